/*
 * fmi3_engine.c - a hostile FMI 3.0 co-simulation host with an oracle: the FMI 3.0 API table, the oracle
 * and the calls only FMI 3.0 has, over the host both versions share (fmi_host.h).  C99 + POSIX (dlopen);
 * built by fuzz/build.py with clang and -fsanitize=address,undefined into fmi3_harness and fmi3_fuzz.
 *
 * A target is a directory laid out like an unzipped FMU, plus target.tbl (fuzz/model_table.py):
 *     target.tbl, modelDescription.xml, resources/, binaries/x86_64-linux/<modelIdentifier>.so
 * The engine dlopens the binary, resolves every fmi3 function and drives it.  It knows the FMU only
 * through target.tbl (fmiVersion 3.x), so any FMI 3.0 co-simulation FMU built with the sanitizers is a
 * target.
 *
 * Every call is checked against FMI 3.0 (section 2.2.3 statuses; section 4.2 and figure "state machine
 * for co-simulation": instantiated, initialization mode, event mode (only with hasEventMode and
 * eventModeUsed), step mode, terminated) and the project's contract (docs/robustness.md): a status of
 * the fmi3Status enumeration; fmi3Error for a call the state machine does not allow and for invalid
 * arguments (NaN/inf Float64, unknown value references, variables that may not be set, NULL arrays,
 * nValues != nValueReferences, bad step sizes, a step past stopTime, the functions of interfaces and
 * capabilities the FMU does not declare); fmi3Discard leaves the state as it was; a message with every
 * fmi3Discard/Error/Fatal and none of status fmi3Discard or worse with fmi3OK; fmi3DoStep's
 * out-arguments set to valid booleans, lastSuccessfulTime = t + h after a full step; values that read
 * back bit for bit what was last set (also after fmi3SetFMUState), the independent variable reading the
 * time the host gave; every FMU state freed with its instance (LeakSanitizer).  A violation prints the
 * last calls and aborts, which the sanitizers and libFuzzer report like a crash.
 */
#define _GNU_SOURCE
#include "fmi3_engine.h"

#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char engine_tag[] = "fmi3";

static void *g_fmu_handle;

/* ================================================================ the API of the FMU */
#define FMI3_FUNCTIONS(X)                                                                                   \
    X(GetVersion) X(SetDebugLogging) X(InstantiateModelExchange) X(InstantiateCoSimulation)                 \
    X(InstantiateScheduledExecution) X(FreeInstance) X(EnterInitializationMode) X(ExitInitializationMode)   \
    X(EnterEventMode) X(Terminate) X(Reset) X(GetFloat32) X(GetFloat64) X(GetInt8) X(GetUInt8) X(GetInt16)  \
    X(GetUInt16) X(GetInt32) X(GetUInt32) X(GetInt64) X(GetUInt64) X(GetBoolean) X(GetString) X(GetBinary)  \
    X(GetClock) X(SetFloat32) X(SetFloat64) X(SetInt8) X(SetUInt8) X(SetInt16) X(SetUInt16) X(SetInt32)     \
    X(SetUInt32) X(SetInt64) X(SetUInt64) X(SetBoolean) X(SetString) X(SetBinary) X(SetClock)               \
    X(GetNumberOfVariableDependencies) X(GetVariableDependencies) X(GetFMUState) X(SetFMUState)             \
    X(FreeFMUState) X(SerializedFMUStateSize) X(SerializeFMUState) X(DeserializeFMUState)                   \
    X(GetDirectionalDerivative) X(GetAdjointDerivative) X(EnterConfigurationMode) X(ExitConfigurationMode)  \
    X(GetIntervalDecimal) X(GetIntervalFraction) X(GetShiftDecimal) X(GetShiftFraction)                     \
    X(SetIntervalDecimal) X(SetIntervalFraction) X(SetShiftDecimal) X(SetShiftFraction)                     \
    X(EvaluateDiscreteStates) X(UpdateDiscreteStates) X(EnterContinuousTimeMode)                            \
    X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetContinuousStateDerivatives)           \
    X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)                           \
    X(GetNumberOfEventIndicators) X(GetNumberOfContinuousStates) X(EnterStepMode) X(GetOutputDerivatives)   \
    X(DoStep) X(ActivateModelPartition)

#define MEMBER(f) fmi3##f##TYPE *f;
static struct { FMI3_FUNCTIONS(MEMBER) } A;
#undef MEMBER

#define VALUES(x, nv) x, nv
HOST_API(FMUState, DeserializeFMUState, fmi3, Float64, Int32)

