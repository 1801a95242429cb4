/* The replay of rwbr_learner/rs_tsmc/replay.py (ReplayRun.advance) in C: each candidate column's
 * arithmetic in numpy's order, so that its results equal numpy's to the last bit (numpy's
 * float64 sin, cos and pow are the C library's, and glibc's sincos gives sin's and cos's bits;
 * maximum, minimum and interp follow numpy's definitions below). Built with -ffp-contract=off:
 * no fused multiply-add.
 *
 * Columns whose whole state is equal (to the bit) and that replay the same plant hypothesis
 * compute the same numbers until their schedules give different corrections, so they are
 * replayed once, as a group, and a column leaves its group at the learner tick where its
 * correction differs; it then goes on from the group's state. Each column's arithmetic is
 * exactly its own, so the results are those of one column at a time.
 * Tests: tests/core/test_replay_kernel.py (equal to the numpy loop, bit for bit). */
#define _GNU_SOURCE /* sincos */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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

/* One column's (or one group's) state through the steps. */
typedef struct {
    double x1, x2, env, kap, cost, peak, pending, h, w, peak_w, cuts;
} Col;

#define KEY_LEN 13 /* the hypothesis (beta, gamma) and the 11 doubles of Col */

static void load_col(const ReplayState *st, int32_t i, Col *c) {
    c->x1 = st->x1[i];
    c->x2 = st->x2[i];
    c->env = st->env[i];
    c->kap = st->kap[i];
    c->cost = st->cost[i];
    c->peak = st->peak[i];
    c->pending = st->pending[i];
    c->h = c->w = c->peak_w = c->cuts = 0.0;
    if (st->m_h) {
        c->h = st->m_h[i];
        c->w = st->m_w[i];
        c->peak_w = st->m_peak_w[i];
        c->cuts = st->m_cuts[i];
    }
}

static void store_col(ReplayState *st, int32_t i, const Col *c) {
    st->x1[i] = c->x1;
    st->x2[i] = c->x2;
    st->env[i] = c->env;
    st->kap[i] = c->kap;
    st->cost[i] = c->cost;
    st->peak[i] = c->peak;
    st->pending[i] = c->pending;
    if (st->m_h) {
        st->m_h[i] = c->h;
        st->m_w[i] = c->w;
        st->m_peak_w[i] = c->peak_w;
        st->m_cuts[i] = c->cuts;
    }
}

/* The schedule of column i at envelope root e, raised to the floors ff and fh (as applied) */
static double schedule(const ReplayArgs *a, int32_t i, double e, int use_floor, double ff,
                       int use_head, double fh) {
    double p = a->lo[i] + a->rise[i] * np_min(np_max((e - a->e0[i]) / a->width[i], 0.0), 1.0);
    if (use_floor) p = np_max(p, ff);
    if (use_head) p = np_max(p, fh);
    return p;
}

static int same_bits(double x, double y) { return memcmp(&x, &y, sizeof x) == 0; }

/* A group waiting to be replayed: its columns idx[b..e), its state from step k (hp: pending). */
typedef struct {
    int32_t b, e, k, hp;
    Col c;
} Task;

typedef struct {
    const ReplayArgs *a;
    int motor;            /* the motor's state is replayed */
    int32_t *idx;         /* the columns, grouped in contiguous ranges */
    double *pend;         /* scratch: each column's new correction at a learner tick */
    Task *stack;
    int32_t top;
} Ctx;

/* Move the columns of idx[g+1..e) whose correction equals idx[g]'s next to it (with their
 * corrections); the end of that run. */
static int32_t gather(Ctx *x, int32_t g, int32_t e) {
    int32_t end = g + 1;
    for (int32_t j = g + 1; j < e; j++) {
        if (same_bits(x->pend[j], x->pend[g])) {
            int32_t ti = x->idx[end];
            double tp = x->pend[end];
            x->idx[end] = x->idx[j];
            x->pend[end] = x->pend[j];
            x->idx[j] = ti;
            x->pend[j] = tp;
            end++;
        }
    }
    return end;
}

/* Replay the group idx[b..e) from state c at step k0 to k1; a column whose correction at a
 * learner tick differs from the group's first column's leaves with its own copy of the state. */
