/*
 * rt_host.c - a C host that checks what a real-time target needs of a native FMU and times its doStep.
 *
 * It dlopens one FMU binary (FMI 2.0 or 3.0), sets parameters, initializes it, runs N communication steps
 * of h with its inputs driven as the plan says, and reads every listed variable after each step.  The host
 * defines malloc, calloc, realloc, free, the libc functions that do file I/O, take locks, read the locale or
 * the environment, or format and parse numbers, and the memory, string and libm functions the FMU binaries
 * import; each counts its call and forwards to glibc.  Linked with -rdynamic, these definitions are the ones
 * the FMU's references resolve to, so every call the FMU makes to them is counted, per phase:
 *     init   fmi2Instantiate / fmi3InstantiateCoSimulation up to the end of exitInitializationMode
 *     step   after initialization, before terminate: the sets, doSteps, gets (expected: libm and memcpy only)
 *     end    terminate and freeInstance
 *     probe  rt_probe() of hosts/rt_probe.c (a dlopened library that calls each function once), which
 *            shows that every wrapper is reached from a library loaded like the FMU
 * The FMI 2.0 allocateMemory / freeMemory callbacks count their calls too.  With `mode time` the host takes
 * clock_gettime(CLOCK_MONOTONIC) around each doStep into an array allocated before the run and prints the
 * percentiles.
 *
 *     rt_host PLAN
 *
 * PLAN, one directive per line:
 *     fmi 2|3
 *     lib PATH                  the FMU binary (binaries/linux64/<id>.so, binaries/x86_64-linux/<id>.so)
 *     guid GUID                 the GUID (FMI 2.0) or instantiation token (FMI 3.0)
 *     param R|I|B VR VALUE      a value set before initialization
 *     get R|I|B VR...           variables read after each step: one call per type
 *     input VR OFFSET AMP FREQ PHASE T_ON T_OFF
 *                               a term of an input set before each step (one call for all inputs): for
 *                               T_ON <= t < T_OFF OFFSET + AMP sin(2 pi FREQ t + PHASE), else 0; the terms of
 *                               one input add up
 *     single 1                  also set each input and get each variable in a call of its own
 *     dirder UNKNOWN KNOWN      a directional derivative after each step
 *     run H N                   N steps of H from t = 0
 *     mode count|time
 *     probe PATH                dlopen PATH and call its rt_probe() first (phase probe)
 * Output, count mode: "count PHASE FUNCTION N" for each counted function, "callback_alloc PHASE N",
 * "messages PHASE N", "message PHASE STATUS TEXT" (the first few), "range VR MIN MAX" per Real read,
 * "seen VR MASK" per Integer / Boolean read (bit v for a value v in 0..31).  Time mode: "time N P50 P99 P999
 * MAX MEAN" in ns, and "timer P50", the median of two clock_gettime calls with nothing between them.  A call
 * that returns more than Warning stops the host with exit status 1.
 * Built with -DRT_NO_SHIM (the timing build of benchmarks/bench_realtime.py) it defines none of them and only
 * times.  C99, POSIX and glibc (the allocators forward to __libc_malloc & co., the others to
 * dlsym(RTLD_NEXT); link with -Wl,--no-as-needed -lm so that libm is there to forward to); used by
 * tests/fmus/test_native_realtime.py and benchmarks/bench_realtime.py.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <semaphore.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"
#include "fmu_loader.h"

/* ------------------------------------------------------------------------------------------ counting */
enum { PH_SETUP, PH_INIT, PH_STEP, PH_END, PH_PROBE, N_PHASES };
static const char *const phase_names[N_PHASES] = {"setup", "init", "step", "end", "probe"};
static int phase = PH_SETUP;

#define COUNTED(X)                                                                                           \
    X(malloc) X(calloc) X(realloc) X(free) X(posix_memalign) X(aligned_alloc)                                \
    X(fopen) X(fdopen) X(freopen) X(fclose) X(fread) X(fwrite) X(fgets) X(fputs) X(fputc) X(putchar)          \
    X(puts) X(printf) X(fprintf) X(vprintf) X(vfprintf) X(fflush) X(fseek) X(ftell) X(perror)                 \
    X(open) X(open64) X(openat) X(close) X(read) X(write) X(lseek)                                           \
    X(pthread_mutex_lock) X(pthread_mutex_trylock) X(pthread_mutex_unlock) X(pthread_rwlock_rdlock)          \
    X(pthread_rwlock_wrlock) X(pthread_spin_lock) X(pthread_once) X(sem_wait)                                \
    X(setlocale) X(localeconv) X(newlocale) X(uselocale) X(freelocale) X(nl_langinfo)                        \
    X(getenv) X(secure_getenv)                                                                               \
    X(snprintf) X(vsnprintf) X(sprintf) X(vsprintf) X(__snprintf_chk) X(__vsnprintf_chk) X(__sprintf_chk)   \
    X(__vsprintf_chk) X(strtod) X(strtol) X(atoi) X(atof)                                                    \
    X(memcpy) X(memmove) X(memset) X(memchr) X(strlen) X(strchr) X(strcmp)                                   \
    X(cos) X(sin) X(exp) X(log) X(sqrt) X(pow) X(floor) X(ceil) X(fabs) X(frexp) X(ldexp)

