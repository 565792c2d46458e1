/*
 * fmi_host_calls.c - what the FMI 2.0 and FMI 3.0 hosts do alike (fmi_host.h): the instances, FMU states
 * and serialized states the host holds, the calls on them with their bookkeeping, the values set last,
 * the end of a sequence and the byte decoder of the fuzz input.  The engines (fmi2_engine.c,
 * fmi3_engine.c) give the FMU's functions, the oracle (check) and the rules where the versions differ (R).
 */
#define _GNU_SOURCE
#include "fmi_host.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

Slot g_slot[NSLOTS];
HState g_state[NSTATES];
Blob g_blob[NBLOBS];

/* ================================================================ the oracle */
int host_any_fatal;

static const char *st_name(int s) {
    switch (s) {
    case ST_INST: return "instantiated";
    case ST_INIT: return "initializationMode";
    case 4: return R.st4;
    case 8: return R.st8;
    case ST_TERM: return "terminated";
    case ST_ERR: return "error";
    case ST_FATAL: return "fatal";
    default: return "?";
    }
}

void begin(Slot *s) {
    s->msgs = 0;
    s->worst_msg = -1;
}

/* FMI 2.0 section 2.1.3 and FMI 3.0 section 2.2.3 (statuses), the state machines (FN.mask) and the
 * contract (docs/robustness.md) */
int check(Slot *s, int f, int st, int expect_error, const char *what) {
    int allowed = (s->state & FN[f].mask) != 0;
    host_calls++;
    if (st >= 0 && st <= 4) host_by_status[st]++;
    host_trace("%s -> %s [%s]", what, status_name(st), st_name(s->state));
    if (st < 0 || st > 4) host_die("%s returned the invalid status %d (%s)", what, st, status_name(st));
    if (st == 2 && !FN[f].discard_ok)
        host_die("%s returned fmi2Discard, which FMI 2.0 allows only for fmi2DoStep, the setters and "
                 "fmi2GetXXXStatus", what);
    if (!allowed && st != 3)
        host_die("%s in state %s returned %s; a call the state machine does not allow must return %s%s", what,
                 st_name(s->state), status_name(st), status_name(3), R.sm_ref);
    if (allowed && expect_error && st != 3 && st != 4)
        host_die("%s returned %s; invalid arguments must give %s", what, status_name(st), status_name(3));
    if (s->cbmode != 1) { /* the host gave a logger */
        if (st >= 2 && s->msgs == 0) host_die("%s returned %s without a logged message", what, status_name(st));
        if (st <= 1 && s->worst_msg >= 2)
            host_die("%s returned %s but logged a message of status %s", what, status_name(st),
                     status_name(s->worst_msg));
    }
    if (st == 4) {
        s->state = ST_FATAL;
        host_any_fatal = 1;
        return 0;
    }
    if (st == 3 && s->state != ST_FATAL) s->state = ST_ERR;
    if (st == 2 && allowed && f == F_DO_STEP && R.discard_state) s->state = R.discard_state;
    return allowed && st <= 1; /* fmi3Discard: "the FMU is in the same state as before the call" */
}

/* May v be set in the oracle state?  0: no (fmi2Error / fmi3Error), 1: yes, 2: not judged */
static int may_set(const EVar *v, int state) {
    if (v->variability == VA_CONSTANT || v->causality == CA_INDEPENDENT) return 0;
    if (v->causality == CA_STRUCTURAL) return 2; /* configuration mode: not driven */
    if (state == ST_INST) return v->causality == CA_INPUT || v->initial == IN_EXACT || v->initial == IN_APPROX;
    if (state == ST_INIT) return v->causality == CA_INPUT || v->initial == IN_EXACT;
    if (state == R.step || state == R.event)
        return v->causality == CA_INPUT || (v->causality == CA_PARAMETER && v->variability == VA_TUNABLE);
    return 0;
}

/* Calls on a NULL or foreign instance: fmi2Error / fmi3Error (or nothing for FreeInstance), no crash. */
void h_bad(int which, int fn) {
    static uint64_t zeros[64];
    void *c, *st = NULL;
    int r, j;
    if (!M.foreign) which = 0; /* foreign pointers only where the FMU promises to recognise them */
    c = which == 0 ? NULL : zeros;
    for (j = 0; which == 2 && j < NSTATES; j++)
        if (g_state[j].used) c = g_state[j].s; /* a state is not an instance */
    r = api_bad(c, fn % R.bad_calls, &st);
    host_calls++;
    host_trace("call %d on a %s %s -> %s", fn % R.bad_calls, which == 0 ? "NULL" : "foreign", R.instance,
               status_name(r));
    if (r != 3) host_die("a call on a NULL or foreign %s returned %s, not %s", R.instance, status_name(r),
                         status_name(3));
    if (st != NULL) host_die("%s on a NULL or foreign %s returned a state", fn_name(F_GET_STATE), R.instance);
}

