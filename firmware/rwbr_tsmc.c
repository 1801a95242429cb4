/* See rwbr_tsmc.h. Formulas: rwbr_control/tsmc.py (eqs. 4, 5, 9 and the departures listed there:
 * real odd roots, the |x1| floor of the singular derivative, eq. 4 inverted with eq. 3). */
#include "rwbr_tsmc.h"

#include <math.h>

static double odd_pow(double x, int32_t q, int32_t p)
{
    if (x == 0.0) {
        return 0.0;
    }
    return copysign(pow(fabs(x), (double)q / (double)p), x);
}

static int in_k(const rwbr_tsmc_config_t *c, const double k[2])
{
    int i;
    for (i = 0; i < 2; i++) {
        if (!isfinite(k[i]) || k[i] < c->k_min[i] || k[i] > c->k_max[i]) {
            return 0;
        }
    }
    return 1;
}

int rwbr_tsmc_compute(const rwbr_tsmc_config_t *c, double phi, double phi_dot,
                      const double kappa[2], rwbr_tsmc_out_t *o)
{
    int clamped = 0, i;
    double k[2];
    double x1, x2, r0, s, dpow, u_eq, z2, u_tsmc, u_adp, u;
    for (i = 0; i < 2; i++) {
        k[i] = kappa[i];
    }
    if (!in_k(c, k)) {
        clamped = 1;
        for (i = 0; i < 2; i++) {
            double v = isfinite(k[i]) ? k[i] : 0.0;
            k[i] = fmin(c->k_max[i], fmax(c->k_min[i], v));
        }
    }
    x1 = phi - 0.0;
    x2 = phi_dot - 0.0;
    r0 = (double)c->q0 / (double)c->p0;
    s = x2 + c->alpha0 * x1 + c->beta0 * odd_pow(x1, c->q0, c->p0);
    dpow = r0 * pow(fmax(fabs(x1), c->x1_floor), r0 - 1.0) * x2;
    u_eq = -(c->alpha0 * x2 + c->beta0 * dpow);
    z2 = odd_pow(s, c->q1, c->p1);
    u_tsmc = u_eq - (c->alpha1 * s + c->beta1 * z2);
    u_adp = -(k[0] * s + k[1] * z2);
    u = u_tsmc + u_adp;
    o->x1 = x1;
    o->x2 = x2;
    o->s = s;
    o->zeta1 = s;
    o->zeta2 = z2;
    o->u_eq = u_eq;
    o->u_tsmc = u_tsmc;
    o->u_adp = u_adp;
    o->u = u;
    o->tau = c->M * c->g * sin(phi) - (c->J - c->I2) * (u + 0.0);
    o->kappa[0] = k[0];
    o->kappa[1] = k[1];
    return clamped;
}

int rwbr_kappa_at(const rwbr_kappa_t *k, const rwbr_tsmc_config_t *c, int use_learner,
                  uint64_t now_us, double kappa[2])
{
    int64_t d_ns, h_ns;
    kappa[0] = 0.0;
    kappa[1] = 0.0;
    if (!use_learner || !k->have) {
        return 0;
    }
    /* the rule of rwbr_control.kappa_hold.Correction.expired, in integer nanoseconds */
    d_ns = ((int64_t)now_us - (int64_t)k->stamp_us) * 1000;
    h_ns = (int64_t)llround(k->horizon_s * 1e9);
    if (d_ns > h_ns || -d_ns > h_ns) {
        return 0; /* expired: plain TSMC */
    }
    if (!in_k(c, k->k)) {
        return 0;
    }
    kappa[0] = k->k[0];
    kappa[1] = k->k[1];
    return 1;
}
