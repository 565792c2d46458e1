/* The stepping loop of cosim.master in C: blocks of communication steps without returning to Python.
 *
 * Built by cosim/step_loop_loader.py with the host's C compiler at first use and cached; loaded with
 * ctypes.  It calls each FMU's fmi2SetReal, fmi2DoStep, fmi2GetReal and fmi2GetBoolean through the
 * function pointers fmpy loaded, in exactly the order of the Python loop of cosim/step_loop.py (the reference;
 * tests/cosim/test_step_loop.py checks the two bit for bit):
 *
 *   for k in [k0, k1):  t = t0 + k h
 *       tables: copy row k of the table into the pool
 *       gauss-seidel: for u in order: exchange(u), doStep(u, t, h), get(u)
 *       jacobi:       for u: exchange(u); for u: doStep(u, t, h); for u: get(u)
 *       record row k + 1
 *
 * exchange(u) copies u's inputs out of the pool (runs of consecutive values) and calls fmi2SetReal when
 * u has inputs; get(u) calls fmi2GetReal into u's slice of the pool, then fmi2GetBoolean and stores the
 * Booleans in the pool as doubles.  The first call that returns more than fmi2Warning stops the block:
 * the failure (unit, call, time, status) is returned and the rows up to the last completed step are
 * written.  No FMA contraction (-ffp-contract=off): t = t0 + k h rounds as in Python.
 */
#include <stddef.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#define HERS_FMI_WARNING 1

typedef int (*set_real_t)(void *, const unsigned int *, size_t, const double *);
typedef int (*do_step_t)(void *, double, double, int);
typedef int (*get_real_t)(void *, const unsigned int *, size_t, double *);
typedef int (*get_bool_t)(void *, const unsigned int *, size_t, int *);

/* One FMU instance.  Field order and types mirror cosim/step_loop_loader.py's _Unit. */
typedef struct {
    void *component;
    set_real_t set_real;
    do_step_t do_step;
    get_real_t get_real;
    get_bool_t get_bool;
    const unsigned int *in_vr;
    size_t n_in;
    double *in_buf;
    const long *in_runs;     /* n_in_runs triples: first input index, first pool index, count */
    size_t n_in_runs;
    const unsigned int *out_vr;
    size_t n_out;
    double *out;             /* u's Real outputs: a slice of the pool */
    const unsigned int *bout_vr;
    size_t n_bout;
    int *bout;
    double *bout_slots;      /* u's Booleans as doubles: the pool right after `out` */
} HersUnit;

/* One run.  Mirrors cosim/step_loop_loader.py's _Plan. */
typedef struct {
    HersUnit *units;         /* in stepping order */
    size_t n_units;
    int gauss_seidel;
    double t0, h;
    double *pool;
    const double *table;     /* table rows (time-major), n_table values per row, or NULL */
    size_t n_table;
    double *table_dst;       /* where the current row goes: a slice of the pool */
    const long *rec_runs;    /* n_rec_runs triples: first column, first pool index, count */
    size_t n_rec_runs;
    size_t row_len;
    /* the failure that stopped the last block */
    long fail_unit;          /* index into units, -1 if none */
    long fail_call;          /* 0 fmi2SetReal, 1 fmi2DoStep, 2 fmi2GetReal, 3 fmi2GetBoolean */
    int fail_status;
    double fail_time;
} HersPlan;

static int fail(HersPlan *p, size_t u, long call, int status, double t)
{
    p->fail_unit = (long)u;
    p->fail_call = call;
    p->fail_status = status;
    p->fail_time = t;
    return 0;
}

static int exchange(HersPlan *p, size_t i, double t)
{
    HersUnit *u = &p->units[i];
    size_t r;
    int st;
    if (!u->n_in)
        return 1;
    for (r = 0; r < u->n_in_runs; r++) {
        const long *run = u->in_runs + 3 * r;
        memcpy(u->in_buf + run[0], p->pool + run[1], (size_t)run[2] * sizeof(double));
    }
    st = u->set_real(u->component, u->in_vr, u->n_in, u->in_buf);
    return st > HERS_FMI_WARNING ? fail(p, i, 0, st, t) : 1;
}

static int step(HersPlan *p, size_t i, double t)
{
    HersUnit *u = &p->units[i];
    int st = u->do_step(u->component, t, p->h, 1);
    return st > HERS_FMI_WARNING ? fail(p, i, 1, st, t) : 1;
}

static int get(HersPlan *p, size_t i, double t)
{
    HersUnit *u = &p->units[i];
    size_t j;
    int st = u->get_real(u->component, u->out_vr, u->n_out, u->out);
    if (st > HERS_FMI_WARNING)
        return fail(p, i, 2, st, t);
    if (u->n_bout) {
        st = u->get_bool(u->component, u->bout_vr, u->n_bout, u->bout);
        if (st > HERS_FMI_WARNING)
            return fail(p, i, 3, st, t);
        for (j = 0; j < u->n_bout; j++)
            u->bout_slots[j] = (double)u->bout[j];
    }
    return 1;
}

/* Steps k0 .. k1-1; row k+1 of each step goes to rows + (k - k0) * row_len.  Returns the steps done. */
long hers_run_steps(HersPlan *p, long k0, long k1, double *rows)
{
    long k;
    size_t i, r;
    p->fail_unit = -1;
    for (k = k0; k < k1; k++) {
        double t = p->t0 + (double)k * p->h;
        double *row = rows + (size_t)(k - k0) * p->row_len;
        if (p->n_table)
            memcpy(p->table_dst, p->table + (size_t)k * p->n_table, p->n_table * sizeof(double));
        if (p->gauss_seidel) {
            for (i = 0; i < p->n_units; i++)
                if (!exchange(p, i, t) || !step(p, i, t) || !get(p, i, t))
                    return k - k0;
        } else {
            for (i = 0; i < p->n_units; i++)
                if (!exchange(p, i, t))
                    return k - k0;
            for (i = 0; i < p->n_units; i++)
                if (!step(p, i, t))
                    return k - k0;
            for (i = 0; i < p->n_units; i++)
                if (!get(p, i, t))
                    return k - k0;
        }
        for (r = 0; r < p->n_rec_runs; r++) {
            const long *run = p->rec_runs + 3 * r;
            memcpy(row + run[0], p->pool + run[1], (size_t)run[2] * sizeof(double));
        }
    }
    return k1 - k0;
}

/* The layout the Python side assumes, checked when the library is loaded. */
size_t hers_sizeof_unit(void) { return sizeof(HersUnit); }
size_t hers_sizeof_plan(void) { return sizeof(HersPlan); }
