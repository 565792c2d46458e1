/*
 * fmi3_engine.h - what fmi3_engine.c (the FMI 3.0 API table, oracle and calls) gives fmi3_battery.c (its
 * cases of the battery): the oracle's states and functions, and the calls only FMI 3.0 has.
 */
#ifndef FMI3_ENGINE_H
#define FMI3_ENGINE_H

#include "fmi_host.h"
#include "fmi3FunctionTypes.h"

enum { VT_F32 = T_MAIN, VT_I8, VT_U8, VT_I16, VT_U16, VT_U32, VT_I64, VT_U64, VT_BIN, VT_CLOCK, VT_N };

enum { ST_EVENT = 4, ST_STEP = 8 }; /* eventMode, stepMode (the others: fmi_host.h) */
#define ST_LIVE (ST_INST | ST_INIT | ST_EVENT | ST_STEP | ST_TERM | ST_ERR)

enum {
    F_ENTER_INIT = F_HOST_N, F_ENTER_EVENT, F_ENTER_STEP, F_UPDATE_DISCRETE, F_EVALUATE_DISCRETE, F_ENTER_CONF,
    F_EXIT_CONF, F_GET, F_SET, F_GET_OTHER, F_SET_OTHER, F_DIR_DER, F_ADJ_DER, F_OUT_DER, F_DEPENDENCIES,
    F_CLOCKS, F_ME, F_SE, F_N
};

int h_instantiate(int k, int name_mode, int kind, int token_mode, int res_mode, int cb_mode, int event_mode,
                  int early_return, int n_required, int visible, int logging);
int h_update_discrete(int k, int null_arg);
int h_other(int k, int type, int set, size_t n, const fmi3ValueReference *vrs, int null_arr);
int h_derivatives(int k, int which, size_t n, const fmi3ValueReference *vrs, int32_t order, double value,
                  int null_arr, int count_delta);
void h_unsupported(int k, int which);

#endif