/* ================================================================ instances */
const char *host_new_instance(int k, int name_mode, int cb_mode, char *name, size_t cap) {
    static int counter;
    Slot *s = &g_slot[k];
    if (s->live) h_free_instance(k);
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "inst%d_%d", k, ++counter);
    snprintf(name, cap, "%s", s->name);
    if (name_mode == 4) snprintf(name, cap, "%s\xff\xc0", s->name);
    if (name_mode == 3) {
        memset(name, 'n', cap - 1);
        name[cap - 1] = '\0';
        memcpy(name, s->name, strlen(s->name));
        name[8] = '%';
    }
    s->cbmode = cb_mode;
    begin(s);
    s->state = ST_INST;
    return name_mode == 1 ? NULL : name_mode == 2 ? "" : name;
}

int host_instance_up(int k, void *c, int name_mode) {
    Slot *s = &g_slot[k];
    if (c == NULL) return 0;
    if (name_mode >= 3) s->name[0] = '\0'; /* long or odd names: the logger does not compare them */
    s->c = c;
    s->live = 1;
    s->known = host_known_new(M.nvars);
    s->t_next = 0.0;
    return 1;
}

static void forget_state(HState *h) {
    host_known_free(h->snap, M.nvars);
    memset(h, 0, sizeof *h);
}

static void forget_blob(Blob *b) {
    free(b->d);
    host_known_free(b->snap, M.nvars);
    memset(b, 0, sizeof *b);
}

void h_free_instance(int k) {
    Slot *s = &g_slot[k];
    int j;
    if (!s->live) return;
    begin(s);
    api_free_instance(s->c);
    host_calls++;
    host_trace("%s(slot %d) [%s]", fn_name(F_FREE), k, st_name(s->state));
    /* fmi2FreeInstance / fmi3FreeInstance free all the memory the FMU's functions allocated (FMI 2.0
     * section 2.1.5, FMI 3.0 section 2.3.1), so the FMU states the host did not free are gone as well */
    for (j = 0; j < NSTATES; j++)
        if (g_state[j].used && g_state[j].owner == k) forget_state(&g_state[j]);
    host_known_free(s->known, M.nvars);
    memset(s, 0, sizeof *s);
}

int h_debug(int k, int on, int ncat_mode) {
    Slot *s = &g_slot[k];
    const char *cats[4];
    size_t n = 0;
    int expect_error = 0;
    char what[96];
    if (!s->live) return 0;
    switch (ncat_mode % 5) {
    case 0: n = 0; break;
    case 1: cats[0] = M.ncat ? M.cats[0] : "logAll", n = 1; break;
    case 2: cats[0] = "noSuchCategory", cats[1] = M.ncat > 1 ? M.cats[1] : "logAll", n = 2; break;
    case 3: cats[0] = NULL, n = 1, expect_error = 1; break;
    default: n = 3, expect_error = 1; break; /* categories NULL with n = 3 */
    }
    snprintf(what, sizeof what, "%s(slot %d, %d, n %lu, mode %d)", fn_name(F_DEBUG), k, on, (unsigned long)n,
             ncat_mode % 5);
    begin(s);
    return check(s, F_DEBUG, api_set_debug(s->c, on, n, ncat_mode % 5 == 4 ? NULL : cats), expect_error, what);
}

/* FMI 2.0's fmi2SetupExperiment, FMI 3.0's fmi3EnterInitializationMode (R.setup_fn) */
int h_setup(int k, int tol_def, double tol, double start, int stop_def, double stop) {
    Slot *s = &g_slot[k];
    int expect_error, ok;
    char what[160];
    if (!s->live) return 0;
    expect_error = !isfinite(start) || (tol_def && !isfinite(tol)) || (stop_def && (!isfinite(stop) || stop < start));
    snprintf(what, sizeof what, "%s(slot %d, tol %d %g, start %g, stop %d %g)", fn_name(R.setup_fn), k, tol_def,
             tol, start, stop_def, stop);
    begin(s);
    ok = check(s, R.setup_fn, api_setup(s->c, tol_def, tol, start, stop_def, stop), expect_error, what);
    if (ok) {
        if (R.setup_state) s->state = R.setup_state;
        s->stop_defined = stop_def;
        s->stop = stop;
        s->t_next = start;
        s->time = start;
        s->time_known = 1;
    }
    return ok;
}

/* the calls of one instance argument (api_simple); the engine's own transitions are api_after's */
int h_simple(int k, int f) {
    Slot *s = &g_slot[k];
    char what[96];
    if (!s->live) return 0;
    snprintf(what, sizeof what, "%s(slot %d)", fn_name(f), k);
    begin(s);
    if (!check(s, f, api_simple(s->c, f), 0, what)) return 0;
    if (f == F_TERMINATE) {
        s->state = ST_TERM;
    } else if (f == F_RESET) {
        s->state = ST_INST;
        s->stop_defined = 0;
        s->t_next = 0.0;
        s->time_known = 0;
        host_known_clear(s->known, M.nvars); /* values are back to their start values */
    } else {
        api_after(k, f);
    }
    return 1;
}

int host_step_expect(const Slot *s, double t, double h) {
    return !isfinite(t) || !isfinite(h) || !(h > 0.0) ||
           (s->stop_defined && t + h > s->stop + 1e-6 * fmax(1.0, fabs(s->stop)));
}

