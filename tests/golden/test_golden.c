/*
** Golden accuracy test of the wear figures (issue 2; doc/wear.md,
** "Measured accuracy").  Data-driven: synthetic recording-car profiles
** (tests/golden/golden_gen.h) with noise sigma 0.2 mm and 2 % outliers in a
** realistic sensor frame, straights, high and low rails (crown wear,
** gauge-corner and gauge-face wear, field-side flow), 54E1 heads seen from
** the field-side under-head slope to the gauge-side web, at three densities:
** 500 points per profile (0.38 mm, a recording car) and 250 (0.76 mm, the
** fixtures/demo set).  Each profile is measured with the TRUE transform
** (estimator error alone) and after rw_fitter in `unworn` and `ab` mode
** (fit + estimator), and compared with the construction truth of
** rw_synth_head_truth (never the measure module).
**
** Bars (statistics over the profiles of a set):
**   B1  W1, W2:  |mean error| <= 0.05 mm and P90 |error| <= 0.05 mm
**       (unworn mode, and true-xf as the estimator's own share)
**   B2  unworn mode: |area_total - truth| <= max(1 mm^2, 2 % of truth)
**       for >= 90 % of the profiles
**   B3  ab mode: area_total - truth <= 1 mm^2 for >= 90 % of the profiles
** Where a bar is not met the test asserts what IS achieved (the measured
** value plus a small margin, in the LIMITS table below, each commented with
** the value measured when it was set) so that a regression fails; the gap
** and its cause are reported in doc/wear.md.
**
** A third set at 4,000 points (0.048 mm) asserts the bars themselves.
**
** Environment: RW_GOLDEN_N (profiles per set, default 300),
** RW_GOLDEN_NPTS=N adds a set at N points (printed, never asserted; seed
** RW_GOLDEN_SEED, default 777),
** RW_GOLDEN_VERBOSE=1 lists the profiles with an area error above 6 mm^2,
** RW_GOLDEN_EST=point (point1) measures with the exact point reading
** (with smooth_mm = 1) instead, RW_GOLDEN_NOASSERT=1 only prints: these
** reproduce the tables of doc/wear.md.
*/
#include <stdio.h>
#include <time.h>

#include "golden_gen.h"
#include "rwtest.h"

/* fit_z / fit_y: the fit's own error, i.e. how far the fitted transform
** moves the nominal crown vertically and the gauge point laterally from
** where the true transform puts them (0 for true-xf). */
enum { F_W1 = 0, F_W2, F_W3, F_AREA, F_AG, F_AF, F_FZ, F_FY, NFIG };
static const char *fig_name[NFIG] = {"W1", "W2", "W3", "area", "area_g", "area_f",
                                     "fit_z", "fit_y"};

enum { M_TRUE = 0, M_UNWORN, M_AB, NMODE };
static const char *mode_name[NMODE] = {"true-xf", "unworn", "ab"};

typedef struct set_result {
  gg_stat st[NMODE][NFIG];
  size_t area_ok[NMODE];   /* |err| <= max(1, 2 % truth) */
  size_t area_le1[NMODE];  /* err <= 1 mm^2 */
  size_t net_le1[NMODE];   /* net area (loss - gain, paper 001's "difference
                           ** in area") - truth's net <= 1 mm^2 */
  size_t n[NMODE];
  size_t fit_bad[NMODE];
} set_result;

