/*
 * fmi3_api.c - the FMI 3.0 co-simulation shell of a native FMU (FMI_VERSION 3) over the core (fmu_core.c) and
 * the slave (hers_slave.c): the FMI 2.0 guard's rules and wording with the FMI 3.0 names.  Co-simulation only
 * (no event mode, clocks or configuration mode).  The rules and the state table: fmus/native/README.md.
 */
#include "fmi_version.h"
#if FMI_VERSION == 3

#include <math.h>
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
#include "fmu_core.h"
#include "hers_slave.h"

#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter" /* the FMI signatures carry what the model needs not */
#endif

enum { S_INST = 1 << 0, S_INIT = 1 << 1, S_STEP = 1 << 2, S_TERM = 1 << 3, S_ERROR = 1 << 4, S_FATAL = 1 << 5 };
static const char *const state_names[6] = {"instantiated", "initializationMode", "stepMode", "terminated", "error",
                                           "fatal"};
#define M_LIVE (S_INST | S_INIT | S_STEP | S_TERM | S_ERROR)
#define M_GET (S_INIT | S_STEP | S_TERM | S_ERROR)
#define M_SET (S_INST | S_INIT | S_STEP)

/* the functions this FMU provides, with the states in which each is allowed (the table above) */
#define FMI3_FUNCTIONS(X)                                                                                       \
    X(SetDebugLogging, M_LIVE) X(EnterInitializationMode, S_INST) X(ExitInitializationMode, S_INIT)            \
    X(Terminate, S_STEP) X(Reset, M_LIVE) X(GetFloat64, M_GET) X(GetInt32, M_GET) X(GetBoolean, M_GET)          \
    X(SetFloat64, M_SET) X(SetInt32, M_SET) X(SetBoolean, M_SET) X(GetDirectionalDerivative, M_GET)             \
    X(DoStep, S_STEP) X(GetFMUState, M_LIVE) X(SetFMUState, M_LIVE) X(SerializedFMUStateSize, M_LIVE)           \
    X(SerializeFMUState, M_LIVE) X(DeserializeFMUState, M_LIVE)
#define MASK_OF(f, mask) M_##f = (mask),
enum { FMI3_FUNCTIONS(MASK_OF) M_NONE = 0 };
#undef MASK_OF

#define FMU3_MAGIC 0x484e4633u  /* "HNF3" */
#define STATE3_MAGIC 0x48475333u /* "HGS3" */
#define TIME_VR ((fmi3ValueReference)MODEL_N_VARIABLES) /* the independent variable `time` */

typedef struct {
    FmuCore core; /* first: the core's callbacks get it */
    Slave *slave;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    double time; /* the independent variable: startTime, then the end of the last successful step */
} Fmu3;

typedef struct {
    FmuStateLink link; /* first: on its owner's list, with the FMI state it restores */
    double time;
    SlaveSnapshot snap;
} State3;

static void emit(const FmuCore *core, int status, const char *category, const char *text) {
    static const char *const by_status[5] = {"logAll", "logStatusWarning", "logStatusDiscard", "logStatusError",
                                             "logStatusFatal"};
    const Fmu3 *f = (const Fmu3 *)core;
    if (f->log == NULL) return;
    if (status < HS_WARNING && !f->core.logging_on) return;
    if (category == NULL || category[0] == '\0') category = by_status[status < 0 ? 0 : (status > 4 ? 4 : status)];
    f->log(f->env, (fmi3Status)status, category, text);
}

static const FmuVersion FMI3 = {state_names, S_ERROR, S_FATAL, "only fmi3FreeInstance is possible", HERS_MSG_MAX,
                                HERS_MSG_MAX, emit};

/* the slave's messages (literal text, status and category as in the Python build) */
static void from_slave(void *env, int status, const char *category, const char *message) {
    Fmu3 *f = (Fmu3 *)env;
    core_logged(&f->core, status);
    emit(&f->core, status, category, message);
}

#define flog(f, ...) core_log(&(f)->core, __VA_ARGS__)
#define reject(f, ...) ((fmi3Status)core_reject(&(f)->core, __VA_ARGS__))
#define finish(f, r) ((fmi3Status)core_finish(&(f)->core, r))

#define as_fmu(instance) ((Fmu3 *)core_checked(instance, FMU3_MAGIC))