/* ================================================================ values set and read */
/* n values of a main type as Known (bool_size: of the version's Boolean) */
static void as_known(int type, size_t n, const void *values, size_t bool_size, Known *out) {
    size_t i;
    memset(out, 0, n * sizeof *out);
    for (i = 0; i < n; i++) {
        if (type == T_REAL) out[i].r = ((const double *)values)[i];
        else if (type == T_INTEGER) out[i].i = ((const int32_t *)values)[i];
        else if (type == T_BOOLEAN) out[i].b = bool_size == 1 ? ((const bool *)values)[i] : ((const int *)values)[i];
        else out[i].s = (char *)((const char *const *)values)[i];
    }
}

/* What setting n values (vals, unless null_val) with function f must give (1: fmi2Error / fmi3Error);
 * *bad_utf8: a string is not UTF-8 */
static int set_expect(const Slot *s, int f, int type, size_t n, const uint32_t *vrs, const Known *vals,
                      int null_vr, int null_val, int *bad_utf8) {
    int expect_error = n > 0 && (null_vr || null_val);
    size_t i;
    *bad_utf8 = 0;
    for (i = 0; i < n && !null_val && type == T_STRING; i++)
        if (vals[i].s != NULL && !host_is_utf8(vals[i].s)) *bad_utf8 = 1;
    if (*bad_utf8 && M.utf8) expect_error = 1;
    for (i = 0; i < n && !null_vr; i++) {
        const EVar *v = host_var_of(type, vrs[i], NULL);
        if (v == NULL || ((s->state & FN[f].mask) && may_set(v, s->state) == 0)) expect_error = 1;
        if (!null_val && type == T_REAL && !isfinite(vals[i].r)) expect_error = 1;
        if (!null_val && type == T_STRING && vals[i].s == NULL) expect_error = 1;
    }
    return expect_error;
}

/* "name(slot k, n N[, nValues NV], vr[0] V[, value[0] X][, vr NULL][, value NULL])" (nv, vals: NULL for none) */
static void describe(char *what, size_t cap, const char *name, int k, size_t n, const size_t *nv, int type,
                     const uint32_t *vrs, const Known *vals, int null_vr, int null_val) {
    char nvs[40] = "", val[48] = "";
    if (nv) snprintf(nvs, sizeof nvs, ", nValues %lu", (unsigned long)*nv);
    if (vals)
        snprintf(val, sizeof val, ", value[0] %g", n && !null_val && type == T_REAL ? vals[0].r
                 : n && !null_val && type == T_INTEGER ? (double)vals[0].i
                 : n && !null_val && type == T_BOOLEAN ? (double)vals[0].b : 0.0);
    snprintf(what, cap, "%s(slot %d, n %lu%s, vr[0] %u%s%s%s)", name, k, (unsigned long)n, nvs,
             n && !null_vr ? (unsigned)vrs[0] : 0u, val, null_vr ? ", vr NULL" : "", null_val ? ", value NULL" : "");
}

/* after a set of n main-type values (vals: the values as Known) that succeeded (ok) or not */
static void remember(Slot *s, int type, size_t n, const uint32_t *vrs, const Known *vals, int ok) {
    size_t i, j;
    for (i = 0; i < n; i++) {
        int idx;
        const EVar *v = host_var_of(type, vrs[i], &idx);
        Known *kn;
        if (v == NULL || !host_tracked(v)) continue;
        kn = &s->known[idx];
        host_known_clear(kn, 1);
        if (!ok) continue; /* not applied, or partly: unknown */
        *kn = vals[i];
        kn->known = 1;
        kn->s = NULL;
        if (type == T_STRING) {
            kn->s = strdup(vals[i].s);
            if (kn->s == NULL) host_fail_setup("out of memory");
        }
    }
    /* a vr set twice in one call: an FMU may apply them in any order */
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++)
            if (vrs[i] == vrs[j]) {
                int idx;
                if (host_var_of(type, vrs[i], &idx) && host_tracked(&M.vars[idx])) host_known_clear(&s->known[idx], 1);
            }
}

/* after a get that succeeded: got[i] must read what was set last; extra(v, idx, i) first checks more */
static void check_read(const Slot *s, int type, size_t n, const uint32_t *vrs, const Known *got, const char *what,
                       void (*extra)(const Slot *s, const EVar *v, int idx, const Known *got, const char *what)) {
    size_t i;
    for (i = 0; i < n; i++) {
        int idx;
        const EVar *v = host_var_of(type, vrs[i], &idx);
        const Known *kn;
        if (type == T_STRING) {
            if (got[i].s == NULL) host_die("%s returned %s but value[%lu] is NULL", what, status_name(0),
                                           (unsigned long)i);
            (void)strlen(got[i].s); /* must be a readable C string (ASan checks the bytes) */
        }
        if (v == NULL) continue;
        if (extra) extra(s, v, idx, &got[i], what);
        if (!host_tracked(v)) continue;
        kn = &s->known[idx];
        if (!kn->known) continue;
        switch (type) {
        case T_REAL:
            if (memcmp(&kn->r, &got[i].r, sizeof kn->r) != 0)
                host_die("%s: %s reads %.17g but %.17g was set last", what, v->name, got[i].r, kn->r);
            break;
        case T_INTEGER:
            if (kn->i != got[i].i)
                host_die("%s: %s reads %d but %d was set last", what, v->name, (int)got[i].i, (int)kn->i);
            break;
        case T_BOOLEAN:
            if ((kn->b != 0) != (got[i].b != 0))
                host_die("%s: %s reads %d but %d was set last", what, v->name, got[i].b, kn->b);
            break;
        default:
            if (strcmp(kn->s, got[i].s) != 0)
                host_die("%s: %s reads '%.40s' but '%.40s' was set last", what, v->name, got[i].s, kn->s);
        }
    }
}

