/*
 * fmi3_api.c - the FMI 3.0 co-simulation functions of a native FMU (FMI_VERSION 3).
 *
 * The same slave (hers_slave.c) and model as the FMI 2.0 build, behind an FMI 3.0 state machine that
 * follows the FMI 2.0 guard's rules and wording with the FMI 3.0 names:
 *  - a call not allowed in the present state, an unknown value reference, a variable that cannot be
 *    set in this state, a non-finite Float64, a non-positive or non-finite step, a step past stopTime
 *    returns fmi3Error with a logged message and puts the instance into the error state;
 *  - an error the model logs during a call makes the call return fmi3Error (the model's messages are
 *    those of the Python build); a step the model discards returns fmi3Discard and keeps the outputs
 *    of the last good communication point;
 *  - messages with status >= fmi3Warning always reach the logger, fmi3OK messages only with loggingOn;
 *  - FMU states are copies of the slave's struct; a serialized state carries the FMI state, a hash of
 *    the instantiation token and a CRC-32, and is refused if either does not match.
 *
 * Co-simulation only (hasEventMode = false, so eventModeUsed = true is refused at instantiation); no
 * clocks, no event mode, no configuration mode.  An FMU state belongs to the instance that made it (or
 * last overwrote it); fmi3FreeInstance frees the states the host did not free.
 *
 *   function                            Inst Init Step Term Err  (x = allowed)
 *   fmi3SetDebugLogging                  x    x    x    x    x
 *   fmi3EnterInitializationMode          x    -    -    -    -
 *   fmi3ExitInitializationMode           -    x    -    -    -
 *   fmi3Get<Type>                        -    x    x    x    x
 *   fmi3Set<Type>                        x    x    x    -    -   (per variable: parameters before the
 *                                                                   step mode, inputs always)
 *   fmi3DoStep                           -    -    x    -    -
 *   fmi3Terminate                        -    -    x    -    -
 *   fmi3Reset, fmi3*FMUState             x    x    x    x    x
 *   fmi3GetDirectionalDerivative         -    x    x    x    x
 *   fmi3FreeInstance                     x    x    x    x    x   (and after fmi3Fatal)
 */
#include "fmi_version.h"
#if FMI_VERSION == 3

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The FMI 3.0 headers declare the two preemption callbacks as `void f()`: clang (15 on) warns under -pedantic
 * (-Wstrict-prototypes), and the headers are the importer's, so the warning is silenced for them only. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#endif
#include "fmi3Functions.h"
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#include "hers_slave.h"

enum { S_INST = 1 << 0, S_INIT = 1 << 1, S_STEP = 1 << 2, S_TERM = 1 << 3, S_ERROR = 1 << 4, S_FATAL = 1 << 5 };
#define M_LIVE (S_INST | S_INIT | S_STEP | S_TERM | S_ERROR)
#define M_GET (S_INIT | S_STEP | S_TERM | S_ERROR)
#define M_SET (S_INST | S_INIT | S_STEP)

#define FMU3_MAGIC 0x484e4633u  /* "HNF3" */
#define STATE3_MAGIC 0x48475333u /* "HGS3" */
#define TIME_VR ((fmi3ValueReference)MODEL_N_VARIABLES) /* the independent variable `time` */

typedef struct State3 State3;

typedef struct {
    uint32_t magic;
    Slave *slave;
    State3 *states; /* the FMU states this instance made (or last overwrote): freed with it */
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    int logging_on;
    unsigned state;
    int stop_defined;
    double stop_time;
    double time; /* the independent variable: startTime, then the end of the last successful step */
} Fmu3;

struct State3 {
    uint32_t magic;
    unsigned state;
    double time;
    Fmu3 *owner;
    State3 *prev, *next; /* on owner->states */
    SlaveSnapshot snap;
};

static const char *state_name(unsigned s) {
    switch (s) {
    case S_INST: return "instantiated";
    case S_INIT: return "initializationMode";
    case S_STEP: return "stepMode";
    case S_TERM: return "terminated";
    case S_ERROR: return "error";
    case S_FATAL: return "fatal";
    default: return "unknown";
    }
}

