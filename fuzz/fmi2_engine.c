/*
 * fmi2_engine.c - a hostile FMI 2.0 co-simulation host with an oracle: the FMI 2.0 API table, the oracle
 * and the calls only FMI 2.0 has, over the host both versions share (fmi_host.h).  C99 + POSIX (dlopen);
 * built by fuzz/build.py with clang and -fsanitize=address,undefined into fmi2_harness and fmi2_fuzz.
 *
 * A "target" is a directory laid out like an unzipped FMU, plus target.tbl (fuzz/model_table.py):
 *     target.tbl, modelDescription.xml, resources/, binaries/linux64/<modelIdentifier>.so
 * The engine dlopens the binary, resolves every fmi2 function and drives it.  It knows the FMU only
 * through target.tbl, so any FMI 2.0 co-simulation FMU built with the sanitizers is a target.
 *
 * Every call is checked against FMI 2.0 (section 4.2.4 state machine, section 2.1.3 statuses) and the
 * project's contract (docs/robustness.md): a legal status; fmi2Error for a call the state machine does not
 * allow, for NaN/inf Reals, unknown value references, variables that may not be set, NULL arrays and bad
 * step sizes; a logged message with every fmi2Discard/fmi2Error/fmi2Fatal and no error message with
 * fmi2OK; values that read back bit for bit what was last set (also after fmi2SetFMUstate).  A violation
 * prints what happened and aborts, which the sanitizers and libFuzzer report like a crash.
 */
#define _GNU_SOURCE
#include "fmi2_engine.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char engine_tag[] = "fmi2";

/* ================================================================ the API of the FMU */
#define MEMBER(f, mask) fmi2##f##TYPE *f;
static struct { FMI2_FUNCTIONS(MEMBER) FMI2_HOST_FUNCTIONS(MEMBER) } A;
#undef MEMBER
#define MASK(f, mask) MASK_##f = (mask),
enum { FMI2_FUNCTIONS(MASK) FMI2_HOST_FUNCTIONS(MASK) };
#undef MASK

/* The stub's control interface (fuzz/stub_fmi2.c); NULL members when the inner is not the stub. */
static struct {
    void (*fault)(const unsigned char *bytes, size_t n);
    void (*live)(int *nonfatal_instances, int *states, int *saw_fatal);
    void (*reap)(void);
} S;

static void *g_fmu_handle;
static char g_inner_path[2600];
static fmi2CallbackFunctions g_cb[NSLOTS];
static long g_alloc_live; /* blocks allocated through the host's allocateMemory and not freed */

#define VALUES(x, nv) x /* FMI 2.0's setters and getters take no nValues */
HOST_API(FMUstate, DeSerializeFMUstate, fmi2, Real, Integer)

/* ================================================================ the oracle */
/* name, mask (FMI2_FUNCTIONS), may it return fmi2Discard (FMI 2.0 section 2.1.3) */
#define ROW(F, f, discard) [F] = {"fmi2" #f, MASK_##f, discard}
FnInfo FN[F_N] = {
    ROW(F_INSTANTIATE, Instantiate, 0), ROW(F_FREE, FreeInstance, 0), ROW(F_DEBUG, SetDebugLogging, 0),
    ROW(F_SETUP, SetupExperiment, 0), ROW(F_ENTER, EnterInitializationMode, 0),
    ROW(F_EXIT, ExitInitializationMode, 0), ROW(F_TERMINATE, Terminate, 0), ROW(F_RESET, Reset, 0),
    ROW(F_GET_R, GetReal, 0), ROW(F_GET_I, GetInteger, 0), ROW(F_GET_B, GetBoolean, 0), ROW(F_GET_S, GetString, 0),
    ROW(F_SET_R, SetReal, 1), ROW(F_SET_I, SetInteger, 1), ROW(F_SET_B, SetBoolean, 1), ROW(F_SET_S, SetString, 1),
    ROW(F_GET_STATE, GetFMUstate, 0), ROW(F_SET_STATE, SetFMUstate, 0), ROW(F_FREE_STATE, FreeFMUstate, 0),
    ROW(F_SER_SIZE, SerializedFMUstateSize, 0), ROW(F_SER, SerializeFMUstate, 0),
    ROW(F_DESER, DeSerializeFMUstate, 0), ROW(F_DIR_DER, GetDirectionalDerivative, 0),
    ROW(F_SET_IN_DER, SetRealInputDerivatives, 0), ROW(F_GET_OUT_DER, GetRealOutputDerivatives, 0),
    ROW(F_DO_STEP, DoStep, 1), ROW(F_CANCEL, CancelStep, 0), /* stepInProgress only: no asynchronous steps */
    ROW(F_STATUS, GetStatus, 1), ROW(F_STATUS_R, GetRealStatus, 1), ROW(F_STATUS_I, GetIntegerStatus, 1),
    ROW(F_STATUS_B, GetBooleanStatus, 1), ROW(F_STATUS_S, GetStringStatus, 1),
};
#undef ROW