void host_put_bool(void *values, size_t i, int b) {
    if (R.bool_size == 1) ((bool *)values)[i] = b != 0;
    else ((int *)values)[i] = b;
}

int h_set(int k, int type, size_t n, const uint32_t *vrs, const void *values, int null_vr, int null_val,
          int nvalues_delta) {
    Slot *s = &g_slot[k];
    int expect_error, ok, bad_utf8, r;
    size_t nv = (size_t)((long)n + nvalues_delta);
    Known vals[MAXN];
    char what[200];
    if (!s->live) return 0;
    if (!null_val) as_known(type, n, values, R.bool_size, vals);
    expect_error = set_expect(s, R.set_fn[type], type, n, vrs, vals, null_vr, null_val, &bad_utf8);
    if (nvalues_delta != 0) expect_error = 1; /* every variable is a scalar (the table has no dimensions) */
    describe(what, sizeof what, R.set_name[type], k, n, R.n_values ? &nv : NULL, type, vrs, vals, null_vr,
                  null_val);
    begin(s);
    r = api_set(s->c, type, null_vr ? NULL : vrs, n, null_val ? NULL : values, nv);
    if (bad_utf8 && r == 4) host_die("%s with a string that is not UTF-8 returned %s", what, status_name(4));
    ok = check(s, R.set_fn[type], r, expect_error, what);
    if (null_vr || null_val || !s->live) return ok;
    if (r == 2 && !R.discard_state) return ok; /* "in the same state as before the call": nothing was set */
    remember(s, type, n, vrs, vals, ok);
    return ok;
}

int h_get(int k, int type, size_t n, const uint32_t *vrs, int null_vr, int null_val, int nvalues_delta) {
    Slot *s = &g_slot[k];
    double rv[MAXN + 2] = {0};
    int32_t iv[MAXN + 2] = {0};
    int bv[MAXN + 2] = {0}; /* fmi2Boolean, or room for fmi3Boolean */
    const char *sv[MAXN + 2] = {NULL};
    void *const arrays[4] = {rv, iv, bv, sv};
    Known got[MAXN];
    int expect_error = n > 0 && (null_vr || null_val), ok;
    size_t i, nv = (size_t)((long)n + nvalues_delta);
    char what[160];
    if (!s->live || n > MAXN || nv > MAXN + 2) return 0;
    if (nvalues_delta != 0) expect_error = 1;
    for (i = 0; i < n && !null_vr; i++)
        if (host_var_of(type, vrs[i], NULL) == NULL) expect_error = 1;
    describe(what, sizeof what, R.get_name[type], k, n, R.n_values ? &nv : NULL, type, vrs, NULL, null_vr,
                  null_val);
    begin(s);
    ok = check(s, R.get_fn[type], api_get(s->c, type, null_vr ? NULL : vrs, n, null_val ? NULL : arrays[type], nv),
               expect_error, what);
    if (!ok || null_vr || null_val) return ok;
    as_known(type, n, arrays[type], R.bool_size, got);
    check_read(s, type, n, vrs, got, what, R.check_read);
    return ok;
}

/* ================================================================ FMU states */
static int free_state_slot(void) {
    int j;
    for (j = 0; j < NSTATES; j++)
        if (!g_state[j].used) return j;
    return -1;
}

static void *foreign_pointer(int which) {
    static uint64_t zeros[64];
    int k;
    if (which == 1) return zeros;
    for (k = 0; k < NSLOTS; k++)
        if (g_slot[k].live) return g_slot[k].c; /* an instance is not a state */
    return zeros;
}

/* After a call that returned a state into h: over the state h held (held), or a fresh one for the free h.  A
 * failed call must not return a fresh state (it leaks); what an overwritten state holds after a failure, and
 * which instance owns it, is not defined, so the host forgets it (the FMU frees it with its instance).  A
 * successful one must return a state, which instance k now owns.  1: it did, the caller says what h holds. */
static int took_state(int ok, int k, HState *h, int held, void *fresh, const char *what) {
    if (!ok) {
        if (!held && fresh != NULL && g_slot[k].state != ST_FATAL)
            host_die("%s failed but returned a state (it leaks)", what);
        if (held) forget_state(h);
        return 0;
    }
    if ((held ? h->s : fresh) == NULL) host_die("%s returned %s but no state", what, status_name(0));
    if (!held) {
        h->used = 1;
        h->s = fresh;
    }
    h->owner = k; /* an overwritten state now belongs to the instance that overwrote it */
    host_known_free(h->snap, M.nvars);
    return 1;
}

