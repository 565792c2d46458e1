/*
 * stub_fmi2.c - a C stand-in for pythonfmu's library under the guard, for fuzzing the guard's own logic
 * at full speed and with faults pythonfmu does not produce on demand.
 *
 * fuzz/build.py compiles it with the guard's generated table header (GUARD_TABLES_HEADER, the same one
 * fmi2guard.c gets) into binaries/linux64/<id>_pythonfmu.so, the file name the guard loads.  It exports
 * every fmi2 function plus a control interface for the host:
 *
 *   stub_fault(bytes, n)   arm a fault for the next inner call (of one kind of function, or any):
 *                          an odd status (fmi2Pending, out of range), messages with odd statuses, NULL or
 *                          empty categories, NULL, long or '%'-laden messages, fmi2Fatal, a NULL result,
 *                          a state created together with an error, a wrong serialized size;
 *   stub_live(&n, &m, &f)  instances it holds that never returned fmi2Fatal, FMU states it holds, and
 *                          whether any instance returned fmi2Fatal;
 *   stub_reap()            frees them (those the guard leaks on purpose after fmi2Fatal) and disarms
 *                          the fault (the host calls it after each sequence).
 *
 * It also checks what the guard promises its inner library, and aborts (a crash for the fuzzer) when the
 * guard breaks it: no call on an instance after it returned fmi2Fatal, fmi2FreeInstance included; only
 * known value references of the right type; no NULL arrays, non-finite Reals or step sizes <= 0; FMU
 * states only of its own making.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* the names and the record of the variable tables guard.py generates (as fmus/guard/fmi2guard.c has them) */
enum { T_REAL, T_INTEGER, T_BOOLEAN, T_STRING };
enum { C_PARAMETER, C_CALCULATED_PARAMETER, C_INPUT, C_OUTPUT, C_LOCAL, C_INDEPENDENT, V_CONSTANT = 0, V_FIXED,
       V_TUNABLE, V_DISCRETE, V_CONTINUOUS, I_NONE = 0, I_EXACT, I_APPROX, I_CALCULATED };
typedef struct { fmi2ValueReference vr; unsigned char causality, variability, initial; const char *name; } GuardVar;
#include GUARD_TABLES_HEADER

#define STUB_EXPORT __attribute__((visibility("default")))
#define INST_MAGIC 0x53544231u  /* "STB1" */
#define STATE_MAGIC 0x53545331u /* "STS1" */

/* what an instance holds and a state keeps: the time and the variables of each type, by index */
typedef struct {
    double time;
    double *r;
    fmi2Integer *i;
    fmi2Boolean *b;
    char **s;
} Values;

typedef struct StubInst {
    unsigned magic;
    struct StubInst *next;
    fmi2CallbackFunctions cb; /* a copy: the guard's struct goes away with the guard's instance */
    int fatal;
    Values v;
} StubInst;

typedef struct StubState {
    unsigned magic;
    struct StubState *next;
    fmi2CallbackFreeMemory free_memory;
    Values v;
} StubState;

static StubInst *g_insts;
static StubState *g_states;
static int g_saw_fatal; /* an instance returned fmi2Fatal since the last stub_reap */

/* ------------------------------------------------------------------ contract */
static void broken(const char *fn, const char *what) {
    fprintf(stderr, "\n==stub== the guard broke its contract with the inner library in %s: %s\n", fn, what);
    fflush(stderr);
    abort();
}

static StubInst *inst_of(fmi2Component c, const char *fn) {
    StubInst *p;
    for (p = g_insts; p; p = p->next)
        if (p == (StubInst *)c) break;
    if (p == NULL || p->magic != INST_MAGIC) broken(fn, "called with an instance the stub did not create");
    if (p->fatal) broken(fn, "called on an instance after it returned fmi2Fatal");
    return p;
}

static StubState *state_of(fmi2FMUstate s, const char *fn) {
    StubState *p;
    for (p = g_states; p; p = p->next)
        if (p == (StubState *)s) return p;
    broken(fn, "called with an FMU state the stub did not create (or one it freed)");
    return NULL;
}