#define ENTER_MASK(fname, mask)                                \
    Fmu3 *f = as_fmu(instance);                                \
    if (f == NULL) return fmi3Error;                           \
    if (!core_allowed(&f->core, fname, mask)) return fmi3Error; \
    f->core.worst = HS_OK
#define ENTER(fn) ENTER_MASK("fmi3" #fn, M_##fn)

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

static const char *set_rule(unsigned state) {
    return state == S_STEP ? "in step mode only inputs can be set"
                           : "only parameters and inputs can be set before the step mode";
}

/* The arguments of a getter (set = 0) or setter (1): the first value reference that is no variable of
 * the type is reported, else (a setter) the first variable that cannot be set or value that is not finite. */
static fmi3Status check_values(Fmu3 *f, const char *fname, int type, int set, const fmi3ValueReference vr[],
                               size_t nvr, const void *values, size_t nValues) {
    size_t i;
    unsigned settable;
    if (nvr > 0 && (vr == NULL || values == NULL))
        return reject(f, "%s: valueReferences or values is NULL but nValueReferences = %lu", fname, (unsigned long)nvr);
    if (nValues != nvr)
        return reject(f, "%s: nValues = %lu must equal nValueReferences = %lu (every variable is a scalar)", fname,
                      (unsigned long)nValues, (unsigned long)nvr);
    for (i = 0; i < nvr; i++) {
        const HersVar *v = slave_var(vr[i]);
        if ((v == NULL || v->type != type) && !(type == HV_REAL && vr[i] == TIME_VR))
            return unknown_vr(f, fname, type, vr[i]);
    }
    /* the causalities settable in this state: inputs, and before step mode parameters */
    settable = f->core.state == S_STEP ? 1u << HC_INPUT : (1u << HC_INPUT) | (1u << HC_PARAMETER);
    for (i = 0; set && i < nvr; i++) {
        const HersVar *v;
        if (vr[i] == TIME_VR)
            return reject(f, "%s: time (vr %u, causality=independent) cannot be set", fname, (unsigned)vr[i]);
        v = &MODEL_VARIABLES[vr[i]]; /* a variable of the type: the loop above checked it */
        if (!(settable >> v->causality & 1u))
            return reject(f, "%s: %s (vr %u, causality=%s) cannot be set in state %s: %s", fname, v->name,
                          (unsigned)v->vr, causality_names[v->causality], core_state_name(&f->core, f->core.state),
                          set_rule(f->core.state));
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
    ENTER(SetDebugLogging);
    if (core_check_categories(&f->core, "fmi3SetDebugLogging", nCategories, categories)) return fmi3Error;
    f->core.logging_on = loggingOn ? 1 : 0;
    return fmi3OK;
}

static fmi3Instance no_instance(fmi3InstanceEnvironment env, fmi3LogMessageCallback log, const char *msg) {
    if (log) log(env, fmi3Error, "logStatusError", msg);
    return NULL;
}

/* the other interface types: refused (`more`, the arguments beyond the common ones, starts with a comma) */
#define CO_SIMULATION_ONLY(Kind, more)                                                                             \
    FMI3_Export fmi3Instance fmi3Instantiate##Kind(                                                                \
        fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,     \
        fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage more) { \
        return no_instance(instanceEnvironment, logMessage,                                                        \
                           "fmi3Instantiate" #Kind ": " MODEL_NAME " is a co-simulation FMU only");                \
    }
#define SCHEDULED_MORE , fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption, \
                         fmi3UnlockPreemptionCallback unlockPreemption
CO_SIMULATION_ONLY(ModelExchange, )
CO_SIMULATION_ONLY(ScheduledExecution, SCHEDULED_MORE)

FMI3_Export fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,
    fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
    fmi3IntermediateUpdateCallback intermediateUpdate) {
    Fmu3 *f;
    char buf[512];
#define REFUSE(msg) return no_instance(instanceEnvironment, logMessage, "fmi3InstantiateCoSimulation: " msg)
    if (instanceName == NULL || instanceName[0] == '\0') REFUSE("instanceName must be a non-empty string");
    if (instantiationToken == NULL || strcmp(instantiationToken, MODEL_GUID) != 0) {
        snprintf(buf, sizeof buf, "fmi3InstantiateCoSimulation: instantiationToken mismatch: expected %s but got %.200s",
                 MODEL_GUID, instantiationToken ? instantiationToken : "NULL");
        return no_instance(instanceEnvironment, logMessage, buf);
    }
    /* FMI 3.0 section 4.3.1: only with hasEventMode = true, else an error */
    if (eventModeUsed) REFUSE("eventModeUsed must be false: " MODEL_NAME " has no event mode (hasEventMode is false)");
    if (nRequiredIntermediateVariables > 0 && requiredIntermediateVariables == NULL)
        REFUSE("requiredIntermediateVariables is NULL but nRequiredIntermediateVariables > 0");
    f = (Fmu3 *)calloc(1, sizeof *f);
    if (f == NULL) REFUSE("out of memory");
    f->core.magic = FMU3_MAGIC;
    f->env = instanceEnvironment;
    f->log = logMessage;
    core_init(&f->core, &FMI3, S_INST, loggingOn);
    f->slave = slave_new(instanceName, from_slave, f);
    if (f->slave == NULL) {
        free(f);
        REFUSE("out of memory");
    }
#undef REFUSE
    /* Hosts such as fmusim ask for intermediate variables whatever the FMU declares.  With
     * providesIntermediateUpdate = false the callback is simply never called (as other exporters do). */
    if (nRequiredIntermediateVariables > 0)
        flog(f, HS_OK, "fmi3InstantiateCoSimulation: %lu requiredIntermediateVariables ignored: "
                       "providesIntermediateUpdate is false, so intermediateUpdate is never called",
             (unsigned long)nRequiredIntermediateVariables);
    return f;
}

