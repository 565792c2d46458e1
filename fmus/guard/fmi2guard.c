/*
 * fmi2guard.c - the FMI 2.0 co-simulation shell over the core (fmus/native/src/fmu_core.c) and a backend:
 * pythonfmu 0.7's library (fmi2_pythonfmu.c) or the C model of a native FMU (fmus/native/src/fmi2_native.c),
 * with the same rules, checks and messages in front of both.  The per-FMU tables come from the header
 * GUARD_TABLES_HEADER that guard.py writes from modelDescription.xml.  The rules, the state table and why
 * each exists (most came from the fuzz hosts under the sanitizers): fmus/guard/README.md.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "fmu_core.h"

/* ------------------------------------------------------------------ variable table types */
enum { T_REAL = 0, T_INTEGER = 1, T_BOOLEAN = 2, T_STRING = 3 };
enum { C_PARAMETER = 0, C_CALCULATED_PARAMETER, C_INPUT, C_OUTPUT, C_LOCAL, C_INDEPENDENT };
enum { V_CONSTANT = 0, V_FIXED, V_TUNABLE, V_DISCRETE, V_CONTINUOUS };
enum { I_NONE = 0, I_EXACT, I_APPROX, I_CALCULATED };

typedef struct {
    fmi2ValueReference vr;
    unsigned char causality, variability, initial;
    const char *name;
} GuardVar;

#ifndef GUARD_TABLES_HEADER
#define GUARD_TABLES_HEADER "guard_tables.h"
#endif
#include GUARD_TABLES_HEADER
/* The generated header defines:
 *   GUARD_MODEL_IDENTIFIER, GUARD_GUID, GUARD_INNER_LIB (file name of the renamed pythonfmu library),
 *   GUARD_CAN_GET_AND_SET_FMU_STATE, GUARD_CAN_SERIALIZE_FMU_STATE, GUARD_PROVIDES_DIRECTIONAL_DERIVATIVE,
 *   GUARD_CAN_INTERPOLATE_INPUTS, GUARD_MAX_OUTPUT_DERIVATIVE_ORDER,
 *   guard_vars[4][], guard_nvars[4]  (per type, sorted by value reference),
 *   guard_slot[4][GUARD_VR_DIRECT]  (per type, the variable of each value reference below GUARD_VR_DIRECT),
 *   GUARD_VR_SPARSE  (1 if some value reference is not below GUARD_VR_DIRECT),
 *   guard_default_category[5]  (category used for messages without one, per status),
 *   guard_log_categories[], GUARD_N_LOG_CATEGORIES */

static const char *const type_names[4] = {"Real", "Integer", "Boolean", "String"};
static const char *const causality_names[6] = {"parameter", "calculatedParameter", "input",
                                               "output", "local", "independent"};
static const char *const variability_names[5] = {"constant", "fixed", "tunable", "discrete",
                                                 "continuous"};

/* ------------------------------------------------------------------ instance */
enum {
    S_INSTANTIATED = 1 << 0, S_INIT = 1 << 1, S_STEP_COMPLETE = 1 << 2, S_STEP_IN_PROGRESS = 1 << 3,
    S_STEP_FAILED = 1 << 4, S_STEP_CANCELED = 1 << 5, S_TERMINATED = 1 << 6, S_ERROR = 1 << 7, S_FATAL = 1 << 8
};
static const char *const state_names[9] = {"instantiated", "initializationMode", "stepComplete", "stepInProgress",
                                           "stepFailed", "stepCanceled", "terminated", "error", "fatal"};

#define M_RESET (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_STEP_CANCELED |       \
                 S_TERMINATED | S_ERROR)
#define M_GET (S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_STEP_CANCELED | S_TERMINATED | S_ERROR)
#define M_SET (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE)
#define M_STATUS (S_STEP_COMPLETE | S_STEP_IN_PROGRESS | S_STEP_FAILED | S_TERMINATED)
#define M_SET_DEBUG_LOGGING (M_RESET | S_STEP_IN_PROGRESS)
#define MASK_OF(f, mask) M_##f = (mask),
enum { FMI2_FUNCTIONS(MASK_OF) M_NONE = 0 };
#undef MASK_OF

#define GUARD_MAGIC 0x48475244u /* "HGRD" */
#define STATE_MAGIC 0x48475331u /* "HGS1" */

static Fmi2Api g_api; /* the backend's functions, set in the first fmi2Instantiate */

typedef struct {
    FmuCore core; /* first: the core's callbacks get it */
    fmi2Component inner;
    fmi2CallbackFunctions host;    /* copy of the host's callbacks */
    fmi2CallbackFunctions innercb; /* what the inner library gets; componentEnvironment = this */
    char *name;
    size_t ncat;
    char **cats;
} Guard;

typedef struct {
    FmuStateLink link; /* first: on its owner's list, with the FMI state it restores */
    fmi2FMUstate inner;
} GuardFMUstate;

static fmi2Status free_inner(Guard *g, const char *fname, fmi2FMUstate *inner);

static char *dup_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = (char *)malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static int category_enabled(const Guard *g, const char *category) {
    size_t i;
    if (g->ncat == 0) return 1;
    for (i = 0; i < g->ncat; i++)
        if (strcmp(g->cats[i], category) == 0 || strcmp(g->cats[i], "logAll") == 0) return 1;
    return 0;
}