const char *fn_name(int f) { return FN[f].name; }

const char *status_name(int st) {
    static const char *const n[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal",
                                    "fmi2Pending"};
    return st >= 0 && st <= 5 ? n[st] : "invalid";
}

/* The guard's FMI state word -> oracle state (0 if it is not one the guard accepts). */
static int hgs1_state(unsigned w) {
    static const int of_bit[8] = {ST_INST, ST_INIT, ST_SC, 0, ST_SF, 0, ST_TERM, ST_ERR};
    return host_state_of_word(w, of_bit, 8);
}

Rules R;

/* fmi2Boolean is an int: besides fmi2False and fmi2True, a host may pass any other */
static int bool_value(unsigned sel) {
    static const fmi2Boolean b[] = {fmi2False, fmi2True, fmi2True, fmi2False, 2, -1, 255};
    return b[sel % 7];
}

/* The guard's serialized states (HGS1: magic and FMI state word before the payload) are taken only at
 * their exact size; a stub fault may change the size the inner library gives, so it is asked twice. */
static void state_rules(void) {
    int t, hgs1 = M.state_magic == HGS1_MAGIC;
    R = (Rules){.step = ST_SC, .env = {hgs1 ? HGS1_MAGIC : 0u, 8, M.id, "{another FMU's GUID}", hgs1_state},
                .env_words = "the HGS1 header and trailer", .size_twice = hgs1, .mutations = 13, .battery_calls = 30,
                .bool_values = 7, .setup_cases = 4, .st4 = "stepComplete", .st8 = "stepFailed", .discard_state = ST_SF,
                .sm_ref = "", .instance = "component", .bad_calls = 8, .setup_fn = F_SETUP,
                .bool_size = sizeof(fmi2Boolean), .bool_of = bool_value};
    for (t = 0; t < T_MAIN; t++) {
        R.set_fn[t] = F_SET_R + t, R.get_fn[t] = F_GET_R + t;
        R.set_name[t] = FN[F_SET_R + t].name, R.get_name[t] = FN[F_GET_R + t].name;
    }
}

/* ================================================================ loading */
static const char *const TYPE_NAMES[4] = {"Real", "Integer", "Boolean", "String"};

static void resolve(void *handle, const char *name, void *fn) {
    void *p = dlsym(handle, name);
    if (p == NULL) host_fail_setup("%s does not export %s", M.so_path, name);
    memcpy(fn, &p, sizeof p);
}