static void run_set(const rw_nominal *nom, size_t npts, int nprof, uint64_t seed,
                    const rw_wear_opts *wo, set_result *R) {
  memset(R, 0, sizeof *R);
  rw_error e;
  rw_synth_head *h = NULL;
  assert_int_equal(rw_synth_head_open(nom, NULL, &h, &e), RW_OK);
  rw_wear *w = NULL;
  if (rw_wear_open(nom, wo, &w, &e) != RW_OK) fail_msg("rw_wear_open: %s", e.msg);
  rw_fitter *fit[2] = {NULL, NULL};
  for (int k = 0; k < 2; k++) {
    rw_fit_opts fo;
    rw_fit_opts_init(&fo);
    fo.mode = k == 0 ? RW_FIT_UNWORN : RW_FIT_AB;
    fo.output = RW_FIT_OUT_KEPT;
    if (rw_fitter_open(nom, &fo, &fit[k], &e) != RW_OK) fail_msg("rw_fitter_open: %s", e.msg);
  }
  rw_pt2 *pts = malloc(npts * sizeof *pts), *al = malloc(npts * sizeof *al);
  rw_pt2 crown, gauge;
  assert_int_equal(rw_nominal_point(nom, RW_NP_CROWN, &crown, NULL, NULL), RW_OK);
  assert_int_equal(rw_nominal_point(nom, RW_NP_GAUGE, &gauge, NULL, NULL), RW_OK);
  for (int k = 0; k < nprof; k++) {
    gg_case c;
    assert_int_equal(gg_make(h, seed, k, npts, 0.2, 0.02, &c, pts), 0);
    for (int m = 0; m < NMODE; m++) {
      size_t na = npts;
      rw_xform2 ex = RW_XFORM2_IDENTITY; /* fitted o true: identity if exact */
      if (m == M_TRUE) {
        rw_xform2 inv = rw_xform2_invert(c.x);
        for (size_t j = 0; j < npts; j++) al[j] = rw_xform2_apply(inv, pts[j]);
      } else {
        rw_fit_result fr;
        if (rw_fit_profile(fit[m - 1], pts, npts, &fr, al, npts, &e) != RW_OK)
          fail_msg("rw_fit_profile: %s", e.msg);
        if (fr.quality == RW_FITQ_FAILED) {
          R->fit_bad[m]++;
          continue;
        }
        na = fr.n_aligned;
        ex = rw_xform2_compose(fr.xf, c.x);
      }
      rw_pt2 c2 = rw_xform2_apply(ex, crown), g2 = rw_xform2_apply(ex, gauge);
      rw_rail_wear r;
      if (rw_wear_rail(w, al, na, &r, &e) != RW_OK) fail_msg("rw_wear_rail: %s", e.msg);
      const rw_synth_truth *t = &c.truth;
      double err[NFIG] = {r.w1_mm - t->w1_mm, r.w2_mm - t->w2_mm, r.w3_mm - t->w3_mm,
                          r.area_total_mm2 - t->area_total_mm2,
                          r.area_gauge_mm2 - t->area_gauge_mm2,
                          r.area_field_mm2 - t->area_field_mm2,
                          c2.z - crown.z, g2.y - gauge.y};
      for (int f = 0; f < NFIG; f++) gg_push(&R->st[m][f], err[f]);
      if (getenv("RW_GOLDEN_VERBOSE") && fabs(err[F_AREA]) > 6 && m != M_AB)
        print_message("  case %d %s role %d: W1 %+.3f W2 %+.3f area %.2f truth %.2f (g %.2f/%.2f "
                      "f %.2f/%.2f) gain %.2f/%.2f noise %.3f flags %u n %zu\n",
                      k, mode_name[m], (int)c.role, err[F_W1], err[F_W2], r.area_total_mm2,
                      t->area_total_mm2, r.area_gauge_mm2, t->area_gauge_mm2, r.area_field_mm2,
                      t->area_field_mm2, r.gain_total_mm2, t->gain_total_mm2, r.noise_mm, r.flags, na);
      R->n[m]++;
      if (fabs(err[F_AREA]) <= fmax(1.0, 0.02 * t->area_total_mm2)) R->area_ok[m]++;
      if (err[F_AREA] <= 1.0) R->area_le1[m]++;
      if ((r.area_total_mm2 - r.gain_total_mm2) - (t->area_total_mm2 - t->gain_total_mm2) <= 1.0)
        R->net_le1[m]++;
    }
  }
  free(pts);
  free(al);
  rw_fitter_close(fit[0]);
  rw_fitter_close(fit[1]);
  rw_wear_close(w);
  rw_synth_head_close(h);
}

