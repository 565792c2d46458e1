/*
 * hers_slave.c - what fmus/hers_slave.py does around a model's hooks, with its messages (see
 * hers_slave.h).  Each function names the HersSlave method it mirrors; keep the two in step.
 */
#include "hers_slave.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------------ variables */
/* the field of variable `var` in the struct at `v`, of type T (CT the const one) */
#define AT(T, v, var) ((T *)(void *)((char *)(v) + (var)->offset))
#define CAT(T, v, var) ((const T *)(const void *)((const char *)(v) + (var)->offset))
#define real_at(v, var) AT(double, v, var)
#define creal_at(v, var) CAT(double, v, var)
#define int_at(v, var) AT(int32_t, v, var)
#define cint_at(v, var) CAT(int32_t, v, var)

/* HersSlave.check for a Real: the message is the first failed check's template around repr(x) */
int slave_check_real(const HersVar *v, double x, PyStr *msg) {
    const char *const *tpl = NULL;
    if (!isfinite(x)) tpl = v->msg_finite;
    else if (v->positive && !(x > 0.0)) tpl = v->msg_positive;
    else if ((v->has_lo && x < v->lo) || (v->has_hi && x > v->hi)) tpl = v->msg_range;
    if (tpl == NULL) return 0;
    ps_cat(msg, tpl[0]);
    ps_repr(msg, x);
    ps_cat(msg, tpl[1]);
    return 1;
}

/* HersSlave.check for an Integer: `value not in allowed` */
int slave_check_integer(const HersVar *v, long long x, PyStr *msg) {
    int i, ok = 0;
    if (v->allowed != NULL) {
        for (i = 0; i < v->n_allowed; i++)
            if (v->allowed[i] == x) ok = 1;
    } else {
        ok = x >= v->ilo && x <= v->ihi;
    }
    if (ok) return 0;
    ps_cat(msg, v->msg_integer[0]);
    ps_long(msg, x);
    ps_cat(msg, v->msg_integer[1]);
    return 1;
}

int slave_check_fields(const Slave *S, const uint32_t *vrs, int n, PyErr *e) {
    int i;
    for (i = 0; i < n; i++) {
        const HersVar *v = slave_var(vrs[i]);
        PyStr m = py_raise(e, PY_HERS_VALUE_ERROR);
        if (v == NULL) continue;
        if (v->type == HV_REAL && slave_check_real(v, *creal_at(&S->s.v, v), &m)) return -1;
        if (v->type == HV_INTEGER && slave_check_integer(v, *cint_at(&S->s.v, v), &m)) return -1;
    }
    e->kind = PY_NO_ERROR;
    e->msg[0] = '\0';
    return 0;
}

#ifdef MODEL_NO_HIDDEN /* the hidden-state hooks of a model without hidden state */
void model_init_hidden(ModelHidden *h) { h->none = 0; }
int model_hidden_problem(const SlaveState *st, PyStr *why) { return (void)st, (void)why, 0; }
#endif

#ifdef MODEL_DIRECTIONAL_DERIVATIVES
int slave_directional_derivative(const Slave *S, const uint32_t *unknowns, size_t nu, const uint32_t *knowns,
                                 size_t nk, const double *seed, double *out, size_t *bad_i, size_t *bad_j) {
    size_t i, j;
    for (i = 0; i < nu; i++) {
        double sum = 0.0, d;
        for (j = 0; j < nk; j++) {
            if (model_directional_derivative(S, unknowns[i], knowns[j], &d) != 0) {
                *bad_i = i, *bad_j = j;
                return -1;
            }
            sum += d * seed[j];
        }
        out[i] = sum;
    }
    return 0;
}
#endif

/* ------------------------------------------------------------------------------ logging */
void slave_log(Slave *S, int status, const char *message) {
    /* Fmi2Slave.log: category "logStatus<Status>", or "logAll" where no such category is declared */
    static const char *const category[5] = {"logAll", "logStatusWarning", "logStatusDiscard",
                                            "logStatusError", "logStatusFatal"};
    int k = status < 0 ? 0 : (status > 4 ? 4 : status);
    if (status > S->worst) S->worst = status;
    if (S->log) S->log(S->log_env, status, category[k], message);
}

