/*
 * fmi2_battery.c - the FMI 2.0 cases of the battery of fuzz/fmi_battery.c: the calls that differ between the
 * versions, in every state, on FMU states and serialized states, and on several instances.
 */
#include "fmi2_engine.h"

int h_instantiate_default(int k, int logging) {
    return h_instantiate(k, 0, fmi2CoSimulation, 0, 0, 0, 0, logging);
}

int h_init(int k, int tol_def, double tol, double start, int stop_def, double stop) {
    return h_setup(k, tol_def, tol, start, stop_def, stop) && h_simple(k, F_ENTER);
}

static void initialize(int k) {
    if (h_init(k, 0, 0.0, 0.0, 0, 0.0) && h_simple(k, F_EXIT)) h_do_step(k, 0.0, 1e-3, 0, 0);
}

void battery_call(int f, int si, const uint32_t *vr) {
    (void)si;
    if ((f >= 5 && f <= 14) || (f >= 25 && f <= 28)) {
        battery_main_call(f < 25 ? f - 5 : f - 15, vr);
        return;
    }
    switch (f) {
    case 0: h_setup(0, 1, 1e-6, 0.0, 1, 1.0); break;
    case 1: h_simple(0, F_ENTER); break;
    case 2: h_simple(0, F_EXIT); break;
    case 3: h_simple(0, F_TERMINATE); break;
    case 4: h_simple(0, F_RESET); break;
    case 15: h_do_step(0, 0.0, 1e-3, 0, 0); break;
    case 16: h_simple(0, F_CANCEL); break;
    case 17: case 18: case 19: case 20: case 21:
        h_status(0, f - 17, fmi2LastSuccessfulTime, 0);
        h_status(0, f - 17, fmi2Terminated, 0);
        h_status(0, f - 17, fmi2DoStepStatus, f == 21);
        break;
    case 22: h_derivatives(0, 0, 1, vr, 1, 1.0, 0); break;
    case 23: h_derivatives(0, 1, 1, vr, 1, 1.0, 0); break;
    case 24: h_derivatives(0, 2, 1, vr, 1, 0.0, 0); break;
    default: h_version(); break;
    }
}

void battery_blobs(void) {
    int m;
    size_t i;
    for (m = 0; m <= 12; m++) {
        h_deserialize(0, 0, m, 3, 0x40, (const uint8_t *)"garbage bytes", 13);
        if (g_slot[0].state == ST_ERR) h_set_state(0, 0, 0);
        for (i = 1; i < NSTATES; i++)
            if (g_state[i].used) {
                if (!g_state[i].tainted) h_set_state(0, (int)i, 0);
                if (g_slot[0].live) h_free_state(0, (int)i, 0);
            }
        if (!g_slot[0].live) break;
    }
    battery_serialize_cases();
}

/* Several instances side by side, a state of one used with another, frees in every order. */
void battery_instances(void) {
    int k;
    battery_side_by_side(0);
    /* instantiate variants */
    for (k = 1; k <= 4; k++) {
        if (h_instantiate(0, k, fmi2CoSimulation, 0, 0, 0, 0, 0)) initialize(0);
        h_free_instance(0);
    }
    for (k = 1; k <= 3; k++) { /* no, an odd or a non-UTF-8 resource location */
        if (h_instantiate(0, 0, fmi2CoSimulation, 0, k, 0, 0, 0)) initialize(0);
        h_free_instance(0);
    }
    h_instantiate(0, 0, fmi2ModelExchange, 0, 0, 0, 0, 0);
    for (k = 1; k <= 3; k++) h_instantiate(0, 0, fmi2CoSimulation, k, 0, 0, 0, 0);
    for (k = 1; k <= 3; k++) {
        if (h_instantiate(0, 0, fmi2CoSimulation, 0, 0, k, 1, 1)) {
            h_setup(0, 0, 0.0, 0.0, 0, 0.0);
            h_simple(0, F_ENTER);
            h_simple(0, F_EXIT);
            h_do_step(0, 0.0, 1e-3, 0, 0);
            h_do_step(0, 0.0, -1.0, 0, 0); /* an error with no logger / no memory functions */
        }
        h_free_instance(0);
    }
    end_sequence();
    battery_bad();
}

