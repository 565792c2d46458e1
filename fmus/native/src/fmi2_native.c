/*
 * fmi2_native.c - the backend of the FMI 2.0 shell (fmi2guard.c) in a native FMU (FMI_VERSION 2): FMI 2.0
 * functions over the slave (hers_slave.c), called the way pythonfmu calls HersSlave and returning what
 * cppfmu returns.  The shell owns the state machine, the argument checks (every value reference reaching
 * these functions is a variable of the type), the status mapping (an error logged during a call makes it
 * return fmi2Error) and the serialized-state envelope, so the messages are those of the pythonfmu build.
 */
#include "fmi_version.h"
#if FMI_VERSION == 2

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "hers_slave.h"

#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter" /* the FMI signatures carry what the model needs not */
#endif

const char *const backend_what = "the native model";
const char *const backend_sync_note = "the native model steps synchronously";

typedef struct {
    Slave *slave;
    fmi2CallbackFunctions cb;
    double last_successful_time; /* fmi2LastSuccessfulTime, as cppfmu keeps it */
} Inner;

static void to_host(void *env, int status, const char *category, const char *message) {
    Inner *in = (Inner *)env;
    /* the message is literal text: pythonfmu passes it as the format, and the guard reads it so */
    if (in->cb.logger)
        in->cb.logger(in->cb.componentEnvironment, in->slave ? in->slave->name : "", (fmi2Status)status,
                      category, message);
}

static fmi2Status unsupported(Inner *in, const char *what) {
    char buf[160];
    PyStr m;
    ps_init(&m, buf, sizeof buf);
    PS_CATS(&m, "FMI function not supported: ", what);
    slave_log(in->slave, HS_ERROR, buf);
    return fmi2Error;
}

#define INNER(c) Inner *in = (Inner *)(c)

static fmi2Component native_Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                         fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                         fmi2Boolean visible, fmi2Boolean loggingOn) {
    Inner *in;
    if (functions == NULL || instanceName == NULL) return NULL;
    in = (Inner *)calloc(1, sizeof *in);
    if (in == NULL) return NULL;
    in->cb = *functions;
    in->last_successful_time = NAN;
    in->slave = slave_new(instanceName, to_host, in);
    if (in->slave == NULL) {
        free(in);
        return NULL;
    }
    return in;
}

static void native_FreeInstance(fmi2Component c) {
    Inner *in = (Inner *)c;
    slave_free(in->slave);
    free(in);
}

static fmi2Status native_SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                          fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INNER(c);
    slave_setup_experiment(in->slave, startTime);
    return fmi2OK;
}

static fmi2Status native_EnterInitializationMode(fmi2Component c) { return fmi2OK; }

static fmi2Status native_ExitInitializationMode(fmi2Component c) {
    INNER(c);
    return (fmi2Status)slave_exit_initialization(in->slave);
}

static fmi2Status native_Terminate(fmi2Component c) { return fmi2OK; }

static fmi2Status native_Reset(fmi2Component c) {
    INNER(c);
    slave_reset(in->slave);
    return fmi2OK;
}

/* every value reference reaching these is a variable of the type (the shell checks it) */
#define ACCESSOR(Dir, Fn, CONST, VT, action)                                                                   \
    static fmi2Status native_##Dir##Fn(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,             \
                                       CONST VT value[]) {                                                     \
        size_t i;                                                                                              \
        INNER(c);                                                                                              \
        for (i = 0; i < nvr; i++) action;                                                                      \
        return fmi2OK;                                                                                         \
    }
ACCESSOR(Get, Real, , fmi2Real, value[i] = slave_get_real(in->slave, vr[i]))
ACCESSOR(Get, Integer, , fmi2Integer, value[i] = slave_get_int(in->slave, vr[i]))
ACCESSOR(Get, Boolean, , fmi2Boolean, value[i] = slave_get_int(in->slave, vr[i]) ? fmi2True : fmi2False)
ACCESSOR(Set, Integer, const, fmi2Integer, slave_set_integer(in->slave, vr[i], value[i]))
ACCESSOR(Set, Boolean, const, fmi2Boolean, slave_set_boolean(in->slave, vr[i], value[i]))

static fmi2Status native_SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INNER(c);
    slave_set_reals(in->slave, vr, nvr, value); /* one call for all: the kernel sets many inputs a step */
    return fmi2OK;
}

static fmi2Status native_GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return nvr == 0 ? fmi2OK : unsupported((Inner *)c, "fmi2GetString (the model has no String variables)");
}

static fmi2Status native_SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2String value[]) {
    return nvr == 0 ? fmi2OK : unsupported((Inner *)c, "fmi2SetString (the model has no String variables)");
}