static void run_group(Ctx *x, ReplayState *st, int32_t b, int32_t e, Col c, int32_t k0,
                      int32_t k1, int hp) {
    const ReplayArgs *a = x->a;
    const double hdt = 0.5 * a->dt;
    const double h_gain = a->dt * a->inv_i2;
    const int32_t rep = x->idx[b];
    const double beta = a->beta ? a->beta[rep] : 0.0, gamma = a->gamma ? a->gamma[rep] : 0.0;
    int has_gravity = 0, has_hold = 0;
    for (int32_t t = 0; t < a->n_terms; t++) {
        has_gravity |= a->terms[t] == TERM_GRAVITY;
        has_hold |= a->terms[t] == TERM_HOLD;
    }
    const int both_trig = has_gravity && has_hold;
    for (int32_t k = k0; k < k1; k++) {
        int tick = 0;
        if (hp) {
            c.kap = c.pending;
            hp = 0;
        }
        double x1 = c.x1, x2 = c.x2, kap = c.kap;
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
            c.env = (1.0 - a->env_alpha) * c.env + a->env_alpha * s * s;
            double ev = sqrt(c.env), ff = 0.0, fh = 0.0;
            int use_floor = a->n_floor > 0, use_head = x->motor && a->has_headroom;
            if (use_floor) {
                double xf = a->shift ? ax1 - a->shift[k] : ax1;
                ff = np_interp(xf, a->floor_x, a->floor_k, a->n_floor);
            }
            if (use_head) {
                double phi = x1 + a->m_phi_d[k], lo, hi;
                envelope(a->m_torque, a->m_speed, c.w, &lo, &hi);
                double avail = phi >= 0.0 ? hi : -lo;
                double m = a->mg * fabs(sin(phi)) / np_max(avail, 1e-9);
                double f = np_min(np_max((m - a->band0) / (a->band1 - a->band0), 0.0), 1.0);
                fh = a->k_lo + (a->k_hi - a->k_lo) * f;
            }
            for (int32_t j = b; j < e; j++)
                x->pend[j] = schedule(a, x->idx[j], ev, use_floor, ff, use_head, fh);
            c.pending = x->pend[b];
            hp = 1;
            tick = e - b > 1;
        }
        double rate = u + a->d[k];
        /* sin and cos of x1 at once where both terms read them (glibc's sincos gives sin's and
         * cos's bits: tests/core/test_replay_kernel.py) */
        double sin_x1 = 0.0, cos_x1 = 0.0;
        if (both_trig) sincos(x1, &sin_x1, &cos_x1);
        for (int32_t t = 0; t < a->n_terms; t++) {
            switch (a->terms[t]) {
            case TERM_INPUT_GAIN:
                rate += beta * (u - a->u_rec[k]);
                break;
            case TERM_GRAVITY:
                rate += gamma * ((both_trig ? sin_x1 : sin(x1)) - a->sin_rec[k]);
                break;
            case TERM_HOLD:
                rate += a->hold_coef * ((both_trig ? cos_x1 : cos(x1)) * x2 - a->hold_rec[k]);
                break;
            case TERM_MOTOR: {
                double phi_d = a->m_phi_d[k], lo, hi;
                c.w = a->m_w[k] + c.h - (x2 - a->m_x2[k]);
                double tau = a->m_tau[k] + a->mg * (sin(x1 + phi_d) - sin(a->m_x1[k] + phi_d)) -
                             (a->jm * (u - a->m_u[k]));
                envelope(a->m_torque, a->m_speed, c.w, &lo, &hi);
                double sat = np_max(lo, np_min(hi, tau));
                double cut = sat - tau;
                c.cuts += fabs(cut) > 1e-9 ? 1.0 : 0.0;
                c.h = c.h + h_gain * (sat - a->m_tau[k]);
                c.peak_w = np_max(c.peak_w, fabs(c.w));
                rate += -cut / a->jm;
                break;
            }
            default:
                break;
            }
        }
        double x2n = x2 + a->dt * rate;
        c.cost += (a->q1w * x1 * x1 + a->q2w * x2 * x2 + a->r * u * u) * a->dt;
        c.peak = np_max(c.peak, ax1);
        c.x1 = x1 + hdt * (x2 + x2n);
        c.x2 = x2n;
        if (tick) {
            /* the columns whose correction differs from the first one's leave the group,
             * in groups of equal corrections, from the state after this step */
            int32_t keep = gather(x, b, e), g = keep;
            while (g < e) {
                int32_t end = gather(x, g, e);
                Task *tk = &x->stack[x->top++];
                tk->b = g;
                tk->e = end;
                tk->k = k + 1;
                tk->hp = 1;
                tk->c = c;
                tk->c.pending = x->pend[g];
                g = end;
            }
            e = keep;
        }
    }
    for (int32_t j = b; j < e; j++) store_col(st, x->idx[j], &c);
}

