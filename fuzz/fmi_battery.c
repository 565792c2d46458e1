/*
 * fmi_battery.c - the deterministic battery of the sanitizer harness and the instantiate/free cycles, for
 * both FMI versions (fmi_host.h): every function in every state, every variable with every hostile value,
 * odd step sizes and times, FMU states and every mutation of a serialized state.  Where the versions call
 * different functions the engine does (battery_call, battery_blobs, battery_instances).
 */
#include "fmi_host.h"

#include <float.h>
#include <math.h>

/* one value of a main type, the hostile value sel of each list (v: NULL for a variable of none) */
static int h_set_one(int k, int type, uint32_t vr, const EVar *v, unsigned sel) {
    static const uint8_t zero[8] = {0};
    double x = host_real_value(sel, v, zero);
    int32_t iv = host_int_value(sel, v, zero);
    int bv;
    const char *sv = host_string_value(sel, v);
    const void *const values[4] = {&x, &iv, &bv, &sv};
    host_put_bool(&bv, 0, R.bool_of(sel));
    return h_set(k, type, 1, &vr, values[type], 0, 0, 0);
}

/* The calls both versions have, in battery_call: g 0-3 get, 4-7 set the main types; 8 an FMU state got, set
 * and freed, 9 serialized and deserialized; 10 debug logging; 11 NULL arrays; 12 NULL and 13 foreign states. */
void battery_main_call(int g, const uint32_t *vr) {
    double x[2] = {1.0, 2.0};
    int32_t iv[1] = {1};
    int bv[1];
    const char *sv[1] = {"s"};
    const void *const values[4] = {x, iv, bv, sv};
    host_put_bool(bv, 0, 1);
    if (g < 4) h_get(0, g, 2, vr, 0, 0, 0);
    else if (g < 8) h_set(0, g - 4, g == 4 ? 2 : 1, vr, values[g - 4], 0, 0, 0);
    else if (g == 8) h_get_state(0, 0, 0), h_set_state(0, 0, 0), h_free_state(0, 0, 0);
    else if (g == 9) h_get_state(0, 0, 0), h_serialize(0, 0, 0, 0), h_deserialize(0, 0, 0, 0, 0, NULL, 0);
    else if (g == 10) h_debug(0, 1, 1), h_debug(0, 0, 2);
    else if (g == 11) h_get(0, T_REAL, 1, vr, 1, 0, 0), h_set(0, T_REAL, 1, vr, x, 0, 1, 0);
    else if (g == 12) h_get_state(0, 0, 1), h_set_state(0, 0, 1), h_free_state(0, 0, 1);
    else h_free_state(0, 0, 2), h_set_state(0, 1, 2), h_free_state(0, 1, 3);
}

int battery_state(int si) {
    const int states[5] = {ST_INST, ST_INIT, R.step, ST_TERM, ST_ERR};
    return states[si];
}

int bring_up(int k, int to) {
    if (!h_instantiate_default(k, 1)) host_die("battery: %s failed", fn_name(F_INSTANTIATE));
    if (to == ST_INST) return 1;
    if (!h_init(k, 0, 0.0, 0.0, 0, 0.0)) return 0;
    if (to == ST_INIT) return 1;
    if (!h_simple(k, F_EXIT)) return 0;
    if (to == R.step) return 1;
    if (to == ST_TERM) {
        if (!h_do_step(k, 0.0, 1e-3, 0, 0)) return 0;
        return h_simple(k, F_TERMINATE);
    }
    if (to == ST_ERR) {
        h_set_one(k, T_REAL, 0xFFFFFFF0u, NULL, 0); /* 0.0 to no variable */
        return g_slot[k].state == ST_ERR;
    }
    return 1;
}

/* Every function in every state, with valid and invalid arguments. */
static void battery_calls_in_states(void) {
    int si, f;
    for (si = 0; si < 5; si++)
        for (f = 0; f < R.battery_calls; f++) {
            uint32_t vr[2];
            int t = f % T_MAIN;
            if (!bring_up(0, battery_state(si))) continue;
            vr[0] = M.n_by_type[t] ? M.vars[M.by_type[t][0]].vr : 0;
            vr[1] = M.n_by_type[t] > 1 ? M.vars[M.by_type[t][1]].vr : vr[0];
            battery_call(f, si, vr);
            end_sequence();
        }
}