#define AS_ID(f) ID_##f,
enum { COUNTED(AS_ID) N_COUNTED };
#define AS_NAME(f) #f,
static const char *const counted_names[N_COUNTED] = {COUNTED(AS_NAME)};
static unsigned long counts[N_PHASES][N_COUNTED];
static unsigned long cb_allocs[N_PHASES], messages[N_PHASES];

#define HIT(f) (counts[phase][ID_##f]++)

#define NEXT(ret, name, args) \
    typedef ret name##_fn args;   \
    static name##_fn *real_##name
/* a union, not memcpy: memcpy is one of the functions counted here */
#define RESOLVE(name)                   \
    do {                                \
        union {                         \
            void *p;                    \
            name##_fn *f;               \
        } u_;                           \
        u_.p = next_sym(#name);         \
        real_##name = u_.f;             \
    } while (0)

#ifndef RT_NO_SHIM /* the timing build (-DRT_NO_SHIM) leaves libc alone: no wrapper inside a timed call */
/* the next definition of a symbol (glibc's), resolved once before anything is counted */
static void *next_sym(const char *name) {
    void *p = dlsym(RTLD_NEXT, name);
    if (p == NULL) { /* dprintf is not counted, so it works before the wrappers are resolved */
        dprintf(2, "rt_host: %s is not in the C library\n", name);
        _exit(3);
    }
    return p;
}

/* ---- allocation: glibc's own entry points, so no dlsym (which allocates) is needed */
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
extern void *__libc_memalign(size_t, size_t);

void *malloc(size_t n) {
    HIT(malloc);
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t size) {
    HIT(calloc);
    return __libc_calloc(n, size);
}
void *realloc(void *p, size_t n) {
    HIT(realloc);
    return __libc_realloc(p, n);
}
void free(void *p) {
    if (p != NULL) HIT(free);
    __libc_free(p);
}
int posix_memalign(void **out, size_t align, size_t n) {
    HIT(posix_memalign);
    *out = __libc_memalign(align, n);
    return *out == NULL && n > 0 ? ENOMEM : 0;
}
void *aligned_alloc(size_t align, size_t n) {
    HIT(aligned_alloc);
    return __libc_memalign(align, n);
}

/* one wrapper a line: `WRAP(ret, name, (parameters), (arguments))` declares real_name, glibc's definition, and
 * defines name, which counts the call and forwards it */
#define WRAP(ret, name, params, args) \
    NEXT(ret, name, params);          \
    ret name params {                 \
        HIT(name);                    \
        return real_##name args;      \
    }
/* a variadic one, forwarded to the va_list function `via` */
#define WRAP_VA(name, via, params, last, args) \
    int name params {                          \
        va_list ap;                            \
        int r;                                 \
        HIT(name);                             \
        va_start(ap, last);                    \
        r = real_##via args;                   \
        va_end(ap);                            \
        return r;                              \
    }
#define WRAP_VOID(name, params, args) \
    NEXT(void, name, params);         \
    void name params {                \
        HIT(name);                    \
        real_##name args;             \
    }

/* ---- stdio */
WRAP(FILE *, fopen, (const char *path, const char *mode), (path, mode))
WRAP(FILE *, fdopen, (int fd, const char *mode), (fd, mode))
WRAP(FILE *, freopen, (const char *path, const char *mode, FILE *f), (path, mode, f))
WRAP(int, fclose, (FILE *f), (f))
WRAP(size_t, fread, (void *p, size_t size, size_t n, FILE *f), (p, size, n, f))
WRAP(size_t, fwrite, (const void *p, size_t size, size_t n, FILE *f), (p, size, n, f))
WRAP(char *, fgets, (char *s, int n, FILE *f), (s, n, f))
WRAP(int, fputs, (const char *s, FILE *f), (s, f))
WRAP(int, fputc, (int c, FILE *f), (c, f))
WRAP(int, putchar, (int c), (c))
WRAP(int, puts, (const char *s), (s))
WRAP(int, vprintf, (const char *fmt, va_list ap), (fmt, ap))
WRAP(int, vfprintf, (FILE *f, const char *fmt, va_list ap), (f, fmt, ap))
WRAP(int, fflush, (FILE *f), (f))
WRAP(int, fseek, (FILE *f, long off, int whence), (f, off, whence))
WRAP(long, ftell, (FILE *f), (f))
WRAP_VOID(perror, (const char *s), (s))
WRAP_VA(printf, vprintf, (const char *fmt, ...), fmt, (fmt, ap))
WRAP_VA(fprintf, vfprintf, (FILE *f, const char *fmt, ...), fmt, (f, fmt, ap))

/* ---- POSIX file descriptors: open's third argument, the mode, is there only when a file may be created */
#define WRAP_OPEN(name, params, args)                                               \
    NEXT(int, name, params);                                                        \
    int name params {                                                               \
        va_list ap;                                                                 \
        mode_t m;                                                                   \
        HIT(name);                                                                  \
        va_start(ap, flags);                                                        \
        m = (flags & (O_CREAT | O_TMPFILE)) ? (mode_t)va_arg(ap, unsigned int) : 0; \
        va_end(ap);                                                                 \
        return real_##name args;                                                    \
    }
WRAP_OPEN(open, (const char *path, int flags, ...), (path, flags, m))
WRAP_OPEN(open64, (const char *path, int flags, ...), (path, flags, m))
WRAP_OPEN(openat, (int dir, const char *path, int flags, ...), (dir, path, flags, m))
WRAP(int, close, (int fd), (fd))
WRAP(ssize_t, read, (int fd, void *p, size_t n), (fd, p, n))
WRAP(ssize_t, write, (int fd, const void *p, size_t n), (fd, p, n))
WRAP(off_t, lseek, (int fd, off_t off, int whence), (fd, off, whence))

/* ---- locks */
WRAP(int, pthread_mutex_lock, (pthread_mutex_t *m), (m))
WRAP(int, pthread_mutex_trylock, (pthread_mutex_t *m), (m))
WRAP(int, pthread_mutex_unlock, (pthread_mutex_t *m), (m))
WRAP(int, pthread_rwlock_rdlock, (pthread_rwlock_t *l), (l))
WRAP(int, pthread_rwlock_wrlock, (pthread_rwlock_t *l), (l))
WRAP(int, pthread_spin_lock, (pthread_spinlock_t *l), (l))
WRAP(int, pthread_once, (pthread_once_t *o, void (*init)(void)), (o, init))
WRAP(int, sem_wait, (sem_t *s), (s))

/* ---- locale and environment */
WRAP(char *, setlocale, (int cat, const char *name), (cat, name))
WRAP(struct lconv *, localeconv, (void), ())
WRAP(locale_t, newlocale, (int mask, const char *name, locale_t base), (mask, name, base))
WRAP(locale_t, uselocale, (locale_t l), (l))
WRAP_VOID(freelocale, (locale_t l), (l))
WRAP(char *, nl_langinfo, (nl_item item), (item))
WRAP(char *, getenv, (const char *name), (name))
WRAP(char *, secure_getenv, (const char *name), (name))

/* ---- formatting and parsing numbers (the C library reads LC_NUMERIC's decimal point for these) */
int __snprintf_chk(char *, size_t, int, size_t, const char *, ...);
int __vsnprintf_chk(char *, size_t, int, size_t, const char *, va_list);
int __sprintf_chk(char *, int, size_t, const char *, ...);
int __vsprintf_chk(char *, int, size_t, const char *, va_list);
WRAP(int, vsnprintf, (char *s, size_t n, const char *fmt, va_list ap), (s, n, fmt, ap))
WRAP(int, vsprintf, (char *s, const char *fmt, va_list ap), (s, fmt, ap))
WRAP(int, __vsnprintf_chk, (char *s, size_t n, int flag, size_t slen, const char *fmt, va_list ap),
     (s, n, flag, slen, fmt, ap))
WRAP(int, __vsprintf_chk, (char *s, int flag, size_t slen, const char *fmt, va_list ap), (s, flag, slen, fmt, ap))
WRAP_VA(snprintf, vsnprintf, (char *s, size_t n, const char *fmt, ...), fmt, (s, n, fmt, ap))
WRAP_VA(sprintf, vsprintf, (char *s, const char *fmt, ...), fmt, (s, fmt, ap))
WRAP_VA(__snprintf_chk, __vsnprintf_chk, (char *s, size_t n, int flag, size_t slen, const char *fmt, ...), fmt,
        (s, n, flag, slen, fmt, ap))
WRAP_VA(__sprintf_chk, __vsprintf_chk, (char *s, int flag, size_t slen, const char *fmt, ...), fmt,
        (s, flag, slen, fmt, ap))
WRAP(double, strtod, (const char *s, char **end), (s, end))
WRAP(long, strtol, (const char *s, char **end, int base), (s, end, base))
int atoi(const char *s) {
    HIT(atoi);
    return (int)real_strtol(s, NULL, 10);
}
double atof(const char *s) {
    HIT(atof);
    return real_strtod(s, NULL);
}

/* ---- memory, strings and libm: the rest of what the FMU binaries import, so that every call they make into
 * the C library is seen (the step path's own calls are among these) */
WRAP(void *, memcpy, (void *d, const void *s, size_t n), (d, s, n))
WRAP(void *, memmove, (void *d, const void *s, size_t n), (d, s, n))
WRAP(void *, memset, (void *d, int c, size_t n), (d, c, n))
WRAP(void *, memchr, (const void *p, int c, size_t n), (p, c, n))
WRAP(size_t, strlen, (const char *s), (s))
WRAP(char *, strchr, (const char *s, int c), (s, c))
WRAP(int, strcmp, (const char *a, const char *b), (a, b))
WRAP(double, cos, (double x), (x))
WRAP(double, sin, (double x), (x))
WRAP(double, exp, (double x), (x))
WRAP(double, log, (double x), (x))
WRAP(double, sqrt, (double x), (x))
WRAP(double, pow, (double x, double y), (x, y))
WRAP(double, floor, (double x), (x))
WRAP(double, ceil, (double x), (x))
WRAP(double, fabs, (double x), (x))
WRAP(double, frexp, (double x, int *e), (x, e))
WRAP(double, ldexp, (double x, int e), (x, e))

#define HOST_SIN real_sin /* the host's own sines must not count as the FMU's */
#define HOST_CEIL real_ceil

static void resolve_all(void) {
    /* the string functions first: dlsym and the others may use them */
    RESOLVE(memcpy); RESOLVE(memmove); RESOLVE(memset); RESOLVE(memchr); RESOLVE(strlen); RESOLVE(strchr);
    RESOLVE(strcmp);
    RESOLVE(fopen); RESOLVE(fdopen); RESOLVE(freopen); RESOLVE(fclose); RESOLVE(fread); RESOLVE(fwrite);
    RESOLVE(fgets); RESOLVE(fputs); RESOLVE(fputc); RESOLVE(putchar); RESOLVE(puts); RESOLVE(vprintf);
    RESOLVE(vfprintf); RESOLVE(fflush); RESOLVE(fseek); RESOLVE(ftell); RESOLVE(perror);
    RESOLVE(open); RESOLVE(open64); RESOLVE(openat); RESOLVE(close); RESOLVE(read); RESOLVE(write); RESOLVE(lseek);
    RESOLVE(pthread_mutex_lock); RESOLVE(pthread_mutex_trylock); RESOLVE(pthread_mutex_unlock);
    RESOLVE(pthread_rwlock_rdlock); RESOLVE(pthread_rwlock_wrlock); RESOLVE(pthread_spin_lock);
    RESOLVE(pthread_once); RESOLVE(sem_wait);
    RESOLVE(setlocale); RESOLVE(localeconv); RESOLVE(newlocale); RESOLVE(uselocale); RESOLVE(freelocale);
    RESOLVE(nl_langinfo); RESOLVE(getenv); RESOLVE(secure_getenv);
    RESOLVE(vsnprintf); RESOLVE(vsprintf); RESOLVE(__vsnprintf_chk); RESOLVE(__vsprintf_chk);
    RESOLVE(strtod); RESOLVE(strtol);
    RESOLVE(cos); RESOLVE(sin); RESOLVE(exp); RESOLVE(log); RESOLVE(sqrt); RESOLVE(pow); RESOLVE(floor);
    RESOLVE(ceil); RESOLVE(fabs); RESOLVE(frexp); RESOLVE(ldexp);
}
#else
#define HOST_SIN sin
#define HOST_CEIL ceil
static void resolve_all(void) {}
#endif /* RT_NO_SHIM */

/* ------------------------------------------------------------------------------------------ the plan */
#define MAX_VARS 512
#define MAX_KEPT 8

typedef struct {
    unsigned vr;
    int slot; /* index of its variable in the set call: the inputs of one variable add up */
    double offset, amp, freq, phase, t_on, t_off;
} Input;

static struct {
    int fmi, single, timed;
    char lib[4096], guid[256], probe[4096];
    int n_param;
    char param_type[MAX_VARS];
    unsigned param_vr[MAX_VARS];
    double param_value[MAX_VARS];
    int n_get[3];
    unsigned get_vr[3][MAX_VARS];
    int n_input, n_slot;
    Input input[MAX_VARS];
    int has_dirder;
    unsigned dir_unknown, dir_known;
    double h;
    long n;
} P;

static unsigned in_vr[MAX_VARS]; /* the inputs, one slot per variable */
static double in_val[MAX_VARS];

static int type_index(char c) { return c == 'R' ? 0 : (c == 'I' ? 1 : (c == 'B' ? 2 : -1)); }

static void die(const char *what, const char *detail) {
    fprintf(stderr, "rt_host: %s: %s\n", what, detail);
    exit(2);
}

/* the next word of the directive `what`, which must have one */
static char *arg(const char *what) {
    char *t = strtok(NULL, " \t\r\n");
    if (t == NULL) die("a directive lacks a value", what);
    return t;
}

static void read_plan(const char *path) {
    static char line[65536];
    FILE *f = fopen(path, "r");
    if (f == NULL) die("cannot open the plan", path);
    P.h = 1e-3;
    while (fgets(line, sizeof line, f)) {
        char *tok = strtok(line, " \t\r\n");
        if (tok == NULL) continue;
        if (strcmp(tok, "fmi") == 0) {
            P.fmi = atoi(arg(tok));
        } else if (strcmp(tok, "lib") == 0 || strcmp(tok, "guid") == 0 || strcmp(tok, "probe") == 0) {
            char *dst = tok[0] == 'l' ? P.lib : (tok[0] == 'g' ? P.guid : P.probe);
            size_t cap = tok[0] == 'g' ? sizeof P.guid : sizeof P.lib;
            char *v = strtok(NULL, "\r\n");
            if (v == NULL || strlen(v) >= cap) die("bad directive", tok);
            memcpy(dst, v, strlen(v) + 1);
        } else if (strcmp(tok, "param") == 0) {
            char *t = arg(tok), *vr = arg(tok), *v = arg(tok);
            if (type_index(t[0]) < 0 || P.n_param == MAX_VARS) die("bad directive", "param");
            P.param_type[P.n_param] = t[0];
            P.param_vr[P.n_param] = (unsigned)strtoul(vr, NULL, 10);
            P.param_value[P.n_param++] = strtod(v, NULL);
        } else if (strcmp(tok, "get") == 0) {
            char *t = arg(tok), *vr;
            int k = type_index(t[0]);
            if (k < 0) die("bad directive", "get");
            while ((vr = strtok(NULL, " \t\r\n")) != NULL && P.n_get[k] < MAX_VARS)
                P.get_vr[k][P.n_get[k]++] = (unsigned)strtoul(vr, NULL, 10);
        } else if (strcmp(tok, "input") == 0) {
            Input *in = &P.input[P.n_input];
            double *field[6];
            int i;
            char *vr = arg(tok);
            field[0] = &in->offset, field[1] = &in->amp, field[2] = &in->freq, field[3] = &in->phase;
            field[4] = &in->t_on, field[5] = &in->t_off;
            if (P.n_input == MAX_VARS) die("bad directive", "input");
            in->vr = (unsigned)strtoul(vr, NULL, 10);
            for (in->slot = 0; in->slot < P.n_slot && in_vr[in->slot] != in->vr; in->slot++) continue;
            if (in->slot == P.n_slot) in_vr[P.n_slot++] = in->vr;
            for (i = 0; i < 6; i++) *field[i] = strtod(arg(tok), NULL);
            P.n_input++;
        } else if (strcmp(tok, "single") == 0) {
            P.single = atoi(arg(tok));
        } else if (strcmp(tok, "dirder") == 0) {
            P.has_dirder = 1;
            P.dir_unknown = (unsigned)strtoul(arg(tok), NULL, 10);
            P.dir_known = (unsigned)strtoul(arg(tok), NULL, 10);
        } else if (strcmp(tok, "run") == 0) {
            P.h = strtod(arg(tok), NULL);
            P.n = strtol(arg(tok), NULL, 10);
        } else if (strcmp(tok, "mode") == 0) {
            P.timed = strcmp(arg(tok), "time") == 0;
        } else {
            die("unknown directive", tok);
        }
    }
    fclose(f);
    if (P.fmi != 2 && P.fmi != 3) die("the plan needs", "fmi 2 or fmi 3");
    if (P.lib[0] == '\0' || P.n <= 0) die("the plan needs", "lib and run");
}

/* ------------------------------------------------------------------------------------------ messages */
static struct {
    int phase, status;
    char text[160];
} kept[MAX_KEPT];
static int n_kept;

/* no libc call in here: it runs inside the counted phases */
static void keep(int status, const char *text) {
    size_t i;
    messages[phase]++;
    if (n_kept == MAX_KEPT) return;
    kept[n_kept].phase = phase;
    kept[n_kept].status = status;
    for (i = 0; text != NULL && text[i] != '\0' && i + 1 < sizeof kept[0].text; i++) kept[n_kept].text[i] = text[i];
    kept[n_kept].text[i] = '\0';
    n_kept++;
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...) {
    (void)env, (void)name, (void)category;
    keep((int)status, message);
}
static void *cb_alloc(size_t n, size_t size) {
    cb_allocs[phase]++;
    return calloc(n, size);
}
static void cb_free(void *p) { free(p); }

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env, (void)category;
    keep((int)status, message);
}

