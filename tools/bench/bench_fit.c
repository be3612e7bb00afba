/* bench_fit: fit N synthetic 500-point rail profiles (sigma 0.2 mm, 2 %
** outliers displaced 3..10 mm) on one core; print profiles/s, the mean and
** 95th-percentile CPU time per profile and the accuracy against the truth.
**
** usage: bench_fit [N [mode [gen [max_fit_points [icp [output]]]]]]
**   mode  ab | unworn (default unworn)
**   gen   own    60E1 head and upper web to z = -65 mm, unworn, random pose
**                +-5 deg / +-30 mm (tests/fit/synth_rail.h)   [default]
**         synth  54E1 worn heads of the synth module (rw_synth_head: field
**                side to z = -40, gauge side to z = -50 mm), random depths
**                (top 0..2, corner 0..4, face 0..2.4, flow 0..1 mm), pose as
**                the synth campaigns (1:20 inclination, 0.5 deg roll, sensor
**                offsets); the fitted profile also goes through rw_wear_rail
**                and W1, W2 and the worn area are compared with the truth
**   max_fit_points  0 = all (default: the library default)
**   icp   auto | always | never (default auto)
**   output kept | smooth (default kept): what goes to the wear figures
**   smooth_mm  half-window of the smoothing (default: the library default) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "synth_rail.h" /* tests/fit: the synthetic generator of the fit tests */
#include "railwear/fit.h"
#include "railwear/measure.h"
#include "railwear/nominal.h"
#include "railwear/synth.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the whole process (all threads, so that library worker
** threads count): the figure per core on a shared, loaded machine. */
static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

enum { NP = 500, K = 64 };
static rw_pt2 pts[K][NP], al[NP];
static rw_xform2 truth[K];
static rw_synth_truth wt[K];

static int die(const rw_error *e) {
  fprintf(stderr, "bench_fit: %s\n", e->msg);
  return 1;
}