/* Every variable set to every interesting value in every state where it may or may not be set. */
static void battery_values(void) {
    int si, vi;
    unsigned sel;
    for (si = 0; si < 3; si++) /* battery_state: instantiated, initializationMode, stepping */
        for (vi = 0; vi < M.nvars; vi++) {
            const EVar *v = &M.vars[vi];
            unsigned nsel = v->type == T_REAL ? 33 : v->type == T_INTEGER ? 10
                          : v->type == T_BOOLEAN ? (unsigned)R.bool_values : 8;
            if (v->type >= T_MAIN) continue;
            if (!bring_up(0, battery_state(si))) continue;
            for (sel = 0; sel < nsel; sel++) {
                if (g_slot[0].state == ST_ERR && !h_simple(0, F_RESET)) break;
                if (g_slot[0].state != battery_state(si) && !bring_up(0, battery_state(si))) break;
                h_set_one(0, v->type, v->vr, v, sel);
                if (g_slot[0].live && (g_slot[0].state & (ST_INIT | R.step))) h_get(0, v->type, 1, &v->vr, 0, 0, 0);
                if (g_slot[0].live && g_slot[0].state == R.step) h_do_step(0, g_slot[0].t_next, 1e-3, 0, 0);
            }
            end_sequence();
        }
}

/* Odd step sizes and times, and the stop time. */
static void battery_steps(void) {
    static const double hs[] = {0.0, -0.0, -1e-3, 1e-300, 5e-324, DBL_MIN, 1e-9, 1e-3, 1.0, 1e3, 1e300,
                                INFINITY, -INFINITY, NAN};
    static const double ts[] = {0.0, -1.0, 1e300, -1e300, NAN, INFINITY, 5e-324};
    size_t i, j;
    for (i = 0; i < sizeof hs / sizeof hs[0]; i++)
        for (j = 0; j < sizeof ts / sizeof ts[0]; j++) {
            if (!bring_up(0, R.step)) continue;
            h_do_step(0, ts[j], hs[i], (int)(i & 1), 0);
            if (g_slot[0].live && g_slot[0].state == R.step) h_do_step(0, g_slot[0].t_next, hs[i], 0, 0);
            end_sequence();
        }
    /* stop time: up to it, then past it */
    if (bring_up(0, ST_INST) && h_init(0, 0, 0.0, 0.0, 1, 0.0025) && h_simple(0, F_EXIT)) {
        h_do_step(0, 0.0, 1e-3, 0, 0);
        h_do_step(0, 1e-3, 1e-3, 0, 0);
        h_do_step(0, 2e-3, 1e-3, 0, 0);
    }
    end_sequence();
    for (i = 0; i < (size_t)R.setup_cases; i++) { /* bad fmi2SetupExperiment / fmi3EnterInitializationMode */
        /* tolerance defined, tolerance, start, stop defined, stop */
        static const double bad[5][5] = {{0, 0.0, NAN, 0, 0.0}, {1, INFINITY, 0.0, 0, 0.0}, {0, 0.0, 1.0, 1, 0.5},
                                         {0, 0.0, 0.0, 1, NAN}, {0, 0.0, -INFINITY, 1, 1.0}};
        if (bring_up(0, ST_INST)) h_setup(0, (int)bad[i][0], bad[i][1], bad[i][2], (int)bad[i][3], bad[i][4]);
        end_sequence();
    }
}

/* FMU states: every mutation of a serialized state (battery_blobs), every byte changed once. */
static void battery_states(void) {
    int st;
    size_t i, n;
    if (!M.can_get_set) return;
    for (st = 0; st < 5; st++) {
        if (!bring_up(0, battery_state(st))) continue;
        if (!h_get_state(0, 0, 0)) {
            end_sequence();
            continue;
        }
        if (g_slot[0].state != ST_ERR) h_do_step(0, 0.0, 1e-3, 0, 0);
        h_set_state(0, 0, 0);
        h_get_state(0, 0, 0); /* overwrite */
        if (M.can_serialize && h_serialize(0, 0, 0, 0)) battery_blobs();
        end_sequence();
    }
    /* every byte of a serialized state changed, and every truncation */
    if (!M.can_serialize || !bring_up(0, R.step) || !h_get_state(0, 0, 0) || !h_serialize(0, 0, 0, 0)) {
        end_sequence();
        return;
    }
    n = g_blob[0].n;
    for (i = 0; i < n && g_slot[0].live; i++) {
        h_deserialize(0, 0, 2, (unsigned)i, 0x01, NULL, 0);
        h_deserialize(0, 0, 1, (unsigned)i, 0, NULL, 0);
        for (st = 1; st < NSTATES; st++)
            if (g_state[st].used) h_free_state(0, st, 0);
        if (g_slot[0].state == ST_ERR) h_set_state(0, 0, 0);
    }
    end_sequence();
}

