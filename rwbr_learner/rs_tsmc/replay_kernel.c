/* The replay of rwbr_learner/rs_tsmc/replay.py (ReplayRun.advance) in C: the same arithmetic in
 * the same order, one candidate column at a time, so that its results equal numpy's to the last
 * bit (numpy's float64 sin, cos and pow are the C library's; maximum, minimum and interp follow
 * numpy's definitions below). Built with -ffp-contract=off: no fused multiply-add.
 * Tests: tests/core/test_replay_kernel.py (equal to the numpy loop, bit for bit). */
#include <math.h>
#include <stdint.h>

/* numpy's maximum / minimum: NaN propagates, ties keep the first argument */
static double np_max(double a, double b) { return (a >= b || isnan(a)) ? a : b; }
static double np_min(double a, double b) { return (a <= b || isnan(a)) ? a : b; }

/* numpy's interp(x, xp, fp) for increasing xp of n >= 2 points, left/right = fp[0] / fp[n-1] */
static double np_interp(double x, const double *xp, const double *fp, int n) {
    if (isnan(x)) return x;
    if (x > xp[n - 1]) return fp[n - 1];
    if (x < xp[0]) return fp[0];
    int j = 0;
    while (j + 1 < n && xp[j + 1] <= x) j++;
    if (j == n - 1 || xp[j] == x) return fp[j];
    double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    double r = slope * (x - xp[j]) + fp[j];
    if (isnan(r)) {
        r = slope * (x - xp[j + 1]) + fp[j + 1];
        if (isnan(r) && fp[j] == fp[j + 1]) r = fp[j];
    }
    return r;
}

/* ActuatorLimits.envelope at wheel speed w: (lo, hi) */
static void envelope(double t, double w0, double w, double *lo, double *hi) {
    if (isinf(w0)) {
        *lo = -t + 0.0 * w;
        *hi = t + 0.0 * w;
        return;
    }
    double cap = t * np_max(0.0, 1.0 - fabs(w) / w0);
    *hi = w > 0.0 ? cap : t;
    *lo = w < 0.0 ? -cap : -t;
}

/* Plant terms, in the order ReplayModel.plant gives them (the motor last) */
enum { TERM_INPUT_GAIN = 1, TERM_GRAVITY = 2, TERM_HOLD = 3, TERM_MOTOR = 4 };

typedef struct {
    /* the loop: TSMC gains of eq. 5 and the cost weights of eq. 11 */
    double alpha0, beta0, alpha1, beta1, r0, r1, x1_floor;
    double q1w, q2w, r;
    double dt;
    int32_t every;
    /* the actor's schedules, per column: lo + rise min(max((e - e0) / width, 0), 1) */
    const double *lo, *rise, *e0, *width;
    double env_alpha;
    /* the shield's floor: n_floor points (0: none), shifted per step (NULL: not) */
    int32_t n_floor;
    const double *floor_x, *floor_k, *shift;
    /* the headroom floor (has_headroom 0: none): band and k at its ends */
    int32_t has_headroom;
    double band0, band1, k_lo, k_hi;
    /* the recorded d* per step and the plant terms */
    const double *d;
    int32_t n_terms;
    const int32_t *terms;
    const double *beta, *u_rec;          /* InputGain: per column, per step */
    const double *gamma, *sin_rec;       /* GravityMismatch */
    double hold_coef;
    const double *hold_rec;              /* HoldDrift: per step */
    /* MotorEnvelope: motor figures and the recorded columns per step */
    double m_torque, m_speed, mg, jm, inv_i2;
    const double *m_x1, *m_x2, *m_u, *m_w, *m_phi_d, *m_tau;
} ReplayArgs;

typedef struct {
    double *x1, *x2, *env, *kap, *cost, *peak, *pending;
    int32_t *has_pending;
    double *m_h, *m_w, *m_peak_w, *m_cuts; /* the motor's state per column (NULL: no motor) */
} ReplayState;