int main(int argc, char **argv) {
  size_t N = argc > 1 ? (size_t)atol(argv[1]) : 2000;
  rw_fit_mode mode = (argc > 2 && !strcmp(argv[2], "ab")) ? RW_FIT_AB : RW_FIT_UNWORN;
  int gen_synth = argc > 3 && !strcmp(argv[3], "synth");
  rw_error e;
  rw_nominal *nom = NULL;
  if (rw_nominal_open(gen_synth ? RW_PTYPE_54E1 : RW_PTYPE_60E1, 0, &nom, &e)) return die(&e);
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = mode;
  if (argc > 4) o.max_fit_points = (size_t)atol(argv[4]);
  if (argc > 5)
    o.icp = !strcmp(argv[5], "always") ? RW_ICP_ALWAYS
            : !strcmp(argv[5], "never") ? RW_ICP_NEVER : RW_ICP_AUTO;
  if (argc > 6 && !strcmp(argv[6], "smooth")) o.output = RW_FIT_OUT_SMOOTH;
  if (argc > 7) o.smooth_mm = atof(argv[7]);
  rw_fitter *f = NULL;
  if (rw_fitter_open(nom, &o, &f, &e)) return die(&e);
  rw_wear *wear = NULL;
  rw_synth_head *head = NULL;
  if (gen_synth) {
    if (rw_wear_open(nom, NULL, &wear, &e)) return die(&e);
    if (rw_synth_head_open(nom, NULL, &head, &e)) return die(&e);
  }
  /* K distinct profiles made up front, cycled, so that making them is not
  ** timed */
  srail_rng r = {4242};
  for (size_t k = 0; k < K; k++) {
    if (!gen_synth) {
      srail_spec sp = {110.0, NP, 0.0, 0.0, 0.2, 0.02, {0, 0, 0}, 1000 + k};
      sp.m = (rw_xform2){(10.0 * srail_u01(&r) - 5.0) * M_PI / 180.0,
                         60.0 * srail_u01(&r) - 30.0, 60.0 * srail_u01(&r) - 30.0};
      truth[k] = sp.m;
      srail_make(nom, &sp, pts[k], NULL);
      continue;
    }
    rw_synth_shape sh = {2.0 * srail_u01(&r), 4.0 * srail_u01(&r), 0, 1.0 * srail_u01(&r)};
    sh.face_mm = 0.6 * sh.corner_mm;
    if (rw_synth_head_truth(head, &sh, &wt[k], &e)) return die(&e);
    if (rw_synth_head_points(head, &sh, NP, pts[k], &e)) return die(&e);
    truth[k] = (rw_xform2){-atan(1.0 / 20.0) + 0.5 * M_PI / 180.0 * srail_gauss(&r),
                           25.0 + 8.0 * (2 * srail_u01(&r) - 1), -60.0 + 5.0 * (2 * srail_u01(&r) - 1)};
    for (size_t j = 0; j < NP; j++) {
      rw_pt2 p = rw_xform2_apply(truth[k], pts[k][j]);
      p.y += 0.2 * srail_gauss(&r);
      p.z += 0.2 * srail_gauss(&r);
      if (srail_u01(&r) < 0.02) {
        double a = 3.0 + 7.0 * srail_u01(&r);
        p.z += srail_u01(&r) < 0.5 ? -a : a;
      }
      pts[k][j] = p;
    }
  }
  double *t = malloc(N * sizeof *t);
  double w1max = 0, w1sum = 0, w2max = 0, w2sum = 0;
  double mw1max = 0, mw2max = 0, aemax = -1e9, aemin = 1e9, aesum = 0;
  size_t good = 0, icp = 0, iters = 0, rounds = 0, area_ok = 0, nw = 0;
  rw_pt2 c, gp;
  rw_nominal_point(nom, RW_NP_CROWN, &c, NULL, NULL);
  rw_nominal_point(nom, RW_NP_GAUGE, &gp, NULL, NULL);
  double t0 = now_s(), c0 = cpu_s();
  for (size_t i = 0; i < N; i++) {
    rw_fit_result res;
    double a = cpu_s();
    if (rw_fit_profile(f, pts[i % K], NP, &res, al, NP, &e)) return die(&e);
    t[i] = cpu_s() - a;
    good += res.quality == RW_FITQ_GOOD;
    icp += res.icp_used != 0;
    iters += (size_t)res.iterations;
    rounds += (size_t)res.rounds;
    rw_xform2 ex = rw_xform2_compose(res.xf, truth[i % K]);
    rw_pt2 c2 = rw_xform2_apply(ex, c), g2 = rw_xform2_apply(ex, gp);
    double w1 = fabs(c2.z - c.z), w2 = fabs(g2.y - gp.y);
    w1sum += w1;
    w2sum += w2;
    if (w1 > w1max) w1max = w1;
    if (w2 > w2max) w2max = w2;
    if (gen_synth && i < K) { /* wear figures once per distinct profile, untimed */
      rw_rail_wear w;
      if (rw_wear_rail(wear, al, res.n_aligned, &w, &e)) return die(&e);
      const rw_synth_truth *tr = &wt[i];
      double d1 = fabs(w.w1_mm - tr->w1_mm), d2 = fabs(w.w2_mm - tr->w2_mm);
      double da = w.area_total_mm2 - tr->area_total_mm2;
      if (d1 > mw1max) mw1max = d1;
      if (d2 > mw2max) mw2max = d2;
      if (da > aemax) aemax = da;
      if (da < aemin) aemin = da;
      aesum += fabs(da);
      double tol = fmax(1.0, 0.02 * tr->area_total_mm2);
      area_ok += mode == RW_FIT_UNWORN ? fabs(da) <= tol : da <= 1.0;
      nw++;
    }
  }
  double total = now_s() - t0, ctotal = cpu_s() - c0;
  qsort(t, N, sizeof *t, cmp_d);
  double mean = 0;
  for (size_t i = 0; i < N; i++) mean += t[i];
  mean /= (double)N;
  printf("bench_fit: %zu profiles x %d points, mode %s, generator %s, max_fit_points %zu, "
         "output %s\n", N, NP, mode == RW_FIT_AB ? "ab" : "unworn",
         gen_synth ? "synth (54E1 worn)" : "own (60E1)", o.max_fit_points,
         o.output == RW_FIT_OUT_SMOOTH ? "smooth" : "kept");
  printf("  CPU: %.0f profiles/s, mean %.1f us, 95%% %.1f us, max %.1f us per profile\n",
         (double)N / ctotal, 1e6 * mean, 1e6 * t[(size_t)(0.95 * (double)(N - 1))], 1e6 * t[N - 1]);
  printf("  wall: %.0f profiles/s (depends on the machine's load)\n", (double)N / total);
  printf("  good %zu/%zu, icp %zu, mean solver rounds %.2f, iterations %.2f\n", good, N, icp,
         (double)rounds / (double)N, (double)iters / (double)N);
  printf("  transform error vs truth: vertical at the crown mean %.4f max %.4f mm; lateral at "
         "the gauge point mean %.4f max %.4f mm\n",
         w1sum / (double)N, w1max, w2sum / (double)N, w2max);
  if (nw)
    printf("  wear (rw_wear_rail) vs truth over %zu profiles: |dW1| max %.4f, |dW2| max %.4f mm, "
           "area error %.3f..%.3f mm^2 (mean |.| %.3f); area bar met %zu/%zu\n",
           nw, mw1max, mw2max, aemin, aemax, aesum / (double)nw, area_ok, nw);
  free(t);
  rw_synth_head_close(head);
  rw_wear_close(wear);
  rw_fitter_close(f);
  rw_nominal_close(nom);
  return 0;
}
