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
 *     probe  rt_probe() of tests/support/rt_probe.c (a dlopened library that calls each function once), which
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

#include "fmi2Functions.h"
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#endif
#include "fmi3Functions.h"
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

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

/* ---- stdio */
NEXT(FILE *, fopen, (const char *, const char *));
NEXT(FILE *, fdopen, (int, const char *));
NEXT(FILE *, freopen, (const char *, const char *, FILE *));
NEXT(int, fclose, (FILE *));
NEXT(size_t, fread, (void *, size_t, size_t, FILE *));
NEXT(size_t, fwrite, (const void *, size_t, size_t, FILE *));
NEXT(char *, fgets, (char *, int, FILE *));
NEXT(int, fputs, (const char *, FILE *));
NEXT(int, fputc, (int, FILE *));
NEXT(int, putchar, (int));
NEXT(int, puts, (const char *));
NEXT(int, vprintf, (const char *, va_list));
NEXT(int, vfprintf, (FILE *, const char *, va_list));
NEXT(int, fflush, (FILE *));
NEXT(int, fseek, (FILE *, long, int));
NEXT(long, ftell, (FILE *));
NEXT(void, perror, (const char *));

FILE *fopen(const char *path, const char *mode) {
    HIT(fopen);
    return real_fopen(path, mode);
}
FILE *fdopen(int fd, const char *mode) {
    HIT(fdopen);
    return real_fdopen(fd, mode);
}
FILE *freopen(const char *path, const char *mode, FILE *f) {
    HIT(freopen);
    return real_freopen(path, mode, f);
}
int fclose(FILE *f) {
    HIT(fclose);
    return real_fclose(f);
}
size_t fread(void *p, size_t size, size_t n, FILE *f) {
    HIT(fread);
    return real_fread(p, size, n, f);
}
size_t fwrite(const void *p, size_t size, size_t n, FILE *f) {
    HIT(fwrite);
    return real_fwrite(p, size, n, f);
}
char *fgets(char *s, int n, FILE *f) {
    HIT(fgets);
    return real_fgets(s, n, f);
}
int fputs(const char *s, FILE *f) {
    HIT(fputs);
    return real_fputs(s, f);
}
int fputc(int c, FILE *f) {
    HIT(fputc);
    return real_fputc(c, f);
}
int putchar(int c) {
    HIT(putchar);
    return real_putchar(c);
}
int puts(const char *s) {
    HIT(puts);
    return real_puts(s);
}
int printf(const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(printf);
    va_start(ap, fmt);
    r = real_vprintf(fmt, ap);
    va_end(ap);
    return r;
}
int fprintf(FILE *f, const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(fprintf);
    va_start(ap, fmt);
    r = real_vfprintf(f, fmt, ap);
    va_end(ap);
    return r;
}
int vprintf(const char *fmt, va_list ap) {
    HIT(vprintf);
    return real_vprintf(fmt, ap);
}
int vfprintf(FILE *f, const char *fmt, va_list ap) {
    HIT(vfprintf);
    return real_vfprintf(f, fmt, ap);
}
int fflush(FILE *f) {
    HIT(fflush);
    return real_fflush(f);
}
int fseek(FILE *f, long off, int whence) {
    HIT(fseek);
    return real_fseek(f, off, whence);
}
long ftell(FILE *f) {
    HIT(ftell);
    return real_ftell(f);
}
void perror(const char *s) {
    HIT(perror);
    real_perror(s);
}

/* ---- POSIX file descriptors */
NEXT(int, open, (const char *, int, ...));
NEXT(int, open64, (const char *, int, ...));
NEXT(int, openat, (int, const char *, int, ...));
NEXT(int, close, (int));
NEXT(ssize_t, read, (int, void *, size_t));
NEXT(ssize_t, write, (int, const void *, size_t));
NEXT(off_t, lseek, (int, off_t, int));

