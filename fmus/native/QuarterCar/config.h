/*
 * config.h of QuarterCar: what the model keeps beside its variables (model_interface.h, generated from
 * fmus/QuarterCar/quarter_car_fmu.py).
 */
#ifndef HERS_CONFIG_H
#define HERS_CONFIG_H

#include "model_interface.h"

/* hers_fmu.vehicle.QuarterCarParams: what QuarterCar.configure builds */
typedef struct {
    double m_b, m_w, k_s, k_t;
} ModelDerived;

/* no hidden state (the plant's state is its outputs z2, z2dot, z1, z1dot): hers_slave.h gives ModelHidden and its hooks */
#define MODEL_NO_HIDDEN

#endif