void engine_load(const char *target_dir) {
    host_read_table(target_dir, 2, TYPE_NAMES, 4, 6, 0);
    snprintf(M.so_path, sizeof M.so_path, "%s/binaries/linux64/%s.so", M.dir, M.identifier);
    snprintf(M.resource, sizeof M.resource, "file://%s/resources", M.dir);
    if (M.libpython[0]) {
        /* pythonfmu's library resolves Py* from the process (it does not link libpython), so the
         * interpreter must be loaded first and globally, as a Python host would have it. */
        if (dlopen(M.libpython, RTLD_NOW | RTLD_GLOBAL) == NULL)
            host_fail_setup("cannot load %s: %s", M.libpython, dlerror());
    }
    g_fmu_handle = dlopen(M.so_path, RTLD_NOW | RTLD_LOCAL);
    if (g_fmu_handle == NULL) host_fail_setup("cannot load %s: %s", M.so_path, dlerror());
#define RESOLVE(f, mask) resolve(g_fmu_handle, "fmi2" #f, &A.f);
    FMI2_FUNCTIONS(RESOLVE) FMI2_HOST_FUNCTIONS(RESOLVE)
#undef RESOLVE
    snprintf(g_inner_path, sizeof g_inner_path, "%s/binaries/linux64/%s_pythonfmu.so", M.dir, M.identifier);
    if (M.stub) {
        /* the same handle the guard gets when it loads its inner library by this path */
        void *h = dlopen(g_inner_path, RTLD_NOW | RTLD_LOCAL);
        if (h == NULL) host_fail_setup("cannot load the stub %s: %s", g_inner_path, dlerror());
        memcpy((void *)&S.fault, (void *[]){dlsym(h, "stub_fault")}, sizeof(void *));
        memcpy((void *)&S.live, (void *[]){dlsym(h, "stub_live")}, sizeof(void *));
        memcpy((void *)&S.reap, (void *[]){dlsym(h, "stub_reap")}, sizeof(void *));
        if (!S.fault || !S.live || !S.reap) host_fail_setup("%s lacks the stub_* control functions", g_inner_path);
    }
    state_rules();
}

/* pythonfmu 0.7 keeps the interpreter in a global shared_ptr whose destructor runs among the exit
 * handlers, after which its ELF destructor (finalizePythonInterpreter) uses the destroyed pointer.
 * Calling finalizePythonInterpreter first, while everything is alive, is what cosim.master does too. */
void engine_shutdown(void) {
    const char *paths[2] = {M.so_path, g_inner_path};
    int i;
    for (i = 0; i < 2; i++) {
        void *h = dlopen(paths[i], RTLD_NOW | RTLD_NOLOAD);
        void (*fin)(void);
        if (h == NULL) continue;
        memcpy((void *)&fin, (void *[]){dlsym(h, "finalizePythonInterpreter")}, sizeof(void *));
        if (fin) fin();
    }
}

/* ================================================================ host callbacks */
static void host_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                        fmi2String category, fmi2String message, ...) {
    Slot *s = (Slot *)env;
    char buf[16384];
    int st = (int)status;
    if (s < g_slot || s >= g_slot + NSLOTS) host_die("logger called with a componentEnvironment %p that is no "
                                                     "instance's", env);
    if (st < fmi2OK || st > fmi2Fatal) host_die("logger called with the invalid status %d", st);
    if (instanceName == NULL) host_die("logger called with instanceName NULL");
    if (category == NULL) host_die("logger called with category NULL");
    if (message == NULL) host_die("logger called with message NULL");
    if (s->live && s->name[0] && strcmp(instanceName, s->name) != 0)
        host_die("logger: instanceName '%.60s' is not the instance's name '%s'", instanceName, s->name);
    if (M.literal_log) {
        /* the guard's contract: the message is literal text with every '%' doubled, no arguments */
        const char *p;
        for (p = message; *p; p++) {
            if (*p != '%') continue;
            if (p[1] != '%') host_die("logger: message has an undoubled '%%' (a format conversion with no "
                                 "argument): %.200s", message);
            p++;
        }
        snprintf(buf, sizeof buf, "%s", message);
    } else {
        va_list ap;
        va_start(ap, message);
        vsnprintf(buf, sizeof buf, message, ap);
        va_end(ap);
    }
    s->msgs++;
    if (st > s->worst_msg) s->worst_msg = st;
}

static void *host_alloc(size_t nobj, size_t size) {
    void *p;
    if (nobj == 0 || size == 0) return NULL;
    p = calloc(nobj, size);
    if (p) g_alloc_live++;
    return p;
}

static void host_free(void *obj) {
    if (obj == NULL) return;
    g_alloc_live--;
    free(obj);
}

static fmi2CallbackFunctions make_callbacks(Slot *s, int mode) {
    fmi2CallbackFunctions cb = {host_logger, host_alloc, host_free, NULL, s};
    if (mode == 1) cb.logger = NULL;             /* no logger: the FMU must stay silent, not crash */
    if (mode == 2) cb.allocateMemory = NULL, cb.freeMemory = NULL; /* FMI 2.0 requires them; survive */
    return cb;
}

