/* One plain C episode of rwbr's model: the reference cost of `rwbr sweep`'s vectorised episodes.
 *
 * The same model as rwbr_sim/plant.py + rwbr_control/tsmc.py + rwbr_tools/episode.py, for plain
 * TSMC (kappa = 0): eq. 1 with the true parameters, RK4 steps of 1 ms, the torque held over each
 * 20 ms control period (50 Hz zero-order hold), d2 of eq. 27 (case 1) or eq. 28 (case 2) sampled
 * at every RK4 stage time, the TSMC of eq. 5 on the nominal model (eq. 3 inverted), and V_c of
 * eq. 11 (X^T Q X by the trapezoid rule on the RK4 steps, r u^2 with u held). No noise, no
 * actuator limits (the paper's study). Prints V_c so it can be checked against Python.
 *
 * Two timings: "inline" evaluates d2 at the stage times inside the episode, as one scalar
 * episode must; "shared" reads d2 from a table made once (not timed), as a sweep of many plants
 * on the same case can, and as rwbr's vectorised episodes do (d2 is common to the batch).
 *
 *     gcc -O2 -o episode episode.c -lm && ./episode [case] [duration_s] [repeats] [phi0]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const double G = 9.81;
/* true (simulation) and nominal (controller) parameters, section 4.1 */
static const double J = 0.033, I2 = 0.0040, M = 0.2742;
static const double JN = 0.0368, I2N = 0.0035, MN = 0.2544;
/* TSMC gains of eq. 25 */
static const double A0 = 3.0, B0 = 1.0, A1 = 2.0, B1 = 1.0, X1_FLOOR = 1e-4;
static const double R0 = 17.0 / 19.0, R1 = 17.0 / 19.0;
static const double FREQS[6] = {1.0, 3.0, 7.0, 11.0, 13.0, 15.0};
static const double PULSES[4][3] = {{10.0, 12.0, 0.2}, {30.0, 32.0, 0.2},
                                    {20.0, 22.0, -0.2}, {40.0, 42.0, -0.2}};

static double d2(int c, double t) {
  double s = 0.0;
  for (int j = 0; j < 6; j++) s += sin(t * FREQS[j]);
  double out = 0.02 * s;
  if (c == 2)
    for (int k = 0; k < 4; k++) out += (t >= PULSES[k][0] && t < PULSES[k][1]) ? PULSES[k][2] : 0.0;
  return out;
}

static double odd_pow(double x, double r) { return copysign(pow(fabs(x), r), x); }

typedef struct {
  double v_c, fell_at, peak_w;
  int fell;
} Result;

/* d2 at every stage time of the episode: steps x (2n + 1) values, the same times as inline */
static double *d2_table(int c, double duration, int n, double dt) {
  const int steps = (int)lround(duration * 50.0);
  const double h = dt / n;
  double *tab = malloc(sizeof(double) * (size_t)steps * (2 * n + 1));
  double t = 0.0;
  for (int k = 0; k < steps; k++, t = t + dt)
    for (int i = 0; i <= 2 * n; i++) tab[(size_t)k * (2 * n + 1) + i] = d2(c, t + 0.5 * h * i);
  return tab;
}