/* ================================================================ host callbacks */
static void host_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    Slot *s = (Slot *)env;
    int st = (int)status;
    if (s < g_slot || s >= g_slot + NSLOTS)
        host_die("logMessage called with an instanceEnvironment %p that is no instance's", env);
    if (st < fmi3OK || st > fmi3Fatal) host_die("logMessage called with the invalid status %d", st);
    if (category == NULL) host_die("logMessage called with category NULL");
    if (message == NULL) host_die("logMessage called with message NULL");
    (void)strlen(category); /* readable C strings (ASan checks the bytes) */
    (void)strlen(message);
    s->msgs++;
    if (st > s->worst_msg) s->worst_msg = st;
}

/* ================================================================ the oracle */
#define GETTABLE (ST_INIT | ST_EVENT | ST_STEP | ST_TERM | ST_ERR)
#define SETTABLE (ST_INST | ST_INIT | ST_EVENT | ST_STEP)
/* name and the states where the call is allowed; fmi3Discard may come from any */
#define ROW(F, name, mask) [F] = {name, mask, 1}
FnInfo FN[F_N] = {
    ROW(F_INSTANTIATE, "fmi3InstantiateCoSimulation", 0), ROW(F_FREE, "fmi3FreeInstance", ST_LIVE | ST_FATAL),
    ROW(F_DEBUG, "fmi3SetDebugLogging", ST_LIVE), ROW(F_ENTER_INIT, "fmi3EnterInitializationMode", ST_INST),
    ROW(F_EXIT, "fmi3ExitInitializationMode", ST_INIT),
    ROW(F_ENTER_EVENT, "fmi3EnterEventMode", ST_STEP), /* only with hasEventMode and eventModeUsed */
    ROW(F_ENTER_STEP, "fmi3EnterStepMode", ST_EVENT), ROW(F_UPDATE_DISCRETE, "fmi3UpdateDiscreteStates", ST_EVENT),
    ROW(F_EVALUATE_DISCRETE, "fmi3EvaluateDiscreteStates", ST_EVENT),
    ROW(F_ENTER_CONF, "fmi3EnterConfigurationMode", ST_INST | ST_STEP), /* only with structural parameters */
    ROW(F_EXIT_CONF, "fmi3ExitConfigurationMode", 0),                   /* configuration mode is never entered */
    ROW(F_TERMINATE, "fmi3Terminate", ST_STEP | ST_EVENT), ROW(F_RESET, "fmi3Reset", ST_LIVE),
    ROW(F_GET, "fmi3Get<Type>", GETTABLE), ROW(F_SET, "fmi3Set<Type>", SETTABLE),
    ROW(F_GET_OTHER, "fmi3Get<other type>", GETTABLE), ROW(F_SET_OTHER, "fmi3Set<other type>", SETTABLE),
    ROW(F_GET_STATE, "fmi3GetFMUState", ST_LIVE), ROW(F_SET_STATE, "fmi3SetFMUState", ST_LIVE),
    ROW(F_FREE_STATE, "fmi3FreeFMUState", ST_LIVE), ROW(F_SER_SIZE, "fmi3SerializedFMUStateSize", ST_LIVE),
    ROW(F_SER, "fmi3SerializeFMUState", ST_LIVE), ROW(F_DESER, "fmi3DeserializeFMUState", ST_LIVE),
    ROW(F_DIR_DER, "fmi3GetDirectionalDerivative", GETTABLE), ROW(F_ADJ_DER, "fmi3GetAdjointDerivative", GETTABLE),
    ROW(F_OUT_DER, "fmi3GetOutputDerivatives", ST_STEP | ST_TERM | ST_ERR),
    ROW(F_DEPENDENCIES, "fmi3Get(NumberOf)VariableDependencies", ST_LIVE),
    ROW(F_CLOCKS, "clock, interval and shift functions", ST_LIVE),
    ROW(F_ME, "Model Exchange functions", 0), /* on a co-simulation instance: never allowed */
    ROW(F_SE, "fmi3ActivateModelPartition", 0), ROW(F_DO_STEP, "fmi3DoStep", ST_STEP),
};
#undef ROW

const char *fn_name(int f) { return FN[f].name; }

const char *status_name(int st) {
    static const char *const n[] = {"fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal"};
    return st >= 0 && st <= 4 ? n[st] : "invalid";
}