FMI3_Export void fmi3FreeInstance(fmi3Instance instance) {
    Fmu3 *f = as_fmu(instance);
    if (f == NULL) return;
    /* FMI 3.0 section 2.3.1: frees all the memory the functions of the FMU allocated, the FMU states
     * the host did not free included */
    core_free_states(&f->core, NULL);
    slave_free(f->slave);
    f->core.magic = 0;
    free(f);
}

FMI3_Export fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                                   fmi3Float64 tolerance, fmi3Float64 startTime,
                                                   fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    ENTER(EnterInitializationMode);
    if (core_check_experiment(&f->core, "fmi3EnterInitializationMode", toleranceDefined, tolerance, startTime,
                              stopTimeDefined, stopTime))
        return fmi3Error;
    slave_setup_experiment(f->slave, startTime);
    f->core.stop_defined = stopTimeDefined ? 1 : 0;
    f->core.stop_time = stopTime;
    f->time = startTime;
    f->core.state = S_INIT;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    int r;
    ENTER(ExitInitializationMode);
    r = slave_exit_initialization(f->slave);
    if (r == HS_OK) f->core.state = S_STEP;
    return finish(f, r);
}

FMI3_Export fmi3Status fmi3Terminate(fmi3Instance instance) {
    ENTER(Terminate);
    f->core.state = S_TERM;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3Reset(fmi3Instance instance) {
    ENTER(Reset);
    slave_reset(f->slave);
    f->core.state = S_INST;
    f->core.stop_defined = 0;
    f->time = 0.0;
    return fmi3OK;
}

/* ------------------------------------------------------------------------------ get / set */
/* Dir Get or Set; `get` reads value reference vr[i], `set` writes values[i] */
#define ACCESSOR(Dir, Fn, T, VT, CONST, mask_set, action, done)                                               \
    FMI3_Export fmi3Status fmi3##Dir##Fn(fmi3Instance instance, const fmi3ValueReference valueReferences[],    \
                                         size_t nValueReferences, CONST VT values[], size_t nValues) {        \
        size_t i;                                                                                             \
        fmi3Status r;                                                                                         \
        ENTER(Dir##Fn);                                                                                       \
        r = check_values(f, "fmi3" #Dir #Fn, T, mask_set, valueReferences, nValueReferences, values, nValues); \
        if (r != fmi3OK) return r;                                                                            \
        for (i = 0; i < nValueReferences; i++) action;                                                        \
        return done;                                                                                          \
    }
#define VR valueReferences[i]
ACCESSOR(Get, Float64, HV_REAL, fmi3Float64, , 0,
         values[i] = VR == TIME_VR ? f->time : slave_get_real(f->slave, VR), fmi3OK)
ACCESSOR(Get, Int32, HV_INTEGER, fmi3Int32, , 0, values[i] = slave_get_int(f->slave, VR), fmi3OK)
ACCESSOR(Get, Boolean, HV_BOOLEAN, fmi3Boolean, , 0, values[i] = slave_get_int(f->slave, VR) != 0, fmi3OK)
ACCESSOR(Set, Float64, HV_REAL, fmi3Float64, const, 1, (void)0,
         (slave_set_reals(f->slave, valueReferences, nValueReferences, values), finish(f, HS_OK)))
ACCESSOR(Set, Int32, HV_INTEGER, fmi3Int32, const, 1, slave_set_integer(f->slave, VR, values[i]), finish(f, HS_OK))
ACCESSOR(Set, Boolean, HV_BOOLEAN, fmi3Boolean, const, 1, slave_set_boolean(f->slave, VR, values[i] ? 1 : 0),
         finish(f, HS_OK))
#undef VR

/* the types this model has no variable of: every value reference is unknown */
static fmi3Status no_variables(fmi3Instance instance, const char *fname, unsigned mask,
                               const fmi3ValueReference valueReferences[], size_t nValueReferences,
                               const void *values, size_t nValues) {
    ENTER_MASK(fname, mask);
    if (nValueReferences == 0) return fmi3OK;
    if (valueReferences == NULL) return reject(f, "%s: valueReferences is NULL", fname);
    return unknown_vr(f, fname, -1, valueReferences[0]);
}
#define NO_VARIABLES_OF(Fn, VT, CONST)                                                                     \
    FMI3_Export fmi3Status fmi3##Fn(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                                    size_t nValueReferences, CONST VT values[], size_t nValues) {          \
        return no_variables(instance, "fmi3" #Fn, #Fn[0] == 'G' ? M_GET : M_SET, valueReferences,         \
                            nValueReferences, values, nValues);                                            \
    }
#define FMI3_ABSENT_TYPES(X) X(Float32) X(Int8) X(UInt8) X(Int16) X(UInt16) X(UInt32) X(Int64) X(UInt64) X(String)
#define NO_GET(T) NO_VARIABLES_OF(Get##T, fmi3##T, )
#define NO_SET(T) NO_VARIABLES_OF(Set##T, fmi3##T, const)
FMI3_ABSENT_TYPES(NO_GET)
FMI3_ABSENT_TYPES(NO_SET)

#define NO_BINARY(Fn, CONST)                                                                                \
    FMI3_Export fmi3Status fmi3##Fn(fmi3Instance instance, const fmi3ValueReference valueReferences[],         \
                                    size_t nValueReferences, CONST size_t valueSizes[], CONST fmi3Binary values[], \
                                    size_t nValues) {                                                          \
        return no_variables(instance, "fmi3" #Fn, #Fn[0] == 'G' ? M_GET : M_SET, valueReferences,             \
                            nValueReferences, values, nValues);                                                \
    }