/* Replay steps k0 <= k < k1 of every column; the body of ReplayRun.advance. */
void rwbr_replay_advance(const ReplayArgs *a, ReplayState *st, int32_t count, int32_t k0,
                         int32_t k1) {
    const double hdt = 0.5 * a->dt;
    const double h_gain = a->dt * a->inv_i2;
    for (int32_t i = 0; i < count; i++) {
        double x1 = st->x1[i], x2 = st->x2[i], env = st->env[i], kap = st->kap[i];
        double cost = st->cost[i], peak = st->peak[i], pending = st->pending[i];
        int has_pending = *st->has_pending;
        double h = 0.0, w = 0.0, peak_w = 0.0, cuts = 0.0;
        if (st->m_h) {
            h = st->m_h[i];
            w = st->m_w[i];
            peak_w = st->m_peak_w[i];
            cuts = st->m_cuts[i];
        }
        for (int32_t k = k0; k < k1; k++) {
            if (has_pending) {
                kap = pending;
                has_pending = 0;
            }
            double ax1 = fabs(x1);
            /* rwbr_control.tsmc.sliding_law */
            double s = x2 + a->alpha0 * x1 + a->beta0 * copysign(pow(ax1, a->r0), x1);
            double dpow = a->r0 * pow(np_max(ax1, a->x1_floor), a->r0 - 1.0) * x2;
            double u_eq = -(a->alpha0 * x2 + a->beta0 * dpow);
            double z2 = copysign(pow(fabs(s), a->r1), s);
            double u_tsmc = u_eq - (a->alpha1 * s + a->beta1 * z2);
            double u_adp = -(kap * s + kap * z2);
            double u = u_tsmc + u_adp;
            if (k % a->every == 0) {
                env = (1.0 - a->env_alpha) * env + a->env_alpha * s * s;
                double e = sqrt(env);
                pending = a->lo[i] + a->rise[i] * np_min(np_max((e - a->e0[i]) / a->width[i], 0.0), 1.0);
                has_pending = 1;
                if (a->n_floor > 0) {
                    double x = a->shift ? ax1 - a->shift[k] : ax1;
                    pending = np_max(pending, np_interp(x, a->floor_x, a->floor_k, a->n_floor));
                }
                if (st->m_h && a->has_headroom) {
                    double phi = x1 + a->m_phi_d[k], lo, hi;
                    envelope(a->m_torque, a->m_speed, w, &lo, &hi);
                    double avail = phi >= 0.0 ? hi : -lo;
                    double m = a->mg * fabs(sin(phi)) / np_max(avail, 1e-9);
                    double f = np_min(np_max((m - a->band0) / (a->band1 - a->band0), 0.0), 1.0);
                    pending = np_max(pending, a->k_lo + (a->k_hi - a->k_lo) * f);
                }
            }
            double rate = u + a->d[k];
            for (int32_t t = 0; t < a->n_terms; t++) {
                switch (a->terms[t]) {
                case TERM_INPUT_GAIN:
                    rate += a->beta[i] * (u - a->u_rec[k]);
                    break;
                case TERM_GRAVITY:
                    rate += a->gamma[i] * (sin(x1) - a->sin_rec[k]);
                    break;
                case TERM_HOLD:
                    rate += a->hold_coef * (cos(x1) * x2 - a->hold_rec[k]);
                    break;
                case TERM_MOTOR: {
                    double phi_d = a->m_phi_d[k], lo, hi;
                    w = a->m_w[k] + h - (x2 - a->m_x2[k]);
                    double tau = a->m_tau[k] + a->mg * (sin(x1 + phi_d) - sin(a->m_x1[k] + phi_d)) -
                                 (a->jm * (u - a->m_u[k]));
                    envelope(a->m_torque, a->m_speed, w, &lo, &hi);
                    double sat = np_max(lo, np_min(hi, tau));
                    double cut = sat - tau;
                    cuts += fabs(cut) > 1e-9 ? 1.0 : 0.0;
                    h = h + h_gain * (sat - a->m_tau[k]);
                    peak_w = np_max(peak_w, fabs(w));
                    rate += -cut / a->jm;
                    break;
                }
                default:
                    break;
                }
            }
            double x2n = x2 + a->dt * rate;
            cost += (a->q1w * x1 * x1 + a->q2w * x2 * x2 + a->r * u * u) * a->dt;
            peak = np_max(peak, ax1);
            x1 = x1 + hdt * (x2 + x2n);
            x2 = x2n;
        }
        st->x1[i] = x1;
        st->x2[i] = x2;
        st->env[i] = env;
        st->kap[i] = kap;
        st->cost[i] = cost;
        st->peak[i] = peak;
        st->pending[i] = pending;
        if (st->m_h) {
            st->m_h[i] = h;
            st->m_w[i] = w;
            st->m_peak_w[i] = peak_w;
            st->m_cuts[i] = cuts;
        }
        if (i == count - 1) *st->has_pending = has_pending;
    }
}
