/*
 * fmi2_engine.h - what fmi2_engine.c (the FMI 2.0 API table, oracle and calls) gives fmi2_battery.c (its
 * cases of the battery): the oracle's states and functions, and the calls only FMI 2.0 has.
 */
#ifndef FMI2_ENGINE_H
#define FMI2_ENGINE_H

#include "fmi_host.h"
#include "fmi2Functions.h"

enum { ST_SC = 4, ST_SF = 8 }; /* stepComplete, stepFailed (the others: fmi_host.h) */
#define ST_LIVE (ST_INST | ST_INIT | ST_SC | ST_SF | ST_TERM | ST_ERR)

/* The FMI 2.0 functions the host drives: the guard's list, FMI2_FUNCTIONS(X) with X(name, mask) (fmi2_api.h),
 * its masks here in the oracle's states (S_* and M_* as the guard names them); the guard answers the functions
 * of FMI2_HOST_FUNCTIONS itself. */
enum { S_INSTANTIATED = ST_INST, S_INIT = ST_INIT, S_STEP_COMPLETE = ST_SC, S_STEP_FAILED = ST_SF,
       S_STEP_IN_PROGRESS = 0, S_FATAL = ST_FATAL, M_RESET = ST_LIVE, M_SET = ST_INST | ST_INIT | ST_SC,
       M_GET = ST_INIT | ST_SC | ST_SF | ST_TERM | ST_ERR, M_STATUS = ST_SC | ST_SF | ST_TERM };
#include "fmi2_api.h"
#define FMI2_HOST_FUNCTIONS(X) X(GetTypesPlatform, 0) X(GetVersion, 0) X(SetDebugLogging, M_RESET)

enum {
    F_SETUP = F_HOST_N, F_ENTER, F_GET_R, F_GET_I, F_GET_B, F_GET_S, F_SET_R, F_SET_I, F_SET_B, F_SET_S,
    F_DIR_DER, F_SET_IN_DER, F_GET_OUT_DER, F_CANCEL, F_STATUS, F_STATUS_R, F_STATUS_I, F_STATUS_B, F_STATUS_S,
    F_N
};

int h_instantiate(int k, int name_mode, int type, int guid_mode, int res_mode, int cb_mode,
                  int visible, int logging);
int h_status(int k, int which, int kind, int null_val);
int h_derivatives(int k, int which, size_t n, const fmi2ValueReference *vrs, fmi2Integer order,
                  double value, int null_arr);

#endif