/* ================================================================ serialized-state envelope */
/* hgs3 (fmus/native/src/fmi3_api.c): magic, FMI state word, time (8 bytes), the slave's bytes, FNV-1a of
 * the instantiation token, CRC-32 of everything before */
#define ENV_HEADER 16

/* the FMI state word of fmi3_api.c -> oracle state (0: none the FMU can be in) */
static int env_state(unsigned w) {
    static const int of_bit[5] = {ST_INST, ST_INIT, ST_STEP, ST_TERM, ST_ERR};
    return host_state_of_word(w, of_bit, 5);
}

Rules R;

/* An instance that accepted a state the oracle cannot predict (corrupted, or forged and resealed): it
 * must still be consistent, every Float64 finite, then it is let go. */
static void check_unpredictable(int k) {
    int i;
    for (i = 0; i < M.n_by_type[T_REAL] && g_slot[k].live && (g_slot[k].state & FN[F_GET].mask); i++) {
        const EVar *v = &M.vars[M.by_type[T_REAL][i]];
        h_get(k, T_REAL, 1, &v->vr, 0, 0, 0);
    }
    h_free_instance(k);
}

/* every Float64 an FMU of this project gives is finite, and the independent variable reads the time */
static void check_read(const Slot *s, const EVar *v, int idx, const Known *got, const char *what) {
    if (v->type == T_REAL && !isfinite(got->r))
        host_die("%s: %s reads %g; every value an FMU of this project gives is finite", what, v->name, got->r);
    if (idx == M.time_index && s->time_known && memcmp(&got->r, &s->time, sizeof s->time) != 0)
        host_die("%s: the independent variable %s reads %.17g but the time is %.17g", what, v->name, got->r,
                 s->time);
}

static int bool_bit(unsigned byte) { return (byte & 1) != 0; }

/* fmi3_api.c's states are sealed in the envelope above; a buffer too small for a state is refused; an
 * accepted forged state is one the oracle cannot predict (check_unpredictable). */
static void state_rules(void) {
    R = (Rules){.step = ST_STEP, .env_words = "the envelope's header and trailer", .small_refused = 1,
                .env = {M.state_magic == HGS3_MAGIC ? HGS3_MAGIC : 0u, ENV_HEADER, M.id, "{another FMU's token}",
                        env_state},
                .sealed_written = 1, .null_buf = 1, .bad_word_any = 1, .taint_forged = 1, .vr_time = 1, .mutations = 14,
                .battery_calls = 40, .bool_values = 2, .setup_cases = 5, .cycle_state = 1,
                .unpredictable = check_unpredictable, .event = ST_EVENT, .st4 = "eventMode", .st8 = "stepMode",
                .sm_ref = " (FMI 3.0 section 2.2.3)", .instance = "instance", .bad_calls = 9,
                .set_fn = {F_SET, F_SET, F_SET, F_SET}, .get_fn = {F_GET, F_GET, F_GET, F_GET},
                .set_name = {"fmi3SetFloat64", "fmi3SetInt32", "fmi3SetBoolean", "fmi3SetString"},
                .get_name = {"fmi3GetFloat64", "fmi3GetInt32", "fmi3GetBoolean", "fmi3GetString"},
                .setup_fn = F_ENTER_INIT, .setup_state = ST_INIT, .n_values = 1, .bool_size = sizeof(fmi3Boolean),
                .bool_of = bool_bit, .check_read = check_read};
    /* the modes and capabilities this FMU has */
    if (!M.has_event_mode) FN[F_ENTER_EVENT].mask = FN[F_ENTER_STEP].mask = FN[F_UPDATE_DISCRETE].mask =
        FN[F_EVALUATE_DISCRETE].mask = 0;
    if (M.n_structural == 0) FN[F_ENTER_CONF].mask = 0;
    if (M.max_out_der < 1) FN[F_OUT_DER].mask = 0;
    if (!M.provides_dd) FN[F_DIR_DER].mask = 0;
    FN[F_ADJ_DER].mask = 0;      /* providesAdjointDerivatives is not in target.tbl: taken as false */
    FN[F_DEPENDENCIES].mask = 0; /* providesPerElementDependencies: likewise */
}

/* ================================================================ loading */
/* the four types the engine sets and reads back (T_*), then the other FMI 3.0 types, called as "other" */
static const char *const TYPE_NAMES[VT_N] = {"Float64", "Int32",  "Boolean", "String", "Float32",
                                             "Int8",    "UInt8",  "Int16",   "UInt16", "UInt32",
                                             "Int64",   "UInt64", "Binary",  "Clock"};