static mode_t mode_arg(int flags, va_list ap) {
    return (flags & (O_CREAT | O_TMPFILE)) ? (mode_t)va_arg(ap, unsigned int) : 0;
}
int open(const char *path, int flags, ...) {
    va_list ap;
    mode_t m;
    HIT(open);
    va_start(ap, flags);
    m = mode_arg(flags, ap);
    va_end(ap);
    return real_open(path, flags, m);
}
int open64(const char *path, int flags, ...) {
    va_list ap;
    mode_t m;
    HIT(open64);
    va_start(ap, flags);
    m = mode_arg(flags, ap);
    va_end(ap);
    return real_open64(path, flags, m);
}
int openat(int dir, const char *path, int flags, ...) {
    va_list ap;
    mode_t m;
    HIT(openat);
    va_start(ap, flags);
    m = mode_arg(flags, ap);
    va_end(ap);
    return real_openat(dir, path, flags, m);
}
int close(int fd) {
    HIT(close);
    return real_close(fd);
}
ssize_t read(int fd, void *p, size_t n) {
    HIT(read);
    return real_read(fd, p, n);
}
ssize_t write(int fd, const void *p, size_t n) {
    HIT(write);
    return real_write(fd, p, n);
}
off_t lseek(int fd, off_t off, int whence) {
    HIT(lseek);
    return real_lseek(fd, off, whence);
}

/* ---- locks */
NEXT(int, pthread_mutex_lock, (pthread_mutex_t *));
NEXT(int, pthread_mutex_trylock, (pthread_mutex_t *));
NEXT(int, pthread_mutex_unlock, (pthread_mutex_t *));
NEXT(int, pthread_rwlock_rdlock, (pthread_rwlock_t *));
NEXT(int, pthread_rwlock_wrlock, (pthread_rwlock_t *));
NEXT(int, pthread_spin_lock, (pthread_spinlock_t *));
NEXT(int, pthread_once, (pthread_once_t *, void (*)(void)));
NEXT(int, sem_wait, (sem_t *));

