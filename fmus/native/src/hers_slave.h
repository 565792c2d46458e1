/*
 * hers_slave.h - the C counterpart of fmus/hers_slave.py (HersSlave), shared by the three native models
 * and independent of the FMI version.
 *
 * A model is a folder with config.h (its derived and hidden data, see below) and model.c (four hooks).
 * The generated model_interface.h (fmus/native/interface.py) gives the variables, read from the Python
 * slave class.  This layer does what HersSlave does around the hooks, with the same messages:
 * per-variable checks on set, exitInitializationMode (configure, outputs, non-finite outputs refused),
 * doStep (exceptions and non-finite outputs discard the step and keep the last good outputs), and the
 * FMU state, which is a plain struct (get/set state is a copy).
 *
 * The FMI 2.0 backend (fmi2_native.c under the guard's shell) and the FMI 3.0 shell (fmi3_api.c) call
 * these functions; neither knows the model.
 */
#ifndef HERS_SLAVE_H
#define HERS_SLAVE_H

#include "strict_fp.h"

#include <stddef.h>
#include <stdint.h>

#include "hers_types.h"
#include "pyerr.h"
#include "pyfmt.h"

/* per model: ModelVariables (generated), ModelDerived (what configure builds from the parameters) and
 * ModelHidden (state that is in no variable, saved with the FMU state only when initialized, like
 * HersSlave.hidden_state) */
#include "config.h"
#ifdef MODEL_NO_HIDDEN
typedef struct {
    int32_t none;
} ModelHidden;
#endif

typedef struct {
    ModelVariables v;
    ModelDerived d;
    ModelHidden h;
    int32_t ready;                /* HersSlave._ready */
    double t0;                    /* HersSlave.t0 (setupExperiment startTime) */
    char why_not[HERS_MSG_MAX];   /* HersSlave._why_not */
} SlaveState;

/* Messages go to the FMI layer as literal text with the status and category pythonfmu gives them. */
typedef void HersLogFn(void *env, int status, const char *category, const char *message);

typedef struct {
    SlaveState s;
    char *name;        /* instance name, the prefix of the model's messages */
    HersLogFn *log;
    void *log_env;
    int worst;         /* worst status logged since the FMI layer last cleared it */
} Slave;

/* An FMU state as the FMI layers hold it: a copy of SlaveState, or the reason why the bytes it was
 * deserialized from are not a state of this model (refused by slave_set_state, as HersSlave does). */
typedef struct {
    uint32_t magic;
    char problem[256];
    SlaveState st;
} SlaveSnapshot;

#define SLAVE_SNAPSHOT_MAGIC 0x484e5331u /* "HNS1" */

/* ---- model hooks (model.c) ------------------------------------------------------------------ */
/* values of the hidden data after __init__ */
void model_init_hidden(ModelHidden *h);
/* HersSlave.configure: build ModelDerived from the parameters; raise (return -1) if invalid */
int model_configure(Slave *S, PyErr *e);
/* HersSlave.update_outputs: the outputs at the start point */
int model_update_outputs(Slave *S, PyErr *e);
/* HersSlave.step: 1 = done, 0 = discarded (the model logged why), -1 = raised */
int model_step(Slave *S, double t, double h, PyErr *e);
/* '' (return 0) if the hidden data of a deserialized state is possible, else why not (return 1) */
int model_hidden_problem(const SlaveState *st, PyStr *why);
#ifdef MODEL_DIRECTIONAL_DERIVATIVES
/* d unknown / d known at the present point; returns 0, or -1 for a pair the model does not provide */
int model_directional_derivative(const Slave *S, uint32_t unknown, uint32_t known, double *d);
/* out[i] = sum over j of d unknowns[i] / d knowns[j] seed[j]; 0, or -1 with (*bad_i, *bad_j) the first pair the
 * model does not provide */
int slave_directional_derivative(const Slave *S, const uint32_t *unknowns, size_t nu, const uint32_t *knowns,
                                 size_t nk, const double *seed, double *out, size_t *bad_i, size_t *bad_j);
#endif

/* ---- the slave ----------------------------------------------------------------------------- */
Slave *slave_new(const char *instance_name, HersLogFn *log, void *log_env);
void slave_free(Slave *S);
/* fmi2Reset / fmi3Reset: as a new instance (pythonfmu creates a new Python object) */
void slave_reset(Slave *S);
void slave_setup_experiment(Slave *S, double start_time);
/* returns HS_OK or HS_ERROR (logged) */
int slave_exit_initialization(Slave *S);
/* returns 1 (step done) or 0 (refused or discarded, logged; outputs of the last good point kept) */
int slave_do_step(Slave *S, double t, double h);

/* pythonfmu numbers the variables 0..n-1 in declaration order: the table is direct */
static inline const HersVar *slave_var(uint32_t vr) {
    return vr < MODEL_N_VARIABLES ? &MODEL_VARIABLES[vr] : NULL;
}
/* HersSlave.check: 0 if allowed, else 1 with the message in msg */
int slave_check_real(const HersVar *v, double x, PyStr *msg);
int slave_check_integer(const HersVar *v, long long x, PyStr *msg);
/* hers_fmu.quantity.check_fields over the variables `vrs` (a dataclass's declared fields, FIELDS_<Class> of
 * model_interface.h): raise HersValueError with the first problem, in the words of the setters' check (in
 * Python both are hers_fmu.quantity.problem); returns 0 or -1 */
int slave_check_fields(const Slave *S, const uint32_t *vrs, int n, PyErr *e);
/* set variables as HersSlave's setters do, in order (invalid values are logged at error and not set);
 * the value references must be variables of this type (the FMI layer checks them), and the Reals
 * finite (both shells refuse the others first) */
void slave_set_reals(Slave *S, const uint32_t *vr, size_t n, const double *x);
void slave_set_integer(Slave *S, uint32_t vr, int32_t x);
void slave_set_boolean(Slave *S, uint32_t vr, int32_t x);
static inline double slave_get_real(const Slave *S, uint32_t vr) {
    const HersVar *v = slave_var(vr);
    return (v != NULL && v->type == HV_REAL) ? *(const double *)(const void *)((const char *)&S->s.v + v->offset) : 0.0;
}
/* Integer or Boolean */
static inline int32_t slave_get_int(const Slave *S, uint32_t vr) {
    const HersVar *v = slave_var(vr);
    return (v != NULL && v->type != HV_REAL) ? *(const int32_t *)(const void *)((const char *)&S->s.v + v->offset) : 0;
}

void slave_log(Slave *S, int status, const char *message);

/* ---- FMU state ----------------------------------------------------------------------------- */
void slave_snapshot(const Slave *S, SlaveSnapshot *out);
/* fmi2SetFMUstate / fmi3SetFMUState (fname, for the message): refuse a state that is not valid (logged error, HS_ERROR), else
 * restore it (HS_OK, or HS_ERROR if re-configuring it failed, as HersSlave does) */
int slave_restore(Slave *S, const SlaveSnapshot *snap, const char *fname);
size_t slave_serialized_size(void);
void slave_serialize(const SlaveSnapshot *snap, unsigned char *out);
/* never fails: bytes that are no state of this model give a snapshot that slave_restore refuses */
void slave_deserialize(const unsigned char *bytes, size_t size, SlaveSnapshot *out);

#endif