/* The grouping key of column i: its hypothesis and its state, as bits. */
static void column_key(const ReplayArgs *a, const ReplayState *st, int32_t i, uint64_t *key) {
    Col c;
    load_col(st, i, &c);
    double v[KEY_LEN] = {a->beta ? a->beta[i] : 0.0, a->gamma ? a->gamma[i] : 0.0,
                         c.x1, c.x2, c.env, c.kap, c.cost, c.peak, c.pending,
                         c.h, c.w, c.peak_w, c.cuts};
    memcpy(key, v, sizeof v);
}

static int key_less(const uint64_t *keys, int32_t i, int32_t j) {
    const uint64_t *p = keys + (size_t)i * KEY_LEN, *q = keys + (size_t)j * KEY_LEN;
    for (int n = 0; n < KEY_LEN; n++)
        if (p[n] != q[n]) return p[n] < q[n];
    return i < j; /* equal keys stay in column order */
}

static int key_equal(const uint64_t *keys, int32_t i, int32_t j) {
    return memcmp(keys + (size_t)i * KEY_LEN, keys + (size_t)j * KEY_LEN,
                  KEY_LEN * sizeof(uint64_t)) == 0;
}

/* merge sort of idx[0..n) by key (tmp: n entries) */
static void sort_by_key(const uint64_t *keys, int32_t *idx, int32_t *tmp, int32_t n) {
    for (int32_t w = 1; w < n; w *= 2) {
        for (int32_t lo = 0; lo < n; lo += 2 * w) {
            int32_t mid = lo + w < n ? lo + w : n, hi = lo + 2 * w < n ? lo + 2 * w : n;
            int32_t i = lo, j = mid, o = lo;
            while (i < mid && j < hi) tmp[o++] = key_less(keys, idx[j], idx[i]) ? idx[j++] : idx[i++];
            while (i < mid) tmp[o++] = idx[i++];
            while (j < hi) tmp[o++] = idx[j++];
        }
        memcpy(idx, tmp, (size_t)n * sizeof *idx);
    }
}

/* Replay steps k0 <= k < k1 of every column; the body of ReplayRun.advance. */
void rwbr_replay_advance(const ReplayArgs *a, ReplayState *st, int32_t count, int32_t k0,
                         int32_t k1) {
    if (count <= 0) return;
    int hp = *st->has_pending;
    Ctx x = {a, st->m_h != NULL, NULL, NULL, NULL, 0};
    size_t n = (size_t)count;
    uint64_t *keys = malloc(n * KEY_LEN * sizeof *keys);
    int32_t *idx = malloc(n * sizeof *idx), *tmp = malloc(n * sizeof *tmp);
    double *pend = malloc(n * sizeof *pend);
    Task *stack = malloc(n * sizeof *stack);
    if (!keys || !idx || !tmp || !pend || !stack) {
        /* no memory for the groups: one column at a time (a group of one never splits) */
        int32_t one = 0;
        double p = 0.0;
        x.idx = &one;
        x.pend = &p;
        for (int32_t i = 0; i < count; i++) {
            Col c;
            one = i;
            load_col(st, i, &c);
            run_group(&x, st, 0, 1, c, k0, k1, hp);
        }
    } else {
        x.idx = idx;
        x.pend = pend;
        x.stack = stack;
        for (int32_t i = 0; i < count; i++) {
            column_key(a, st, i, keys + (size_t)i * KEY_LEN);
            idx[i] = i;
        }
        sort_by_key(keys, idx, tmp, count);
        int32_t b = 0;
        while (b < count) {
            int32_t e = b + 1;
            while (e < count && key_equal(keys, idx[b], idx[e])) e++;
            Col c;
            load_col(st, idx[b], &c);
            x.top = 0;
            run_group(&x, st, b, e, c, k0, k1, hp);
            while (x.top > 0) {
                Task t = stack[--x.top];
                run_group(&x, st, t.b, t.e, t.c, t.k, k1, t.hp);
            }
            b = e;
        }
    }
    free(keys);
    free(idx);
    free(tmp);
    free(pend);
    free(stack);
    /* a step applies the pending correction and a learner tick makes a new one */
    if (k1 > k0) hp = (k1 - 1) % a->every == 0;
    *st->has_pending = hp;
}