static void fail(const char *call, int status) {
    int i;
    fprintf(stderr, "rt_host: %s returned %d in phase %s\n", call, status, phase_names[phase]);
    for (i = 0; i < n_kept; i++) fprintf(stderr, "  [%d] %s\n", kept[i].status, kept[i].text);
    exit(1);
}
#define CHECK(call, expr)                   \
    do {                                    \
        int st_ = (int)(expr);              \
        if (st_ > 1) fail(call, st_);       \
    } while (0)

/* ------------------------------------------------------------------------------------------ the FMU */
static Lib lib;
static Fmi2Calls A2;
static Fmi3Calls A3;
/* what this host calls beyond the shared list: the status after a step, a directional derivative */
static fmi2GetRealStatusTYPE *get_real_status2;
static fmi2GetBooleanStatusTYPE *get_boolean_status2;
static fmi2GetDirectionalDerivativeTYPE *dirder2;
static fmi3GetDirectionalDerivativeTYPE *dirder3;
static void *inst;

/* values read: one slot per variable of each type, and the ranges seen */
static double rvals[MAX_VARS], rmin[MAX_VARS], rmax[MAX_VARS];
static int ivals[MAX_VARS];
static fmi2Boolean bvals2[MAX_VARS];
static fmi3Boolean bvals3[MAX_VARS];
static unsigned long seen[2][MAX_VARS];