int h_get_state(int k, int j, int mode) {
    Slot *s = &g_slot[k];
    HState *h = &g_state[j];
    const char *name = fn_name(F_GET_STATE);
    void *fresh = NULL, **dst;
    int expect_error, ok;
    char what[96];
    if (!s->live) return 0;
    if (mode == 2 && !M.foreign) mode = 1;
    expect_error = !M.can_get_set || mode != 0;
    if (mode == 2) {
        void *alien = foreign_pointer(j & 1);
        snprintf(what, sizeof what, "%s(slot %d, *%s foreign)", name, k, name + 7);
        begin(s);
        ok = check(s, F_GET_STATE, api_get_state(s->c, &alien), 1, what);
        if (alien != foreign_pointer(j & 1)) host_die("%s replaced the foreign pointer", what);
        return ok;
    }
    dst = h->used ? &h->s : &fresh;
    snprintf(what, sizeof what, "%s(slot %d, state %d%s%s)", name, k, j, h->used ? ", overwrite" : "",
             mode == 1 ? ", NULL" : "");
    begin(s);
    ok = check(s, F_GET_STATE, api_get_state(s->c, mode == 1 ? NULL : dst), expect_error, what);
    if (mode == 1 || !took_state(ok, k, h, h->used, fresh, what)) return ok;
    h->snap = host_known_copy(s->known, M.nvars);
    h->taken = s->state;
    h->tainted = 0;
    h->time_known = s->time_known;
    h->time = s->time;
    return 1;
}

int h_set_state(int k, int j, int mode) {
    Slot *s = &g_slot[k];
    HState *h = &g_state[j];
    int ok;
    char what[96];
    if (!s->live) return 0;
    if (mode == 2 && !M.foreign) mode = 1; /* a foreign pointer is undefined behaviour otherwise */
    if (mode == 0 && !h->used) return 0;
    snprintf(what, sizeof what, "%s(slot %d, state %d, mode %d)", fn_name(F_SET_STATE), k, j, mode);
    begin(s);
    ok = check(s, F_SET_STATE, api_set_state(s->c, mode == 0 ? h->s : mode == 1 ? NULL : foreign_pointer(j & 1)),
               mode != 0 || !M.can_get_set, what);
    if (!ok) return 0;
    if (h->tainted && R.unpredictable == NULL) {
        /* an accepted corrupted state: nothing is known any more; let the instance go */
        h_free_instance(k);
        return 1;
    }
    s->state = h->taken;
    host_known_free(s->known, M.nvars);
    s->known = host_known_copy(h->snap, M.nvars);
    s->time_known = h->time_known;
    s->time = h->time;
    s->t_next = NAN;
    if (h->tainted) R.unpredictable(k);
    return 1;
}

int h_free_state(int k, int j, int mode) {
    Slot *s = &g_slot[k];
    HState *h = &g_state[j];
    void *tmp = NULL;
    int r;
    char what[96];
    if (!s->live) return 0;
    if (mode == 3 && !M.foreign) mode = 1;
    if (mode == 0 && !h->used) return 0;
    if (mode == 3) tmp = foreign_pointer(j & 1);
    snprintf(what, sizeof what, "%s(slot %d, state %d, mode %d)", fn_name(F_FREE_STATE), k, j, mode);
    begin(s);
    r = api_free_state(s->c, mode == 0 ? &h->s : mode == 1 ? NULL : &tmp);
    check(s, F_FREE_STATE, r, (mode == 1 || mode == 3 || !M.can_get_set), what);
    if (mode == 0) {
        /* the state is released (the guard releases its part even in fatal); the pointer is set to NULL
         * if the call succeeded */
        if (r <= 1 && h->s != NULL)
            host_die("%s returned %s but did not set the pointer to NULL", what, status_name(r));
        if (h->s == NULL || r <= 1 || s->state == ST_FATAL) forget_state(h);
    }
    return r <= 1;
}

int h_ser_size(int k, int j, int mode, size_t *out) {
    Slot *s = &g_slot[k];
    HState *h = &g_state[j];
    size_t size = 0;
    int ok;
    char what[96];
    void *st;
    if (!s->live) return 0;
    if (mode == 3 && !M.foreign) mode = 2;
    if (mode != 2 && mode != 3 && !h->used) return 0;
    st = mode == 2 ? NULL : mode == 3 ? foreign_pointer(j & 1) : h->s;
    snprintf(what, sizeof what, "%s(slot %d, state %d, mode %d)", fn_name(F_SER_SIZE), k, j, mode);
    begin(s);
    ok = check(s, F_SER_SIZE, api_ser_size(s->c, st, mode == 1 ? NULL : &size), mode != 0 || !M.can_serialize,
               what);
    if (ok && R.env.magic && size < R.env.header + HOST_ENVELOPE_TRAILER)
        host_die("%s gave %lu bytes, less than %s", what, (unsigned long)size, R.env_words);
    if (ok && size > ((size_t)1 << 28)) host_die("%s gave an implausible %lu bytes", what, (unsigned long)size);
    if (out) *out = size;
    return ok;
}