/* Forward one message (literal text) to the host, filtered. */
static void emit(const FmuCore *core, int status, const char *category, const char *text) {
    const Guard *g = (const Guard *)core;
    const char *cat = category;
    int sidx = status < 0 ? 0 : (status > 4 ? 4 : status);
    if (g->host.logger == NULL) return;
    if (cat == NULL || cat[0] == '\0') cat = guard_default_category[sidx];
    if (status < fmi2Warning && !(g->core.logging_on && category_enabled(g, cat))) return;
    {
        /* The text goes out as the format with every '%' doubled and no variadic arguments:
         * a formatting host prints the text, and a host that cannot format varargs (ctypes,
         * so no process-global proxy such as fmpy's addLoggerProxy is needed) reads it as is. */
        char esc[8192];
        size_t i = 0;
        const char *p;
        for (p = text; *p != '\0' && i + 2 < sizeof esc; p++) {
            if (*p == '%') esc[i++] = '%';
            esc[i++] = *p;
        }
        esc[i] = '\0';
        g->host.logger(g->host.componentEnvironment, g->name, (fmi2Status)status, cat, esc);
    }
}

/* fmi2Instantiate's libpython error names every path tried: 5120 */
static const FmuVersion FMI2 = {state_names, S_ERROR, S_FATAL,
                                "an earlier call returned fmi2Fatal; only fmi2FreeInstance is possible", 5120, 2048,
                                emit};

#define glog(g, ...) core_log(&(g)->core, __VA_ARGS__)
#define reject(g, ...) ((fmi2Status)core_reject(&(g)->core, __VA_ARGS__))

/* Logger handed to the inner library.  pythonfmu passes the message as 'format' without arguments,
 * so it is forwarded verbatim (never interpreted as a format). */
static void inner_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                         fmi2String category, fmi2String message, ...) {
    Guard *g = (Guard *)env;
    int st = (int)status;
    (void)instanceName;
    if (core_checked(g, GUARD_MAGIC) == NULL) return;
    if (st < fmi2OK || st > fmi2Fatal) {
        /* hosts index tables by the status: it must be one of the five; the call fails */
        core_logged(&g->core, fmi2Error);
        glog(g, fmi2Error, "the inner library logged a message with the invalid status %d: %s", st,
             message ? message : "");
        return;
    }
    core_logged(&g->core, st);
    emit(&g->core, st, category, message ? message : "");
}

#define as_guard(c) ((Guard *)core_checked(c, GUARD_MAGIC))

/* Null component or foreign pointer: cannot log (no callbacks), just fail. */
#define ENTER_MASK(fname, mask)                                                                    \
    Guard *g = as_guard(c);                                                                        \
    if (g == NULL) return fmi2Error;                                                               \
    if (!core_allowed(&g->core, fname, mask)) return fmi2Error
#define ENTER(f) ENTER_MASK("fmi2" #f, M_##f)

/* Combine the inner status with what the inner logged during the call and update the state. */
static fmi2Status finish(Guard *g, const char *fname, fmi2Status inner_status, int discard_ok) {
    static const char *const names[5] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal"};
    int r = (int)inner_status, said = 0, worst = g->core.worst;
    if (r < fmi2OK || r > fmi2Pending) {
        glog(g, fmi2Error, "%s: inner library returned the invalid status %d", fname, r);
        r = fmi2Error, said = 1;
    }
    if (r == fmi2Pending) {
        glog(g, fmi2Error, "%s: inner library returned fmi2Pending (asynchronous steps are not "
                           "supported by the guard)", fname);
        r = fmi2Error, said = 1;
    }
    if (worst >= fmi2Discard && worst > r) r = worst;
    if (r == fmi2Discard && !discard_ok) {
        glog(g, fmi2Error, "%s: the slave reported fmi2Discard, which %s cannot return; treated as "
                           "fmi2Error", fname, fname);
        r = fmi2Error, said = 1;
    }
    /* a failure always reaches the host with a reason */
    if (r >= fmi2Discard && worst < fmi2Warning && !said)
        glog(g, r, "%s: the inner library returned %s without a message", fname, names[r]);
    return (fmi2Status)core_finish(&g->core, r);
}

#define BEGIN_INNER(g) ((g)->core.worst = fmi2OK)

/* ------------------------------------------------------------------ variable lookup */
static const GuardVar *find_var(int type, fmi2ValueReference vr) {
    if (vr < GUARD_VR_DIRECT) return guard_slot[type][vr];
    if (GUARD_VR_SPARSE) { /* the value references beyond the direct table */
        size_t lo = 0, hi = guard_nvars[type];
        const GuardVar *tab = guard_vars[type];
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (tab[mid].vr == vr) return &tab[mid];
            if (tab[mid].vr < vr) lo = mid + 1;
            else hi = mid;
        }
    }
    return NULL;
}