static void bind_api(void) {
    if (P.fmi == 2) {
        bind_fmi2(lib, &A2);
        FMU_BIND(lib, get_real_status2, "fmi2GetRealStatus");
        FMU_BIND(lib, get_boolean_status2, "fmi2GetBooleanStatus");
        FMU_BIND(lib, dirder2, "fmi2GetDirectionalDerivative");
    } else {
        bind_fmi3(lib, &A3);
        FMU_BIND(lib, dirder3, "fmi3GetDirectionalDerivative");
    }
}

static void set_param(int i) {
    const char *call;
    int st = fmu_set_value(P.fmi, &A2, &A3, inst, type_index(P.param_type[i]), P.param_vr[i], P.param_value[i], &call);
    CHECK(call, st);
}

static void instantiate(void) {
    int i;
    if (P.fmi == 2) {
        static fmi2CallbackFunctions cb = {logger2, cb_alloc, cb_free, NULL, NULL};
        inst = A2.fmi2Instantiate("rt", fmi2CoSimulation, P.guid, "file:///nonexistent", &cb, fmi2False, fmi2True);
        if (inst == NULL) fail("fmi2Instantiate", 3);
        CHECK("fmi2SetupExperiment", A2.fmi2SetupExperiment(inst, fmi2False, 0.0, 0.0, fmi2True, P.h * (double)P.n));
    } else {
        inst = A3.fmi3InstantiateCoSimulation("rt", P.guid, NULL, fmi3False, fmi3True, fmi3False, fmi3False, NULL, 0,
                                              NULL, logger3, NULL);
        if (inst == NULL) fail("fmi3InstantiateCoSimulation", 3);
    }
    for (i = 0; i < P.n_param; i++) set_param(i);
    if (P.fmi == 2)
        CHECK("fmi2EnterInitializationMode", A2.fmi2EnterInitializationMode(inst));
    else
        CHECK("fmi3EnterInitializationMode",
              A3.fmi3EnterInitializationMode(inst, fmi3False, 0.0, 0.0, fmi3True, P.h * (double)P.n));
}