/* ------------------------------------------------------------------------------ life cycle */
static void set_why_not(SlaveState *st, const char *why) {
    size_t n = strlen(why);
    if (n >= sizeof st->why_not) n = sizeof st->why_not - 1;
    memset(st->why_not, 0, sizeof st->why_not);
    memcpy(st->why_not, why, n);
}

static void init_state(SlaveState *st) {
    memset(st, 0, sizeof *st);
    memcpy(&st->v, &MODEL_START, sizeof st->v);
    model_init_hidden(&st->h);
    st->ready = 0;
    st->t0 = 0.0;
    set_why_not(st, MODEL_WHY_NOT_INITIAL);
}

Slave *slave_new(const char *instance_name, HersLogFn *log, void *log_env) {
    Slave *S = (Slave *)calloc(1, sizeof *S);
    size_t n;
    if (S == NULL) return NULL;
    n = strlen(instance_name) + 1;
    S->name = (char *)malloc(n);
    if (S->name == NULL) {
        free(S);
        return NULL;
    }
    memcpy(S->name, instance_name, n);
    S->log = log;
    S->log_env = log_env;
    init_state(&S->s);
    return S;
}

void slave_free(Slave *S) {
    if (S == NULL) return;
    free(S->name);
    free(S);
}

void slave_reset(Slave *S) { init_state(&S->s); }

/* HersSlave.setup_experiment */
void slave_setup_experiment(Slave *S, double start_time) { S->s.t0 = start_time; }

/* HersSlave._nonfinite_outputs: '' if every Real output is finite, else 'name = value, ...' */
static int nonfinite_outputs(const Slave *S, PyStr *out) {
    size_t i;
    int bad = 0;
    for (i = 0; i < MODEL_N_VARIABLES; i++) {
        const HersVar *v = &MODEL_VARIABLES[i];
        double x;
        if (v->causality != HC_OUTPUT || v->type != HV_REAL) continue;
        x = *creal_at(&S->s.v, v);
        if (isfinite(x)) continue;
        if (bad++) ps_cat(out, ", ");
        PS_CATS(out, v->name, " = ");
        ps_repr(out, x);
    }
    return bad;
}

/* HersSlave._fail */
static void fail(Slave *S, const char *why) {
    S->s.ready = 0;
    set_why_not(&S->s, why);
    slave_log(S, HS_ERROR, why);
}

/* HersSlave.exit_initialization_mode */
int slave_exit_initialization(Slave *S) {
    ModelVariables kept;
    PyErr e;
    char buf[HERS_MSG_MAX], bad[HERS_MSG_MAX];
    PyStr why, b;
    memcpy(&kept, &S->s.v, sizeof kept);
    e.kind = PY_NO_ERROR;
    ps_init(&why, buf, sizeof buf);
    PS_CATS(&why, S->name, ": ");
    if (model_configure(S, &e) == 0 && model_update_outputs(S, &e) == 0) {
        ps_init(&b, bad, sizeof bad);
        if (!nonfinite_outputs(S, &b)) {
            S->s.ready = 1;
            return HS_OK;
        }
        PS_CATS(&why, "the start values give non-finite outputs (", bad, ")");
    } else if (e.kind == PY_HERS_VALUE_ERROR) {
        ps_cat(&why, e.msg);
    } else { /* never let an exception reach pythonfmu */
        ps_cat(&why, "internal error in exitInitializationMode: ");
        ps_err_repr(&why, &e);
    }
    fail(S, buf);
    memcpy(&S->s.v, &kept, sizeof kept); /* a failed initialization leaves the outputs as they were */
    return HS_ERROR;
}

static void step_prefix(Slave *S, PyStr *m, double t, double h) {
    PS_CATS(m, S->name, ": doStep(");
    ps_repr(m, t);
    ps_cat(m, ", ");
    ps_repr(m, h);
    ps_cat(m, ") ");
}