static void emit(const Fmu3 *f, int status, const char *category, const char *text) {
    static const char *const by_status[5] = {"logAll", "logStatusWarning", "logStatusDiscard", "logStatusError",
                                             "logStatusFatal"};
    if (f->log == NULL) return;
    if (status < HS_WARNING && !f->logging_on) return;
    if (category == NULL || category[0] == '\0') category = by_status[status < 0 ? 0 : (status > 4 ? 4 : status)];
    f->log(f->env, (fmi3Status)status, category, text);
}

/* the slave's messages (literal text, status and category as in the Python build) */
static void from_slave(void *env, int status, const char *category, const char *message) {
    emit((const Fmu3 *)env, status, category, message);
}

static void flog(Fmu3 *f, int status, const char *fmt, ...) {
    char buf[HERS_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    emit(f, status, NULL, buf);
}

static void to_error(Fmu3 *f) {
    if (f->state != S_FATAL) f->state = S_ERROR;
}

static fmi3Status reject(Fmu3 *f, const char *fmt, ...) {
    char buf[HERS_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    emit(f, HS_ERROR, NULL, buf);
    to_error(f);
    return fmi3Error;
}

static Fmu3 *as_fmu(fmi3Instance instance) {
    Fmu3 *f = (Fmu3 *)instance;
    return (f != NULL && f->magic == FMU3_MAGIC) ? f : NULL;
}

static int allowed(Fmu3 *f, const char *fname, unsigned mask) {
    if (f->state & mask) return 1;
    if (f->state == S_FATAL)
        flog(f, HS_ERROR, "%s is not allowed in state fatal (only fmi3FreeInstance is possible)", fname);
    else
        reject(f, "%s is not allowed in state %s", fname, state_name(f->state));
    return 0;
}

#define ENTER(fname, mask)                     \
    Fmu3 *f = as_fmu(instance);                \
    if (f == NULL) return fmi3Error;           \
    if (!allowed(f, fname, mask)) return fmi3Error; \
    f->slave->worst = HS_OK

/* the call's status: at least the worst the model logged during it (from fmi3Discard on) */
static fmi3Status finish(Fmu3 *f, int r) {
    if (f->slave->worst >= HS_DISCARD && f->slave->worst > r) r = f->slave->worst;
    if (r == HS_ERROR) to_error(f);
    if (r == HS_FATAL) f->state = S_FATAL;
    return (fmi3Status)r;
}

/* ------------------------------------------------------------------------------ variables */
static const char *const type_names[3] = {"Float64", "Int32", "Boolean"};
static const char *const causality_names[3] = {"parameter", "input", "output"};

static fmi3Status unknown_vr(Fmu3 *f, const char *fname, int type, fmi3ValueReference vr) {
    const HersVar *v = slave_var(vr);
    if (vr == TIME_VR && type != HV_REAL)
        return reject(f, "%s: unknown value reference %u (vr %u is the Float64 variable time, not %s)", fname,
                      (unsigned)vr, (unsigned)vr, type < 0 ? "of this type" : type_names[type]);
    if (v != NULL)
        return reject(f, "%s: unknown value reference %u (vr %u is the %s variable %s, not %s)", fname, (unsigned)vr,
                      (unsigned)vr, type_names[v->type], v->name, type < 0 ? "of this type" : type_names[type]);
    return reject(f, "%s: unknown value reference %u", fname, (unsigned)vr);
}

static fmi3Status check_refs(Fmu3 *f, const char *fname, int type, const fmi3ValueReference vr[], size_t nvr,
                             const void *values, size_t nValues) {
    size_t i;
    if (nvr > 0 && (vr == NULL || values == NULL))
        return reject(f, "%s: valueReferences or values is NULL but nValueReferences = %lu", fname, (unsigned long)nvr);
    if (nValues != nvr)
        return reject(f, "%s: nValues = %lu must equal nValueReferences = %lu (every variable is a scalar)", fname,
                      (unsigned long)nValues, (unsigned long)nvr);
    for (i = 0; i < nvr; i++) {
        const HersVar *v = slave_var(vr[i]);
        if (type == HV_REAL && vr[i] == TIME_VR) continue;
        if (v == NULL || v->type != type) return unknown_vr(f, fname, type, vr[i]);
    }
    return fmi3OK;
}

static const char *set_rule(unsigned state) {
    return state == S_STEP ? "in step mode only inputs can be set"
                           : "only parameters and inputs can be set before the step mode";
}

static fmi3Status check_set(Fmu3 *f, const char *fname, int type, const fmi3ValueReference vr[], size_t nvr,
                            const void *values, size_t nValues) {
    size_t i;
    fmi3Status r = check_refs(f, fname, type, vr, nvr, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nvr; i++) {
        const HersVar *v = slave_var(vr[i]);
        if (vr[i] == TIME_VR)
            return reject(f, "%s: time (vr %u, causality=independent) cannot be set", fname, (unsigned)vr[i]);
        if (v->causality == HC_OUTPUT || (f->state == S_STEP && v->causality != HC_INPUT))
            return reject(f, "%s: %s (vr %u, causality=%s) cannot be set in state %s: %s", fname, v->name,
                          (unsigned)v->vr, causality_names[v->causality], state_name(f->state), set_rule(f->state));
        if (type == HV_REAL && !isfinite(((const double *)values)[i]))
            return reject(f, "%s: %s (vr %u) must be finite but was %g", fname, v->name, (unsigned)v->vr,
                          ((const double *)values)[i]);
    }
    return fmi3OK;
}

/* ------------------------------------------------------------------------------ life cycle */
FMI3_Export const char *fmi3GetVersion(void) { return fmi3Version; }

FMI3_Export fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                                           const fmi3String categories[]) {
    size_t i;
    ENTER("fmi3SetDebugLogging", M_LIVE);
    if (nCategories > 0 && categories == NULL)
        return reject(f, "fmi3SetDebugLogging: categories is NULL but nCategories = %lu", (unsigned long)nCategories);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL) return reject(f, "fmi3SetDebugLogging: categories[%lu] is NULL", (unsigned long)i);
    f->logging_on = loggingOn ? 1 : 0;
    return fmi3OK;
}