static fmi2Status unknown_vr(Guard *g, const char *fname, int type, fmi2ValueReference vr) {
    int t;
    for (t = 0; t < 4; t++) {
        const GuardVar *v;
        if (t == type) continue;
        v = find_var(t, vr);
        if (v)
            return reject(g, "%s: unknown value reference %u (vr %u is the %s variable %s, not %s %s)",
                          fname, (unsigned)vr, (unsigned)vr, type_names[t], v->name,
                          type == T_INTEGER ? "an" : "a", type_names[type]);
    }
    return reject(g, "%s: unknown value reference %u", fname, (unsigned)vr);
}

/* NULL if v can be set in state, else the rule that forbids it */
static const char *not_settable(const GuardVar *v, unsigned state) {
    if (v->variability == V_CONSTANT) return "constants cannot be set";
    switch (state) {
    case S_INSTANTIATED:
        if (v->causality == C_INPUT || v->initial == I_EXACT || v->initial == I_APPROX) return NULL;
        return "before initialization only inputs and variables with initial=exact or approx can be set";
    case S_INIT:
        if (v->causality == C_INPUT || v->initial == I_EXACT) return NULL;
        return "in initialization mode only inputs and variables with initial=exact can be set";
    case S_STEP_COMPLETE:
        if (v->causality == C_INPUT || (v->causality == C_PARAMETER && v->variability == V_TUNABLE)) return NULL;
        return "after initialization only inputs and tunable parameters can be set";
    default: return "no variable can be set in this state";
    }
}

/* 1 if s is UTF-8 as Python's strict decoder takes it (RFC 3629: no overlong forms, no surrogates, at
 * most U+10FFFF).  FMI 2.0 strings are UTF-8; pythonfmu answers anything else with fmi2Fatal. */
static int valid_utf8(const char *s) {
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        unsigned c = *p++, n, cp, k;
        if (c < 0x80) continue;
        if (c >= 0xC2 && c <= 0xDF) n = 1, cp = c & 0x1Fu;
        else if (c >= 0xE0 && c <= 0xEF) n = 2, cp = c & 0x0Fu;
        else if (c >= 0xF0 && c <= 0xF4) n = 3, cp = c & 0x07u;
        else return 0;
        for (k = 0; k < n; k++) {
            if ((*p & 0xC0) != 0x80) return 0; /* also stops at the terminating NUL */
            cp = (cp << 6) | (*p++ & 0x3Fu);
        }
        if (n == 2 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) return 0;
        if (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) return 0;
    }
    return 1;
}

/* The arguments of a getter (set = 0) or setter (1): fmi2OK or the rejection status. */
static fmi2Status check_values(Guard *g, const char *fname, int type, int set, const fmi2ValueReference vr[],
                               size_t nvr, const void *value) {
    size_t i;
    const char *rule;
    if (vr == NULL) return reject(g, "%s: vr is NULL but nvr = %lu", fname, (unsigned long)nvr);
    if (value == NULL) return reject(g, "%s: value is NULL but nvr = %lu", fname, (unsigned long)nvr);
    for (i = 0; i < nvr; i++) {
        const GuardVar *v = find_var(type, vr[i]);
        if (v == NULL) return unknown_vr(g, fname, type, vr[i]);
        if (!set) continue;
        /* an input is settable in every state a setter is allowed in (M_SET): not_settable only for others */
        if ((v->causality != C_INPUT || v->variability == V_CONSTANT) &&
            (rule = not_settable(v, g->core.state)) != NULL)
            return reject(g, "%s: %s (vr %u, causality=%s, variability=%s) cannot be set in state "
                             "%s: %s", fname, v->name, (unsigned)v->vr, causality_names[v->causality],
                          variability_names[v->variability], core_state_name(&g->core, g->core.state), rule);
        if (type == T_REAL) {
            double x = ((const fmi2Real *)value)[i];
            if (!isfinite(x))
                return reject(g, "%s: %s (vr %u) must be finite but was %g", fname, v->name,
                              (unsigned)v->vr, x);
        } else if (type == T_STRING) {
            if (((const fmi2String *)value)[i] == NULL)
                return reject(g, "%s: value[%lu] for %s (vr %u) is NULL", fname, (unsigned long)i,
                              v->name, (unsigned)v->vr);
            if (!valid_utf8(((const fmi2String *)value)[i]))
                return reject(g, "%s: value[%lu] for %s (vr %u) is not UTF-8 (FMI 2.0 strings are UTF-8)",
                              fname, (unsigned long)i, v->name, (unsigned)v->vr);
        }
    }
    return fmi2OK;
}

/* ------------------------------------------------------------------ common functions */
FMI2_Export const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
FMI2_Export const char *fmi2GetVersion(void) { return fmi2Version; }

