/*
 * model.c of QuarterCar: the two-mass plant of Sec. 2 (Table 1), sub-stepped RK4 over each step.
 *
 * A line-by-line counterpart of hers_fmu/vehicle.py and fmus/QuarterCar/quarter_car_fmu.py: the same
 * operations in the same order (so the same doubles) and the same exceptions and messages.
 */
#include "hers_slave.h"

#include <math.h>
#include <string.h>

#if N_fv_vd != HERS_N_TABLE || N_fv_F != HERS_N_TABLE
#error "QuarterCar's damper table inputs no longer match hers_fmu.hesa.N_TABLE"
#endif

static double in_at(const ModelVariables *v, size_t offset) {
    return *(const double *)(const void *)((const char *)v + offset);
}

/* the damper force inside a step: the table, the tangent, or the held force (vehicle.step's `damper`) */
typedef struct {
    int kind; /* 0: held force, 1: tangent a0 + dfdv vd, 2: table */
    double force, a0, dfdv;
    double vs[HERS_N_TABLE], fs[HERS_N_TABLE];
} DamperLaw;

/* bisect.bisect_right, as CPython's C code runs it (so that a NaN lands where it lands in Python) */
static int bisect_right(const double *a, int n, double x) {
    size_t lo = 0, hi = (size_t)n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (x < a[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return (int)lo;
}

/* vehicle.table_force: piecewise-linear interpolation, linear extrapolation outside */
static double table_force(const double *vs, const double *fs, int n, double v) {
    int j = bisect_right(vs, n, v) - 1;
    if (j < 0)
        j = 0;
    else if (j > n - 2)
        j = n - 2;
    return fs[j] + (fs[j + 1] - fs[j]) * (v - vs[j]) / (vs[j + 1] - vs[j]);
}

static double damper(const DamperLaw *d, double vd) {
    if (d->kind == 2) return table_force(d->vs, d->fs, HERS_N_TABLE, vd);
    if (d->kind == 1) return d->a0 + d->dfdv * vd;
    return d->force;
}

/* QuarterCar._table: 1 and the table if its velocities are set (and increasing), 0 if unset, -1 raised */
static int read_table(const ModelVariables *v, double vs[HERS_N_TABLE], double fs[HERS_N_TABLE], PyErr *e) {
    int j, any = 0;
    for (j = 0; j < HERS_N_TABLE; j++) {
        vs[j] = in_at(v, SEQ_fv_vd[j]);
        if (vs[j] != 0.0) any = 1;
    }
    if (!any) return 0;
    for (j = 0; j + 1 < HERS_N_TABLE; j++) {
        if (vs[j + 1] <= vs[j]) {
            PyStr m = py_raise(e, PY_VALUE_ERROR); /* QuarterCar._table raises a plain ValueError */
            int k;
            ps_cat(&m, "fv_vd_1..fv_vd_");
            ps_long(&m, HERS_N_TABLE);
            ps_cat(&m, " must be increasing but were [");
            for (k = 0; k < HERS_N_TABLE; k++) {
                if (k) ps_cat(&m, ", ");
                ps_repr(&m, vs[k]);
            }
            ps_cat(&m, "] (m/s)");
            return -1;
        }
    }
    for (j = 0; j < HERS_N_TABLE; j++) fs[j] = in_at(v, SEQ_fv_F[j]);
    return 1;
}

/* QuarterCar._publish */
static void publish(ModelVariables *v, const double x[4], double a2, double a1, double q) {
    v->z2 = x[0];
    v->z2dot = x[1];
    v->z1 = x[2];
    v->z1dot = x[3];
    v->z2ddot = a2;
    v->z1ddot = a1;
    v->fd = x[0] - x[2];
    v->vd = x[1] - x[3];
    v->F_tire = v->k_t * (x[2] - q);
}

/* QuarterCar.configure: values_of(QuarterCarParams) */
int model_configure(Slave *S, PyErr *e) {
    ModelDerived *p = &S->s.d;
    if (slave_check_fields(S, FIELDS_QuarterCarParams, N_FIELDS_QuarterCarParams, e)) return -1;
    p->m_b = S->s.v.m_b;
    p->m_w = S->s.v.m_w;
    p->k_s = S->s.v.k_s;
    p->k_t = S->s.v.k_t;
    return 0;
}

/* QuarterCar.update_outputs: the plant at its initial state, the accelerations for the present inputs */
int model_update_outputs(Slave *S, PyErr *e) {
    ModelVariables *v = &S->s.v;
    const ModelDerived *p = &S->s.d;
    double x[4], vs[HERS_N_TABLE], fs[HERS_N_TABLE], force, f_s;
    int table;
    if (slave_check_fields(S, FIELDS_InitialState, N_FIELDS_InitialState, e)) return -1; /* values_of(InitialState) */
    x[0] = v->z2_0;
    x[1] = v->z2dot_0;
    x[2] = v->z1_0;
    x[3] = v->z1dot_0;
    v->vd = x[1] - x[3];
    /* QuarterCar._force */
    table = read_table(v, vs, fs, e);
    if (table < 0) return -1;
    if (table)
        force = table_force(vs, fs, HERS_N_TABLE, v->vd);
    else if (v->dF_dvd > 0.0)
        force = v->F_0 + v->dF_dvd * v->vd;
    else
        force = v->F;
    /* vehicle.accelerations */
    f_s = p->k_s * (x[0] - x[2]) + force;
    publish(v, x, -f_s / p->m_b, (f_s - p->k_t * (x[2] - v->q)) / p->m_w, v->q);
    return 0;
}

/* QuarterCar.step and vehicle.step */
int model_step(Slave *S, double t, double h, PyErr *e) {
    ModelVariables *v = &S->s.v;
    const ModelDerived *p = &S->s.d;
    double dfdv = v->dF_dvd, q = v->q, qdot = v->qdot, h_sub_max = v->h_sub_max;
    double z2 = v->z2, v2 = v->z2dot, z1 = v->z1, v1 = v->z1dot;
    double n_steps, dt, ks, kt, ib, iw, half, fs_, x[4], a2, a1;
    DamperLaw d;
    long i, n;
    int table = read_table(v, d.vs, d.fs, e); /* QuarterCar.step evaluates table=self._table() first */
    if (table < 0) return -1;
    if (table) {
        d.kind = 2;
    } else if (dfdv != 0.0) { /* `elif dfdv:`; f0 = F_0 since dfdv > 0 */
        d.kind = 1;
        d.dfdv = dfdv;
        d.a0 = dfdv > 0.0 ? v->F_0 : v->F - dfdv * (v2 - v1);
    } else {
        d.kind = 0;
        d.force = v->F;
    }
    /* n = max(1, math.ceil(h / h_sub_max - 1e-9)) */
    if (py_ceil(h / h_sub_max - 1e-9, &n_steps, e)) return -1;
    if (n_steps < 1.0) n_steps = 1.0;
    if (n_steps > (double)HERS_MAX_SUBSTEPS) {
        PyStr m = py_raise(e, PY_HERS_VALUE_ERROR);
        ps_cat(&m, "a step of h = ");
        ps_repr(&m, h);
        ps_cat(&m, " s needs ");
        ps_intdiff(&m, n_steps, 0);
        ps_cat(&m, " RK4 sub-steps of h_sub_max = ");
        ps_repr(&m, h_sub_max);
        ps_cat(&m, " s; at most ");
        ps_long(&m, HERS_MAX_SUBSTEPS);
        ps_cat(&m, " are allowed: raise h_sub_max or shorten the step");
        return -1;
    }
    n = (long)n_steps;
    dt = h / n_steps;
    ks = p->k_s, kt = p->k_t, ib = 1.0 / p->m_b, iw = 1.0 / p->m_w;
    half = 0.5 * dt;
    for (i = 0; i < n; i++) {
        double t0 = (double)i * dt, s;
        double a2_1, a1_1, a2_2, a1_2, a2_3, a1_3, a2_4, a1_4;
        double z2b, v2b, z1b, v1b, z2c, v2c, z1c, v1c, z2d, v2d, z1d, v1d;
        fs_ = ks * (z2 - z1) + damper(&d, v2 - v1);
        a2_1 = -fs_ * ib;
        a1_1 = (fs_ - kt * (z1 - q - qdot * t0)) * iw;
        z2b = z2 + half * v2, v2b = v2 + half * a2_1, z1b = z1 + half * v1, v1b = v1 + half * a1_1;
        fs_ = ks * (z2b - z1b) + damper(&d, v2b - v1b);
        a2_2 = -fs_ * ib;
        a1_2 = (fs_ - kt * (z1b - q - qdot * (t0 + half))) * iw;
        z2c = z2 + half * v2b, v2c = v2 + half * a2_2, z1c = z1 + half * v1b, v1c = v1 + half * a1_2;
        fs_ = ks * (z2c - z1c) + damper(&d, v2c - v1c);
        a2_3 = -fs_ * ib;
        a1_3 = (fs_ - kt * (z1c - q - qdot * (t0 + half))) * iw;
        z2d = z2 + dt * v2c, v2d = v2 + dt * a2_3, z1d = z1 + dt * v1c, v1d = v1 + dt * a1_3;
        fs_ = ks * (z2d - z1d) + damper(&d, v2d - v1d);
        a2_4 = -fs_ * ib;
        a1_4 = (fs_ - kt * (z1d - q - qdot * (t0 + dt))) * iw;
        s = dt / 6.0;
        z2 += s * (v2 + 2.0 * (v2b + v2c) + v2d);
        z1 += s * (v1 + 2.0 * (v1b + v1c) + v1d);
        v2 += s * (a2_1 + 2.0 * (a2_2 + a2_3) + a2_4);
        v1 += s * (a1_1 + 2.0 * (a1_2 + a1_3) + a1_4);
    }
    fs_ = ks * (z2 - z1) + damper(&d, v2 - v1);
    x[0] = z2, x[1] = v2, x[2] = z1, x[3] = v1;
    a2 = -fs_ * ib;
    a1 = (fs_ - kt * (z1 - q - qdot * h)) * iw;
    if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(x[3]))) {
        char buf[HERS_MSG_MAX];
        PyStr m;
        ps_init(&m, buf, sizeof buf);
        PS_CATS(&m, S->name, ": state became non-finite in doStep(");
        ps_repr(&m, t);
        ps_cat(&m, ", ");
        ps_repr(&m, h);
        ps_cat(&m, "); inputs F = ");
        ps_repr(&m, v->F);
        ps_cat(&m, " N, q = ");
        ps_repr(&m, v->q);
        ps_cat(&m, " m");
        slave_log(S, HS_DISCARD, buf);
        return 0;
    }
    publish(v, x, a2, a1, q + qdot * h);
    return 1;
}