int h_serialize(int k, int j, int b, int delta) {
    Slot *s = &g_slot[k];
    HState *h = &g_state[j];
    Blob *bl = &g_blob[b];
    const char *name = fn_name(F_SER);
    size_t size = 0, n;
    uint8_t *buf;
    int ok, consistent = 1;
    char what[112];
    if (!s->live) return 0;
    if (delta >= BAD_STATE && (!R.null_buf || delta < NULL_BUF)) {
        uint8_t tmp[64];
        void *st = delta == BAD_STATE || !M.foreign ? NULL : foreign_pointer(j & 1);
        snprintf(what, sizeof what, "%s(slot %d, %s state)", name, k, st ? "a foreign" : "a NULL");
        begin(s);
        return check(s, F_SER, api_serialize(s->c, st, tmp, sizeof tmp), 1, what);
    }
    if (!h->used) return 0;
    if (!h_ser_size(k, j, 0, &size)) return 0;
    if (!s->live) return 0;
    if (R.size_twice) {
        /* the exact-size rule needs an inner library that gives one size per state; an inner that
         * changes its answer (a stub fault) leaves the right size undefined */
        size_t again = 0;
        if (!h_ser_size(k, j, 0, &again) || !s->live) return 0;
        consistent = again == size;
    }
    if (delta == NULL_BUF) {
        snprintf(what, sizeof what, "%s(slot %d, state %d, serializedState NULL)", name, k, j);
        begin(s);
        return check(s, F_SER, api_serialize(s->c, h->s, NULL, size), size > 0, what);
    }
    if (delta >= TINY) delta = (int)(delta - TINY) - (int)size;
    if (delta < 0 && (size_t)(-delta) > size) delta = -(int)size;
    n = size + (size_t)(long)delta;
    buf = (uint8_t *)malloc(n ? n : 1);
    if (buf == NULL) host_fail_setup("out of memory");
    memset(buf, 0xA5, n ? n : 1);
    snprintf(what, sizeof what, "%s(slot %d, state %d, %lu bytes of %lu)", name, k, j, (unsigned long)n,
             (unsigned long)size);
    begin(s);
    /* a buffer smaller than the size given cannot hold the state; states with no length field (the
     * envelopes) are taken only at the exact size */
    ok = check(s, F_SER, api_serialize(s->c, h->s, buf, n),
               (R.small_refused && delta < 0) || (R.env.magic && delta != 0 && consistent), what);
    if (!ok || delta != 0) { /* keep only exact blobs: they are what hosts store */
        free(buf);
        return ok;
    }
    if (R.sealed_written && R.env.magic && !host_sealed(&R.env, buf, n))
        host_die("%s wrote a blob whose envelope is not valid", what);
    forget_blob(bl);
    bl->used = 1;
    bl->d = buf;
    bl->n = n;
    bl->taken = h->taken;
    bl->time_known = h->time_known && !h->tainted;
    bl->time = h->time;
    bl->snap = h->tainted ? host_known_new(M.nvars) : host_known_copy(h->snap, M.nvars);
    return 1;
}

/* m: the mutation of host_mutate, or 11 into a held state, 12 into a foreign *FMUstate */
int h_deserialize(int k, int b, int m, unsigned arg, unsigned x, const uint8_t *raw, size_t nraw) {
    Slot *s = &g_slot[k];
    Blob *bl = &g_blob[b];
    const char *name = fn_name(F_DESER);
    int into = -1, held, j, ok;
    void *fresh = NULL, **dst = &fresh;
    Mutant mu;
    char what[128];
    if (!s->live) return 0;
    if (m != 3 && m != 7 && m != 8 && m != 6 && !bl->used) m = 3;
    host_mutate(&R.env, m, bl->used ? bl->d : NULL, bl->n, bl->taken, arg, x, raw, nraw, &mu);
    if (bl->used && m == 12 && M.foreign) { /* into a foreign *FMUstate: refused, the pointer left alone */
        void *alien = foreign_pointer((int)arg & 1);
        snprintf(what, sizeof what, "%s(slot %d, into a foreign pointer)", name, k);
        begin(s);
        ok = check(s, F_DESER, api_deserialize(s->c, mu.d, mu.n, &alien), 1, what);
        if (alien != foreign_pointer((int)arg & 1)) host_die("%s replaced the foreign pointer", what);
        free(mu.d);
        return ok;
    }
    if (bl->used && m == 11) {
        for (j = 0; j < NSTATES; j++)
            if (g_state[(j + (int)arg) % NSTATES].used) { /* any held state, also another instance's */
                into = (j + (int)arg) % NSTATES;
                break;
            }
        if (into >= 0) dst = &g_state[into].s;
    }
    if (into < 0 && free_state_slot() < 0) {
        free(mu.d);
        return 0;
    }
    held = into >= 0;
    if (!held) into = free_state_slot(); /* the call changes no slot: the same one is free after it */
    snprintf(what, sizeof what, "%s(slot %d, %lu bytes, mutation %d%s)", name, k, (unsigned long)mu.n, m,
             held ? ", into a held state" : "");
    begin(s);
    ok = check(s, F_DESER, api_deserialize(s->c, mu.null_ptr ? NULL : mu.d, mu.n, dst),
               !M.can_serialize || mu.null_ptr || (mu.corrupt && R.env.magic) ||
                   (mu.bad_word && R.env.magic && (R.bad_word_any || m == 5)),
               what);
    free(mu.d);
    if (!took_state(ok, k, &g_state[into], held, fresh, what)) return 0;
    if (mu.corrupt || mu.forged) {
        g_state[into].snap = host_known_new(M.nvars);
        g_state[into].taken = mu.taken ? mu.taken : ST_ERR;
        g_state[into].tainted = R.taint_forged || mu.corrupt || mu.taken == 0;
        g_state[into].time_known = 0;
    } else {
        g_state[into].snap = host_known_copy(bl->snap, M.nvars);
        g_state[into].taken = bl->taken;
        g_state[into].tainted = 0;
        g_state[into].time_known = bl->time_known;
        g_state[into].time = bl->time;
    }
    return 1;
}