/* mode bits of name/guid/resources/callbacks:  guid_mode 0 right, 1 wrong, 2 NULL, 3 empty;
 * name_mode 0 normal, 1 NULL, 2 empty, 3 long; res_mode 0 right, 1 NULL, 2 a file that is not a
 * directory URI; cb_mode 0 full, 1 no logger, 2 no memory functions, 3 NULL struct; type 0 ME, 1 CS */
int h_instantiate(int k, int name_mode, int type, int guid_mode, int res_mode, int cb_mode,
                  int visible, int logging) {
    Slot *s = &g_slot[k];
    char name[4200];
    const char *guid, *res, *nm = host_new_instance(k, name_mode, cb_mode, name, sizeof name);
    int expect_null;
    fmi2Component c;
    g_cb[k] = make_callbacks(s, cb_mode);
    guid = guid_mode == 0 ? M.id : guid_mode == 1 ? "{00000000-0000-0000-0000-000000000000}"
                                   : guid_mode == 2 ? NULL : "";
    res = res_mode == 0 ? M.resource : res_mode == 1 ? NULL : res_mode == 2 ? "file:///dev/null"
        : "file:///tmp/\xff\xfe";
    expect_null = guid_mode != 0 || name_mode == 1 || name_mode == 2 || type != fmi2CoSimulation ||
                  cb_mode == 3 || (M.utf8 && (name_mode == 4 || res_mode == 1 || res_mode == 3));
    c = A.Instantiate(nm, (fmi2Type)type, guid, res, cb_mode == 3 ? NULL : &g_cb[k], visible ? fmi2True : fmi2False,
                      logging ? fmi2True : fmi2False);
    host_calls++;
    host_trace("fmi2Instantiate(slot %d, name %d, type %d, guid %d, res %d, cb %d) -> %p", k, name_mode, type,
          guid_mode, res_mode, cb_mode, c);
    if (c != NULL && expect_null) host_die("fmi2Instantiate with invalid arguments returned an instance");
    if (c == NULL && cb_mode == 0 && !expect_null && s->worst_msg < fmi2Warning)
        host_die("fmi2Instantiate returned NULL without logging a message");
    return host_instance_up(k, c, name_mode);
}

int api_setup(void *c, int tol_def, double tol, double start, int stop_def, double stop) {
    return A.SetupExperiment(c, tol_def ? fmi2True : fmi2False, tol, start, stop_def ? fmi2True : fmi2False, stop);
}

int api_simple(void *c, int f) { /* h_simple calls no other */
    return f == F_ENTER ? A.EnterInitializationMode(c) : f == F_EXIT ? A.ExitInitializationMode(c)
         : f == F_TERMINATE ? A.Terminate(c) : f == F_RESET ? A.Reset(c) : A.CancelStep(c);
}

void api_after(int k, int f) {
    if (f == F_ENTER) g_slot[k].state = ST_INIT;
    if (f == F_EXIT) g_slot[k].state = ST_SC;
}

int h_do_step(int k, double t, double h, int no_prior, int null_mode) {
    Slot *s = &g_slot[k];
    int expect_error, ok;
    char what[128];
    (void)null_mode; /* FMI 2.0's fmi2DoStep has no out-arguments */
    if (!s->live) return 0;
    expect_error = host_step_expect(s, t, h);
    snprintf(what, sizeof what, "fmi2DoStep(slot %d, %.17g, %.17g, %d)", k, t, h, no_prior);
    begin(s);
    ok = check(s, F_DO_STEP, A.DoStep(s->c, t, h, no_prior ? fmi2True : fmi2False), expect_error, what);
    if (ok) {
        s->state = ST_SC;
        s->t_next = t + h;
    }
    return ok;
}