int pthread_mutex_lock(pthread_mutex_t *m) {
    HIT(pthread_mutex_lock);
    return real_pthread_mutex_lock(m);
}
int pthread_mutex_trylock(pthread_mutex_t *m) {
    HIT(pthread_mutex_trylock);
    return real_pthread_mutex_trylock(m);
}
int pthread_mutex_unlock(pthread_mutex_t *m) {
    HIT(pthread_mutex_unlock);
    return real_pthread_mutex_unlock(m);
}
int pthread_rwlock_rdlock(pthread_rwlock_t *l) {
    HIT(pthread_rwlock_rdlock);
    return real_pthread_rwlock_rdlock(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t *l) {
    HIT(pthread_rwlock_wrlock);
    return real_pthread_rwlock_wrlock(l);
}
int pthread_spin_lock(pthread_spinlock_t *l) {
    HIT(pthread_spin_lock);
    return real_pthread_spin_lock(l);
}
int pthread_once(pthread_once_t *o, void (*init)(void)) {
    HIT(pthread_once);
    return real_pthread_once(o, init);
}
int sem_wait(sem_t *s) {
    HIT(sem_wait);
    return real_sem_wait(s);
}

/* ---- locale and environment */
NEXT(char *, setlocale, (int, const char *));
NEXT(struct lconv *, localeconv, (void));
NEXT(locale_t, newlocale, (int, const char *, locale_t));
NEXT(locale_t, uselocale, (locale_t));
NEXT(void, freelocale, (locale_t));
NEXT(char *, nl_langinfo, (nl_item));
NEXT(char *, getenv, (const char *));
NEXT(char *, secure_getenv, (const char *));

char *setlocale(int cat, const char *name) {
    HIT(setlocale);
    return real_setlocale(cat, name);
}
struct lconv *localeconv(void) {
    HIT(localeconv);
    return real_localeconv();
}
locale_t newlocale(int mask, const char *name, locale_t base) {
    HIT(newlocale);
    return real_newlocale(mask, name, base);
}
locale_t uselocale(locale_t l) {
    HIT(uselocale);
    return real_uselocale(l);
}
void freelocale(locale_t l) {
    HIT(freelocale);
    real_freelocale(l);
}
char *nl_langinfo(nl_item item) {
    HIT(nl_langinfo);
    return real_nl_langinfo(item);
}
char *getenv(const char *name) {
    HIT(getenv);
    return real_getenv(name);
}
char *secure_getenv(const char *name) {
    HIT(secure_getenv);
    return real_secure_getenv(name);
}

/* ---- formatting and parsing numbers (the C library reads LC_NUMERIC's decimal point for these) */
int __snprintf_chk(char *, size_t, int, size_t, const char *, ...);
int __vsnprintf_chk(char *, size_t, int, size_t, const char *, va_list);
int __sprintf_chk(char *, int, size_t, const char *, ...);
int __vsprintf_chk(char *, int, size_t, const char *, va_list);
NEXT(int, vsnprintf, (char *, size_t, const char *, va_list));
NEXT(int, vsprintf, (char *, const char *, va_list));
NEXT(int, __vsnprintf_chk, (char *, size_t, int, size_t, const char *, va_list));
NEXT(int, __vsprintf_chk, (char *, int, size_t, const char *, va_list));
NEXT(double, strtod, (const char *, char **));
NEXT(long, strtol, (const char *, char **, int));

int snprintf(char *s, size_t n, const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(snprintf);
    va_start(ap, fmt);
    r = real_vsnprintf(s, n, fmt, ap);
    va_end(ap);
    return r;
}
int vsnprintf(char *s, size_t n, const char *fmt, va_list ap) {
    HIT(vsnprintf);
    return real_vsnprintf(s, n, fmt, ap);
}
int sprintf(char *s, const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(sprintf);
    va_start(ap, fmt);
    r = real_vsprintf(s, fmt, ap);
    va_end(ap);
    return r;
}
int vsprintf(char *s, const char *fmt, va_list ap) {
    HIT(vsprintf);
    return real_vsprintf(s, fmt, ap);
}
int __snprintf_chk(char *s, size_t n, int flag, size_t slen, const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(__snprintf_chk);
    va_start(ap, fmt);
    r = real___vsnprintf_chk(s, n, flag, slen, fmt, ap);
    va_end(ap);
    return r;
}
int __vsnprintf_chk(char *s, size_t n, int flag, size_t slen, const char *fmt, va_list ap) {
    HIT(__vsnprintf_chk);
    return real___vsnprintf_chk(s, n, flag, slen, fmt, ap);
}
int __sprintf_chk(char *s, int flag, size_t slen, const char *fmt, ...) {
    va_list ap;
    int r;
    HIT(__sprintf_chk);
    va_start(ap, fmt);
    r = real___vsprintf_chk(s, flag, slen, fmt, ap);
    va_end(ap);
    return r;
}
int __vsprintf_chk(char *s, int flag, size_t slen, const char *fmt, va_list ap) {
    HIT(__vsprintf_chk);
    return real___vsprintf_chk(s, flag, slen, fmt, ap);
}
double strtod(const char *s, char **end) {
    HIT(strtod);
    return real_strtod(s, end);
}
long strtol(const char *s, char **end, int base) {
    HIT(strtol);
    return real_strtol(s, end, base);
}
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
NEXT(void *, memcpy, (void *, const void *, size_t));
NEXT(void *, memmove, (void *, const void *, size_t));
NEXT(void *, memset, (void *, int, size_t));
NEXT(void *, memchr, (const void *, int, size_t));
NEXT(size_t, strlen, (const char *));
NEXT(char *, strchr, (const char *, int));
NEXT(int, strcmp, (const char *, const char *));
NEXT(double, cos, (double));
NEXT(double, sin, (double));
NEXT(double, exp, (double));
NEXT(double, log, (double));
NEXT(double, sqrt, (double));
NEXT(double, pow, (double, double));
NEXT(double, floor, (double));
NEXT(double, ceil, (double));
NEXT(double, fabs, (double));
NEXT(double, frexp, (double, int *));
NEXT(double, ldexp, (double, int));

void *memcpy(void *d, const void *s, size_t n) {
    HIT(memcpy);
    return real_memcpy(d, s, n);
}
void *memmove(void *d, const void *s, size_t n) {
    HIT(memmove);
    return real_memmove(d, s, n);
}
void *memset(void *d, int c, size_t n) {
    HIT(memset);
    return real_memset(d, c, n);
}
void *memchr(const void *p, int c, size_t n) {
    HIT(memchr);
    return real_memchr(p, c, n);
}
size_t strlen(const char *s) {
    HIT(strlen);
    return real_strlen(s);
}
char *strchr(const char *s, int c) {
    HIT(strchr);
    return real_strchr(s, c);
}
int strcmp(const char *a, const char *b) {
    HIT(strcmp);
    return real_strcmp(a, b);
}
double cos(double x) {
    HIT(cos);
    return real_cos(x);
}
double sin(double x) {
    HIT(sin);
    return real_sin(x);
}
double exp(double x) {
    HIT(exp);
    return real_exp(x);
}
double log(double x) {
    HIT(log);
    return real_log(x);
}
double sqrt(double x) {
    HIT(sqrt);
    return real_sqrt(x);
}
double pow(double x, double y) {
    HIT(pow);
    return real_pow(x, y);
}
double floor(double x) {
    HIT(floor);
    return real_floor(x);
}
double ceil(double x) {
    HIT(ceil);
    return real_ceil(x);
}
double fabs(double x) {
    HIT(fabs);
    return real_fabs(x);
}
double frexp(double x, int *e) {
    HIT(frexp);
    return real_frexp(x, e);
}
double ldexp(double x, int e) {
    HIT(ldexp);
    return real_ldexp(x, e);
}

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
static void *lib;

static void *sym(const char *name) {
    void *p = dlsym(lib, name);
    if (p == NULL) die("missing symbol", name);
    return p;
}
#define BIND(var, name) memcpy(&(var), &(void *){sym(name)}, sizeof(var))

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2TerminateTYPE *terminate;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2DoStepTYPE *do_step;
    fmi2GetRealStatusTYPE *get_real_status;
    fmi2GetBooleanStatusTYPE *get_boolean_status;
    fmi2GetDirectionalDerivativeTYPE *dirder;
} Api2;

