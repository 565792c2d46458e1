/*
 * fmi2_api.h - the FMI 2.0 functions the shell (fmi2guard.c) forwards to its backend, once, and what a
 * backend provides: pythonfmu's library (fmi2_pythonfmu.c) or the native C model (fmus/native/src/
 * fmi2_native.c).
 *
 * FMI2_FUNCTIONS(X) calls X(name, mask) for each, mask being the states in which the call is allowed
 * (the state bits S_* and the masks M_* of fmi2guard.c; the table is at the top of that file).
 */
#ifndef FMI2_API_H
#define FMI2_API_H

#include <stddef.h>

#include "fmi2Functions.h"

#define FMI2_FUNCTIONS(X)                                                                                  \
    X(Instantiate, 0) X(FreeInstance, M_RESET | S_FATAL) X(SetupExperiment, S_INSTANTIATED)                \
    X(EnterInitializationMode, S_INSTANTIATED) X(ExitInitializationMode, S_INIT)                           \
    X(Terminate, S_STEP_COMPLETE | S_STEP_FAILED) X(Reset, M_RESET)                                        \
    X(GetReal, M_GET) X(GetInteger, M_GET) X(GetBoolean, M_GET) X(GetString, M_GET)                        \
    X(SetReal, M_SET) X(SetInteger, M_SET) X(SetBoolean, M_SET) X(SetString, M_SET)                        \
    X(GetFMUstate, M_RESET) X(SetFMUstate, M_RESET) X(FreeFMUstate, M_RESET)                               \
    X(SerializedFMUstateSize, M_RESET) X(SerializeFMUstate, M_RESET) X(DeSerializeFMUstate, M_RESET)       \
    X(GetDirectionalDerivative, M_GET) X(SetRealInputDerivatives, M_SET) X(GetRealOutputDerivatives,       \
    M_GET & ~S_INIT) X(DoStep, S_STEP_COMPLETE) X(CancelStep, S_STEP_IN_PROGRESS)                          \
    X(GetStatus, M_STATUS) X(GetRealStatus, M_STATUS) X(GetIntegerStatus, M_STATUS)                        \
    X(GetBooleanStatus, M_STATUS) X(GetStringStatus, M_STATUS)

/* the backend's functions, with the FMI 2.0 signatures */
#define FMI2_API_FIELD(f, mask) fmi2##f##TYPE *f;
typedef struct {
    FMI2_FUNCTIONS(FMI2_API_FIELD)
} Fmi2Api;
#undef FMI2_API_FIELD

/* ---- provided by the backend -------------------------------------------------------------------- */
/* what the backend is, in messages ("the pythonfmu library (X_pythonfmu.so)"), and why no status is
 * pending ("pythonfmu steps synchronously") */
extern const char *const backend_what;
extern const char *const backend_sync_note;
/* fills api on the first call; 1 on success, else 0 with a message in err.  warn gets what the host
 * should know though the load succeeded */
int backend_load(Fmi2Api *api, char *err, size_t errlen, char *warn, size_t warnlen);
/* 1 if fmuResourceLocation is what the backend needs, else 0 with the reason in why */
int backend_resources_ok(const char *uri, char *why, size_t whylen);

#endif