NO_BINARY(GetBinary, )
NO_BINARY(SetBinary, const)

/* ------------------------------------------------------------------------------ not provided */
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

/* ------------------------------------------------------------------------------ derivatives */
FMI3_Export fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
    ENTER(GetDirectionalDerivative);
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
        if (slave_directional_derivative(f->slave, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, &i, &j))
            return reject(f, "fmi3GetDirectionalDerivative: unknown %u and known %u must be a Float64 output "
                             "and a Float64 input", (unsigned)unknowns[i], (unsigned)knowns[j]);
        return fmi3OK;
    }
#else
    return reject(f, "fmi3GetDirectionalDerivative is not supported (providesDirectionalDerivatives is false)");
#endif
}

/* ------------------------------------------------------------------------------ stepping */
FMI3_Export fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                                  fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                  fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                                  fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    double t = currentCommunicationPoint, h = communicationStepSize;
    int ok;
    ENTER(DoStep);
    if (eventHandlingNeeded == NULL || terminateSimulation == NULL || earlyReturn == NULL || lastSuccessfulTime == NULL)
        return reject(f, "fmi3DoStep: an output argument is NULL");
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = t;
    if (core_check_step(&f->core, "fmi3DoStep", t, h, "fmi3EnterInitializationMode")) return fmi3Error;
    ok = slave_do_step(f->slave, t, h);
    if (ok) {
        f->time = t + h;
        *lastSuccessfulTime = t + h;
        return finish(f, HS_OK);
    }
    return finish(f, HS_DISCARD);
}