typedef struct {
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3FreeInstanceTYPE *free_instance;
    fmi3EnterInitializationModeTYPE *enter;
    fmi3ExitInitializationModeTYPE *exit_init;
    fmi3TerminateTYPE *terminate;
    fmi3GetFloat64TYPE *get_float64;
    fmi3GetInt32TYPE *get_int32;
    fmi3GetBooleanTYPE *get_boolean;
    fmi3SetFloat64TYPE *set_float64;
    fmi3SetInt32TYPE *set_int32;
    fmi3SetBooleanTYPE *set_boolean;
    fmi3DoStepTYPE *do_step;
    fmi3GetDirectionalDerivativeTYPE *dirder;
} Api3;

static Api2 A2;
static Api3 A3;
static void *inst;

/* values read: one slot per variable of each type, and the ranges seen */
static double rvals[MAX_VARS], rmin[MAX_VARS], rmax[MAX_VARS];
static int ivals[MAX_VARS];
static fmi2Boolean bvals2[MAX_VARS];
static fmi3Boolean bvals3[MAX_VARS];
static unsigned long seen[2][MAX_VARS];

static void bind_api(void) {
    if (P.fmi == 2) {
        BIND(A2.instantiate, "fmi2Instantiate"), BIND(A2.free_instance, "fmi2FreeInstance");
        BIND(A2.setup, "fmi2SetupExperiment"), BIND(A2.enter, "fmi2EnterInitializationMode");
        BIND(A2.exit_init, "fmi2ExitInitializationMode"), BIND(A2.terminate, "fmi2Terminate");
        BIND(A2.get_real, "fmi2GetReal"), BIND(A2.get_integer, "fmi2GetInteger");
        BIND(A2.get_boolean, "fmi2GetBoolean"), BIND(A2.set_real, "fmi2SetReal");
        BIND(A2.set_integer, "fmi2SetInteger"), BIND(A2.set_boolean, "fmi2SetBoolean");
        BIND(A2.do_step, "fmi2DoStep"), BIND(A2.get_real_status, "fmi2GetRealStatus");
        BIND(A2.get_boolean_status, "fmi2GetBooleanStatus"), BIND(A2.dirder, "fmi2GetDirectionalDerivative");
    } else {
        BIND(A3.instantiate, "fmi3InstantiateCoSimulation"), BIND(A3.free_instance, "fmi3FreeInstance");
        BIND(A3.enter, "fmi3EnterInitializationMode"), BIND(A3.exit_init, "fmi3ExitInitializationMode");
        BIND(A3.terminate, "fmi3Terminate"), BIND(A3.get_float64, "fmi3GetFloat64");
        BIND(A3.get_int32, "fmi3GetInt32"), BIND(A3.get_boolean, "fmi3GetBoolean");
        BIND(A3.set_float64, "fmi3SetFloat64"), BIND(A3.set_int32, "fmi3SetInt32");
        BIND(A3.set_boolean, "fmi3SetBoolean"), BIND(A3.do_step, "fmi3DoStep");
        BIND(A3.dirder, "fmi3GetDirectionalDerivative");
    }
}