static int index_of(int type, fmi2ValueReference vr, const char *fn) {
    size_t lo = 0, hi = guard_nvars[type];
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (guard_vars[type][mid].vr == vr) return (int)mid;
        if (guard_vars[type][mid].vr < vr) lo = mid + 1;
        else hi = mid;
    }
    broken(fn, "forwarded an unknown value reference (or one of another type)");
    return -1;
}

/* ------------------------------------------------------------------ faults */
enum { K_ANY = 0, K_INSTANTIATE, K_SETUP, K_INIT, K_TERMINATE_RESET, K_GET, K_SET, K_GET_STATE, K_SET_STATE,
       K_FREE_STATE, K_SER_SIZE, K_SERIALIZE, K_DESERIALIZE, K_DO_STEP, K_STATUS, K_N };
enum { E_STATUS, E_LOG, E_FATAL, E_NULL_RESULT, E_RESULT_AND_ERROR, E_SIZE, E_LOG_ERROR_RETURN_OK,
       E_LOG_TWICE, E_N };

static struct {
    int armed, kind, effect;
    unsigned char a, b, c;
} g_fault;

STUB_EXPORT void stub_fault(const unsigned char *bytes, size_t n) {
    g_fault.armed = 1;
    g_fault.kind = n > 0 ? (bytes[0] >> 4) % K_N : K_ANY;
    g_fault.effect = n > 0 ? (bytes[0] & 0x0F) % E_N : E_STATUS;
    g_fault.a = n > 1 ? bytes[1] : 0;
    g_fault.b = n > 2 ? bytes[2] : 0;
    g_fault.c = n > 3 ? bytes[3] : 0;
}

/* The fault armed for a call of this kind, consumed; -1 if none. */
static int take_fault(int kind) {
    if (!g_fault.armed || (g_fault.kind != K_ANY && g_fault.kind != kind)) return -1;
    g_fault.armed = 0;
    return g_fault.effect;
}

static const char *long_message(void) {
    static char buf[6001];
    if (buf[0] == '\0') {
        size_t i;
        for (i = 0; i < sizeof buf - 1; i++) buf[i] = (i % 7 == 3) ? '%' : 'm';
    }
    return buf;
}

static void log_msg(StubInst *p, int status, int kind, const char *text) {
    const char *cat = "logAll", *msg = text;
    if (p->cb.logger == NULL) return;
    switch (kind % 6) {
    case 1: cat = NULL; break;
    case 2: cat = ""; break;
    case 3: msg = NULL; break;
    case 4: msg = long_message(); break;
    case 5: msg = "conversions %s %d %n %%"; break;
    default: break;
    }
    /* pythonfmu passes the message as the format and no arguments; so does the stub */
    p->cb.logger(p->cb.componentEnvironment, "inner", (fmi2Status)status, cat, msg);
    if (status == fmi2Fatal) p->fatal = g_saw_fatal = 1; /* it said so: the guard takes it at its word */
}

static int odd_status(unsigned char a) {
    static const int st[8] = {fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending, 7, -1};
    return st[a % 8];
}

/* Applies a fault's status/log part; returns the status to return (or `normal`). */
static fmi2Status with_fault(StubInst *p, int effect, fmi2Status normal) {
    int st;
    switch (effect) {
    case E_STATUS:
        st = odd_status(g_fault.a);
        break;
    case E_LOG:
        log_msg(p, g_fault.a % 6 == 5 ? 9 : g_fault.a % 6, g_fault.b, "stub: a message");
        st = g_fault.c % 5;
        break;
    case E_FATAL:
        log_msg(p, fmi2Fatal, 0, "stub: deliberate fatal error");
        st = fmi2Fatal;
        break;
    case E_LOG_ERROR_RETURN_OK:
        log_msg(p, fmi2Error, g_fault.b, "stub: an error logged, but fmi2OK returned");
        st = fmi2OK;
        break;
    case E_LOG_TWICE:
        log_msg(p, fmi2Warning, 0, "stub: first message");
        log_msg(p, g_fault.a % 5, g_fault.b, "stub: second message");
        st = (int)normal;
        break;
    default:
        return normal;
    }
    if (st == fmi2Fatal) p->fatal = g_saw_fatal = 1;
    return (fmi2Status)st;
}