/* ------------------------------------------------------------------------------ FMU state */
#define as_state(s) ((State3 *)core_checked(s, STATE3_MAGIC))

/* the FMU state *FMUState (a new one if NULL), on this instance's list, with the FMI state and time it
 * restores; NULL after the rejection */
static State3 *keep_state(Fmu3 *f, const char *fname, fmi3FMUState *FMUState, unsigned state, double time) {
    State3 *w = (State3 *)*FMUState;
    if (w != NULL && as_state(w) == NULL) {
        reject(f, "%s: *FMUState is neither NULL nor a state of this FMU", fname);
        return NULL;
    }
    if (w == NULL && (w = (State3 *)calloc(1, sizeof *w)) == NULL) {
        reject(f, "%s: out of memory", fname);
        return NULL;
    }
    core_own_state(&f->core, &w->link);
    w->link.magic = STATE3_MAGIC;
    w->link.state = state;
    w->time = time;
    *FMUState = w;
    return w;
}

FMI3_Export fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    State3 *w;
    ENTER(GetFMUState);
    if (FMUState == NULL) return reject(f, "fmi3GetFMUState: FMUState is NULL");
    w = keep_state(f, "fmi3GetFMUState", FMUState, f->core.state, f->time);
    if (w == NULL) return fmi3Error;
    slave_snapshot(f->slave, &w->snap);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    State3 *w;
    int r;
    ENTER(SetFMUState);
    w = as_state(FMUState);
    if (w == NULL) return reject(f, "fmi3SetFMUState: FMUState is not a valid state of this FMU");
    r = slave_restore(f->slave, &w->snap, "fmi3SetFMUState");
    if (r == HS_OK) {
        f->core.state = w->link.state;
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
    core_drop_state(&w->link);
    *FMUState = NULL;
    return fmi3OK;
}

#define SER_HEADER 16 /* magic, FMI state, time */
#define SER_TRAILER CORE_SER_TRAILER

FMI3_Export fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    ENTER(SerializedFMUStateSize);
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
    ENTER(SerializeFMUState);
    w = as_state(FMUState);
    if (w == NULL) return reject(f, "fmi3SerializeFMUState: FMUState is not a state of this FMU");
    if (out == NULL) return reject(f, "fmi3SerializeFMUState: serializedState is NULL");
    if (size != need)
        return reject(f, "fmi3SerializeFMUState: size %lu is not fmi3SerializedFMUStateSize = %lu", (unsigned long)size,
                      (unsigned long)need);
    core_seal_header(out, STATE3_MAGIC, w->link.state);
    memcpy(out + 8, &w->time, sizeof w->time);
    slave_serialize(&w->snap, out + SER_HEADER);
    core_seal(out, size, MODEL_GUID);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                               fmi3FMUState *FMUState) {
    State3 *w;
    const unsigned char *in = (const unsigned char *)serializedState;
    unsigned st;
    double t;
    ENTER(DeserializeFMUState);
    if (in == NULL) return reject(f, "fmi3DeserializeFMUState: serializedState is NULL");
    if (FMUState == NULL) return reject(f, "fmi3DeserializeFMUState: FMUState is NULL");
    if (core_open(&f->core, "fmi3DeserializeFMUState", in, size, SER_HEADER, STATE3_MAGIC, MODEL_GUID,
                  "instantiationToken", M_LIVE, &st))
        return fmi3Error;
    memcpy(&t, in + 8, sizeof t);
    if (!isfinite(t))
        return reject(f, "fmi3DeserializeFMUState: the serialized state holds the time %g (it must be finite)", t);
    w = keep_state(f, "fmi3DeserializeFMUState", FMUState, st, t);
    if (w == NULL) return fmi3Error;
    slave_deserialize(in + SER_HEADER, size - SER_HEADER - SER_TRAILER, &w->snap);
    return fmi3OK;
}

#endif /* FMI_VERSION == 3 */