/* ================================================================ the end of a sequence */
void host_drop_states(int free_odd_only) {
    int j, k;
    for (j = 0; j < NSTATES; j++)
        if (g_state[j].used && g_slot[g_state[j].owner].live && (!free_odd_only || (j & 1)))
            h_free_state(g_state[j].owner, j, 0); /* the others: left to the FMU's free instance */
    for (k = 0; k < NSLOTS; k++) h_free_instance(k);
    for (j = 0; j < NSTATES; j++) forget_state(&g_state[j]);
    for (j = 0; j < NBLOBS; j++) forget_blob(&g_blob[j]);
}

/* ================================================================ the fuzz decoder */
uint32_t pick_vr(Reader *r, int type) {
    unsigned b = host_u8(r);
    uint8_t x[4] = {0};
    if (b < 200 && M.n_by_type[type] > 0) return M.vars[M.by_type[type][b % M.n_by_type[type]]].vr;
    if (b < (R.vr_time ? 224u : 225u) && M.nvars > 0) return M.vars[b % M.nvars].vr; /* maybe another type's */
    if (R.vr_time && b == 224 && M.time_index >= 0) return M.vars[M.time_index].vr; /* the independent one */
    if (b < 240) return (uint32_t)(b - 225 + 1000);
    host_raw(r, x, 4);
    return (uint32_t)x[0] << 24 | (uint32_t)x[1] << 16 | (uint32_t)x[2] << 8 | x[3];
}

/* OP_SET / OP_SET2 (one: one value, the common case, cheap to reach) and OP_GET; fuzz/seeds.py mirrors them */
void host_op_set(Reader *r, int one, int k) {
    int type, delta = 0;
    size_t n, i;
    uint32_t vrs[MAXN];
    double rv[MAXN];
    int32_t iv[MAXN];
    int bv[MAXN];
    const char *sv[MAXN];
    const void *const arrays[4] = {rv, iv, bv, sv};
    unsigned a = host_u8(r);
    type = (int)(a & 3);
    n = one ? 1 : 1 + (a >> 2) % MAXN;
    for (i = 0; i < n; i++) {
        const EVar *v;
        vrs[i] = pick_vr(r, type);
        v = host_var_of(type, vrs[i], NULL);
        if (type == T_REAL) rv[i] = host_read_real(r, v);
        else if (type == T_INTEGER) iv[i] = host_read_int(r, v);
        else if (type == T_BOOLEAN) host_put_bool(bv, i, R.bool_of(host_u8(r)));
        else sv[i] = host_string_value(host_u8(r), v);
    }
    if (R.n_values && !one && (a & 0xF0) == 0xD0) delta = -1;
    h_set(k, type, n, vrs, arrays[type], (a & 0xF0) == 0xF0, (a & 0xF0) == 0xE0, delta);
}

void host_op_get(Reader *r, int k) {
    unsigned a = host_u8(r);
    size_t n = (a >> 2) % (MAXN + 1), i;
    uint32_t vrs[MAXN];
    int delta = R.n_values && (a & 0xC0) == 0x80 ? ((a & 0x20) ? 1 : -1) : 0;
    for (i = 0; i < n; i++) vrs[i] = pick_vr(r, (int)(a & 3));
    if (n == 0) delta = 0; /* nValues with no value reference: not judged */
    h_get(k, (int)(a & 3), n, vrs, (a & 0xC0) == 0xC0 && (a & 0x20), (a & 0xC0) == 0xC0 && !(a & 0x20), delta);
}

void host_read_instantiate(Reader *r, int *name_mode, int *id_mode, int *res_mode, unsigned *cb, unsigned *c) {
    unsigned a = host_u8(r), b = host_u8(r);
    *c = host_u8(r);
    *name_mode = (a & 0x0F) < 12 ? 0 : (int)(a & 0x0F) - 11;
    *id_mode = (a >> 4) < 13 ? 0 : (int)(a >> 4) - 12;
    *res_mode = (b & 0x0F) < 13 ? 0 : (int)(b & 0x0F) - 12;
    *cb = b >> 4;
}

size_t host_read_deriv(Reader *r, size_t nmod, unsigned *a, unsigned *b, uint32_t *vrs, double *value) {
    size_t n, i;
    *a = host_u8(r);
    *b = host_u8(r);
    n = (*a >> 2) % nmod;
    for (i = 0; i < n; i++) vrs[i] = pick_vr(r, T_REAL);
    *value = host_read_real(r, NULL);
    return n;
}