/* ------------------------------------------------------------------ values */
static void *alloc_(const fmi2CallbackFunctions *cb, size_t n, size_t size) {
    return cb->allocateMemory(n ? n : 1, size);
}

static char *copy_string(const fmi2CallbackFunctions *cb, const char *s) {
    size_t n = strlen(s) + 1;
    char *d = (char *)alloc_(cb, n, 1);
    if (d) memcpy(d, s, n);
    return d;
}

static void free_values(fmi2CallbackFreeMemory fr, Values *v) {
    size_t k;
    for (k = 0; v->s && k < guard_nvars[T_STRING]; k++) fr(v->s[k]);
    fr(v->r), fr(v->i), fr(v->b), fr(v->s);
}

static int alloc_values(const fmi2CallbackFunctions *cb, Values *v) {
    size_t k;
    v->r = (double *)alloc_(cb, guard_nvars[T_REAL], sizeof *v->r);
    v->i = (fmi2Integer *)alloc_(cb, guard_nvars[T_INTEGER], sizeof *v->i);
    v->b = (fmi2Boolean *)alloc_(cb, guard_nvars[T_BOOLEAN], sizeof *v->b);
    v->s = (char **)alloc_(cb, guard_nvars[T_STRING] + 1, sizeof *v->s);
    if (!v->r || !v->i || !v->b || !v->s) return 0;
    for (k = 0; k < guard_nvars[T_STRING]; k++)
        if ((v->s[k] = copy_string(cb, "")) == NULL) return 0;
    return 1;
}

static void defaults(StubInst *p) {
    size_t k;
    for (k = 0; k < guard_nvars[T_REAL]; k++) p->v.r[k] = 0.0;
    for (k = 0; k < guard_nvars[T_INTEGER]; k++) p->v.i[k] = 0;
    for (k = 0; k < guard_nvars[T_BOOLEAN]; k++) p->v.b[k] = fmi2False;
    for (k = 0; k < guard_nvars[T_STRING]; k++) {
        char *e = copy_string(&p->cb, "");
        if (e) {
            p->cb.freeMemory(p->v.s[k]);
            p->v.s[k] = e;
        }
    }
    p->v.time = 0.0;
}

/* ------------------------------------------------------------------ control */
STUB_EXPORT void stub_live(int *instances, int *states, int *saw_fatal) {
    StubInst *p;
    StubState *q;
    *instances = *states = 0;
    for (p = g_insts; p; p = p->next) *instances += !p->fatal; /* the guard may leak only fatal ones */
    for (q = g_states; q; q = q->next) (*states)++;
    *saw_fatal = g_saw_fatal;
}

static void free_state_(StubState *q) {
    q->magic = 0;
    free_values(q->free_memory, &q->v);
    q->free_memory(q);
}

static void free_inst_(StubInst *p) {
    fmi2CallbackFreeMemory fr = p->cb.freeMemory;
    p->magic = 0;
    free_values(fr, &p->v);
    fr(p);
}

STUB_EXPORT void stub_reap(void) {
    g_fault.armed = 0; /* each fuzz input starts with no fault armed: inputs replay alone */
    g_saw_fatal = 0;
    while (g_states) {
        StubState *q = g_states;
        g_states = q->next;
        free_state_(q);
    }
    while (g_insts) {
        StubInst *p = g_insts;
        g_insts = p->next;
        free_inst_(p);
    }
}

/* ------------------------------------------------------------------ FMI 2.0 */
FMI2_Export const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
FMI2_Export const char *fmi2GetVersion(void) { return fmi2Version; }