FMI2_Export fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                                           const fmi2String categories[]) {
    size_t i, j;
    char **cats = NULL;
    fmi2Status result = fmi2OK;
    ENTER_MASK("fmi2SetDebugLogging", M_SET_DEBUG_LOGGING);
    if (core_check_categories(&g->core, "fmi2SetDebugLogging", nCategories, categories)) return fmi2Error;
    if (nCategories > 0) {
        cats = (char **)calloc(nCategories, sizeof *cats);
        if (cats == NULL) return reject(g, "fmi2SetDebugLogging: out of memory");
        for (i = 0; i < nCategories; i++) {
            int known = 0;
            cats[i] = dup_string(categories[i]);
            if (cats[i] == NULL) {
                for (j = 0; j < i; j++) free(cats[j]);
                free(cats);
                return reject(g, "fmi2SetDebugLogging: out of memory");
            }
            for (j = 0; j < GUARD_N_LOG_CATEGORIES; j++)
                if (strcmp(guard_log_categories[j], categories[i]) == 0) known = 1;
            if (!known) {
                glog(g, fmi2Warning, "fmi2SetDebugLogging: log category '%s' is not defined in "
                                     "modelDescription.xml", categories[i]);
                result = fmi2Warning;
            }
        }
    }
    for (i = 0; i < g->ncat; i++) free(g->cats[i]);
    free(g->cats);
    g->cats = cats;
    g->ncat = nCategories;
    g->core.logging_on = loggingOn ? 1 : 0;
    /* not forwarded: the inner must keep reporting everything to the guard */
    return result;
}

static void *default_alloc(size_t nobj, size_t size) { return calloc(nobj, size); }
static void default_free(void *obj) { free(obj); }

FMI2_Export fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean loggingOn) {
    Guard tmp, *g;
    char err[5120], warn[1200];
/* an instance that is refused: the message goes to the host through tmp */
#define REFUSE(...) do { glog(&tmp, fmi2Error, "fmi2Instantiate: " __VA_ARGS__); return NULL; } while (0)
    if (functions == NULL) return NULL;
    memset(&tmp, 0, sizeof tmp);
    core_init(&tmp.core, &FMI2, S_INSTANTIATED, loggingOn);
    tmp.host = *functions;
    tmp.name = (char *)(instanceName ? instanceName : "?");
    if (instanceName == NULL || instanceName[0] == '\0') REFUSE("instanceName must be a non-empty string");
    if (!valid_utf8(instanceName)) { /* pythonfmu dereferences the NULL str it makes of it */
        tmp.name = (char *)"?";
        REFUSE("instanceName is not UTF-8 (FMI 2.0 strings are UTF-8)");
    }
    if (fmuType != fmi2CoSimulation)
        REFUSE("%s only supports fmi2CoSimulation (fmuType = %d)", GUARD_MODEL_IDENTIFIER, (int)fmuType);
    /* pythonfmu makes a std::string of it: NULL aborted the host process (uncaught logic_error) */
    if (fmuResourceLocation == NULL || !valid_utf8(fmuResourceLocation))
        REFUSE("fmuResourceLocation must be the UTF-8 URI of the FMU's resources folder but was %s",
               fmuResourceLocation ? "not UTF-8" : "NULL");
    if (!backend_resources_ok(fmuResourceLocation, err, sizeof err)) REFUSE("%s", err);
    if (fmuGUID == NULL || strcmp(fmuGUID, GUARD_GUID) != 0)
        REFUSE("GUID mismatch: expected %s but got %s", GUARD_GUID, fmuGUID ? fmuGUID : "NULL");
    warn[0] = '\0';
    if (!backend_load(&g_api, err, sizeof err, warn, sizeof warn)) REFUSE("%s", err);
    if (warn[0] != '\0') glog(&tmp, fmi2Warning, "fmi2Instantiate: %s", warn);
    g = (Guard *)calloc(1, sizeof *g);
    if (g == NULL) REFUSE("out of memory");
    g->host = *functions;
    g->name = dup_string(instanceName);
    if (g->name == NULL) {
        free(g);
        REFUSE("out of memory");
    }
#undef REFUSE
    g->core.magic = GUARD_MAGIC;
    core_init(&g->core, &FMI2, S_INSTANTIATED, loggingOn);
    g->innercb.logger = inner_logger;
    g->innercb.allocateMemory = functions->allocateMemory ? functions->allocateMemory : default_alloc;
    g->innercb.freeMemory = functions->freeMemory ? functions->freeMemory : default_free;
    g->innercb.stepFinished = NULL;
    g->innercb.componentEnvironment = g;
    BEGIN_INNER(g);
    g->inner = g_api.Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, &g->innercb,
                                 visible, fmi2True /* always: pythonfmu drops all messages otherwise */);
    if (g->inner == NULL) {
        glog(g, fmi2Error, "fmi2Instantiate: %s failed to instantiate %s", backend_what, instanceName);
        g->core.magic = 0;
        free(g->name);
        free(g);
        return NULL;
    }
    return g;
}

/* the inner part of an FMU state the host did not free, freed with its instance */
static void free_left_over(FmuCore *core, FmuStateLink *link) {
    Guard *g = (Guard *)core;
    GuardFMUstate *w = (GuardFMUstate *)link;
    free_inner(g, "fmi2FreeInstance", &w->inner);
}