static void print_set(const char *title, const set_result *R) {
  print_message("%s\n", title);
  print_message("  %-8s %-7s %8s %8s %8s %8s\n", "mode", "figure", "mean", "rms", "P90|e|",
                "P10..P90");
  for (int m = 0; m < NMODE; m++) {
    for (int f = 0; f < NFIG; f++) {
      const gg_stat *s = &R->st[m][f];
      print_message("  %-8s %-7s %+8.3f %8.3f %8.3f %+.2f..%+.2f\n", mode_name[m], fig_name[f],
                    gg_mean(s), gg_rms(s), gg_pabs(s, 0.9), gg_pq(s, 0.1), gg_pq(s, 0.9));
    }
    print_message("  %-8s profiles %zu (fit failed %zu): area within max(1, 2%%) %.0f %%, "
                  "area - truth <= 1 mm^2 %.0f %%, net area - truth's <= 1 mm^2 %.0f %%\n",
                  mode_name[m], R->n[m], R->fit_bad[m],
                  100.0 * (double)R->area_ok[m] / (double)(R->n[m] ? R->n[m] : 1),
                  100.0 * (double)R->area_le1[m] / (double)(R->n[m] ? R->n[m] : 1),
                  100.0 * (double)R->net_le1[m] / (double)(R->n[m] ? R->n[m] : 1));
  }
}

static void free_set(set_result *R) {
  for (int m = 0; m < NMODE; m++)
    for (int f = 0; f < NFIG; f++) gg_free(&R->st[m][f]);
}

static int nprof_env(void) {
  const char *s = getenv("RW_GOLDEN_N");
  int n = s ? atoi(s) : 0;
  return n > 0 ? n : 300;
}

/* LIMITS[density][mode]: the asserted ceilings.  Bars (B1..B3 above) where
** they are met; otherwise the measured value (comment) plus a margin of
** about 3 standard errors of the statistic over nprof profiles. */
typedef struct limits {
  double w_mean, w1_p90, w2_p90; /* mm */
  double area_ok_frac;           /* B2 (unworn, true-xf) or B3 (ab): >= */
  double area_mean;              /* |mean area error| <= (not for ab), mm^2:
                                 ** noise must not read as wear (the point
                                 ** reading is +3.1 mm^2 here) */
} limits;

static void check(const set_result *R, int m, const limits *L, const char *what) {
  double mw1 = gg_mean(&R->st[m][F_W1]), mw2 = gg_mean(&R->st[m][F_W2]);
  double p1 = gg_pabs(&R->st[m][F_W1], 0.9), p2 = gg_pabs(&R->st[m][F_W2], 0.9);
  double n = (double)R->n[m];
  double frac = m == M_AB ? (double)R->area_le1[m] / n : (double)R->area_ok[m] / n;
  if (m == M_AB)
    print_message("%s %s: area - truth <= 1 mm^2 for %.2f (>= %.2f)\n", what, mode_name[m],
                  frac, L->area_ok_frac);
  else
    print_message("%s %s: |mean| W1 %.3f W2 %.3f (<= %.3f), P90 W1 %.3f (<= %.3f) "
                  "W2 %.3f (<= %.3f), area ok %.2f (>= %.2f), |mean area| %.2f (<= %.2f)\n",
                  what, mode_name[m], fabs(mw1), fabs(mw2), L->w_mean, p1, L->w1_p90, p2,
                  L->w2_p90, frac, L->area_ok_frac, fabs(gg_mean(&R->st[m][F_AREA])),
                  L->area_mean);
  assert_true(R->n[m] >= 0.95 * (double)(R->n[m] + R->fit_bad[m]));
  if (getenv("RW_GOLDEN_NOASSERT")) return;
  assert_true(frac >= L->area_ok_frac);
  /* ab: W1/W2 are lower bounds by design, B3 only (on the loss and on the
  ** net difference of areas alike) */
  if (m == M_AB) {
    assert_true((double)R->net_le1[m] / n >= L->area_ok_frac);
    return;
  }
  assert_true(fabs(gg_mean(&R->st[m][F_AREA])) <= L->area_mean);
  assert_true(fabs(mw1) <= L->w_mean);
  assert_true(fabs(mw2) <= L->w_mean);
  assert_true(p1 <= L->w1_p90);
  assert_true(p2 <= L->w2_p90);
}

