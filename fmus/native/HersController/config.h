/*
 * config.h of HersController: what the model keeps beside its variables (model_interface.h, generated
 * from fmus/HersController/hers_controller_fmu.py).
 */
#ifndef HERS_CONFIG_H
#define HERS_CONFIG_H

#include "model_interface.h"

/* fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative: dF/dvd (model_directional_derivative) */
#define MODEL_DIRECTIONAL_DERIVATIVES

/* hers_fmu.hesa.HesaParams after __post_init__ */
typedef struct {
    double comp_a2, comp_a1, comp_a0, c_comp, c_ext, ext_a2, ext_a1, ext_a0, v_blend, v_fit, piston_area,
        rod_area, q_m, eta_m, eta_v, k_gen, r_int, fd_scale;
    double G, annulus_area; /* derived in __post_init__ */
} Hesa;

/* hers_fmu.control.ControllerParams */
typedef struct {
    double I_passive, I_max, c_sky, alpha, k_s, c_gnd, c_hyb, alpha_hyb, f_cross, k_t, lqr_fd, lqr_z2dot,
        lqr_tire, lqr_z1dot, w_harvest;
} Ctrl;

/* hers_fmu.damper.IdealDamperParams */
typedef struct {
    double c_min, c_max;
} Ideal;

/* what HersController.configure builds */
typedef struct {
    Hesa hesa;                        /* _hesa */
    Ctrl ctrl;                        /* _ctrl */
    Ideal ideal;                      /* _ideal */
    int32_t law;                      /* _law, as its id */
    int32_t law_ideal;                /* _law_ideal: the law it runs on the ideal damper (control.IDEAL_AS) */
    double table_vd[HERS_N_TABLE];    /* _table_vd */
    double table_base[HERS_N_TABLE];  /* _table: F_d(v) */
    double table_gain[HERS_N_TABLE];  /* _table: K(v) */
} ModelDerived;

/* no hidden state (the outputs and the configured objects are all there is): hers_slave.h gives ModelHidden and its hooks */
#define MODEL_NO_HIDDEN

#endif