static void set_param(int i) {
    unsigned vr = P.param_vr[i];
    double v = P.param_value[i];
    char t = P.param_type[i];
    if (P.fmi == 2) {
        fmi2Integer iv = (fmi2Integer)v;
        fmi2Boolean bv = v != 0.0;
        if (t == 'R') CHECK("fmi2SetReal", A2.set_real(inst, &vr, 1, &v));
        if (t == 'I') CHECK("fmi2SetInteger", A2.set_integer(inst, &vr, 1, &iv));
        if (t == 'B') CHECK("fmi2SetBoolean", A2.set_boolean(inst, &vr, 1, &bv));
    } else {
        fmi3Int32 iv = (fmi3Int32)v;
        fmi3Boolean bv = v != 0.0;
        if (t == 'R') CHECK("fmi3SetFloat64", A3.set_float64(inst, &vr, 1, &v, 1));
        if (t == 'I') CHECK("fmi3SetInt32", A3.set_int32(inst, &vr, 1, &iv, 1));
        if (t == 'B') CHECK("fmi3SetBoolean", A3.set_boolean(inst, &vr, 1, &bv, 1));
    }
}

static void instantiate(void) {
    int i;
    if (P.fmi == 2) {
        static fmi2CallbackFunctions cb = {logger2, cb_alloc, cb_free, NULL, NULL};
        inst = A2.instantiate("rt", fmi2CoSimulation, P.guid, "file:///nonexistent", &cb, fmi2False, fmi2True);
        if (inst == NULL) fail("fmi2Instantiate", 3);
        CHECK("fmi2SetupExperiment", A2.setup(inst, fmi2False, 0.0, 0.0, fmi2True, P.h * (double)P.n));
    } else {
        inst = A3.instantiate("rt", P.guid, NULL, fmi3False, fmi3True, fmi3False, fmi3False, NULL, 0, NULL, logger3,
                              NULL);
        if (inst == NULL) fail("fmi3InstantiateCoSimulation", 3);
    }
    for (i = 0; i < P.n_param; i++) set_param(i);
    if (P.fmi == 2)
        CHECK("fmi2EnterInitializationMode", A2.enter(inst));
    else
        CHECK("fmi3EnterInitializationMode", A3.enter(inst, fmi3False, 0.0, 0.0, fmi3True, P.h * (double)P.n));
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
        CHECK("fmi2SetReal", A2.set_real(inst, in_vr, (size_t)P.n_slot, in_val));
        if (P.single)
            for (i = 0; i < P.n_slot; i++) CHECK("fmi2SetReal", A2.set_real(inst, &in_vr[i], 1, &in_val[i]));
    } else {
        CHECK("fmi3SetFloat64", A3.set_float64(inst, in_vr, (size_t)P.n_slot, in_val, (size_t)P.n_slot));
        if (P.single)
            for (i = 0; i < P.n_slot; i++)
                CHECK("fmi3SetFloat64", A3.set_float64(inst, &in_vr[i], 1, &in_val[i], 1));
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
        if (nr) CHECK("fmi2GetReal", A2.get_real(inst, P.get_vr[0], nr, rvals));
        if (ni) CHECK("fmi2GetInteger", A2.get_integer(inst, P.get_vr[1], ni, ivals));
        if (nb) CHECK("fmi2GetBoolean", A2.get_boolean(inst, P.get_vr[2], nb, bvals2));
        if (P.single) {
            for (i = 0; i < nr; i++) CHECK("fmi2GetReal", A2.get_real(inst, &P.get_vr[0][i], 1, &rvals[i]));
            for (i = 0; i < ni; i++) CHECK("fmi2GetInteger", A2.get_integer(inst, &P.get_vr[1][i], 1, &ivals[i]));
            for (i = 0; i < nb; i++) CHECK("fmi2GetBoolean", A2.get_boolean(inst, &P.get_vr[2][i], 1, &bvals2[i]));
        }
        CHECK("fmi2GetRealStatus", A2.get_real_status(inst, fmi2LastSuccessfulTime, &last));
        CHECK("fmi2GetBooleanStatus", A2.get_boolean_status(inst, fmi2Terminated, &terminated));
        if (P.has_dirder) {
            double seed = 1.0, d;
            CHECK("fmi2GetDirectionalDerivative", A2.dirder(inst, &P.dir_unknown, 1, &P.dir_known, 1, &seed, &d));
        }
    } else {
        if (nr) CHECK("fmi3GetFloat64", A3.get_float64(inst, P.get_vr[0], nr, rvals, nr));
        if (ni) CHECK("fmi3GetInt32", A3.get_int32(inst, P.get_vr[1], ni, ivals, ni));
        if (nb) CHECK("fmi3GetBoolean", A3.get_boolean(inst, P.get_vr[2], nb, bvals3, nb));
        if (P.single) {
            for (i = 0; i < nr; i++) CHECK("fmi3GetFloat64", A3.get_float64(inst, &P.get_vr[0][i], 1, &rvals[i], 1));
            for (i = 0; i < ni; i++) CHECK("fmi3GetInt32", A3.get_int32(inst, &P.get_vr[1][i], 1, &ivals[i], 1));
            for (i = 0; i < nb; i++) CHECK("fmi3GetBoolean", A3.get_boolean(inst, &P.get_vr[2][i], 1, &bvals3[i], 1));
        }
        if (P.has_dirder) {
            double seed = 1.0, d;
            CHECK("fmi3GetDirectionalDerivative",
                  A3.dirder(inst, &P.dir_unknown, 1, &P.dir_known, 1, &seed, 1, &d, 1));
        }
    }
    note();
}

static int do_step(double t) {
    if (P.fmi == 2) return (int)A2.do_step(inst, t, P.h, fmi2True);
    {
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        return (int)A3.do_step(inst, t, P.h, fmi3True, &event, &terminate, &early, &last);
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
    lib = dlopen(P.lib, RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) die("dlopen failed", dlerror());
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
          P.fmi == 2 ? (int)A2.exit_init(inst) : (int)A3.exit_init(inst));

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
          P.fmi == 2 ? (int)A2.terminate(inst) : (int)A3.terminate(inst));
    if (P.fmi == 2)
        A2.free_instance(inst);
    else
        A3.free_instance(inst);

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