int h_status(int k, int which, int kind, int null_val) {
    Slot *s = &g_slot[k];
    fmi2Status sv = fmi2OK;
    fmi2Real rv = 0;
    fmi2Integer iv = 0;
    fmi2Boolean bv = 0;
    fmi2String strv = NULL;
    int r;
    int f = F_STATUS + which % 5;
    char what[96];
    if (!s->live) return 0;
    snprintf(what, sizeof what, "%s(slot %d, kind %d%s)", FN[f].name, k, kind, null_val ? ", NULL" : "");
    begin(s);
    switch (f) {
    case F_STATUS: r = A.GetStatus(s->c, (fmi2StatusKind)kind, null_val ? NULL : &sv); break;
    case F_STATUS_R: r = A.GetRealStatus(s->c, (fmi2StatusKind)kind, null_val ? NULL : &rv); break;
    case F_STATUS_I: r = A.GetIntegerStatus(s->c, (fmi2StatusKind)kind, null_val ? NULL : &iv); break;
    case F_STATUS_B: r = A.GetBooleanStatus(s->c, (fmi2StatusKind)kind, null_val ? NULL : &bv); break;
    default: r = A.GetStringStatus(s->c, (fmi2StatusKind)kind, null_val ? NULL : &strv); break;
    }
    if (check(s, f, r, null_val, what) && f == F_STATUS_S && strv == NULL)
        host_die("%s returned fmi2OK but the string is NULL", what);
    return r <= fmi2Warning;
}

/* which: 0 directional derivative, 1 input derivatives, 2 output derivatives */
int h_derivatives(int k, int which, size_t n, const fmi2ValueReference *vrs, fmi2Integer order,
                  double value, int null_arr) {
    static const int fns[3] = {F_DIR_DER, F_SET_IN_DER, F_GET_OUT_DER};
    Slot *s = &g_slot[k];
    fmi2Real dv[MAXN], out[MAXN];
    fmi2Integer ord[MAXN];
    size_t i;
    int expect_error = null_arr && n > 0;
    int r;
    char what[128];
    if (!s->live || n > MAXN) return 0;
    if ((which == 0 && !M.provides_dd) || (which == 1 && !M.can_interpolate) || (which == 2 && M.max_out_der < 1))
        expect_error = 1; /* not supported: refused whatever the arguments */
    for (i = 0; i < n; i++) {
        const EVar *v = host_var_of(T_REAL, vrs[i], NULL);
        dv[i] = value;
        ord[i] = order;
        out[i] = 0;
        if (v == NULL) expect_error = 1;
        if (which != 2 && !isfinite(value)) expect_error = 1;
        if (which == 1 && (order < 1 || (v && v->causality != CA_INPUT))) expect_error = 1;
        if (which == 2 && (order < 1 || order > M.max_out_der)) expect_error = 1;
    }
    snprintf(what, sizeof what, "%s(slot %d, n %lu, order %d, %g%s)", FN[fns[which]].name, k, (unsigned long)n,
             (int)order, value, null_arr ? ", NULL" : "");
    begin(s);
    if (which == 0)
        r = A.GetDirectionalDerivative(s->c, null_arr ? NULL : vrs, n, null_arr ? NULL : vrs, n,
                                       null_arr ? NULL : dv, null_arr ? NULL : out);
    else if (which == 1)
        r = A.SetRealInputDerivatives(s->c, null_arr ? NULL : vrs, n, null_arr ? NULL : ord, null_arr ? NULL : dv);
    else
        r = A.GetRealOutputDerivatives(s->c, null_arr ? NULL : vrs, n, null_arr ? NULL : ord, null_arr ? NULL : out);
    return check(s, fns[which], r, expect_error, what);
}

int api_bad(void *c, int fn, void **st) {
    fmi2ValueReference vr = 0;
    fmi2Real rv = 0;
    size_t size;
    switch (fn) {
    case 0: return A.DoStep(c, 0.0, 0.1, fmi2True);
    case 1: return A.SetReal(c, &vr, 1, &rv);
    case 2: return A.GetReal(c, &vr, 1, &rv);
    case 3: return A.GetFMUstate(c, st);
    case 4: return A.SerializedFMUstateSize(c, NULL, &size);
    case 5: return A.Reset(c);
    case 6: return A.Terminate(c);
    default: A.FreeInstance(c); return fmi2Error;
    }
}

void h_version(void) {
    const char *v = A.GetVersion(), *p = A.GetTypesPlatform();
    if (v == NULL || strcmp(v, "2.0") != 0) host_die("fmi2GetVersion returned '%s', not '2.0'", v ? v : "NULL");
    if (p == NULL || strcmp(p, "default") != 0) host_die("fmi2GetTypesPlatform returned '%s'", p ? p : "NULL");
}