FMI2_Export fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)on, (void)n, (void)cats;
    inst_of(c, "fmi2SetDebugLogging");
    broken("fmi2SetDebugLogging", "the guard forwards fmi2SetDebugLogging (it must keep the inner verbose)");
    return fmi2Error;
}

FMI2_Export fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                                          const fmi2CallbackFunctions *f, fmi2Boolean visible,
                                          fmi2Boolean loggingOn) {
    StubInst *p;
    int effect = take_fault(K_INSTANTIATE);
    (void)res, (void)visible;
    if (name == NULL || guid == NULL || f == NULL || f->allocateMemory == NULL || f->freeMemory == NULL)
        broken("fmi2Instantiate", "forwarded a NULL name, GUID, callbacks or memory function");
    if (type != fmi2CoSimulation || strcmp(guid, GUARD_GUID) != 0)
        broken("fmi2Instantiate", "forwarded a wrong fmuType or GUID");
    if (loggingOn != fmi2True) broken("fmi2Instantiate", "forwarded loggingOn = false");
    if (effect == E_NULL_RESULT) {
        if (f->logger) f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError", "stub: no instance");
        return NULL;
    }
    p = (StubInst *)f->allocateMemory(1, sizeof *p);
    if (p == NULL) return NULL;
    p->cb = *f;
    if (!alloc_values(&p->cb, &p->v)) {
        free_inst_(p);
        return NULL;
    }
    p->magic = INST_MAGIC;
    p->next = g_insts;
    g_insts = p;
    return p;
}

FMI2_Export void fmi2FreeInstance(fmi2Component c) {
    StubInst *p = inst_of(c, "fmi2FreeInstance"), **pp;
    for (pp = &g_insts; *pp; pp = &(*pp)->next)
        if (*pp == p) {
            *pp = p->next;
            break;
        }
    free_inst_(p);
}

FMI2_Export fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean sd, fmi2Real stop) {
    StubInst *p = inst_of(c, "fmi2SetupExperiment");
    (void)td, (void)tol, (void)sd, (void)stop;
    if (!isfinite(start)) broken("fmi2SetupExperiment", "forwarded a non-finite start time");
    p->v.time = start;
    return with_fault(p, take_fault(K_SETUP), fmi2OK);
}

/* the calls of one instance argument: BODY, then the fault of kind KIND */
#define STUB_SIMPLE(F, KIND, BODY)                                          \
    FMI2_Export fmi2Status fmi2##F(fmi2Component c) {                       \
        StubInst *p = inst_of(c, "fmi2" #F);                                \
        BODY;                                                               \
        return with_fault(p, take_fault(KIND), fmi2OK);                     \
    }
STUB_SIMPLE(EnterInitializationMode, K_INIT, (void)0)
/* an fmi2OK message with printf conversions, as a Python slave may log */
STUB_SIMPLE(ExitInitializationMode, K_INIT, log_msg(p, fmi2OK, 0, "stub initialized: 100% done %s"))
STUB_SIMPLE(Terminate, K_TERMINATE_RESET, (void)0)
STUB_SIMPLE(Reset, K_TERMINATE_RESET, defaults(p))

/* fmi2Get<T> / fmi2Set<T>: the guard forwards only arrays that are there and known value references of
 * the right type; FIELD is the instance's array of the type, CHECK what a set's value must be */