static void no_instance(fmi3InstanceEnvironment env, fmi3LogMessageCallback log, const char *msg) {
    if (log) log(env, fmi3Error, "logStatusError", msg);
}

FMI3_Export fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                                      fmi3String resourcePath, fmi3Boolean visible,
                                                      fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                                      fmi3LogMessageCallback logMessage) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    no_instance(instanceEnvironment, logMessage,
                "fmi3InstantiateModelExchange: " MODEL_NAME " is a co-simulation FMU only");
    return NULL;
}

FMI3_Export fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
    fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
    fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    no_instance(instanceEnvironment, logMessage,
                "fmi3InstantiateScheduledExecution: " MODEL_NAME " is a co-simulation FMU only");
    return NULL;
}

FMI3_Export fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,
    fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
    fmi3IntermediateUpdateCallback intermediateUpdate) {
    Fmu3 *f;
    char buf[512];
    (void)resourcePath, (void)visible, (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables, (void)intermediateUpdate;
    if (instanceName == NULL || instanceName[0] == '\0') {
        no_instance(instanceEnvironment, logMessage,
                    "fmi3InstantiateCoSimulation: instanceName must be a non-empty string");
        return NULL;
    }
    if (instantiationToken == NULL || strcmp(instantiationToken, MODEL_GUID) != 0) {
        snprintf(buf, sizeof buf, "fmi3InstantiateCoSimulation: instantiationToken mismatch: expected %s but got %.200s",
                 MODEL_GUID, instantiationToken ? instantiationToken : "NULL");
        no_instance(instanceEnvironment, logMessage, buf);
        return NULL;
    }
    if (eventModeUsed) { /* FMI 3.0 section 4.3.1: only with hasEventMode = true, else an error */
        no_instance(instanceEnvironment, logMessage,
                    "fmi3InstantiateCoSimulation: eventModeUsed must be false: " MODEL_NAME " has no event mode "
                    "(hasEventMode is false)");
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0 && requiredIntermediateVariables == NULL) {
        no_instance(instanceEnvironment, logMessage,
                    "fmi3InstantiateCoSimulation: requiredIntermediateVariables is NULL but "
                    "nRequiredIntermediateVariables > 0");
        return NULL;
    }
    f = (Fmu3 *)calloc(1, sizeof *f);
    if (f == NULL) {
        no_instance(instanceEnvironment, logMessage, "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    f->magic = FMU3_MAGIC;
    f->env = instanceEnvironment;
    f->log = logMessage;
    f->logging_on = loggingOn ? 1 : 0;
    f->state = S_INST;
    f->slave = slave_new(instanceName, from_slave, f);
    if (f->slave == NULL) {
        free(f);
        no_instance(instanceEnvironment, logMessage, "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    /* Hosts such as fmusim ask for intermediate variables whatever the FMU declares.  With
     * providesIntermediateUpdate = false the callback is simply never called (as other exporters do). */
    if (nRequiredIntermediateVariables > 0)
        flog(f, HS_OK, "fmi3InstantiateCoSimulation: %lu requiredIntermediateVariables ignored: "
                       "providesIntermediateUpdate is false, so intermediateUpdate is never called",
             (unsigned long)nRequiredIntermediateVariables);
    return f;
}

static void unlink_state(State3 *w) {
    if (w->owner == NULL) return;
    if (w->prev) w->prev->next = w->next;
    else w->owner->states = w->next;
    if (w->next) w->next->prev = w->prev;
    w->owner = NULL, w->prev = w->next = NULL;
}

/* a state belongs to the instance that made it, or last overwrote it with fmi3GetFMUState or
 * fmi3DeserializeFMUState; fmi3FreeInstance frees those the host did not free */
static void own_state(Fmu3 *f, State3 *w) {
    unlink_state(w);
    w->owner = f;
    w->next = f->states;
    if (f->states) f->states->prev = w;
    f->states = w;
}

FMI3_Export void fmi3FreeInstance(fmi3Instance instance) {
    Fmu3 *f = as_fmu(instance);
    if (f == NULL) return;
    /* FMI 3.0 section 2.3.1: frees all the memory the functions of the FMU allocated, the FMU states
     * the host did not free included */
    while (f->states != NULL) {
        State3 *w = f->states;
        unlink_state(w);
        w->magic = 0;
        free(w);
    }
    slave_free(f->slave);
    f->magic = 0;
    free(f);
}

FMI3_Export fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                                   fmi3Float64 tolerance, fmi3Float64 startTime,
                                                   fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    ENTER("fmi3EnterInitializationMode", S_INST);
    if (!isfinite(startTime))
        return reject(f, "fmi3EnterInitializationMode: startTime must be finite but was %g", startTime);
    if (toleranceDefined && !isfinite(tolerance))
        return reject(f, "fmi3EnterInitializationMode: tolerance must be finite but was %g", tolerance);
    if (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime))
        return reject(f, "fmi3EnterInitializationMode: stopTime must be finite and >= startTime = %g but was %g",
                      startTime, stopTime);
    slave_setup_experiment(f->slave, startTime);
    f->stop_defined = stopTimeDefined ? 1 : 0;
    f->stop_time = stopTime;
    f->time = startTime;
    f->state = S_INIT;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    int r;
    ENTER("fmi3ExitInitializationMode", S_INIT);
    r = slave_exit_initialization(f->slave);
    if (r == HS_OK) f->state = S_STEP;
    return finish(f, r);
}

FMI3_Export fmi3Status fmi3Terminate(fmi3Instance instance) {
    ENTER("fmi3Terminate", S_STEP);
    f->state = S_TERM;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3Reset(fmi3Instance instance) {
    ENTER("fmi3Reset", M_LIVE);
    slave_reset(f->slave);
    f->state = S_INST;
    f->stop_defined = 0;
    f->time = 0.0;
    return fmi3OK;
}

/* ------------------------------------------------------------------------------ get / set */
FMI3_Export fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3GetFloat64", M_GET);
    r = check_refs(f, "fmi3GetFloat64", HV_REAL, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++)
        values[i] = valueReferences[i] == TIME_VR ? f->time : slave_get_real(f->slave, valueReferences[i]);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3GetInt32", M_GET);
    r = check_refs(f, "fmi3GetInt32", HV_INTEGER, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++) values[i] = slave_get_int(f->slave, valueReferences[i]);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, fmi3Boolean values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3GetBoolean", M_GET);
    r = check_refs(f, "fmi3GetBoolean", HV_BOOLEAN, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++) values[i] = slave_get_int(f->slave, valueReferences[i]) != 0;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3SetFloat64", M_SET);
    r = check_set(f, "fmi3SetFloat64", HV_REAL, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++) slave_set_real(f->slave, valueReferences[i], values[i]);
    return finish(f, HS_OK);
}

FMI3_Export fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3SetInt32", M_SET);
    r = check_set(f, "fmi3SetInt32", HV_INTEGER, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++) slave_set_integer(f->slave, valueReferences[i], values[i]);
    return finish(f, HS_OK);
}

FMI3_Export fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, const fmi3Boolean values[], size_t nValues) {
    size_t i;
    fmi3Status r;
    ENTER("fmi3SetBoolean", M_SET);
    r = check_set(f, "fmi3SetBoolean", HV_BOOLEAN, valueReferences, nValueReferences, values, nValues);
    if (r != fmi3OK) return r;
    for (i = 0; i < nValueReferences; i++) slave_set_boolean(f->slave, valueReferences[i], values[i] ? 1 : 0);
    return finish(f, HS_OK);
}

/* the types this model has no variable of: every value reference is unknown */
#define NO_VARIABLES_OF(Fn, VT, CONST)                                                                     \
    FMI3_Export fmi3Status fmi3##Fn(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                                    size_t nValueReferences, CONST VT values[], size_t nValues) {          \
        ENTER("fmi3" #Fn, #Fn[0] == 'G' ? M_GET : M_SET);                                                  \
        (void)values;                                                                                       \
        (void)nValues;                                                                                      \
        if (nValueReferences == 0) return fmi3OK;                                                           \
        if (valueReferences == NULL) return reject(f, "fmi3" #Fn ": valueReferences is NULL");             \
        return unknown_vr(f, "fmi3" #Fn, -1, valueReferences[0]);                                           \
    }
NO_VARIABLES_OF(GetFloat32, fmi3Float32, )
NO_VARIABLES_OF(GetInt8, fmi3Int8, )
NO_VARIABLES_OF(GetUInt8, fmi3UInt8, )
NO_VARIABLES_OF(GetInt16, fmi3Int16, )
NO_VARIABLES_OF(GetUInt16, fmi3UInt16, )
NO_VARIABLES_OF(GetUInt32, fmi3UInt32, )
NO_VARIABLES_OF(GetInt64, fmi3Int64, )
NO_VARIABLES_OF(GetUInt64, fmi3UInt64, )
NO_VARIABLES_OF(GetString, fmi3String, )
NO_VARIABLES_OF(SetFloat32, fmi3Float32, const)
NO_VARIABLES_OF(SetInt8, fmi3Int8, const)
NO_VARIABLES_OF(SetUInt8, fmi3UInt8, const)
NO_VARIABLES_OF(SetInt16, fmi3Int16, const)
NO_VARIABLES_OF(SetUInt16, fmi3UInt16, const)
NO_VARIABLES_OF(SetUInt32, fmi3UInt32, const)
NO_VARIABLES_OF(SetInt64, fmi3Int64, const)
NO_VARIABLES_OF(SetUInt64, fmi3UInt64, const)
NO_VARIABLES_OF(SetString, fmi3String, const)

FMI3_Export fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                     size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                                     size_t nValues) {
    ENTER("fmi3GetBinary", M_GET);
    (void)valueSizes, (void)values, (void)nValues;
    if (nValueReferences == 0) return fmi3OK;
    if (valueReferences == NULL) return reject(f, "fmi3GetBinary: valueReferences is NULL");
    return unknown_vr(f, "fmi3GetBinary", -1, valueReferences[0]);
}

FMI3_Export fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                     size_t nValueReferences, const size_t valueSizes[], const fmi3Binary values[],
                                     size_t nValues) {
    ENTER("fmi3SetBinary", M_SET);
    (void)valueSizes, (void)values, (void)nValues;
    if (nValueReferences == 0) return fmi3OK;
    if (valueReferences == NULL) return reject(f, "fmi3SetBinary: valueReferences is NULL");
    return unknown_vr(f, "fmi3SetBinary", -1, valueReferences[0]);
}

/* ------------------------------------------------------------------------------ not provided */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter" /* the arguments of a function that is not provided */
#endif
static fmi3Status not_provided(fmi3Instance instance, const char *what) {
    Fmu3 *f = as_fmu(instance);
    if (f == NULL) return fmi3Error;
    return reject(f, "%s is not supported by " MODEL_NAME " (co-simulation without event mode, clocks, "
                     "configuration mode or output derivatives)", what);
}

#define NOT_PROVIDED(Fn, ...) \
    FMI3_Export fmi3Status fmi3##Fn(fmi3Instance instance, __VA_ARGS__) { return not_provided(instance, "fmi3" #Fn); }
#define NOT_PROVIDED0(Fn) \
    FMI3_Export fmi3Status fmi3##Fn(fmi3Instance instance) { return not_provided(instance, "fmi3" #Fn); }

NOT_PROVIDED0(EnterEventMode)
NOT_PROVIDED0(EnterConfigurationMode)
NOT_PROVIDED0(ExitConfigurationMode)
NOT_PROVIDED0(EvaluateDiscreteStates)
NOT_PROVIDED0(EnterContinuousTimeMode)
NOT_PROVIDED0(EnterStepMode)
NOT_PROVIDED(GetClock, const fmi3ValueReference valueReferences[], size_t nValueReferences, fmi3Clock values[])
NOT_PROVIDED(SetClock, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3Clock values[])
NOT_PROVIDED(GetNumberOfVariableDependencies, fmi3ValueReference valueReference, size_t *nDependencies)
NOT_PROVIDED(GetVariableDependencies, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
             fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
             fmi3DependencyKind dependencyKinds[], size_t nDependencies)
NOT_PROVIDED(GetAdjointDerivative, const fmi3ValueReference unknowns[], size_t nUnknowns,
             const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
             fmi3Float64 sensitivity[], size_t nSensitivity)
NOT_PROVIDED(GetIntervalDecimal, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
NOT_PROVIDED(GetIntervalFraction, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
NOT_PROVIDED(GetShiftDecimal, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             fmi3Float64 shifts[])
NOT_PROVIDED(GetShiftFraction, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             fmi3UInt64 counters[], fmi3UInt64 resolutions[])
NOT_PROVIDED(SetIntervalDecimal, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3Float64 intervals[])
NOT_PROVIDED(SetIntervalFraction, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT_PROVIDED(SetShiftDecimal, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3Float64 shifts[])
NOT_PROVIDED(SetShiftFraction, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT_PROVIDED(UpdateDiscreteStates, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
             fmi3Boolean *nominalsOfContinuousStatesChanged, fmi3Boolean *valuesOfContinuousStatesChanged,
             fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
NOT_PROVIDED(CompletedIntegratorStep, fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode,
             fmi3Boolean *terminateSimulation)
NOT_PROVIDED(SetTime, fmi3Float64 time)
NOT_PROVIDED(SetContinuousStates, const fmi3Float64 continuousStates[], size_t nContinuousStates)
NOT_PROVIDED(GetContinuousStateDerivatives, fmi3Float64 derivatives[], size_t nContinuousStates)
NOT_PROVIDED(GetEventIndicators, fmi3Float64 eventIndicators[], size_t nEventIndicators)
NOT_PROVIDED(GetContinuousStates, fmi3Float64 continuousStates[], size_t nContinuousStates)
NOT_PROVIDED(GetNominalsOfContinuousStates, fmi3Float64 nominals[], size_t nContinuousStates)
NOT_PROVIDED(GetNumberOfEventIndicators, size_t *nEventIndicators)
NOT_PROVIDED(GetNumberOfContinuousStates, size_t *nContinuousStates)
NOT_PROVIDED(GetOutputDerivatives, const fmi3ValueReference valueReferences[], size_t nValueReferences,
             const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
NOT_PROVIDED(ActivateModelPartition, fmi3ValueReference clockReference, fmi3Float64 activationTime)
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/* ------------------------------------------------------------------------------ derivatives */
FMI3_Export fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
    ENTER("fmi3GetDirectionalDerivative", M_GET);
#ifdef MODEL_DIRECTIONAL_DERIVATIVES
    {
        size_t i, j;
        if (nSeed != nKnowns || nSensitivity != nUnknowns)
            return reject(f, "fmi3GetDirectionalDerivative: nSeed must equal nKnowns and nSensitivity nUnknowns");
        if ((nUnknowns > 0 && (unknowns == NULL || sensitivity == NULL)) || (nKnowns > 0 && (knowns == NULL || seed == NULL)))
            return reject(f, "fmi3GetDirectionalDerivative: NULL array argument");
        for (i = 0; i < nUnknowns + nKnowns; i++) { /* every value reference, also when the other list is empty */
            fmi3ValueReference vr = i < nUnknowns ? unknowns[i] : knowns[i - nUnknowns];
            const HersVar *v = slave_var(vr);
            if (v == NULL || v->type != HV_REAL)
                return unknown_vr(f, "fmi3GetDirectionalDerivative", HV_REAL, vr);
        }
        for (j = 0; j < nKnowns; j++)
            if (!isfinite(seed[j]))
                return reject(f, "fmi3GetDirectionalDerivative: seed[%lu] must be finite but was %g", (unsigned long)j,
                              seed[j]);
        for (i = 0; i < nUnknowns; i++) {
            double sum = 0.0;
            for (j = 0; j < nKnowns; j++) {
                double d;
                if (model_directional_derivative(f->slave, unknowns[i], knowns[j], &d) != 0)
                    return reject(f, "fmi3GetDirectionalDerivative: unknown %u and known %u must be a Float64 output "
                                     "and a Float64 input", (unsigned)unknowns[i], (unsigned)knowns[j]);
                sum += d * seed[j];
            }
            sensitivity[i] = sum;
        }
        return fmi3OK;
    }
#else
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed, (void)sensitivity;
    (void)nSensitivity;
    return reject(f, "fmi3GetDirectionalDerivative is not supported (providesDirectionalDerivatives is false)");
#endif
}

/* ------------------------------------------------------------------------------ stepping */
FMI3_Export fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                                  fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                  fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                                  fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    double t = currentCommunicationPoint, h = communicationStepSize;
    double tol;
    int ok;
    ENTER("fmi3DoStep", S_STEP);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (eventHandlingNeeded == NULL || terminateSimulation == NULL || earlyReturn == NULL || lastSuccessfulTime == NULL)
        return reject(f, "fmi3DoStep: an output argument is NULL");
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = t;
    if (!isfinite(t)) return reject(f, "fmi3DoStep: currentCommunicationPoint must be finite but was %g", t);
    if (!isfinite(h)) return reject(f, "fmi3DoStep: communicationStepSize must be finite but was %g", h);
    if (!(h > 0.0)) return reject(f, "fmi3DoStep: communicationStepSize must be > 0 but was %g", h);
    tol = 1e-9 * (f->stop_time > 1.0 ? f->stop_time : (f->stop_time < -1.0 ? -f->stop_time : 1.0));
    if (f->stop_defined && t + h > f->stop_time + tol)
        return reject(f, "fmi3DoStep: currentCommunicationPoint + communicationStepSize = %.17g is past stopTime = "
                         "%.17g (fmi3EnterInitializationMode)", t + h, f->stop_time);
    ok = slave_do_step(f->slave, t, h);
    if (ok) {
        f->time = t + h;
        *lastSuccessfulTime = t + h;
        return finish(f, HS_OK);
    }
    return finish(f, HS_DISCARD);
}

/* ------------------------------------------------------------------------------ FMU state */
static State3 *as_state(fmi3FMUState s) {
    State3 *w = (State3 *)s;
    return (w != NULL && w->magic == STATE3_MAGIC) ? w : NULL;
}

FMI3_Export fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    State3 *w;
    ENTER("fmi3GetFMUState", M_LIVE);
    if (FMUState == NULL) return reject(f, "fmi3GetFMUState: FMUState is NULL");
    w = (State3 *)*FMUState;
    if (w != NULL && as_state(w) == NULL)
        return reject(f, "fmi3GetFMUState: *FMUState is neither NULL nor a state of this FMU");
    if (w == NULL) {
        w = (State3 *)calloc(1, sizeof *w);
        if (w == NULL) return reject(f, "fmi3GetFMUState: out of memory");
    }
    own_state(f, w);
    w->magic = STATE3_MAGIC;
    w->state = f->state;
    w->time = f->time;
    slave_snapshot(f->slave, &w->snap);
    *FMUState = w;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    State3 *w;
    int r;
    ENTER("fmi3SetFMUState", M_LIVE);
    w = as_state(FMUState);
    if (w == NULL) return reject(f, "fmi3SetFMUState: FMUState is not a valid state of this FMU");
    r = slave_restore(f->slave, &w->snap, "fmi3SetFMUState");
    if (r == HS_OK) {
        f->state = w->state;
        f->time = w->time;
    }
    return finish(f, r);
}

FMI3_Export fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    State3 *w;
    Fmu3 *f = as_fmu(instance);
    if (f == NULL) return fmi3Error;
    if (FMUState == NULL) return reject(f, "fmi3FreeFMUState: FMUState is NULL");
    if (*FMUState == NULL) return fmi3OK;
    w = as_state(*FMUState);
    if (w == NULL) return reject(f, "fmi3FreeFMUState: *FMUState is not a state of this FMU");
    unlink_state(w);
    w->magic = 0;
    free(w);
    *FMUState = NULL;
    return fmi3OK;
}

#define SER_HEADER 16 /* magic, FMI state, time */
#define SER_TRAILER 8 /* hash of the instantiation token, CRC-32 */

static void put_be32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16), p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}
static uint32_t get_be32(const unsigned char *p) {
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

FMI3_Export fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    ENTER("fmi3SerializedFMUStateSize", M_LIVE);
    if (size == NULL) return reject(f, "fmi3SerializedFMUStateSize: size is NULL");
    if (as_state(FMUState) == NULL) return reject(f, "fmi3SerializedFMUStateSize: FMUState is not a state of this FMU");
    *size = SER_HEADER + slave_serialized_size() + SER_TRAILER;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                             size_t size) {
    State3 *w;
    unsigned char *out = (unsigned char *)serializedState;
    size_t need = SER_HEADER + slave_serialized_size() + SER_TRAILER;
    ENTER("fmi3SerializeFMUState", M_LIVE);
    w = as_state(FMUState);
    if (w == NULL) return reject(f, "fmi3SerializeFMUState: FMUState is not a state of this FMU");
    if (out == NULL) return reject(f, "fmi3SerializeFMUState: serializedState is NULL");
    if (size != need)
        return reject(f, "fmi3SerializeFMUState: size %lu is not fmi3SerializedFMUStateSize = %lu", (unsigned long)size,
                      (unsigned long)need);
    put_be32(out, STATE3_MAGIC);
    put_be32(out + 4, w->state);
    memcpy(out + 8, &w->time, sizeof w->time);
    slave_serialize(&w->snap, out + SER_HEADER);
    put_be32(out + size - SER_TRAILER, hers_fnv1a(MODEL_GUID));
    put_be32(out + size - 4, hers_crc32(out, size - 4));
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                               fmi3FMUState *FMUState) {
    State3 *w;
    const unsigned char *in = (const unsigned char *)serializedState;
    uint32_t st;
    double t;
    ENTER("fmi3DeserializeFMUState", M_LIVE);
    if (in == NULL) return reject(f, "fmi3DeserializeFMUState: serializedState is NULL");
    if (FMUState == NULL) return reject(f, "fmi3DeserializeFMUState: FMUState is NULL");
    if (size < SER_HEADER + SER_TRAILER || get_be32(in) != STATE3_MAGIC)
        return reject(f, "fmi3DeserializeFMUState: not a serialized state of this FMU (bad header)");
    if (get_be32(in + size - SER_TRAILER) != hers_fnv1a(MODEL_GUID))
        return reject(f, "fmi3DeserializeFMUState: the serialized state belongs to another FMU (instantiationToken "
                         "differs from %s) or is truncated", MODEL_GUID);
    if (get_be32(in + size - 4) != hers_crc32(in, size - 4))
        return reject(f, "fmi3DeserializeFMUState: the serialized state is corrupted (CRC-32 mismatch)");
    st = get_be32(in + 4);
    if (st == 0 || (st & (st - 1)) != 0 || !(st & M_LIVE))
        return reject(f, "fmi3DeserializeFMUState: invalid FMI state %u in serialized state", (unsigned)st);
    memcpy(&t, in + 8, sizeof t);
    if (!isfinite(t))
        return reject(f, "fmi3DeserializeFMUState: the serialized state holds the time %g (it must be finite)", t);
    w = (State3 *)*FMUState;
    if (w != NULL && as_state(w) == NULL)
        return reject(f, "fmi3DeserializeFMUState: *FMUState is neither NULL nor a state of this FMU");
    if (w == NULL) {
        w = (State3 *)calloc(1, sizeof *w);
        if (w == NULL) return reject(f, "fmi3DeserializeFMUState: out of memory");
    }
    own_state(f, w);
    w->magic = STATE3_MAGIC;
    w->state = st;
    w->time = t;
    slave_deserialize(in + SER_HEADER, size - SER_HEADER - SER_TRAILER, &w->snap);
    *FMUState = w;
    return fmi3OK;
}

#endif /* FMI_VERSION == 3 */