/* ================================================================ end of a sequence */
void end_sequence(void) {
    host_drop_states(0);
    if (S.live) {
        int ni = 0, ns = 0, fatal = 0;
        S.live(&ni, &ns, &fatal);
        if (ni != 0)
            host_die("after freeing every instance the inner library still holds %d instances that never returned "
                "fmi2Fatal (only those may be left, by design)", ni);
        if (!fatal && ns != 0)
            host_die("after freeing every instance the inner library still holds %d FMU states", ns);
        S.reap();
    }
    if (g_alloc_live != 0 && (!host_any_fatal || S.live))
        host_die("%ld blocks allocated through the host's allocateMemory were not freed", g_alloc_live);
    g_alloc_live = 0;
    host_any_fatal = 0;
}

/* ================================================================ the fuzz decoder */
/* fuzz/seeds.py mirrors this list and the argument bytes of each op */
enum { OP_ENTER = OP_OWN, OP_GET, OP_SET, OP_SET2, OP_STATUS, OP_DERIV, OP_CANCEL };
const int engine_ops[] = {
    OP_INSTANTIATE, OP_FREE, OP_DEBUG, OP_SETUP, OP_ENTER, OP_EXIT, OP_TERMINATE, OP_RESET, OP_GET, OP_SET,
    OP_SET2, OP_GET_STATE, OP_SET_STATE, OP_FREE_STATE, OP_SER_SIZE, OP_SERIALIZE, OP_DESERIALIZE, OP_STEP,
    OP_STEP2, OP_STATUS, OP_DERIV, OP_CANCEL, OP_FAULT, OP_BAD, OP_VERSION, OP_BRING_UP};
const int engine_nops = sizeof engine_ops / sizeof engine_ops[0];

int engine_op(Reader *r, unsigned op, int k) {
    double value;
    Slot *s = &g_slot[k];
    unsigned a, b, c;
    size_t n;
    fmi2ValueReference vrs[MAXN];
    switch (op) {
    case OP_INSTANTIATE: {
        int name_mode, guid_mode, res_mode;
        host_read_instantiate(r, &name_mode, &guid_mode, &res_mode, &b, &c);
        h_instantiate(k, name_mode, (c & 0xFC) == 0xFC ? fmi2ModelExchange : fmi2CoSimulation, guid_mode,
                      res_mode, b < 12 ? 0 : (int)b - 12, (int)(c & 1), (int)((c >> 1) & 1));
        return 1;
    }
    case OP_ENTER: h_simple(k, F_ENTER); return 1;
    case OP_GET: host_op_get(r, k); return 1;
    case OP_SET: case OP_SET2: host_op_set(r, op == OP_SET2, k); return 1;
    case OP_STATUS:
        a = host_u8(r);
        h_status(k, (int)(a % 5), (int)((a >> 3) % 5), (a & 0xE0) == 0xE0);
        return 1;
    case OP_DERIV:
        n = host_read_deriv(r, 4, &a, &b, vrs, &value);
        h_derivatives(k, (int)(a % 3), n, vrs, (fmi2Integer)(b % 4) - 1, value, (a & 0xC0) == 0xC0);
        return 1;
    case OP_CANCEL: h_simple(k, F_CANCEL); return 1;
    case OP_FAULT: {
        uint8_t bytes[8];
        n = 1 + host_u8(r) % 8;
        host_raw(r, bytes, n);
        if (S.fault) {
            host_trace("stub fault: byte %u (stub_fault decodes it), args %u %u %u", bytes[0],
                  n > 1 ? bytes[1] : 0u, n > 2 ? bytes[2] : 0u, n > 3 ? bytes[3] : 0u);
            S.fault(bytes, n);
        }
        return 1;
    }
    case OP_BRING_UP: /* instantiate and initialize in one op: the common prefix, cheap to reach */
        a = host_u8(r);
        if (!s->live) h_instantiate(k, 0, fmi2CoSimulation, 0, 0, 0, 0, (int)(a & 1));
        if (s->live && s->state == ST_INST) {
            h_setup(k, 0, 0.0, 0.0, 0, 0.0);
            h_simple(k, F_ENTER);
            h_simple(k, F_EXIT);
        }
        return 1;
    default: return 0;
    }
}

