/* The plant's zero-order-hold RK4 of rwbr_sim/plant.py (rk4_hold) in C: the same arithmetic in
 * the same order, one plant at a time, so that its results equal the Python loop's (floats) and
 * the numpy loop's (arrays) to the last bit (Python's math.sin and numpy's float64 sin are the C
 * library's; max and min below keep the first argument on a tie, as Python's and numpy's do).
 * Built with -ffp-contract=off: no fused multiply-add. Tests: tests/core/test_rk4_kernel.py. */
#include <math.h>
#include <stdint.h>

static double max_first(double a, double b) { return (a >= b || isnan(a)) ? a : b; }
static double min_first(double a, double b) { return (a <= b || isnan(a)) ? a : b; }

/* ActuatorLimits.apply: the command cut to the envelope at wheel speed w */
static double motor_apply(double tau, double w, double t, double w0) {
    double lo, hi;
    if (isinf(w0)) {
        lo = -t + 0.0 * w;
        hi = t + 0.0 * w;
    } else {
        double cap = t * max_first(0.0, 1.0 - fabs(w) / w0);
        hi = w > 0.0 ? cap : t;
        lo = w < 0.0 ? -cap : -t;
    }
    return max_first(lo, min_first(hi, tau));
}

typedef struct {
    int32_t plants;       /* N */
    int32_t n;            /* RK4 steps of h */
    double h;
    const double *dd;     /* d1 - d2 at the 2n + 1 stage times: per stage (shared) or [stage][N] */
    int32_t dd_per_plant; /* 1: dd is [stage][N] */
    const double *d2;     /* d2 per stage (shared) */
    const double *mg, *jm, *inv_i2; /* per plant */
    double q1, q2, fall_angle;
    int32_t limited;      /* a real motor (ActuatorLimits not off) */
    double t_stall, w0, cc;
} Rk4Args;

typedef struct {
    double *phi, *phid, *th, *thd; /* in: the state; out: the new state */
    const double *tau_cmd;
    double *peak_w;                /* in and out */
    int32_t *fell;                 /* in and out */
    double *tau, *cost, *energy, *tau_sq, *t_tlim, *t_wlim; /* out */
} Rk4State;

void rwbr_rk4_hold(const Rk4Args *a, Rk4State *st) {
    const int32_t np = a->plants;
    const double h = a->h;
    for (int32_t i = 0; i < np; i++) {
        double phi = st->phi[i], phid = st->phid[i], th = st->th[i], thd = st->thd[i];
        const double tau_cmd = st->tau_cmd[i], mg = a->mg[i], jm = a->jm[i], inv_i2 = a->inv_i2[i];
        double peak_w = st->peak_w[i];
        int32_t fell = st->fell[i];
        double cost = 0.0, energy = 0.0, tau_sq = 0.0, t_tlim = 0.0, t_wlim = 0.0;
        double prev_c = a->q1 * phi * phi + a->q2 * phid * phid;
        double tau = tau_cmd;
        for (int32_t k = 0; k < a->n; k++) {
            if (a->limited) {
                tau = motor_apply(tau_cmd, thd, a->t_stall, a->w0);
                double asked = fabs(tau_cmd);
                t_tlim = t_tlim + h * (asked > a->t_stall ? 1.0 : 0.0);
                t_wlim = t_wlim + h * (fabs(tau) < min_first(asked, a->t_stall) ? 1.0 : 0.0);
            }
            double t2 = tau * tau;
            energy = energy + h * max_first(tau * thd + a->cc * t2, 0.0);
            tau_sq = tau_sq + h * t2;
            int32_t j = 2 * k;
            double da, db, dc;
            if (a->dd_per_plant) {
                da = a->dd[j * np + i];
                db = a->dd[(j + 1) * np + i];
                dc = a->dd[(j + 2) * np + i];
            } else {
                da = a->dd[j];
                db = a->dd[j + 1];
                dc = a->dd[j + 2];
            }
            double ea = a->d2[j], eb = a->d2[j + 1], ec = a->d2[j + 2];
            double a1 = (mg * sin(phi) - tau + da) / jm;
            double w1 = (tau + ea) * inv_i2 - a1;
            double p2 = phi + 0.5 * h * phid;
            double v2 = phid + 0.5 * h * a1;
            double a2 = (mg * sin(p2) - tau + db) / jm;
            double w2 = (tau + eb) * inv_i2 - a2;
            double p3 = phi + 0.5 * h * v2;
            double v3 = phid + 0.5 * h * a2;
            double a3 = (mg * sin(p3) - tau + db) / jm;
            double w3 = (tau + eb) * inv_i2 - a3;
            double p4 = phi + h * v3;
            double v4 = phid + h * a3;
            double a4 = (mg * sin(p4) - tau + dc) / jm;
            double w4 = (tau + ec) * inv_i2 - a4;
            phi = phi + h / 6.0 * (phid + 2.0 * v2 + 2.0 * v3 + v4);
            phid = phid + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            th = th + (h / 6.0 *
                       (thd + 2.0 * (thd + 0.5 * h * w1) + 2.0 * (thd + 0.5 * h * w2) + (thd + h * w3)));
            thd = thd + h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
            double c = a->q1 * phi * phi + a->q2 * phid * phid;
            cost = cost + 0.5 * h * (prev_c + c);
            prev_c = c;
            peak_w = max_first(peak_w, fabs(thd));
            fell = fell | (fabs(phi) > a->fall_angle);
        }
        st->phi[i] = phi;
        st->phid[i] = phid;
        st->th[i] = th;
        st->thd[i] = thd;
        st->peak_w[i] = peak_w;
        st->fell[i] = fell;
        st->tau[i] = tau;
        st->cost[i] = cost;
        st->energy[i] = energy;
        st->tau_sq[i] = tau_sq;
        st->t_tlim[i] = t_tlim;
        st->t_wlim[i] = t_wlim;
    }
}

/* One plant (RwbrPlant): the same step with plain arguments, so that a call from Python
 * converts only the two stage lists. s[4]: the state in and out; out[6]: tau, cost, energy,
 * tau_sq, t_tlim, t_wlim; io[0]: the running peak |theta_dot|; *fell in and out. */
void rwbr_rk4_hold_1(double *s, double tau_cmd, const double *dd, const double *d2, int32_t n,
                     double h, double mg, double jm, double inv_i2, double q1, double q2,
                     double fall_angle, int32_t limited, double t_stall, double w0, double cc,
                     double *peak_w, int32_t *fell, double *out) {
    Rk4Args a = {1, n, h, dd, 0, d2, &mg, &jm, &inv_i2, q1, q2, fall_angle, limited, t_stall, w0, cc};
    Rk4State st = {&s[0], &s[1], &s[2], &s[3], &tau_cmd, peak_w, fell,
                   &out[0], &out[1], &out[2], &out[3], &out[4], &out[5]};
    rwbr_rk4_hold(&a, &st);
}