#define STUB_GET(T, CT, TYPE, FIELD)                                                                   \
    FMI2_Export fmi2Status fmi2Get##T(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,      \
                                      CT value[]) {                                                    \
        StubInst *p = inst_of(c, "fmi2Get" #T);                                                        \
        size_t k;                                                                                      \
        if (nvr > 0 && (vr == NULL || value == NULL)) broken("fmi2Get" #T, "forwarded a NULL array");  \
        for (k = 0; k < nvr; k++) value[k] = p->v.FIELD[index_of(TYPE, vr[k], "fmi2Get" #T)];          \
        return with_fault(p, take_fault(K_GET), fmi2OK);                                               \
    }
STUB_GET(Real, fmi2Real, T_REAL, r)
STUB_GET(Integer, fmi2Integer, T_INTEGER, i)
STUB_GET(Boolean, fmi2Boolean, T_BOOLEAN, b)
STUB_GET(String, fmi2String, T_STRING, s)

#define STUB_SET(T, CT, TYPE, FIELD, CHECK, VALUE)                                                     \
    FMI2_Export fmi2Status fmi2Set##T(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,      \
                                      const CT value[]) {                                              \
        StubInst *p = inst_of(c, "fmi2Set" #T);                                                        \
        size_t k;                                                                                      \
        if (nvr > 0 && (vr == NULL || value == NULL)) broken("fmi2Set" #T, "forwarded a NULL array");  \
        for (k = 0; k < nvr; k++) {                                                                    \
            if (!(CHECK)) broken("fmi2Set" #T, "forwarded a non-finite value");                        \
            p->v.FIELD[index_of(TYPE, vr[k], "fmi2Set" #T)] = VALUE;                                   \
        }                                                                                              \
        return with_fault(p, take_fault(K_SET), fmi2OK);                                               \
    }
STUB_SET(Real, fmi2Real, T_REAL, r, isfinite(value[k]), value[k])
STUB_SET(Integer, fmi2Integer, T_INTEGER, i, 1, value[k])
STUB_SET(Boolean, fmi2Boolean, T_BOOLEAN, b, 1, value[k] ? fmi2True : fmi2False)

FMI2_Export fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                     const fmi2String value[]) {
    StubInst *p = inst_of(c, "fmi2SetString");
    size_t k;
    if (nvr > 0 && (vr == NULL || value == NULL)) broken("fmi2SetString", "forwarded a NULL array");
    for (k = 0; k < nvr; k++) {
        int idx = index_of(T_STRING, vr[k], "fmi2SetString");
        char *d;
        if (value[k] == NULL) broken("fmi2SetString", "forwarded a NULL string");
        d = copy_string(&p->cb, value[k]);
        if (d == NULL) return fmi2Error;
        p->cb.freeMemory(p->v.s[idx]);
        p->v.s[idx] = d;
    }
    return with_fault(p, take_fault(K_SET), fmi2OK);
}

/* ------------------------------------------------------------------ FMU states */
static StubState *new_state(StubInst *p) {
    StubState *q = (StubState *)p->cb.allocateMemory(1, sizeof *q);
    size_t k;
    if (q == NULL) return NULL;
    q->free_memory = p->cb.freeMemory;
    if (!alloc_values(&p->cb, &q->v)) {
        free_state_(q);
        return NULL;
    }
    for (k = 0; k < guard_nvars[T_STRING]; k++) q->free_memory(q->v.s[k]), q->v.s[k] = NULL;
    q->magic = STATE_MAGIC;
    q->next = g_states;
    g_states = q;
    return q;
}

static void unlink_state(StubState *q) {
    StubState **pp;
    for (pp = &g_states; *pp; pp = &(*pp)->next)
        if (*pp == q) {
            *pp = q->next;
            return;
        }
}

/* The values of an instance or a state into another's: each string copied with cb, the old one freed with fr;
 * 0 if a copy failed (that string stays as it was). */
static int copy_values(Values *d, const Values *src, const fmi2CallbackFunctions *cb, fmi2CallbackFreeMemory fr) {
    size_t k;
    d->time = src->time;
    memcpy(d->r, src->r, guard_nvars[T_REAL] * sizeof *d->r);
    memcpy(d->i, src->i, guard_nvars[T_INTEGER] * sizeof *d->i);
    memcpy(d->b, src->b, guard_nvars[T_BOOLEAN] * sizeof *d->b);
    for (k = 0; k < guard_nvars[T_STRING]; k++) {
        char *t = copy_string(cb, src->s[k]);
        if (t == NULL) return 0;
        fr(d->s[k]);
        d->s[k] = t;
    }
    return 1;
}

/* Creates a state, or not, as the armed fault says; *out is set unless E_NULL_RESULT. */
static fmi2Status state_result(StubInst *p, int effect, StubState *q, fmi2FMUstate *out) {
    if (effect == E_NULL_RESULT) {
        unlink_state(q);
        free_state_(q);
        *out = NULL;
        return fmi2OK;
    }
    *out = q;
    if (effect == E_RESULT_AND_ERROR) {
        log_msg(p, fmi2Error, 0, "stub: the state was made, but an error is reported");
        return (g_fault.a & 1) ? fmi2Error : fmi2Discard;
    }
    return with_fault(p, effect, fmi2OK);
}

FMI2_Export fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    StubInst *p = inst_of(c, "fmi2GetFMUstate");
    int effect = take_fault(K_GET_STATE);
    StubState *q;
    if (s == NULL) broken("fmi2GetFMUstate", "forwarded a NULL FMUstate pointer");
    if (*s != NULL) broken("fmi2GetFMUstate", "asked to overwrite a state (the guard always asks for a new one)");
    q = new_state(p);
    if (q == NULL || !copy_values(&q->v, &p->v, &p->cb, q->free_memory)) return fmi2Error;
    return state_result(p, effect, q, s);
}

FMI2_Export fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    StubInst *p = inst_of(c, "fmi2SetFMUstate");
    StubState *q = state_of(s, "fmi2SetFMUstate");
    if (!copy_values(&p->v, &q->v, &p->cb, p->cb.freeMemory)) return fmi2Error;
    return with_fault(p, take_fault(K_SET_STATE), fmi2OK);
}

FMI2_Export fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    StubInst *p = inst_of(c, "fmi2FreeFMUstate");
    StubState *q;
    if (s == NULL || *s == NULL) broken("fmi2FreeFMUstate", "forwarded a NULL state");
    q = state_of(*s, "fmi2FreeFMUstate");
    unlink_state(q);
    free_state_(q);
    *s = NULL;
    return with_fault(p, take_fault(K_FREE_STATE), fmi2OK);
}

/* serialized: "STB1", then the counts of the four types as u32, time, reals, integers, booleans,
 * strings as u32 length + bytes; all little-endian as in memory */
static size_t serialized_size(const StubState *q) {
    size_t n = 4 + 16 + 8 + guard_nvars[T_REAL] * 8 + guard_nvars[T_INTEGER] * 4 + guard_nvars[T_BOOLEAN] * 4, k;
    for (k = 0; k < guard_nvars[T_STRING]; k++) n += 4 + strlen(q->v.s[k]);
    return n;
}

FMI2_Export fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    StubInst *p = inst_of(c, "fmi2SerializedFMUstateSize");
    StubState *q = state_of(s, "fmi2SerializedFMUstateSize");
    int effect = take_fault(K_SER_SIZE);
    if (size == NULL) broken("fmi2SerializedFMUstateSize", "forwarded a NULL size pointer");
    *size = serialized_size(q);
    if (effect == E_SIZE) {
        static const size_t lies[4] = {(size_t)-1, (size_t)-8, (size_t)-16, 0};
        *size = g_fault.a % 5 == 4 ? *size - 3 : lies[g_fault.a % 5];
        return fmi2OK;
    }
    return with_fault(p, effect, fmi2OK);
}

static void put(uint8_t **w, const void *src, size_t n) {
    memcpy(*w, src, n);
    *w += n;
}

FMI2_Export fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte buf[], size_t size) {
    StubInst *p = inst_of(c, "fmi2SerializeFMUstate");
    StubState *q = state_of(s, "fmi2SerializeFMUstate");
    size_t need = serialized_size(q), k;
    uint32_t counts[4];
    uint8_t *w = (uint8_t *)buf;
    if (buf == NULL) broken("fmi2SerializeFMUstate", "forwarded a NULL buffer");
    memset(buf, 0x5A, size); /* the whole buffer the guard claims to have: ASan checks the claim */
    if (size < need) {
        log_msg(p, fmi2Error, 0, "stub: the buffer is too small for the serialized state");
        return fmi2Error;
    }
    for (k = 0; k < 4; k++) counts[k] = (uint32_t)guard_nvars[k];
    put(&w, "STB1", 4);
    put(&w, counts, sizeof counts);
    put(&w, &q->v.time, 8);
    put(&w, q->v.r, guard_nvars[T_REAL] * 8);
    put(&w, q->v.i, guard_nvars[T_INTEGER] * 4);
    put(&w, q->v.b, guard_nvars[T_BOOLEAN] * 4);
    for (k = 0; k < guard_nvars[T_STRING]; k++) {
        uint32_t len = (uint32_t)strlen(q->v.s[k]);
        put(&w, &len, 4);
        put(&w, q->v.s[k], len);
    }
    return with_fault(p, take_fault(K_SERIALIZE), fmi2OK);
}

FMI2_Export fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte buf[], size_t size,
                                               fmi2FMUstate *s) {
    StubInst *p = inst_of(c, "fmi2DeSerializeFMUstate");
    int effect = take_fault(K_DESERIALIZE);
    const uint8_t *r = (const uint8_t *)buf, *end;
    uint32_t counts[4];
    size_t k, fixed;
    StubState *q;
    unsigned sum = 0;
    if (s == NULL || *s != NULL) broken("fmi2DeSerializeFMUstate", "forwarded a NULL or non-empty state pointer");
    if (buf == NULL && size > 0) broken("fmi2DeSerializeFMUstate", "forwarded a NULL buffer");
    for (k = 0; k < size; k++) sum += r[k]; /* reads every byte the guard claims to have */
    (void)sum;
    end = r + size;
    fixed = 4 + 16 + 8 + guard_nvars[T_REAL] * 8 + guard_nvars[T_INTEGER] * 4 + guard_nvars[T_BOOLEAN] * 4;
    if (size < fixed || memcmp(r, "STB1", 4) != 0) goto bad;
    memcpy(counts, r + 4, sizeof counts);
    for (k = 0; k < 4; k++)
        if (counts[k] != guard_nvars[k]) goto bad;
    q = new_state(p);
    if (q == NULL) return fmi2Error;
    r += 20;
    memcpy(&q->v.time, r, 8), r += 8;
    memcpy(q->v.r, r, guard_nvars[T_REAL] * 8), r += guard_nvars[T_REAL] * 8;
    memcpy(q->v.i, r, guard_nvars[T_INTEGER] * 4), r += guard_nvars[T_INTEGER] * 4;
    memcpy(q->v.b, r, guard_nvars[T_BOOLEAN] * 4), r += guard_nvars[T_BOOLEAN] * 4;
    for (k = 0; k < guard_nvars[T_STRING]; k++) {
        uint32_t len;
        if ((size_t)(end - r) < 4) break;
        memcpy(&len, r, 4), r += 4;
        if ((size_t)(end - r) < len) break;
        q->v.s[k] = (char *)alloc_(&p->cb, (size_t)len + 1, 1);
        if (q->v.s[k] == NULL) break;
        memcpy(q->v.s[k], r, len), r += len;
        q->v.s[k][len] = '\0';
    }
    if (k < guard_nvars[T_STRING] || r != end) {
        unlink_state(q);
        for (; k < guard_nvars[T_STRING]; k++) q->v.s[k] = NULL;
        free_state_(q);
        goto bad;
    }
    return state_result(p, effect, q, s);
bad:
    log_msg(p, fmi2Error, 0, "stub: not a serialized state of this stub");
    return fmi2Error;
}

/* ------------------------------------------------------------------ stepping and the rest */
FMI2_Export fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    StubInst *p = inst_of(c, "fmi2DoStep");
    size_t k;
    double sum = 0.0;
    (void)noSetPrior;
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0)) broken("fmi2DoStep", "forwarded a bad time or step size");
    for (k = 0; k < guard_nvars[T_REAL]; k++)
        if (guard_vars_real[k].causality == C_INPUT) sum += p->v.r[k];
    for (k = 0; k < guard_nvars[T_REAL]; k++)
        if (guard_vars_real[k].causality == C_OUTPUT) p->v.r[k] = t + h + sum;
    for (k = 0; k < guard_nvars[T_INTEGER]; k++)
        if (guard_vars_integer[k].causality == C_OUTPUT) p->v.i[k] = (fmi2Integer)((unsigned)p->v.i[k] + 1u);
    p->v.time = t + h;
    return with_fault(p, take_fault(K_DO_STEP), fmi2OK);
}