FMI2_Export void fmi2FreeInstance(fmi2Component c) {
    size_t i;
    Guard *g = as_guard(c);
    if (g == NULL) return;
    if (!(g->core.state & M_FreeInstance)) {
        /* stepInProgress only; cannot happen with pythonfmu */
        glog(g, fmi2Error, "fmi2FreeInstance is not allowed in state %s", core_state_name(&g->core, g->core.state));
        return;
    }
    /* Not after fmi2Fatal: pythonfmu has already released its Python object then, and its
     * fmi2FreeInstance releases it again; the host's next garbage collection segfaulted (measured,
     * pythonfmu 0.7.0, every time within 6 fatal instances).  The inner instance is leaked instead,
     * and so are the inner parts of its FMU states. */
    core_free_states(&g->core, free_left_over);
    if (g->inner && g->core.state != S_FATAL) g_api.FreeInstance(g->inner);
    g->inner = NULL;
    g->core.magic = 0;
    for (i = 0; i < g->ncat; i++) free(g->cats[i]);
    free(g->cats);
    free(g->name);
    free(g);
}

/* ------------------------------------------------------------------ initialization, termination */
FMI2_Export fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                           fmi2Real tolerance, fmi2Real startTime,
                                           fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    fmi2Status r;
    ENTER(SetupExperiment);
    if (core_check_experiment(&g->core, "fmi2SetupExperiment", toleranceDefined, tolerance, startTime,
                              stopTimeDefined, stopTime))
        return fmi2Error;
    BEGIN_INNER(g);
    r = finish(g, "fmi2SetupExperiment",
               g_api.SetupExperiment(g->inner, toleranceDefined, tolerance, startTime, stopTimeDefined,
                                     stopTime), 0);
    if (r <= fmi2Warning) {
        g->core.stop_defined = stopTimeDefined ? 1 : 0;
        g->core.stop_time = stopTime;
    }
    return r;
}

/* a call that moves the instance to state `to` when the backend accepts it (then `also` runs) */
#define TRANSITION(Fn, to, also)                                                                   \
    FMI2_Export fmi2Status fmi2##Fn(fmi2Component c) {                                             \
        fmi2Status r;                                                                              \
        ENTER(Fn);                                                                                 \
        BEGIN_INNER(g);                                                                            \
        r = finish(g, "fmi2" #Fn, g_api.Fn(g->inner), 0);                                          \
        if (r <= fmi2Warning) g->core.state = (to), also;                                          \
        return r;                                                                                  \
    }
TRANSITION(EnterInitializationMode, S_INIT, (void)0)
TRANSITION(ExitInitializationMode, S_STEP_COMPLETE, (void)0)
TRANSITION(Terminate, S_TERMINATED, (void)0)
TRANSITION(Reset, S_INSTANTIATED, g->core.stop_defined = 0) /* fmi2Reset forgets the stop time */