/* The serialized state of state 0 into buffers too small, too large or NULL, of NULL and foreign states, and
 * the size asked with NULL arguments, twice (the end of battery_blobs). */
void battery_serialize_cases(void) {
    int i;
    for (i = 0; g_slot[0].live && i < 2; i++) {
        h_serialize(0, 0, 1, -1 - i);
        h_serialize(0, 0, 1, 7);
        h_serialize(0, 0, 1, 1 << 20); /* pythonfmu copied this much out of a 100-byte state */
        h_serialize(0, 0, 1, TINY + 8);
        h_serialize(0, 0, 1, BAD_STATE);
        h_serialize(0, 0, 1, BAD_STATE + 1);
        if (R.null_buf) h_serialize(0, 0, 1, NULL_BUF), h_ser_size(0, 0, 1, NULL);
        h_ser_size(0, 0, 2, NULL);
        h_ser_size(0, 0, 3, NULL);
        h_get_state(0, 1, 2);
        h_set_state(0, 0, 0); /* nothing if state 0 went with a failed overwrite */
    }
}

/* Several instances side by side, a state of one used with another, frees in every order (a battery_instances
 * begins with it); the second instance steps at its next time (NaN after the state) or at 0 (t_zero). */
void battery_side_by_side(int t_zero) {
    int k;
    for (k = 0; k < NSLOTS; k++) bring_up(k, R.step);
    h_get_state(0, 0, 0);
    h_get_state(1, 1, 0);
    h_free_instance(1); /* with a state held: the FMU frees it */
    h_do_step(0, 0.0, 1e-3, 0, 0);
    h_do_step(2, 0.0, 1e-3, 0, 0);
    h_free_instance(0);
    bring_up(0, ST_INIT);
    h_free_instance(2);
    end_sequence();
    /* a state overwritten by another instance becomes that instance's: it outlives its first owner */
    bring_up(0, R.step);
    bring_up(2, R.step);
    h_get_state(0, 0, 0);
    h_get_state(2, 0, 0);
    h_free_instance(0);
    h_set_state(2, 0, 0);
    h_do_step(2, t_zero ? 0.0 : g_slot[2].t_next, 1e-3, 0, 0);
    end_sequence();
}

/* NULL and foreign instances (a battery_instances ends with it) */
void battery_bad(void) {
    int k;
    for (k = 0; k < R.bad_calls; k++) h_bad(k % 3, k);
    for (k = 0; k < 3 * R.bad_calls; k++) h_bad(k % 3, k / 3);
    h_version();
    end_sequence();
}

void engine_battery(void) {
    host_trace_reset();
    battery_calls_in_states();
    battery_values();
    battery_steps();
    battery_states();
    battery_instances();
}

/* ================================================================ leak per instantiate/free cycle */
/* The soak's cycle: instantiate, initialize, 10 steps, get the Reals / Float64s, (FMI 3.0: an FMU state
 * got and left to the FMU's free instance), terminate, free. */
void battery_cycle(void) {
    int i;
    uint32_t vr[MAXN];
    size_t n = 0;
    if (!bring_up(0, R.step)) host_die("cycle: initialization failed");
    for (i = 0; i < 10; i++) h_do_step(0, i * 1e-3, 1e-3, 0, 0);
    for (i = 0; i < M.n_by_type[T_REAL] && n < MAXN; i++) vr[n++] = M.vars[M.by_type[T_REAL][i]].vr;
    if (n) h_get(0, T_REAL, n, vr, 0, 0, 0);
    if (R.cycle_state && M.can_get_set) h_get_state(0, 0, 0);
    h_simple(0, F_TERMINATE);
    end_sequence();
}