static void run_state_op(Reader *r, unsigned op, int k) {
    unsigned a = host_u8(r), b;
    switch (op) {
    case OP_GET_STATE: h_get_state(k, (int)(a % NSTATES), (a & 0xF0) == 0xF0 ? 1 + (int)((a >> 2) & 1) : 0); break;
    case OP_SET_STATE: h_set_state(k, (int)(a % NSTATES), (a >> 6) == 3 ? 1 + (int)((a >> 5) & 1) : 0); break;
    case OP_FREE_STATE: h_free_state(k, (int)(a % NSTATES), (a >> 6) == 3 ? 1 + (int)((a >> 4) % 3) : 0); break;
    case OP_SER_SIZE:
        h_ser_size(k, (int)(a % NSTATES), (a & 0xF0) == 0xF0 ? 1 + (int)((a >> 2) & 3) % 3 : 0, NULL);
        break;
    case OP_SERIALIZE: {
        int delta;
        b = host_u8(r);
        delta = b < 200 ? 0 : b < 215 ? -(int)(b - 199) : b < 225 ? TINY + (int)(b - 215)
              : b < 240 ? (int)(b - 224) : b < 250 ? BAD_STATE + (int)(b & 1)
              : R.null_buf && b < 253 ? NULL_BUF : 1 << 20;
        h_serialize(k, (int)(a % NSTATES), (int)((a >> 2) % NBLOBS), delta);
        break;
    }
    default: { /* OP_DESERIALIZE */
        unsigned m, arg, x;
        uint8_t bytes[512];
        size_t nraw = 0;
        m = host_u8(r) % (unsigned)R.mutations;
        arg = host_u8(r);
        arg |= host_u8(r) << 8;
        x = host_u8(r);
        if (m == 3) {
            nraw = host_u8(r) * 2u;
            host_raw(r, bytes, nraw);
        }
        h_deserialize(k, (int)(a % NBLOBS), (int)m, arg, x, bytes, nraw);
        break;
    }
    }
}

static void run_op(Reader *r) {
    unsigned op = (unsigned)engine_ops[host_u8(r) % (unsigned)engine_nops], a, b;
    int k = (int)(host_u8(r) % NSLOTS);
    Slot *s = &g_slot[k];
    if (!s->live && op != OP_INSTANTIATE && op != OP_FAULT && op != OP_BAD && op != OP_VERSION &&
        op != OP_BRING_UP)
        op = OP_INSTANTIATE;
    switch (op) {
    case OP_FREE: h_free_instance(k); break;
    case OP_DEBUG:
        a = host_u8(r);
        b = host_u8(r);
        h_debug(k, (int)(a & 1), (int)b);
        break;
    case OP_SETUP: {
        unsigned f = host_u8(r);
        double start = (f & 4) ? host_read_real(r, NULL) : 0.0;
        double stop = (f & 2) ? host_read_real(r, NULL) : 1.0;
        double tol = (f & 1) ? host_read_real(r, NULL) : 1e-6;
        if ((f & 0x18) == 0x18) stop = start + 0.05; /* a near stop time: exercises the stopTime rule */
        h_setup(k, (int)(f & 1), tol, start, (int)((f >> 1) & 1) || (f & 0x18) == 0x18, stop);
        break;
    }
    case OP_EXIT: h_simple(k, F_EXIT); break;
    case OP_TERMINATE: h_simple(k, F_TERMINATE); break;
    case OP_RESET: h_simple(k, F_RESET); break;
    case OP_GET_STATE: case OP_SET_STATE: case OP_FREE_STATE: case OP_SER_SIZE: case OP_SERIALIZE:
    case OP_DESERIALIZE: run_state_op(r, op, k); break;
    case OP_STEP: {
        double t = host_pick_time(r, s->t_next), h = host_pick_step(r);
        a = host_u8(r);
        h_do_step(k, t, h, (int)(a & 1), (a & 0xF0) == 0xF0 ? 1 + (int)((a >> 1) & 3) : 0);
        break;
    }
    case OP_STEP2: h_do_step(k, isnan(s->t_next) ? 0.0 : s->t_next, 1e-3, 0, 0); break;
    case OP_BAD:
        a = host_u8(r);
        h_bad((int)(a % 3), (int)(a >> 2));
        break;
    case OP_VERSION: h_version(); break;
    default: engine_op(r, op, k); break;
    }
}

const char *engine_identifier(void) { return M.identifier; }

void engine_run(const uint8_t *data, size_t size, int max_ops) {
    Reader r = {data, size, 0};
    int ops = 0;
    host_trace_reset();
    while (r.i < r.n && ops++ < max_ops) run_op(&r);
    end_sequence();
}

/* load everything the first instance loads (the guard's inner library, Python) before fuzzing, so that
 * coverage counters and one-time allocations are not attributed to the first input (OP_BRING_UP, the last op) */
void engine_warm_up(void) {
    const uint8_t in[3] = {(uint8_t)(engine_nops - 1), 0, 0};
    engine_run(in, 3, 8);
}