/* HersSlave.do_step */
int slave_do_step(Slave *S, double t, double h) {
    ModelVariables kept;
    PyErr e;
    char buf[HERS_MSG_MAX], bad[HERS_MSG_MAX];
    PyStr m, b;
    int ok;
    ps_init(&m, buf, sizeof buf);
    /* a non-finite time or a step <= 0 the shells refuse before (core_check_step) */
    if (!S->s.ready) {
        PS_CATS(&m, S->name, ": cannot step: ", S->s.why_not);
        slave_log(S, HS_ERROR, buf);
        return 0;
    }
    memcpy(&kept, &S->s.v, sizeof kept);
    e.kind = PY_NO_ERROR;
    ok = model_step(S, t, h, &e);
    if (ok < 0) {
        step_prefix(S, &m, t, h);
        PS_CATS(&m, "failed: ", e.msg);
        slave_log(S, HS_DISCARD, buf);
        ok = 0;
    } else if (ok) {
        ps_init(&b, bad, sizeof bad);
        if (nonfinite_outputs(S, &b)) {
            step_prefix(S, &m, t, h);
            PS_CATS(&m, "discarded: non-finite outputs (", bad, ")");
            slave_log(S, HS_DISCARD, buf);
            ok = 0;
        }
    }
    if (!ok) memcpy(&S->s.v, &kept, sizeof kept); /* the outputs of the last good communication point */
    return ok;
}

/* ------------------------------------------------------------------------------ get / set */
/* HersSlave.check passes for a finite x (slave_check_real would give no message): the setters' fast path */
static int finite_real_ok(const HersVar *v, double x) {
    return !(v->positive && !(x > 0.0)) && !((v->has_lo && x < v->lo) || (v->has_hi && x > v->hi));
}

/* the message of a refused value, logged (the buffer is only on the stack when a value is refused) */
static void refuse(Slave *S, const HersVar *v, double x, long long ix) {
    char buf[HERS_MSG_MAX];
    PyStr m;
    ps_init(&m, buf, sizeof buf);
    if (v->type == HV_REAL) slave_check_real(v, x, &m);
    else slave_check_integer(v, ix, &m);
    slave_log(S, HS_ERROR, buf);
}

void slave_set_reals(Slave *S, const uint32_t *vr, size_t n, const double *x) {
    size_t i;
    for (i = 0; i < n; i++) {
        const HersVar *v = &MODEL_VARIABLES[vr[i]];
        /* an output: pythonfmu's plain setattr, used by state restore only */
        if (v->causality == HC_OUTPUT || finite_real_ok(v, x[i])) *real_at(&S->s.v, v) = x[i];
        else refuse(S, v, x[i], 0);
    }
}

void slave_set_integer(Slave *S, uint32_t vr, int32_t x) {
    const HersVar *v = slave_var(vr);
    char scratch[8];
    PyStr m;
    if (v == NULL || v->type != HV_INTEGER) return;
    ps_init(&m, scratch, sizeof scratch);
    if (v->causality != HC_OUTPUT && slave_check_integer(v, x, &m)) refuse(S, v, 0.0, x);
    else *int_at(&S->s.v, v) = x;
}

void slave_set_boolean(Slave *S, uint32_t vr, int32_t x) {
    const HersVar *v = slave_var(vr);
    if (v == NULL || v->type != HV_BOOLEAN) return;
    *int_at(&S->s.v, v) = x != 0; /* pythonfmu: PyBool_FromLong */
}

/* ------------------------------------------------------------------------------ FMU state */
void slave_snapshot(const Slave *S, SlaveSnapshot *out) {
    memset(out, 0, sizeof *out);
    out->magic = SLAVE_SNAPSHOT_MAGIC;
    memcpy(&out->st, &S->s, sizeof out->st);
}

