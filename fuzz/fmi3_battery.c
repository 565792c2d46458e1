/*
 * fmi3_battery.c - the FMI 3.0 cases of the battery of fuzz/fmi_battery.c: the calls that differ between the
 * versions, in every state, on FMU states and serialized states, and on several instances.
 */
#include "fmi3_engine.h"

#include <math.h>

int h_instantiate_default(int k, int logging) { return h_instantiate(k, 0, 0, 0, 0, 0, 0, 0, 0, 0, logging); }

int h_init(int k, int tol_def, double tol, double start, int stop_def, double stop) {
    return h_setup(k, tol_def, tol, start, stop_def, stop);
}

void battery_call(int f, int si, const uint32_t *vr) {
    double x[2] = {1.0, 2.0};
    switch (f) {
    case 0: h_setup(0, 1, 1e-6, 0.0, 1, 1.0); break;
    case 1: h_simple(0, F_EXIT); break;
    case 2: h_simple(0, F_TERMINATE); break;
    case 3: h_simple(0, F_RESET); break;
    case 4: case 5: case 6: case 7: case 8: case 9: case 10: case 11: case 12: case 13:
        battery_main_call(f - 4, vr);
        break;
    case 14: h_do_step(0, 0.0, 1e-3, 0, 0); break;
    case 15: h_do_step(0, 0.0, 1e-3, 1, 1 + (int)(si % 4)); break;
    case 16: h_simple(0, F_ENTER_EVENT); break;
    case 17: h_simple(0, F_ENTER_STEP); break;
    case 18: h_update_discrete(0, 0); break;
    case 19: h_simple(0, F_EVALUATE_DISCRETE); break;
    case 20: h_simple(0, F_ENTER_CONF); break;
    case 21: h_simple(0, F_EXIT_CONF); break;
    case 22: h_derivatives(0, 0, 2, vr, 1, 1.0, 0, 0); break;
    case 23: h_derivatives(0, 1, 2, vr, 1, 1.0, 0, 0); break;
    case 24: h_derivatives(0, 2, 1, vr, 1, 0.0, 0, 0); break;
    case 25: case 26: battery_main_call(f - 15, vr); break;
    case 27: h_get(0, T_REAL, 1, vr, 0, 0, 1); h_set(0, T_REAL, 2, vr, x, 0, 0, -1); break;
    case 28: case 29: battery_main_call(f - 16, vr); break;
    case 30: h_debug(0, 1, 3); break;
    case 31: h_debug(0, 1, 4); break;
    case 32: h_other(0, VT_F32 + si, 0, 1, vr, 0); h_other(0, VT_U64 - si, 1, 1, vr, 0); break;
    case 33: h_other(0, VT_BIN, si & 1, 1, vr, 0); h_other(0, VT_CLOCK, 1, 1, vr, 0); break;
    case 34: h_other(0, VT_I8 + si, 1, 1, vr, 1); break;
    case 35: case 36: case 37: {
        int w;
        for (w = (f - 35) * 8; w < (f - 34) * 8; w++) {
            if (!g_slot[0].live) break;
            h_unsupported(0, w);
            if (g_slot[0].state == ST_ERR && battery_state(si) != ST_ERR) bring_up(0, battery_state(si));
        }
        break;
    }
    case 38: h_derivatives(0, 0, 2, vr, 1, 1.0, 1, 0); h_derivatives(0, 0, 2, vr, 1, NAN, 0, 1); break;
    default: h_version(); break;
    }
}

void battery_blobs(void) {
    int m;
    size_t i;
    for (m = 0; m <= 13; m++) {
        unsigned arg;
        for (arg = 0; arg < (m == 13 || m == 5 ? 4u : 1u); arg++) {
            if (!g_slot[0].live && (!bring_up(0, ST_STEP) || !h_get_state(0, 0, 0))) break;
            h_deserialize(0, 0, m, m == 5 ? 1u << arg : 3 + arg, m == 5 ? 0x00 : 0x40,
                          (const uint8_t *)"garbage bytes", 13);
            if (g_slot[0].live && g_slot[0].state == ST_ERR && g_state[0].used) h_set_state(0, 0, 0);
            for (i = 1; i < NSTATES; i++)
                if (g_state[i].used && g_slot[0].live) {
                    h_set_state(0, (int)i, 0);
                    if (g_slot[0].live) h_free_state(0, (int)i, 0);
                }
        }
        if (!g_slot[0].live) bring_up(0, ST_STEP), h_get_state(0, 0, 0);
    }
    battery_serialize_cases();
}

/* Several instances side by side, a state of one used with another, frees in every order. */
void battery_instances(void) {
    int k;
    battery_side_by_side(1);
    /* a state of one instance set into another */
    bring_up(0, ST_STEP);
    bring_up(1, ST_INST);
    h_do_step(0, 0.0, 1e-3, 0, 0);
    h_get_state(0, 2, 0);
    h_set_state(1, 2, 0);
    h_do_step(1, 1e-3, 1e-3, 0, 0);
    end_sequence();
    /* instantiate variants */
    for (k = 1; k <= 4; k++) {
        if (h_instantiate(0, k, 0, 0, 0, 0, 0, 0, 0, 0, 0) && h_setup(0, 0, 0.0, 0.0, 0, 0.0)) h_simple(0, F_EXIT);
        h_free_instance(0);
    }
    for (k = 1; k <= 3; k++) { /* no, a file as, or a non-UTF-8 resource path */
        if (h_instantiate(0, 0, 0, 0, k, 0, 0, 0, 0, 0, 0) && h_setup(0, 0, 0.0, 0.0, 0, 0.0)) h_simple(0, F_EXIT);
        h_free_instance(0);
    }
    for (k = 1; k <= 3; k++) h_instantiate(0, 0, 0, k, 0, 0, 0, 0, 0, 0, 0);
    h_instantiate(0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0); /* model exchange */
    h_instantiate(0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0); /* scheduled execution */
    h_instantiate(0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0); /* eventModeUsed */
    h_instantiate(0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0); /* earlyReturnAllowed */
    if (g_slot[0].live) bring_up(0, ST_STEP), h_do_step(0, 0.0, 1e-3, 0, 0);
    h_instantiate(0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0); /* requiredIntermediateVariables, no callback */
    h_free_instance(0);
    if (h_instantiate(0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1)) { /* no logger: errors stay silent, no crash */
        h_setup(0, 0, 0.0, 0.0, 0, 0.0);
        h_simple(0, F_EXIT);
        h_do_step(0, 0.0, 1e-3, 0, 0);
        h_do_step(0, 0.0, -1.0, 0, 0);
        h_simple(0, F_RESET);
    }
    end_sequence();
    battery_bad();
}