static void drive(double t) {
    int i;
    for (i = 0; i < P.n_slot; i++) in_val[i] = 0.0;
    for (i = 0; i < P.n_input; i++) {
        const Input *in = &P.input[i];
        if (t >= in->t_on && t < in->t_off)
            in_val[in->slot] += in->offset + in->amp * HOST_SIN(6.283185307179586 * in->freq * t + in->phase);
    }
}

static void set_inputs(void) {
    int i;
    if (P.n_slot == 0) return;
    if (P.fmi == 2) {
        CHECK("fmi2SetReal", A2.fmi2SetReal(inst, in_vr, (size_t)P.n_slot, in_val));
        if (P.single)
            for (i = 0; i < P.n_slot; i++) CHECK("fmi2SetReal", A2.fmi2SetReal(inst, &in_vr[i], 1, &in_val[i]));
    } else {
        CHECK("fmi3SetFloat64", A3.fmi3SetFloat64(inst, in_vr, (size_t)P.n_slot, in_val, (size_t)P.n_slot));
        if (P.single)
            for (i = 0; i < P.n_slot; i++)
                CHECK("fmi3SetFloat64", A3.fmi3SetFloat64(inst, &in_vr[i], 1, &in_val[i], 1));
    }
}

static void note(void) {
    int i;
    for (i = 0; i < P.n_get[0]; i++) {
        if (rvals[i] < rmin[i]) rmin[i] = rvals[i];
        if (rvals[i] > rmax[i]) rmax[i] = rvals[i];
    }
    for (i = 0; i < P.n_get[1]; i++)
        if (ivals[i] >= 0 && ivals[i] < 32) seen[0][i] |= 1ul << ivals[i];
    for (i = 0; i < P.n_get[2]; i++) seen[1][i] |= 1ul << (P.fmi == 2 ? (bvals2[i] != 0) : (bvals3[i] != 0));
}