/* ------------------------------------------------------------------ getters and setters */
/* Dir Get or Set (set = 1); a setter may return fmi2Discard */
#define ACCESSOR(Dir, Fn, T, VT, CONST, set)                                                            \
    FMI2_Export fmi2Status fmi2##Dir##Fn(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,   \
                                         CONST VT value[]) {                                           \
        fmi2Status chk;                                                                                \
        ENTER(Dir##Fn);                                                                                \
        if (nvr == 0) return fmi2OK;                                                                   \
        chk = check_values(g, "fmi2" #Dir #Fn, T, set, vr, nvr, value);                                \
        if (chk != fmi2OK) return chk;                                                                 \
        BEGIN_INNER(g);                                                                                \
        return finish(g, "fmi2" #Dir #Fn, g_api.Dir##Fn(g->inner, vr, nvr, value), set);               \
    }
#define FMI2_TYPES(X) X(Real, T_REAL) X(Integer, T_INTEGER) X(Boolean, T_BOOLEAN) X(String, T_STRING)
#define GETTER(Fn, T) ACCESSOR(Get, Fn, T, fmi2##Fn, , 0)
#define SETTER(Fn, T) ACCESSOR(Set, Fn, T, fmi2##Fn, const, 1)
FMI2_TYPES(GETTER)
FMI2_TYPES(SETTER)

/* ------------------------------------------------------------------ FMU state */
#define as_state(s) ((GuardFMUstate *)core_checked(s, STATE_MAGIC))

/* a capability flag of modelDescription.xml: 1 if set, else the rejection */
static int capable(Guard *g, int flag, const char *attribute, const char *fname) {
    if (!flag) reject(g, "%s is not supported (%s is false in modelDescription.xml)", fname, attribute);
    return flag;
}
#define CAN_GET_AND_SET GUARD_CAN_GET_AND_SET_FMU_STATE, "canGetAndSetFMUstate"
#define CAN_SERIALIZE GUARD_CAN_SERIALIZE_FMU_STATE, "canSerializeFMUstate"
/* ENTER(f), then the capability (flag, attribute) that f needs */
#define ENTER_IF(f, ...) \
    ENTER(f);            \
    if (!capable(g, __VA_ARGS__, "fmi2" #f)) return fmi2Error

/* the wrapper of an FMU state that holds an inner state, else NULL after the rejection */
static GuardFMUstate *valid_state(Guard *g, const char *fname, fmi2FMUstate s) {
    GuardFMUstate *w = as_state(s);
    if (w == NULL || w->inner == NULL) reject(g, "%s: FMUstate is not a valid state of this FMU", fname);
    return w != NULL && w->inner != NULL ? w : NULL;
}

/* Free an inner FMU state on the guard's own account (one being replaced, or one the host never got):
 * its status counts like that of any inner call, and after fmi2Fatal nothing reaches the inner library
 * (the state is leaked then). */
static fmi2Status free_inner(Guard *g, const char *fname, fmi2FMUstate *inner) {
    fmi2Status r = fmi2OK;
    if (*inner != NULL && g->core.state != S_FATAL) {
        BEGIN_INNER(g);
        r = finish(g, fname, g_api.FreeFMUstate(g->inner, inner), 0);
    }
    *inner = NULL;
    return r;
}

/* After the inner call that made `fresh` (status r): wrap it in w (a new wrapper if w is NULL, else the
 * one it overwrites), on this instance's list, with the FMI state it restores. */
static fmi2Status keep_state(Guard *g, const char *fname, fmi2Status r, fmi2FMUstate fresh, const char *null_is,
                             GuardFMUstate *w, fmi2FMUstate *FMUstate, unsigned state) {
    fmi2Status r2;
    if (r > fmi2Warning) {
        r2 = free_inner(g, fname, &fresh);
        return r2 > r ? r2 : r;
    }
    if (fresh == NULL) return reject(g, "%s: inner library returned %s", fname, null_is);
    if (w == NULL) {
        w = (GuardFMUstate *)calloc(1, sizeof *w);
        if (w == NULL) {
            free_inner(g, fname, &fresh);
            return reject(g, "%s: out of memory", fname);
        }
        w->link.magic = STATE_MAGIC;
        *FMUstate = w;
    } else {
        r2 = free_inner(g, fname, &w->inner); /* overwrite an existing state */
        if (r2 > r) r = r2;
    }
    core_own_state(&g->core, &w->link);
    w->inner = fresh;
    w->link.state = state;
    return r;
}

FMI2_Export fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    fmi2FMUstate fresh = NULL;
    GuardFMUstate *w = NULL;
    fmi2Status r;
    ENTER_IF(GetFMUstate, CAN_GET_AND_SET);
    if (FMUstate == NULL) return reject(g, "fmi2GetFMUstate: FMUstate is NULL");
    if (*FMUstate != NULL) {
        w = as_state(*FMUstate);
        if (w == NULL)
            return reject(g, "fmi2GetFMUstate: *FMUstate is neither NULL nor a state of this FMU");
    }
    BEGIN_INNER(g);
    r = finish(g, "fmi2GetFMUstate", g_api.GetFMUstate(g->inner, &fresh), 0);
    return keep_state(g, "fmi2GetFMUstate", r, fresh, "a NULL state", w, FMUstate, g->core.state);
}

FMI2_Export fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    GuardFMUstate *w;
    fmi2Status r;
    ENTER_IF(SetFMUstate, CAN_GET_AND_SET);
    if (FMUstate == NULL) return reject(g, "fmi2SetFMUstate: FMUstate is NULL");
    if ((w = valid_state(g, "fmi2SetFMUstate", FMUstate)) == NULL) return fmi2Error;
    BEGIN_INNER(g);
    r = finish(g, "fmi2SetFMUstate", g_api.SetFMUstate(g->inner, w->inner), 0);
    if (r <= fmi2Warning) g->core.state = w->link.state;
    return r;
}

FMI2_Export fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    GuardFMUstate *w;
    fmi2Status r = fmi2OK;
    Guard *g = as_guard(c);
    if (g == NULL) return fmi2Error;
    if (g->core.state == S_FATAL) {
        /* Do not touch the inner library; release the wrapper, leak the inner state. */
        if (FMUstate != NULL && (w = as_state(*FMUstate)) != NULL) {
            core_drop_state(&w->link);
            *FMUstate = NULL;
        }
        glog(g, fmi2Error, "fmi2FreeFMUstate is not allowed in state fatal (the inner FMU state is "
                           "leaked)");
        return fmi2Error;
    }
    if (!core_allowed(&g->core, "fmi2FreeFMUstate", M_FreeFMUstate)) return fmi2Error;
    if (!capable(g, CAN_GET_AND_SET, "fmi2FreeFMUstate")) return fmi2Error;
    if (FMUstate == NULL) return reject(g, "fmi2FreeFMUstate: FMUstate is NULL");
    if (*FMUstate == NULL) return fmi2OK; /* FMI 2.0: ignored */
    w = as_state(*FMUstate);
    if (w == NULL) return reject(g, "fmi2FreeFMUstate: *FMUstate is not a state of this FMU");
    if (w->inner != NULL) {
        BEGIN_INNER(g);
        r = finish(g, "fmi2FreeFMUstate", g_api.FreeFMUstate(g->inner, &w->inner), 0);
    }
    core_drop_state(&w->link);
    *FMUstate = NULL;
    return r;
}

#define SER_HEADER 8
#define SER_TRAILER CORE_SER_TRAILER

FMI2_Export fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate,
                                                  size_t *size) {
    GuardFMUstate *w;
    size_t inner_size = 0;
    fmi2Status r;
    ENTER_IF(SerializedFMUstateSize, CAN_SERIALIZE);
    if (size == NULL) return reject(g, "fmi2SerializedFMUstateSize: size is NULL");
    if ((w = valid_state(g, "fmi2SerializedFMUstateSize", FMUstate)) == NULL) return fmi2Error;
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializedFMUstateSize",
               g_api.SerializedFMUstateSize(g->inner, w->inner, &inner_size), 0);
    if (r <= fmi2Warning && inner_size > (size_t)-1 - SER_HEADER - SER_TRAILER)
        return reject(g, "fmi2SerializedFMUstateSize: the inner library gave an impossible size %lu",
                      (unsigned long)inner_size);
    if (r <= fmi2Warning) *size = inner_size + SER_HEADER + SER_TRAILER;
    return r;
}