FMI2_Export fmi2Status fmi2CancelStep(fmi2Component c) {
    inst_of(c, "fmi2CancelStep");
    broken("fmi2CancelStep", "forwarded fmi2CancelStep, which no state of the guard allows");
    return fmi2Error;
}

FMI2_Export fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference k[], size_t nk,
                                                    const fmi2Real dk[], fmi2Real du[]) {
    StubInst *p = inst_of(c, "fmi2GetDirectionalDerivative");
    size_t i;
    if ((nu && (!u || !du)) || (nk && (!k || !dk))) broken("fmi2GetDirectionalDerivative", "NULL array");
    for (i = 0; i < nu; i++) du[i] = 0.0 * (double)index_of(T_REAL, u[i], "fmi2GetDirectionalDerivative");
    for (i = 0; i < nk; i++) (void)index_of(T_REAL, k[i], "fmi2GetDirectionalDerivative");
    return with_fault(p, take_fault(K_GET), fmi2OK);
}

FMI2_Export fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    log_msg(inst_of(c, "fmi2SetRealInputDerivatives"), fmi2Error, 0,
            "stub: fmi2SetRealInputDerivatives is not supported");
    return fmi2Error;
}

FMI2_Export fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                    const fmi2Integer order[], fmi2Real value[]) {
    StubInst *p = inst_of(c, "fmi2GetRealOutputDerivatives");
    size_t i;
    if (nvr && (!vr || !order || !value)) broken("fmi2GetRealOutputDerivatives", "NULL array");
    for (i = 0; i < nvr; i++) value[i] = 0.0 * (double)index_of(T_REAL, vr[i], "fmi2GetRealOutputDerivatives");
    return with_fault(p, take_fault(K_GET), fmi2OK);
}