static void get_all(void) {
    size_t nr = (size_t)P.n_get[0], ni = (size_t)P.n_get[1], nb = (size_t)P.n_get[2], i;
    if (P.fmi == 2) {
        fmi2Real last;
        fmi2Boolean terminated;
        if (nr) CHECK("fmi2GetReal", A2.fmi2GetReal(inst, P.get_vr[0], nr, rvals));
        if (ni) CHECK("fmi2GetInteger", A2.fmi2GetInteger(inst, P.get_vr[1], ni, ivals));
        if (nb) CHECK("fmi2GetBoolean", A2.fmi2GetBoolean(inst, P.get_vr[2], nb, bvals2));
        if (P.single) {
            for (i = 0; i < nr; i++) CHECK("fmi2GetReal", A2.fmi2GetReal(inst, &P.get_vr[0][i], 1, &rvals[i]));
            for (i = 0; i < ni; i++) CHECK("fmi2GetInteger", A2.fmi2GetInteger(inst, &P.get_vr[1][i], 1, &ivals[i]));
            for (i = 0; i < nb; i++) CHECK("fmi2GetBoolean", A2.fmi2GetBoolean(inst, &P.get_vr[2][i], 1, &bvals2[i]));
        }
        CHECK("fmi2GetRealStatus", get_real_status2(inst, fmi2LastSuccessfulTime, &last));
        CHECK("fmi2GetBooleanStatus", get_boolean_status2(inst, fmi2Terminated, &terminated));
        if (P.has_dirder) {
            double seed = 1.0, d;
            CHECK("fmi2GetDirectionalDerivative", dirder2(inst, &P.dir_unknown, 1, &P.dir_known, 1, &seed, &d));
        }
    } else {
        if (nr) CHECK("fmi3GetFloat64", A3.fmi3GetFloat64(inst, P.get_vr[0], nr, rvals, nr));
        if (ni) CHECK("fmi3GetInt32", A3.fmi3GetInt32(inst, P.get_vr[1], ni, ivals, ni));
        if (nb) CHECK("fmi3GetBoolean", A3.fmi3GetBoolean(inst, P.get_vr[2], nb, bvals3, nb));
        if (P.single) {
            for (i = 0; i < nr; i++) CHECK("fmi3GetFloat64", A3.fmi3GetFloat64(inst, &P.get_vr[0][i], 1, &rvals[i], 1));
            for (i = 0; i < ni; i++) CHECK("fmi3GetInt32", A3.fmi3GetInt32(inst, &P.get_vr[1][i], 1, &ivals[i], 1));
            for (i = 0; i < nb; i++)
                CHECK("fmi3GetBoolean", A3.fmi3GetBoolean(inst, &P.get_vr[2][i], 1, &bvals3[i], 1));
        }
        if (P.has_dirder) {
            double seed = 1.0, d;
            CHECK("fmi3GetDirectionalDerivative",
                  dirder3(inst, &P.dir_unknown, 1, &P.dir_known, 1, &seed, 1, &d, 1));
        }
    }
    note();
}