FMI2_Export fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                             fmi2Byte serializedState[], size_t size) {
    GuardFMUstate *w;
    size_t inner_size = 0;
    fmi2Status r;
    ENTER_IF(SerializeFMUstate, CAN_SERIALIZE);
    if ((w = valid_state(g, "fmi2SerializeFMUstate", FMUstate)) == NULL) return fmi2Error;
    if (serializedState == NULL) return reject(g, "fmi2SerializeFMUstate: serializedState is NULL");
    if (size < SER_HEADER + SER_TRAILER)
        return reject(g, "fmi2SerializeFMUstate: size %lu is too small", (unsigned long)size);
    /* pythonfmu copies `size` bytes out of its state whatever the state's length: a larger buffer made
     * it read past its heap block (a 1 MiB buffer segfaulted the host), a smaller one gave a blob cut
     * short.  The blob has no length field, so only the exact size round-trips. */
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializeFMUstate", g_api.SerializedFMUstateSize(g->inner, w->inner, &inner_size), 0);
    if (r > fmi2Warning) return r;
    if (inner_size > (size_t)-1 - SER_HEADER - SER_TRAILER || size != inner_size + SER_HEADER + SER_TRAILER)
        return reject(g, "fmi2SerializeFMUstate: size must be %lu (fmi2SerializedFMUstateSize) but was %lu",
                      (unsigned long)(inner_size + SER_HEADER + SER_TRAILER), (unsigned long)size);
    core_seal_header((unsigned char *)serializedState, STATE_MAGIC, w->link.state);
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializeFMUstate",
               g_api.SerializeFMUstate(g->inner, w->inner, serializedState + SER_HEADER,
                                       size - SER_HEADER - SER_TRAILER), 0);
    if (r <= fmi2Warning) {
        core_seal((unsigned char *)serializedState, size, GUARD_GUID);
    }
    return r;
}

FMI2_Export fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                               size_t size, fmi2FMUstate *FMUstate) {
    GuardFMUstate *w = NULL;
    fmi2FMUstate fresh = NULL;
    unsigned st;
    fmi2Status r;
    ENTER_IF(DeSerializeFMUstate, CAN_SERIALIZE);
    if (serializedState == NULL) return reject(g, "fmi2DeSerializeFMUstate: serializedState is NULL");
    if (FMUstate == NULL) return reject(g, "fmi2DeSerializeFMUstate: FMUstate is NULL");
    /* stepCanceled is never reached here */
    if (core_open(&g->core, "fmi2DeSerializeFMUstate", (const unsigned char *)serializedState, size, SER_HEADER,
                  STATE_MAGIC, GUARD_GUID, "GUID", M_DeSerializeFMUstate & ~(unsigned)S_STEP_CANCELED, &st))
        return fmi2Error;
    if (*FMUstate != NULL) {
        w = as_state(*FMUstate);
        if (w == NULL)
            return reject(g, "fmi2DeSerializeFMUstate: *FMUstate is neither NULL nor a state of this "
                             "FMU");
    }
    BEGIN_INNER(g);
    r = finish(g, "fmi2DeSerializeFMUstate",
               g_api.DeSerializeFMUstate(g->inner, serializedState + SER_HEADER,
                                         size - SER_HEADER - SER_TRAILER, &fresh), 0);
    return keep_state(g, "fmi2DeSerializeFMUstate", r, fresh, "NULL", w, FMUstate, st);
}