static void golden_density(size_t npts, uint64_t seed, const limits L[NMODE]) {
  rw_nominal *nom = NULL;
  rw_error e;
  assert_int_equal(rw_nominal_open(RW_PTYPE_54E1, 0, &nom, &e), RW_OK);
  rw_wear_opts wo;
  rw_wear_opts_default(&wo); /* the library defaults (AUTO -> ROBUST here) */
  const char *est = getenv("RW_GOLDEN_EST"); /* "point": the exact reading, for
                                             ** the comparison in doc/wear.md */
  if (est && !strcmp(est, "point")) wo.est = RW_WEAR_EST_POINT;
  if (est && !strcmp(est, "point1")) {
    wo.est = RW_WEAR_EST_POINT;
    wo.smooth_mm = 1.0;
  }
  set_result R;
  int np = nprof_env();
  clock_t t0 = clock();
  run_set(nom, npts, np, seed, &wo, &R);
  char title[128];
  snprintf(title, sizeof title, "54E1, %zu points per profile, %d profiles, seed %llu (%.1f s)",
           npts, np, (unsigned long long)seed, (double)(clock() - t0) / CLOCKS_PER_SEC);
  print_set(title, &R);
  /* the robust reading was used (noise 0.2 mm >> noise_floor_mm) */
  char what[32];
  snprintf(what, sizeof what, "%zu pts", npts);
  for (int m = 0; m < NMODE; m++) check(&R, m, &L[m], what);
  free_set(&R);
  rw_nominal_close(nom);
}

/* Measured with the defaults at these seeds, 300 profiles (robust reading,
** doc/wear.md "Measured accuracy"); a ceiling is the bar where the bar is
** met, else the measured value plus about 10 % (fractions: minus 0.04). */
static void test_golden_500(void **st) {
  (void)st;
  static const limits L[NMODE] = {
      /* true-xf: P90 W1 0.076, W2 0.103; area ok 0.81; mean area -0.11 */
      {0.05, 0.085, 0.115, 0.77, 0.3},
      /* unworn: P90 W1 0.077, W2 0.109; area ok 0.68; mean area -0.07 */
      {0.05, 0.085, 0.125, 0.63, 0.3},
      /* ab: area - truth <= 1 mm^2 for 1.00 (bar B3 met) */
      {0, 0, 0, 0.90, 0},
  };
  golden_density(500, 20261212, L);
}

static void test_golden_250(void **st) {
  (void)st;
  static const limits L[NMODE] = {
      /* true-xf: P90 W1 0.104, W2 0.150; area ok 0.62; mean area -0.15 */
      {0.05, 0.115, 0.165, 0.56, 0.3},
      /* unworn: P90 W1 0.117, W2 0.164; area ok 0.51; mean area -0.15 */
      {0.05, 0.130, 0.180, 0.47, 0.3},
      /* ab: 1.00 (bar B3 met) */
      {0, 0, 0, 0.90, 0},
  };
  golden_density(250, 42, L);
}

/* 4,000 points per profile (0.048 mm): the density at which the scatter
** of a single profile fits the bars; the bars B1..B3 themselves are
** asserted (doc/wear.md, "Measured accuracy": at 500 points the noise
** alone spreads W2 and the area beyond them, whatever the estimator). */
static void test_golden_dense(void **st) {
  (void)st;
  static const limits L[NMODE] = {
      /* true-xf: P90 W1 0.032, W2 0.042; area ok 1.00 */
      {0.05, 0.05, 0.05, 0.90, 0.3},
      /* unworn: P90 W1 0.034, W2 0.048; area ok 0.97 */
      {0.05, 0.05, 0.05, 0.90, 0.3},
      /* ab: 1.00 */
      {0, 0, 0, 0.90, 0},
  };
  golden_density(4000, 777, L);
}

/* RW_GOLDEN_NPTS=N: one more set at N points per profile, printed only. */
static void test_golden_env(void **st) {
  (void)st;
  const char *s = getenv("RW_GOLDEN_NPTS");
  if (!s || atoi(s) < 50) {
    skip();
    return;
  }
  static const limits L[NMODE] = {{1e9, 1e9, 1e9, 0, 1e9}, {1e9, 1e9, 1e9, 0, 1e9}, {0, 0, 0, 0, 0}};
  const char *sd = getenv("RW_GOLDEN_SEED");
  golden_density((size_t)atoi(s), sd ? strtoull(sd, NULL, 10) : 777, L);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_golden_500),
      cmocka_unit_test(test_golden_250),
      cmocka_unit_test(test_golden_dense),
      cmocka_unit_test(test_golden_env),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