static Result episode(int c, double duration, double phi0, const double *table) {
  const double dt = 1.0 / 50.0, fall = M_PI / 3.0;
  const int n = (int)ceil(dt / 1e-3 - 1e-9);
  const double h = dt / n, mg = M * G, jm = J - I2, inv_i2 = 1.0 / I2;
  const int steps = (int)lround(duration * 50.0);
  double phi = phi0, phid = 0.0, th = 0.0, thd = 0.0, t = 0.0;
  double v_state = 0.0, v_eff = 0.0, peak_w = 0.0;
  double dd[2 * 64 + 1], e[2 * 64 + 1];
  Result res = {0.0, -1.0, 0.0, 0};
  for (int k = 0; k < steps; k++) {
    /* TSMC of eq. 5 (kappa = 0), eq. 3 inverted with nominal parameters */
    double x1 = phi, x2 = phid;
    double s = x2 + A0 * x1 + B0 * odd_pow(x1, R0);
    double dpow = R0 * pow(fmax(fabs(x1), X1_FLOOR), R0 - 1.0) * x2;
    double u = -(A0 * x2 + B0 * dpow) - (A1 * s + B1 * odd_pow(s, R1));
    double tau = MN * G * sin(phi) - (JN - I2N) * u;
    /* plant: torque held for dt, RK4 steps of h */
    for (int i = 0; i <= 2 * n; i++) {
      e[i] = table ? table[(size_t)k * (2 * n + 1) + i] : d2(c, t + 0.5 * h * i);
      dd[i] = 0.0 - e[i];
    }
    double cost = 0.0, prev_c = phi * phi + phid * phid;
    for (int j = 0; j < n; j++) {
      double da = dd[2 * j], db = dd[2 * j + 1], dc = dd[2 * j + 2];
      double ea = e[2 * j], eb = e[2 * j + 1], ec = e[2 * j + 2];
      double a1 = (mg * sin(phi) - tau + da) / jm, w1 = (tau + ea) * inv_i2 - a1;
      double p2 = phi + 0.5 * h * phid, v2 = phid + 0.5 * h * a1;
      double a2 = (mg * sin(p2) - tau + db) / jm, w2 = (tau + eb) * inv_i2 - a2;
      double p3 = phi + 0.5 * h * v2, v3 = phid + 0.5 * h * a2;
      double a3 = (mg * sin(p3) - tau + db) / jm, w3 = (tau + eb) * inv_i2 - a3;
      double p4 = phi + h * v3, v4 = phid + h * a3;
      double a4 = (mg * sin(p4) - tau + dc) / jm, w4 = (tau + ec) * inv_i2 - a4;
      phi = phi + h / 6.0 * (phid + 2.0 * v2 + 2.0 * v3 + v4);
      phid = phid + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      th = th + h / 6.0 * (thd + 2.0 * (thd + 0.5 * h * w1) + 2.0 * (thd + 0.5 * h * w2) + (thd + h * w3));
      thd = thd + h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
      double cc = phi * phi + phid * phid;
      cost = cost + 0.5 * h * (prev_c + cc);
      prev_c = cc;
      if (fabs(thd) > peak_w) peak_w = fabs(thd);
      if (fabs(phi) > fall) res.fell = 1;
    }
    t = t + dt;
    v_state += cost;
    v_eff += u * u * dt;
    if (res.fell) {
      res.fell_at = t;
      break;
    }
  }
  res.v_c = v_state + v_eff;
  res.peak_w = peak_w + 0.0 * th; /* th is integrated as in Python; keep it live */
  return res;
}

int main(int argc, char **argv) {
  int c = argc > 1 ? atoi(argv[1]) : 1;
  double duration = argc > 2 ? atof(argv[2]) : 50.0;
  int repeats = argc > 3 ? atoi(argv[3]) : 20;
  double phi0 = argc > 4 ? atof(argv[4]) : 0.1;
  if ((c != 1 && c != 2) || !(duration > 0.0) || repeats < 1) {
    fprintf(stderr, "usage: episode [case 1|2] [duration_s > 0] [repeats >= 1] [phi0]\n");
    return 2;
  }
  const int n = (int)ceil((1.0 / 50.0) / 1e-3 - 1e-9);
  double *table = d2_table(c, duration, n, 1.0 / 50.0);
  Result r = {0}, rs = {0};
  double best = 1e30, best_shared = 1e30;
  for (int i = 0; i < repeats; i++) {
    struct timespec a, b, d;
    clock_gettime(CLOCK_MONOTONIC, &a);
    r = episode(c, duration, phi0, NULL);
    clock_gettime(CLOCK_MONOTONIC, &b);
    rs = episode(c, duration, phi0, table);
    clock_gettime(CLOCK_MONOTONIC, &d);
    double ms = (b.tv_sec - a.tv_sec) * 1e3 + (b.tv_nsec - a.tv_nsec) * 1e-6;
    double ms_s = (d.tv_sec - b.tv_sec) * 1e3 + (d.tv_nsec - b.tv_nsec) * 1e-6;
    if (ms < best) best = ms;
    if (ms_s < best_shared) best_shared = ms_s;
  }
  free(table);
  if (rs.v_c != r.v_c) {
    fprintf(stderr, "shared-d2 episode differs: %.17g vs %.17g\n", rs.v_c, r.v_c);
    return 1;
  }
  printf("V_c %.17g fell %d fell_at %.17g peak_wheel_speed %.17g ms_inline %.4f ms_shared %.4f\n",
         r.v_c, r.fell, r.fell_at, r.peak_w, best, best_shared);
  return 0;
}