/* fmi2GetStatus, fmi2GetIntegerStatus and fmi2GetStringStatus: the guard answers them itself */
#define STUB_NOT_FORWARDED(T, CT)                                                              \
    FMI2_Export fmi2Status fmi2Get##T(fmi2Component c, const fmi2StatusKind s, CT *value) {    \
        (void)s, (void)value;                                                                  \
        inst_of(c, "fmi2Get" #T);                                                              \
        broken("fmi2Get" #T, "forwarded (the guard answers it itself)");                       \
        return fmi2Error;                                                                      \
    }
STUB_NOT_FORWARDED(Status, fmi2Status)
STUB_NOT_FORWARDED(IntegerStatus, fmi2Integer)
STUB_NOT_FORWARDED(StringStatus, fmi2String)

/* the kind of each that the guard forwards, and the value */
#define STUB_STATUS(T, CT, KIND, VALUE)                                                                 \
    FMI2_Export fmi2Status fmi2Get##T(fmi2Component c, const fmi2StatusKind s, CT *value) {             \
        StubInst *p = inst_of(c, "fmi2Get" #T);                                                         \
        if (value == NULL || s != KIND) broken("fmi2Get" #T, "forwarded a NULL value or kind");         \
        *value = VALUE;                                                                                 \
        return with_fault(p, take_fault(K_STATUS), fmi2OK);                                             \
    }
STUB_STATUS(RealStatus, fmi2Real, fmi2LastSuccessfulTime, p->v.time)
STUB_STATUS(BooleanStatus, fmi2Boolean, fmi2Terminated, fmi2False)