/* ------------------------------------------------------------------ derivatives */
FMI2_Export fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
                                                    const fmi2ValueReference vUnknown_ref[],
                                                    size_t nUnknown,
                                                    const fmi2ValueReference vKnown_ref[],
                                                    size_t nKnown, const fmi2Real dvKnown[],
                                                    fmi2Real dvUnknown[]) {
    size_t i;
    ENTER_IF(GetDirectionalDerivative, GUARD_PROVIDES_DIRECTIONAL_DERIVATIVE, "providesDirectionalDerivative");
    if ((nUnknown > 0 && (vUnknown_ref == NULL || dvUnknown == NULL)) ||
        (nKnown > 0 && (vKnown_ref == NULL || dvKnown == NULL)))
        return reject(g, "fmi2GetDirectionalDerivative: NULL array argument");
    for (i = 0; i < nUnknown; i++)
        if (!find_var(T_REAL, vUnknown_ref[i]))
            return unknown_vr(g, "fmi2GetDirectionalDerivative", T_REAL, vUnknown_ref[i]);
    for (i = 0; i < nKnown; i++) {
        if (!find_var(T_REAL, vKnown_ref[i]))
            return unknown_vr(g, "fmi2GetDirectionalDerivative", T_REAL, vKnown_ref[i]);
        if (!isfinite(dvKnown[i]))
            return reject(g, "fmi2GetDirectionalDerivative: dvKnown[%lu] must be finite but was %g",
                          (unsigned long)i, dvKnown[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2GetDirectionalDerivative",
                  g_api.GetDirectionalDerivative(g->inner, vUnknown_ref, nUnknown, vKnown_ref, nKnown,
                                                 dvKnown, dvUnknown), 0);
}

FMI2_Export fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                                   size_t nvr, const fmi2Integer order[],
                                                   const fmi2Real value[]) {
    size_t i;
    ENTER_IF(SetRealInputDerivatives, GUARD_CAN_INTERPOLATE_INPUTS, "canInterpolateInputs");
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || order == NULL || value == NULL)
        return reject(g, "fmi2SetRealInputDerivatives: NULL array argument");
    for (i = 0; i < nvr; i++) {
        const GuardVar *v = find_var(T_REAL, vr[i]);
        if (v == NULL) return unknown_vr(g, "fmi2SetRealInputDerivatives", T_REAL, vr[i]);
        if (v->causality != C_INPUT)
            return reject(g, "fmi2SetRealInputDerivatives: %s (vr %u) is not an input", v->name,
                          (unsigned)v->vr);
        if (order[i] < 1)
            return reject(g, "fmi2SetRealInputDerivatives: order must be >= 1 but was %d",
                          (int)order[i]);
        if (!isfinite(value[i]))
            return reject(g, "fmi2SetRealInputDerivatives: derivative of %s must be finite but was %g",
                          v->name, value[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2SetRealInputDerivatives",
                  g_api.SetRealInputDerivatives(g->inner, vr, nvr, order, value), 0);
}

FMI2_Export fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                                    size_t nvr, const fmi2Integer order[],
                                                    fmi2Real value[]) {
    size_t i;
    ENTER(GetRealOutputDerivatives);
    if (GUARD_MAX_OUTPUT_DERIVATIVE_ORDER < 1)
        return reject(g, "fmi2GetRealOutputDerivatives is not supported (maxOutputDerivativeOrder is 0 "
                         "in modelDescription.xml)");
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || order == NULL || value == NULL)
        return reject(g, "fmi2GetRealOutputDerivatives: NULL array argument");
    for (i = 0; i < nvr; i++) {
        if (!find_var(T_REAL, vr[i])) return unknown_vr(g, "fmi2GetRealOutputDerivatives", T_REAL, vr[i]);
        if (order[i] < 1 || order[i] > GUARD_MAX_OUTPUT_DERIVATIVE_ORDER)
            return reject(g, "fmi2GetRealOutputDerivatives: order must be in 1..%d but was %d",
                          GUARD_MAX_OUTPUT_DERIVATIVE_ORDER, (int)order[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2GetRealOutputDerivatives",
                  g_api.GetRealOutputDerivatives(g->inner, vr, nvr, order, value), 0);
}

/* ------------------------------------------------------------------ stepping */
FMI2_Export fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    fmi2Status r;
    ENTER(DoStep);
    if (core_check_step(&g->core, "fmi2DoStep", currentCommunicationPoint, communicationStepSize,
                        "fmi2SetupExperiment"))
        return fmi2Error;
    BEGIN_INNER(g);
    r = finish(g, "fmi2DoStep",
               g_api.DoStep(g->inner, currentCommunicationPoint, communicationStepSize,
                            noSetFMUStatePriorToCurrentPoint), 1);
    if (r <= fmi2Warning) g->core.state = S_STEP_COMPLETE;
    else if (r == fmi2Discard) g->core.state = S_STEP_FAILED;
    return r;
}

FMI2_Export fmi2Status fmi2CancelStep(fmi2Component c) {
    ENTER(CancelStep);
    BEGIN_INNER(g);
    return finish(g, "fmi2CancelStep", g_api.CancelStep(g->inner), 0);
}

static fmi2Status status_unavailable(Guard *g, const char *fname, int kind) {
    glog(g, fmi2Discard, "%s: status kind %d is not available (%s, no asynchronous step is pending)", fname, kind,
         backend_sync_note);
    return fmi2Discard;
}

/* fmi2Get<Kind>Status: `answered` is the one status kind the backend answers (-1: none) */
#define STATUS_GETTER(Kind, VT, answered)                                                               \
    FMI2_Export fmi2Status fmi2Get##Kind##Status(fmi2Component c, const fmi2StatusKind s, VT *value) {   \
        ENTER(Get##Kind##Status);                                                                       \
        if (value == NULL) return reject(g, "fmi2Get" #Kind "Status: value is NULL");                   \
        if ((int)s != (answered)) return status_unavailable(g, "fmi2Get" #Kind "Status", (int)s);       \
        BEGIN_INNER(g);                                                                                 \
        return finish(g, "fmi2Get" #Kind "Status", g_api.Get##Kind##Status(g->inner, s, value), 1);     \
    }
STATUS_GETTER(, fmi2Status, -1)
STATUS_GETTER(Real, fmi2Real, fmi2LastSuccessfulTime)
STATUS_GETTER(Integer, fmi2Integer, -1)
STATUS_GETTER(Boolean, fmi2Boolean, fmi2Terminated)
STATUS_GETTER(String, fmi2String, -1)