/* ---- FMU state: a copy of the slave's struct ------------------------------------------------ */
/* a new snapshot in *state, or fmi2Error (logged) */
static fmi2Status new_snapshot(Inner *in, const char *out_of_memory, fmi2FMUstate *state) {
    *state = malloc(sizeof(SlaveSnapshot));
    if (*state != NULL) return fmi2OK;
    slave_log(in->slave, HS_ERROR, out_of_memory);
    return fmi2Error;
}

static fmi2Status native_GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    INNER(c);
    if (new_snapshot(in, "fmi2GetFMUstate: out of memory", state) != fmi2OK) return fmi2Error;
    slave_snapshot(in->slave, (SlaveSnapshot *)*state);
    return fmi2OK;
}

static fmi2Status native_SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    INNER(c);
    slave_restore(in->slave, (const SlaveSnapshot *)state, "fmi2SetFMUstate");
    return fmi2OK; /* a refusal is logged at error: the guard returns fmi2Error (as with pythonfmu) */
}

static fmi2Status native_FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    SlaveSnapshot *snap = (SlaveSnapshot *)*state;
    if (snap != NULL) snap->magic = 0;
    free(snap);
    *state = NULL;
    return fmi2OK;
}

static fmi2Status native_SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    *size = slave_serialized_size();
    return fmi2OK;
}

static fmi2Status native_SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    INNER(c);
    if (size != slave_serialized_size()) {
        slave_log(in->slave, HS_ERROR, "fmi2SerializeFMUstate: the buffer does not have the size given by "
                                       "fmi2SerializedFMUstateSize");
        return fmi2Error;
    }
    slave_serialize((const SlaveSnapshot *)state, (unsigned char *)bytes);
    return fmi2OK;
}

static fmi2Status native_DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                              fmi2FMUstate *state) {
    INNER(c);
    if (new_snapshot(in, "fmi2DeSerializeFMUstate: out of memory", state) != fmi2OK) return fmi2Error;
    slave_deserialize((const unsigned char *)bytes, size, (SlaveSnapshot *)*state);
    return fmi2OK;
}

/* ---- derivatives ------------------------------------------------------------------------------ */
static fmi2Status native_GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                                   size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                                   size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INNER(c);
#ifdef MODEL_DIRECTIONAL_DERIVATIVES
    {
        size_t i, j;
        if (slave_directional_derivative(in->slave, (const uint32_t *)vUnknown_ref, nUnknown,
                                         (const uint32_t *)vKnown_ref, nKnown, dvKnown, dvUnknown, &i, &j) == 0)
            return fmi2OK;
        slave_log(in->slave, HS_ERROR, "fmi2GetDirectionalDerivative: the unknowns must be outputs and the knowns "
                                       "inputs");
        return fmi2Error;
    }
#else
    return unsupported(in, "fmi2GetDirectionalDerivative");
#endif
}

/* ---- stepping ----------------------------------------------------------------------------------- */
static fmi2Status native_DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                                 fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    INNER(c);
    if (slave_do_step(in->slave, currentCommunicationPoint, communicationStepSize)) {
        in->last_successful_time = currentCommunicationPoint + communicationStepSize;
        return fmi2OK;
    }
    in->last_successful_time = currentCommunicationPoint;
    return fmi2Discard;
}

static fmi2Status native_GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    INNER(c);
    if (s != fmi2LastSuccessfulTime) return unsupported(in, "fmi2GetRealStatus for this status kind");
    *value = in->last_successful_time;
    return fmi2OK;
}

static fmi2Status native_GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    INNER(c);
    if (s != fmi2Terminated) return unsupported(in, "fmi2GetBooleanStatus for this status kind");
    *value = fmi2False; /* the model never asks the master to end the simulation */
    return fmi2OK;
}

/* what the model does not provide: the message cppfmu gives */
#define UNSUPPORTED(Fn, ...)                                                                   \
    static fmi2Status native_##Fn(fmi2Component c, __VA_ARGS__) {                               \
        return unsupported((Inner *)c, "fmi2" #Fn);                                            \
    }
UNSUPPORTED(SetRealInputDerivatives, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
            const fmi2Real value[])
UNSUPPORTED(GetRealOutputDerivatives, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
            fmi2Real value[])
UNSUPPORTED(GetStatus, const fmi2StatusKind s, fmi2Status *value)
UNSUPPORTED(GetIntegerStatus, const fmi2StatusKind s, fmi2Integer *value)
UNSUPPORTED(GetStringStatus, const fmi2StatusKind s, fmi2String *value)
static fmi2Status native_CancelStep(fmi2Component c) { return unsupported((Inner *)c, "fmi2CancelStep"); }

#define NATIVE_OF(f, mask) native_##f,
static const Fmi2Api native = {FMI2_FUNCTIONS(NATIVE_OF)};

int backend_load(Fmi2Api *api, char *err, size_t errlen, char *warn, size_t warnlen) {
    *api = native;
    return 1;
}

/* a C model reads no resources */
int backend_resources_ok(const char *uri, char *why, size_t whylen) {
    return 1;
}

#endif /* FMI_VERSION == 2 */