void engine_load(const char *target_dir) {
    host_read_table(target_dir, 3, TYPE_NAMES, VT_N, 7, 1);
    snprintf(M.so_path, sizeof M.so_path, "%s/binaries/x86_64-linux/%s.so", M.dir, M.identifier);
    snprintf(M.resource, sizeof M.resource, "%s/resources/", M.dir); /* FMI 3.0: a path, '/' last */
    g_fmu_handle = dlopen(M.so_path, RTLD_NOW | RTLD_LOCAL);
    if (g_fmu_handle == NULL) host_fail_setup("cannot load %s: %s", M.so_path, dlerror());
#define RESOLVE(f)                                                                 \
    {                                                                              \
        void *p = dlsym(g_fmu_handle, "fmi3" #f);                                  \
        if (p == NULL) host_fail_setup("%s does not export fmi3" #f, M.so_path);   \
        memcpy((void *)&A.f, &p, sizeof p);                                        \
    }
    FMI3_FUNCTIONS(RESOLVE)
#undef RESOLVE
    state_rules();
}

void engine_shutdown(void) {}

/* ================================================================ the calls */
/* name_mode 0 normal, 1 NULL, 2 empty, 3 long, 4 not UTF-8; token_mode 0 right, 1 wrong, 2 NULL, 3 empty;
 * res_mode 0 right, 1 NULL, 2 a file, 3 not UTF-8; cb_mode 0 logger, 1 none; kind 0 CS, 1 ME, 2 SE;
 * n_required: requiredIntermediateVariables (with no intermediateUpdate callback) */
int h_instantiate(int k, int name_mode, int kind, int token_mode, int res_mode, int cb_mode, int event_mode,
                  int early_return, int n_required, int visible, int logging) {
    Slot *s = &g_slot[k];
    char name[4200];
    const char *token, *res, *nm = host_new_instance(k, name_mode, cb_mode, name, sizeof name);
    fmi3LogMessageCallback log = cb_mode == 1 ? NULL : host_logger;
    int expect_null;
    fmi3ValueReference req[2] = {0, 1};
    fmi3Instance c;
    token = token_mode == 0 ? M.id : token_mode == 1 ? "{00000000-0000-0000-0000-000000000000}"
          : token_mode == 2 ? NULL : "";
    res = res_mode == 0 ? M.resource : res_mode == 1 ? NULL : res_mode == 2 ? "/dev/null" : "/tmp/\xff\xfe/";
    if ((kind == 1 && M.has_me) || (kind == 2 && M.has_se)) kind = 0; /* only co-simulation is driven */
    /* FMI 3.0 section 4.3.1: eventModeUsed may only be fmi3True if hasEventMode = true, "otherwise the FMU
     * must raise an error" */
    expect_null = token_mode != 0 || name_mode == 1 || name_mode == 2 || kind != 0 ||
                  (event_mode && !M.has_event_mode) || (M.utf8 && (name_mode == 4 || res_mode == 3));
    if (kind == 1)
        c = A.InstantiateModelExchange(nm, token, res, visible, logging, s, log);
    else if (kind == 2)
        c = A.InstantiateScheduledExecution(nm, token, res, visible, logging, s, log, NULL, NULL, NULL);
    else
        c = A.InstantiateCoSimulation(nm, token, res, visible, logging, event_mode, early_return,
                                      n_required ? req : NULL, (size_t)n_required, s, log, NULL);
    host_calls++;
    host_trace("fmi3Instantiate%s(slot %d, name %d, token %d, res %d, cb %d, event %d, early %d, required %d) -> %p",
          kind == 1 ? "ModelExchange" : kind == 2 ? "ScheduledExecution" : "CoSimulation", k, name_mode, token_mode,
          res_mode, cb_mode, event_mode, early_return, n_required, c);
    if (c != NULL && expect_null) host_die("fmi3Instantiate with invalid arguments returned an instance");
    if (c == NULL && cb_mode == 0 && s->msgs == 0)
        host_die("fmi3Instantiate returned NULL without a message (FMI 3.0: logMessage is called with the reason)");
    if (c == NULL && cb_mode == 0 && s->worst_msg < fmi3Warning)
        host_die("fmi3Instantiate returned NULL but logged nothing worse than fmi3OK");
    if (!host_instance_up(k, c, name_mode)) return 0;
    s->event_mode = event_mode && M.has_event_mode;
    s->early_return = early_return;
    return 1;
}

int api_setup(void *c, int tol_def, double tol, double start, int stop_def, double stop) {
    return A.EnterInitializationMode(c, tol_def ? true : false, tol, start, stop_def ? true : false, stop);
}

int api_simple(void *c, int f) { /* h_simple calls no other */
    return f == F_EXIT ? A.ExitInitializationMode(c) : f == F_ENTER_EVENT ? A.EnterEventMode(c)
         : f == F_ENTER_STEP ? A.EnterStepMode(c) : f == F_EVALUATE_DISCRETE ? A.EvaluateDiscreteStates(c)
         : f == F_ENTER_CONF ? A.EnterConfigurationMode(c) : f == F_EXIT_CONF ? A.ExitConfigurationMode(c)
         : f == F_TERMINATE ? A.Terminate(c) : A.Reset(c);
}

void api_after(int k, int f) {
    Slot *s = &g_slot[k];
    if (f == F_EXIT) s->state = s->event_mode ? ST_EVENT : ST_STEP;
    if (f == F_ENTER_EVENT) s->state = ST_EVENT;
    if (f == F_ENTER_STEP) s->state = ST_STEP;
    if (f == F_ENTER_CONF) h_free_instance(k); /* configuration mode is not driven */
}

int h_update_discrete(int k, int null_arg) {
    Slot *s = &g_slot[k];
    bool b[5] = {false, false, false, false, false};
    double next = 0.0;
    char what[96];
    if (!s->live) return 0;
    snprintf(what, sizeof what, "fmi3UpdateDiscreteStates(slot %d%s)", k, null_arg ? ", NULL" : "");
    begin(s);
    return check(s, F_UPDATE_DISCRETE,
                 A.UpdateDiscreteStates(s->c, null_arg ? NULL : &b[0], &b[1], &b[2], &b[3], &b[4], &next), null_arg,
                 what);
}

/* The other FMI 3.0 types (Float32 ... UInt64, Binary, Clock): every value reference must be one of a
 * variable of that type, else fmi3Error.  set: 1 setter, 0 getter. */
int h_other(int k, int type, int set, size_t n, const fmi3ValueReference *vrs, int null_arr) {
    Slot *s = &g_slot[k];
    uint64_t buf[MAXN];
    size_t sizes[MAXN];
    fmi3Binary bins[MAXN];
    fmi3Clock clocks[MAXN];
    static const uint8_t bytes[4] = {1, 2, 3, 4};
    const fmi3ValueReference *v = null_arr ? NULL : vrs;
    int expect_error = n > 0 && null_arr;
    size_t i;
    fmi3Status r;
    char what[128];
    if (!s->live || n > MAXN || type < T_MAIN || type >= VT_N) return 0;
    for (i = 0; i < n; i++) {
        buf[i] = 0;
        sizes[i] = sizeof bytes;
        bins[i] = bytes;
        clocks[i] = false;
        if (!null_arr && host_var_of(type, vrs[i], NULL) == NULL) expect_error = 1;
    }
    if (type == VT_CLOCK && n > 0) expect_error = 1; /* clocks are not driven: no variable is one */
    snprintf(what, sizeof what, "fmi3%s%s(slot %d, n %lu, vr[0] %u%s)", set ? "Set" : "Get", TYPE_NAMES[type], k,
             (unsigned long)n, n && !null_arr ? (unsigned)vrs[0] : 0u, null_arr ? ", NULL" : "");
    begin(s);
#define OTHER(T, CT)                                                                                          \
    r = set ? A.Set##T(s->c, v, n, null_arr ? NULL : (const CT *)buf, n)                                       \
            : A.Get##T(s->c, v, n, null_arr ? NULL : (CT *)buf, n)
    switch (type) {
    case VT_F32: OTHER(Float32, fmi3Float32); break;
    case VT_I8: OTHER(Int8, fmi3Int8); break;
    case VT_U8: OTHER(UInt8, fmi3UInt8); break;
    case VT_I16: OTHER(Int16, fmi3Int16); break;
    case VT_U16: OTHER(UInt16, fmi3UInt16); break;
    case VT_U32: OTHER(UInt32, fmi3UInt32); break;
    case VT_I64: OTHER(Int64, fmi3Int64); break;
    case VT_U64: OTHER(UInt64, fmi3UInt64); break;
    case VT_BIN:
        r = set ? A.SetBinary(s->c, v, n, null_arr ? NULL : sizes, null_arr ? NULL : bins, n)
                : A.GetBinary(s->c, v, n, null_arr ? NULL : sizes, null_arr ? NULL : bins, n);
        break;
    default:
        r = set ? A.SetClock(s->c, v, n, null_arr ? NULL : clocks) : A.GetClock(s->c, v, n, null_arr ? NULL : clocks);
        break;
    }
#undef OTHER
    if (type == VT_CLOCK) return check(s, F_CLOCKS, r, expect_error, what);
    return check(s, set ? F_SET_OTHER : F_GET_OTHER, r, expect_error, what);
}

int h_do_step(int k, double t, double h, int no_prior, int null_mode) {
    Slot *s = &g_slot[k];
    int expect_error, ok;
    unsigned char flag[3] = {2, 2, 2}; /* 2 is no boolean: the FMU must write each */
    double lst = -12345.0;
    fmi3Status r;
    char what[140];
    if (!s->live) return 0;
    expect_error = null_mode != 0 || host_step_expect(s, t, h);
    snprintf(what, sizeof what, "fmi3DoStep(slot %d, %.17g, %.17g, %d%s)", k, t, h, no_prior,
             null_mode ? ", an out-argument NULL" : "");
    begin(s);
    r = A.DoStep(s->c, t, h, no_prior ? true : false, null_mode == 1 ? NULL : (fmi3Boolean *)&flag[0],
                 null_mode == 2 ? NULL : (fmi3Boolean *)&flag[1], null_mode == 3 ? NULL : (fmi3Boolean *)&flag[2],
                 null_mode == 4 ? NULL : &lst);
    ok = check(s, F_DO_STEP, r, expect_error, what);
    if (ok) {
        int i;
        for (i = 0; i < 3; i++)
            if (flag[i] > 1) host_die("%s returned %s but left out-argument %d (%s) unset", what, status_name(r), i,
                                 i == 0 ? "eventHandlingNeeded" : i == 1 ? "terminateSimulation" : "earlyReturn");
        if (flag[0] && !s->event_mode) host_die("%s: eventHandlingNeeded = true, but eventModeUsed was false", what);
        if (flag[2] && !s->early_return) host_die("%s: earlyReturn = true, but earlyReturnAllowed was false", what);
        if (!flag[2] && lst != t + h)
            host_die("%s: a full step, but lastSuccessfulTime = %.17g, not t + h = %.17g", what, lst, t + h);
        if (flag[2] && !(lst >= t && lst <= t + h)) host_die("%s: early return at %.17g, outside the step", what, lst);
        s->state = ST_STEP;
        s->t_next = lst;
        s->time = lst;
        s->time_known = 1;
    }
    return ok;
}

/* which: 0 directional, 1 adjoint, 2 output derivatives */
int h_derivatives(int k, int which, size_t n, const fmi3ValueReference *vrs, int32_t order, double value,
                  int null_arr, int count_delta) {
    static const int fns[3] = {F_DIR_DER, F_ADJ_DER, F_OUT_DER};
    Slot *s = &g_slot[k];
    fmi3ValueReference unknowns[MAXN], knowns[MAXN];
    double seed[MAXN + 2], out[MAXN + 2];
    int32_t ord[MAXN];
    size_t i, nk = 0, nu = 0, m = (size_t)((long)n + count_delta);
    int expect_error = (null_arr && n > 0) || count_delta != 0;
    fmi3Status r;
    char what[128];
    if (!s->live || n > MAXN || m > MAXN + 2) return 0;
    if ((which == 0 && !M.provides_dd) || which == 1 || (which == 2 && M.max_out_der < 1)) expect_error = 1;
    for (i = 0; i < n; i++) { /* the first half are unknowns, the rest knowns */
        if (host_var_of(T_REAL, vrs[i], NULL) == NULL) expect_error = 1;
        if (i < (n + 1) / 2 || which == 2) unknowns[nu++] = vrs[i];
        else knowns[nk++] = vrs[i];
        ord[i] = order;
        if (which == 2 && (order < 1 || order > M.max_out_der)) expect_error = 1;
    }
    for (i = 0; i < MAXN + 2; i++) seed[i] = value, out[i] = 0.0;
    snprintf(what, sizeof what, "%s(slot %d, n %lu, delta %d, order %d, %g%s)", FN[fns[which]].name, k,
             (unsigned long)n, count_delta, (int)order, value, null_arr ? ", NULL" : "");
    begin(s);
    if (which == 2)
        r = A.GetOutputDerivatives(s->c, null_arr ? NULL : unknowns, nu, null_arr ? NULL : ord, null_arr ? NULL : out,
                                   nu + (size_t)(m - n));
    else {
        fmi3GetDirectionalDerivativeTYPE *fn = which == 0 ? A.GetDirectionalDerivative : A.GetAdjointDerivative;
        size_t nseed = which == 0 ? nk : nu, nsens = which == 0 ? nu : nk;
        r = fn(s->c, null_arr ? NULL : unknowns, nu, null_arr ? NULL : knowns, nk, null_arr ? NULL : seed,
               nseed + (size_t)(m - n), null_arr ? NULL : out, nsens);
    }
    return check(s, fns[which], r, expect_error, what);
}

/* The functions of interfaces and capabilities the FMU does not declare (and the dependency queries):
 * fmi3Error, whatever the arguments */
void h_unsupported(int k, int which) {
    Slot *s = &g_slot[k];
    fmi3ValueReference vr = M.nvars ? M.vars[0].vr : 0;
    size_t nd = 0, idx[2] = {0, 0};
    fmi3ValueReference ind[2];
    fmi3DependencyKind kinds[2];
    double d[2] = {0, 0};
    uint64_t u[2] = {0, 0}, u2[2] = {1, 1};
    fmi3IntervalQualifier q[2];
    bool b1 = false, b2 = false;
    fmi3Status r;
    int f = F_ME;
    char what[96];
    if (!s->live) return;
    begin(s);
    switch (which % 24) {
    case 0: r = A.GetNumberOfVariableDependencies(s->c, vr, &nd), f = F_DEPENDENCIES; break;
    case 1: r = A.GetVariableDependencies(s->c, vr, idx, ind, idx, kinds, 1), f = F_DEPENDENCIES; break;
    case 2: r = A.GetIntervalDecimal(s->c, &vr, 1, d, q), f = F_CLOCKS; break;
    case 3: r = A.GetIntervalFraction(s->c, &vr, 1, u, u2, q), f = F_CLOCKS; break;
    case 4: r = A.GetShiftDecimal(s->c, &vr, 1, d), f = F_CLOCKS; break;
    case 5: r = A.GetShiftFraction(s->c, &vr, 1, u, u2), f = F_CLOCKS; break;
    case 6: r = A.SetIntervalDecimal(s->c, &vr, 1, d), f = F_CLOCKS; break;
    case 7: r = A.SetIntervalFraction(s->c, &vr, 1, u, u2), f = F_CLOCKS; break;
    case 8: r = A.SetShiftDecimal(s->c, &vr, 1, d), f = F_CLOCKS; break;
    case 9: r = A.SetShiftFraction(s->c, &vr, 1, u, u2), f = F_CLOCKS; break;
    case 10: r = A.EnterContinuousTimeMode(s->c); break;
    case 11: r = A.CompletedIntegratorStep(s->c, true, &b1, &b2); break;
    case 12: r = A.SetTime(s->c, 1.0); break;
    case 13: r = A.SetContinuousStates(s->c, d, 1); break;
    case 14: r = A.GetContinuousStateDerivatives(s->c, d, 1); break;
    case 15: r = A.GetEventIndicators(s->c, d, 1); break;
    case 16: r = A.GetContinuousStates(s->c, d, 1); break;
    case 17: r = A.GetNominalsOfContinuousStates(s->c, d, 1); break;
    case 18: r = A.GetNumberOfEventIndicators(s->c, &nd); break;
    case 19: r = A.GetNumberOfContinuousStates(s->c, &nd); break;
    case 20: r = A.ActivateModelPartition(s->c, vr, 0.0), f = F_SE; break;
    case 21: r = A.GetNumberOfVariableDependencies(s->c, vr, NULL), f = F_DEPENDENCIES; break;
    case 22: r = A.GetIntervalDecimal(s->c, NULL, 1, NULL, NULL), f = F_CLOCKS; break;
    default: r = A.SetTime(s->c, NAN); break;
    }
    snprintf(what, sizeof what, "%s #%d (slot %d)", FN[f].name, which % 24, k);
    check(s, f, r, 1, what);
}

int api_bad(void *c, int fn, void **st) {
    fmi3ValueReference vr = 0;
    double rv = 0;
    bool b[3];
    size_t size;
    switch (fn) {
    case 0: return A.DoStep(c, 0.0, 0.1, true, &b[0], &b[1], &b[2], &rv);
    case 1: return A.SetFloat64(c, &vr, 1, &rv, 1);
    case 2: return A.GetFloat64(c, &vr, 1, &rv, 1);
    case 3: return A.GetFMUState(c, st);
    case 4: return A.SerializedFMUStateSize(c, NULL, &size);
    case 5: return A.Reset(c);
    case 6: return A.Terminate(c);
    case 7: return A.EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0);
    default: A.FreeInstance(c); return fmi3Error;
    }
}

void h_version(void) {
    const char *v = A.GetVersion();
    host_calls++;
    if (v == NULL || strncmp(v, "3.", 2) != 0) host_die("fmi3GetVersion returned '%s', not 3.x", v ? v : "NULL");
}

/* ================================================================ end of a sequence */
void end_sequence(void) { host_drop_states(1); /* the even states are left to fmi3FreeInstance */ }

/* ================================================================ the fuzz decoder */
/* fuzz/seeds.py (OPS3) mirrors this list and the argument bytes of each op */
enum { OP_GET = OP_OWN, OP_SET, OP_SET2, OP_OTHER, OP_DERIV, OP_MODE, OP_UNSUPPORTED };
const int engine_ops[] = {
    OP_INSTANTIATE, OP_FREE, OP_DEBUG, OP_SETUP, OP_EXIT, OP_TERMINATE, OP_RESET, OP_GET, OP_SET, OP_SET2,
    OP_OTHER, OP_GET_STATE, OP_SET_STATE, OP_FREE_STATE, OP_SER_SIZE, OP_SERIALIZE, OP_DESERIALIZE, OP_STEP,
    OP_STEP2, OP_DERIV, OP_MODE, OP_UNSUPPORTED, OP_BAD, OP_VERSION, OP_BRING_UP};
const int engine_nops = sizeof engine_ops / sizeof engine_ops[0];

int engine_op(Reader *r, unsigned op, int k) {
    double value;
    Slot *s = &g_slot[k];
    unsigned a, b, c, d;
    size_t n, i;
    fmi3ValueReference vrs[MAXN];
    switch (op) {
    case OP_INSTANTIATE: {
        int name_mode, token_mode, res_mode;
        host_read_instantiate(r, &name_mode, &token_mode, &res_mode, &b, &c);
        d = host_u8(r);
        h_instantiate(k, name_mode, (c & 0xF0) == 0xF0 ? 1 + (int)((c >> 3) & 1) : 0, token_mode, res_mode, b == 15,
                      (int)((c >> 2) & 1), (int)(d & 1), (d & 0xF0) == 0xF0 ? 2 : 0, (int)(c & 1), (int)((c >> 1) & 1));
        return 1;
    }
    case OP_GET: host_op_get(r, k); return 1;
    case OP_SET: case OP_SET2: host_op_set(r, op == OP_SET2, k); return 1;
    case OP_OTHER: {
        int type;
        a = host_u8(r);
        b = host_u8(r);
        type = T_MAIN + (int)(a % (VT_N - T_MAIN));
        n = b % 4;
        for (i = 0; i < n; i++) vrs[i] = pick_vr(r, type);
        h_other(k, type, (int)((a >> 4) & 1), n, vrs, (b & 0xC0) == 0xC0);
        return 1;
    }
    case OP_DERIV:
        n = host_read_deriv(r, 5, &a, &b, vrs, &value);
        h_derivatives(k, (int)(a % 3), n, vrs, (int32_t)(b % 4) - 1, value, (a & 0xC0) == 0xC0,
                      (b & 0xF0) == 0xF0 ? 1 : 0);
        return 1;
    case OP_MODE: /* event mode, step mode, discrete states, configuration mode */
        a = host_u8(r);
        switch (a % 6) {
        case 0: h_simple(k, F_ENTER_EVENT); break;
        case 1: h_simple(k, F_ENTER_STEP); break;
        case 2: h_update_discrete(k, (a & 0x80) != 0); break;
        case 3: h_simple(k, F_EVALUATE_DISCRETE); break;
        case 4: h_simple(k, F_ENTER_CONF); break;
        default: h_simple(k, F_EXIT_CONF); break;
        }
        return 1;
    case OP_UNSUPPORTED: h_unsupported(k, (int)host_u8(r)); return 1;
    case OP_BRING_UP: /* instantiate and initialize in one op: the common prefix, cheap to reach */
        a = host_u8(r);
        if (!s->live) h_instantiate(k, 0, 0, 0, 0, 0, (int)((a >> 1) & 1), 0, 0, 0, (int)(a & 1));
        if (s->live && s->state == ST_INST && h_setup(k, 0, 0.0, 0.0, 0, 0.0)) h_simple(k, F_EXIT);
        return 1;
    default: return 0;
    }
}