/* HersSlave._state_problem: 0 if `st` is a complete, valid state of this model, else 1 and why */
static int state_problem(const SlaveState *st, PyStr *why) {
    size_t i;
    for (i = 0; i < MODEL_N_VARIABLES; i++) {
        const HersVar *v = &MODEL_VARIABLES[i];
        char buf[HERS_MSG_MAX];
        PyStr m;
        int refused; /* by HersSlave.check, the message in buf */
        ps_init(&m, buf, sizeof buf);
        if (v->type == HV_REAL) {
            double x = *creal_at(&st->v, v);
            if (!isfinite(x)) {
                PS_CATS(why, "the FMU state holds an invalid Real value for ", v->name, ": ");
                ps_repr(why, x);
                return 1;
            }
            refused = v->causality != HC_OUTPUT && slave_check_real(v, x, &m);
        } else {
            int32_t x = *cint_at(&st->v, v);
            if (v->type == HV_BOOLEAN && x != 0 && x != 1) {
                PS_CATS(why, "the FMU state holds an invalid Boolean value for ", v->name, ": ");
                ps_long(why, x);
                return 1;
            }
            refused = v->type == HV_INTEGER && v->causality != HC_OUTPUT && slave_check_integer(v, x, &m);
        }
        if (refused) {
            PS_CATS(why, "the FMU state holds an invalid value: ", buf);
            return 1;
        }
    }
    if (!((st->ready == 0 || st->ready == 1) && isfinite(st->t0) &&
          memchr(st->why_not, '\0', sizeof st->why_not) != NULL)) {
        ps_cat(why, "the FMU state has invalid bookkeeping entries");
        return 1;
    }
    if (st->ready && model_hidden_problem(st, why)) return 1;
    return 0;
}

/* HersSlave._set_fmu_state */
int slave_restore(Slave *S, const SlaveSnapshot *snap, const char *fname) {
    char buf[HERS_MSG_MAX];
    PyStr m;
    PyErr e;
    int refused = snap == NULL || snap->magic != SLAVE_SNAPSHOT_MAGIC;
    ps_init(&m, buf, sizeof buf);
    PS_CATS(&m, S->name, ": ", fname, " refused: ");
    if (refused) ps_cat(&m, "not an FMU state of " MODEL_NAME);
    else if ((refused = snap->problem[0] != '\0')) ps_cat(&m, snap->problem);
    else refused = state_problem(&snap->st, &m);
    if (refused) {
        slave_log(S, HS_ERROR, buf);
        return HS_ERROR;
    }
    memcpy(&S->s.v, &snap->st.v, sizeof S->s.v);
    S->s.ready = snap->st.ready;
    memcpy(S->s.why_not, snap->st.why_not, sizeof S->s.why_not);
    S->s.t0 = snap->st.t0;
    if (S->s.ready) { /* configure, then the hidden state (a state taken before initialization has none) */
        e.kind = PY_NO_ERROR;
        if (model_configure(S, &e) != 0) {
            ps_cat(&m, "invalid hidden state (");
            ps_err_repr(&m, &e);
            ps_cat(&m, ")");
            fail(S, buf);
            return HS_ERROR;
        }
        memcpy(&S->s.h, &snap->st.h, sizeof S->s.h);
    }
    return HS_OK;
}

/* serialized inner state: magic, layout word, 1.0 (byte order and double format), the struct */
#define SER_PREFIX 16

size_t slave_serialized_size(void) { return SER_PREFIX + sizeof(SlaveState); }

static void put_le32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}
static uint32_t get_le32(const unsigned char *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

void slave_serialize(const SlaveSnapshot *snap, unsigned char *out) {
    const double one = 1.0;
    put_le32(out, SLAVE_SNAPSHOT_MAGIC);
    put_le32(out + 4, (uint32_t)sizeof(SlaveState));
    memcpy(out + 8, &one, sizeof one);
    memcpy(out + SER_PREFIX, &snap->st, sizeof snap->st);
}

void slave_deserialize(const unsigned char *bytes, size_t size, SlaveSnapshot *out) {
    double one;
    PyStr why;
    memset(out, 0, sizeof *out);
    out->magic = SLAVE_SNAPSHOT_MAGIC;
    ps_init(&why, out->problem, sizeof out->problem);
    if (size != slave_serialized_size() || get_le32(bytes) != SLAVE_SNAPSHOT_MAGIC ||
        get_le32(bytes + 4) != (uint32_t)sizeof(SlaveState)) {
        ps_cat(&why, "the serialized FMU state is corrupt (not a state of this build of " MODEL_NAME ")");
        return;
    }
    memcpy(&one, bytes + 8, sizeof one);
    if (one != 1.0) {
        ps_cat(&why, "the serialized FMU state is corrupt (written on a platform with another byte order)");
        return;
    }
    memcpy(&out->st, bytes + SER_PREFIX, sizeof out->st);
}