static int do_step(double t) {
    if (P.fmi == 2) return (int)A2.fmi2DoStep(inst, t, P.h, fmi2True);
    {
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        return (int)A3.fmi3DoStep(inst, t, P.h, fmi3True, &event, &terminate, &early, &last);
    }
}

static int by_value(const void *a, const void *b) {
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* nearest rank: the smallest sample with at least a fraction q of the samples at or below it */
static long long quantile(const long long *s, long n, double q) {
    long k = (long)HOST_CEIL(q * (double)n) - 1;
    return s[k < 0 ? 0 : (k >= n ? n - 1 : k)];
}

int main(int argc, char **argv) {
    long k;
    int i, p, f;
    long long *samples = NULL;
    resolve_all();
    if (argc != 2) die("usage", "rt_host PLAN");
    read_plan(argv[1]);
#ifdef RT_NO_SHIM
    if (!P.timed) die("built with -DRT_NO_SHIM, it counts nothing", "use mode time");
#endif
    if (P.probe[0] != '\0') {
        void (*probe)(void);
        void *h = dlopen(P.probe, RTLD_NOW | RTLD_LOCAL);
        if (h == NULL) die("dlopen failed", dlerror());
        memcpy(&probe, &(void *){dlsym(h, "rt_probe")}, sizeof probe);
        if (probe == NULL) die("missing symbol", "rt_probe");
        phase = PH_PROBE;
        probe();
        phase = PH_SETUP;
    }
    lib = lib_open(P.lib);
    if (lib == NULL) die("dlopen failed", lib_error());
    bind_api();
    if (P.timed) {
        samples = (long long *)malloc((size_t)P.n * sizeof *samples);
        if (samples == NULL) die("out of memory", "samples");
        memset(samples, 0, (size_t)P.n * sizeof *samples); /* touch every page before the run */
    }
    for (i = 0; i < MAX_VARS; i++) rmin[i] = INFINITY, rmax[i] = -INFINITY;

    phase = PH_INIT;
    instantiate();
    drive(0.0);
    set_inputs();
    CHECK(P.fmi == 2 ? "fmi2ExitInitializationMode" : "fmi3ExitInitializationMode",
          P.fmi == 2 ? (int)A2.fmi2ExitInitializationMode(inst) : (int)A3.fmi3ExitInitializationMode(inst));

    phase = PH_STEP;
    get_all();
    for (k = 0; k < P.n; k++) {
        double t = (double)k * P.h;
        int st;
        drive(t);
        set_inputs();
        if (P.timed) {
            struct timespec a, b;
            clock_gettime(CLOCK_MONOTONIC, &a);
            st = do_step(t);
            clock_gettime(CLOCK_MONOTONIC, &b);
            samples[k] = (long long)(b.tv_sec - a.tv_sec) * 1000000000LL + (long long)(b.tv_nsec - a.tv_nsec);
        } else {
            st = do_step(t);
        }
        if (st > 1) fail(P.fmi == 2 ? "fmi2DoStep" : "fmi3DoStep", st);
        get_all();
    }

    phase = PH_END;
    CHECK(P.fmi == 2 ? "fmi2Terminate" : "fmi3Terminate",
          P.fmi == 2 ? (int)A2.fmi2Terminate(inst) : (int)A3.fmi3Terminate(inst));
    if (P.fmi == 2)
        A2.fmi2FreeInstance(inst);
    else
        A3.fmi3FreeInstance(inst);

    phase = PH_SETUP;
    if (P.timed) {
        double sum = 0.0;
        for (k = 0; k < P.n; k++) sum += (double)samples[k];
        qsort(samples, (size_t)P.n, sizeof *samples, by_value);
        printf("time %ld %lld %lld %lld %lld %.1f\n", P.n, quantile(samples, P.n, 0.5), quantile(samples, P.n, 0.99),
               quantile(samples, P.n, 0.999), samples[P.n - 1], sum / (double)P.n);
        /* what the two clock_gettime calls cost without a call between them */
        for (k = 0; k < P.n; k++) {
            struct timespec a, b;
            clock_gettime(CLOCK_MONOTONIC, &a);
            clock_gettime(CLOCK_MONOTONIC, &b);
            samples[k] = (long long)(b.tv_sec - a.tv_sec) * 1000000000LL + (long long)(b.tv_nsec - a.tv_nsec);
        }
        qsort(samples, (size_t)P.n, sizeof *samples, by_value);
        printf("timer %lld\n", quantile(samples, P.n, 0.5));
        free(samples);
        return 0;
    }
    for (p = 0; p < N_PHASES; p++) {
        for (f = 0; f < N_COUNTED; f++) printf("count %s %s %lu\n", phase_names[p], counted_names[f], counts[p][f]);
        printf("callback_alloc %s %lu\nmessages %s %lu\n", phase_names[p], cb_allocs[p], phase_names[p], messages[p]);
    }
    for (i = 0; i < n_kept; i++) printf("message %s %d %s\n", phase_names[kept[i].phase], kept[i].status, kept[i].text);
    for (i = 0; i < P.n_get[0]; i++) printf("range %u %.17g %.17g\n", P.get_vr[0][i], rmin[i], rmax[i]);
    for (i = 0; i < P.n_get[1]; i++) printf("seen %u %lu\n", P.get_vr[1][i], seen[0][i]);
    for (i = 0; i < P.n_get[2]; i++) printf("seen %u %lu\n", P.get_vr[2][i], seen[1][i]);
    return 0;
}
