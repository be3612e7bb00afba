/* Tests of the fit module against synthetic profiles with known truth.
**
** Every measured profile is made by synth_rail.h from the exact nominal
** definition, a known wear, a known NOMINAL -> MEASURED transform m, seeded
** noise and outliers.  The fitter must return xf ~ m^-1; the error is
** measured as the displacement of the nominal crown and gauge point under
** xf o m (identity when exact) and its rotation. */
#include <math.h>

#include "railwear/fit.h"
#include "railwear/nominal.h"
#include "railwear/synth.h"
#include "rwtest.h"
#include "synth_rail.h"

#define DEG (M_PI / 180.0)
#define NMAX 2000

typedef struct fit_err {
  double crown_dy, crown_dz, gauge_dy, gauge_dz, dtheta;
} fit_err;

static fit_err transform_error(const rw_nominal *nom, rw_xform2 xf, rw_xform2 m) {
  rw_xform2 e = rw_xform2_compose(xf, m);
  rw_pt2 c, g;
  rw_nominal_point(nom, RW_NP_CROWN, &c, NULL, NULL);
  rw_nominal_point(nom, RW_NP_GAUGE, &g, NULL, NULL);
  rw_pt2 c2 = rw_xform2_apply(e, c), g2 = rw_xform2_apply(e, g);
  fit_err r = {c2.y - c.y, c2.z - c.z, g2.y - g.y, g2.z - g.z, e.theta_rad};
  return r;
}

static rw_nominal *open_nominal(rw_profile_type t) {
  rw_nominal *n = NULL;
  rw_error e;
  if (rw_nominal_open(t, 0, &n, &e)) fail_msg("nominal: %s", e.msg);
  return n;
}

static srail_spec default_spec(void) {
  srail_spec sp = {0};
  sp.half_arc_mm = 110.0; /* head and upper web, to z ~ -65 mm */
  sp.n = 500;
  sp.sigma_mm = 0.2;
  sp.outlier_frac = 0.02;
  sp.m = (rw_xform2){2.5 * DEG, -18.0, 42.0};
  sp.seed = 12345;
  return sp;
}

typedef struct run_out {
  rw_fit_result res;      /* res.flags points to flags[] below */
  fit_err err;
  size_t n_true_outliers, n_true_found;
} run_out;

static uint8_t run_flags[NMAX]; /* copy of the last run's flags */

static run_out run_fit(const rw_nominal *nom, const rw_fit_opts *o,
                       const srail_spec *sp) {
  static rw_pt2 pts[NMAX], al[NMAX];
  static unsigned char isout[NMAX];
  run_out r;
  memset(&r, 0, sizeof r);
  r.n_true_outliers = srail_make(nom, sp, pts, isout);
  rw_fitter *f = NULL;
  rw_error e;
  if (rw_fitter_open(nom, o, &f, &e)) fail_msg("open: %s", e.msg);
  if (rw_fit_profile(f, pts, sp->n, &r.res, al, NMAX, &e)) fail_msg("fit: %s", e.msg);
  r.err = transform_error(nom, r.res.xf, sp->m);
  memcpy(run_flags, r.res.flags, sp->n);
  r.res.flags = run_flags; /* the fitter's copy dies with it */
  for (size_t i = 0; i < sp->n; i++)
    if (isout[i] && (r.res.flags[i] & RW_FITPT_OUTLIER)) r.n_true_found++;
  print_message("  mode %d q=%s (%s) rms=%.3f sd=%.4f used=%zu zone=%zu inl=%zu out=%zu/%zu(true %zu) "
                "it=%d rounds=%d icp=%d | crown (%.4f, %.4f) gauge (%.4f, %.4f) dth %.3f mrad\n",
                (int)o->mode, rw_fit_quality_name(r.res.quality), rw_fit_reason_name(r.res.reason),
                r.res.rms_mm, r.res.sd_mm, r.res.n_used, r.res.n_zone, r.res.n_inliers,
                r.n_true_found, r.res.n_outliers, r.n_true_outliers, r.res.iterations,
                r.res.rounds, r.res.icp_used, r.err.crown_dy, r.err.crown_dz, r.err.gauge_dy,
                r.err.gauge_dz, r.err.dtheta * 1e3);
  rw_fitter_close(f);
  return r;
}

/* The error components where wear is read: vertical at the crown (W1),
** lateral at the gauge point (W2); all four components and the rotation
** bounded too. */
static void assert_close(const run_out *r, double tol_w_mm, double tol_mm,
                         double tol_rad) {
  assert_int_equal(r->res.quality, RW_FITQ_GOOD);
  assert_near(r->err.crown_dz, 0, tol_w_mm);
  assert_near(r->err.gauge_dy, 0, tol_w_mm);
  assert_near(r->err.crown_dy, 0, tol_mm);
  assert_near(r->err.gauge_dz, 0, tol_mm);
  assert_near(r->err.dtheta, 0, tol_rad);
}

/* Noise-free, outlier-free: both modes must recover the transform to the
** sampling accuracy of the nominal polyline. */
static void test_exact_both_modes(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  srail_spec sp = default_spec();
  sp.sigma_mm = 0;
  sp.outlier_frac = 0;
  for (int mode = RW_FIT_AB; mode <= RW_FIT_UNWORN; mode++) {
    rw_fit_opts o;
    rw_fit_opts_init(&o);
    o.mode = (rw_fit_mode)mode;
    run_out r = run_fit(nom, &o, &sp);
    assert_close(&r, 2e-3, 2e-3, 5e-5);
    assert_true(r.res.rms_mm < 5e-3);
    assert_int_equal(r.res.n_outliers, 0);
    assert_int_equal(r.res.icp_used, 0);
  }
  rw_nominal_close(nom);
}

/* sigma 0.2 mm per coordinate and 2 % outliers of 3..10 mm over 24 seeds
** and poses (+-5 deg, tens of mm).  The noise floor of a 500-point profile
** is about 0.02 mm (1 sigma) in unworn mode, so each fit is held to 0.06 mm
** and the mean absolute error over the seeds to 0.025 mm (W1/W2 points);
** ab mode fits fewer points (crown and gauge face only) and is held to
** 0.06 / 0.15 mm.  Each true outlier displaced more than 1.5 mm off the
** profile must be removed by step 1. */
static void test_noise_outliers_both_modes(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  const rw_profile *np = rw_nominal_profile(nom);
  enum { NSEED = 24 };
  for (int mode = RW_FIT_AB; mode <= RW_FIT_UNWORN; mode++) {
    double sum_w1 = 0, sum_w2 = 0, sum_th = 0;
    srail_rng pr = {99 + (uint64_t)mode};
    for (int k = 0; k < NSEED; k++) {
      srail_spec sp = default_spec();
      sp.m = (rw_xform2){(10.0 * srail_u01(&pr) - 5.0) * DEG, 80.0 * srail_u01(&pr) - 40.0,
                         80.0 * srail_u01(&pr) - 40.0};
      sp.seed = 1000 + (uint64_t)k;
      rw_fit_opts o;
      rw_fit_opts_init(&o);
      o.mode = (rw_fit_mode)mode;
      run_out r = run_fit(nom, &o, &sp);
      if (mode == RW_FIT_UNWORN)
        assert_close(&r, 0.06, 0.1, 2.5e-3);
      else
        assert_close(&r, 0.15, 0.3, 6e-3);
      sum_w1 += fabs(r.err.crown_dz);
      sum_w2 += fabs(r.err.gauge_dy);
      sum_th += fabs(r.err.dtheta);
      /* inlier RMS near the normal noise sigma (0.2 mm, minus the tails) */
      assert_near(r.res.rms_mm, 0.19, 0.05);
      /* outliers: regenerate the profile and check each harmful one */
      static rw_pt2 pts[NMAX];
      static unsigned char isout[NMAX];
      srail_make(nom, &sp, pts, isout);
      rw_xform2 inv = rw_xform2_invert(sp.m);
      size_t missed = 0;
      for (size_t i = 0; i < sp.n; i++) {
        double d = rw_profile_project(np, rw_xform2_apply(inv, pts[i]), NULL, NULL);
        if (isout[i] && fabs(d) > 1.5 && !(r.res.flags[i] & RW_FITPT_OUTLIER)) missed++;
      }
      assert_int_equal(missed, 0);
      assert_true(r.res.n_outliers <= r.n_true_outliers + 3);
    }
    print_message("  mode %d: mean |W1 err| %.4f, |W2 err| %.4f mm, |dtheta| %.3f mrad\n", mode,
                  sum_w1 / NSEED, sum_w2 / NSEED, 1e3 * sum_th / NSEED);
    if (mode == RW_FIT_UNWORN) {
      assert_true(sum_w1 / NSEED < 0.025);
      assert_true(sum_w2 / NSEED < 0.025);
      assert_true(sum_th / NSEED < 0.8e-3);
    } else {
      assert_true(sum_w1 / NSEED < 0.03);
      assert_true(sum_w2 / NSEED < 0.06);
    }
  }
  rw_nominal_close(nom);
}

/* 3 mm gauge wear and 1 mm crown wear: unworn mode still recovers the
** truth; ab mode is biased so that the aligned profile sits higher and
** further towards the gauge side than the truth (wear hidden: lower
** bound). */
static void test_worn_unworn_vs_ab(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  srail_spec sp = default_spec();
  sp.w1_mm = 1.0;
  sp.w2_mm = 3.0;
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_UNWORN;
  run_out u = run_fit(nom, &o, &sp);
  assert_close(&u, 0.06, 0.08, 1.5e-3);
  o.mode = RW_FIT_AB;
  run_out a = run_fit(nom, &o, &sp);
  assert_true(a.res.quality != RW_FITQ_FAILED);
  /* the worn crown and gauge face pulled onto the nominal */
  assert_true(a.err.crown_dz > 0.5 && a.err.crown_dz < 1.0 + 0.05);
  assert_true(a.err.gauge_dy > 1.0 && a.err.gauge_dy < 3.0 + 0.05);
  rw_nominal_close(nom);
}

/* Resampling (resample_mm, PCL uniform sampling) makes the fit independent
** of the sensor's point density: the same worn, noise-free surface sampled
** evenly and with ten times the density over the worn gauge corner (a
** camera that sees the corner face-on).  In `ab` mode the zone holds worn
** surface, so the least squares depend on how the points are spread; with
** resampling both samplings give the same transform. */
static size_t dense_corner(const rw_nominal *nom, const srail_spec *sp, rw_pt2 *out,
                           size_t cap) {
  double s_c;
  rw_pt2 gauge;
  rw_nominal_point(nom, RW_NP_CROWN, NULL, &s_c, NULL);
  rw_nominal_point(nom, RW_NP_GAUGE, &gauge, NULL, NULL);
  double a = s_c - sp->half_arc_mm, b = s_c + sp->half_arc_mm, ds = 2 * sp->half_arc_mm / 499;
  size_t n = 0;
  for (double s = a; s <= b + 1e-9 && n < cap; ) {
    rw_pt2 p;
    rw_nominal_eval(nom, s, &p, NULL, NULL, NULL);
    out[n++] = rw_xform2_apply(sp->m, srail_wear(sp, gauge, p));
    s += (s > s_c + 15 && s < s_c + 35) ? ds / 10 : ds; /* the gauge corner */
  }
  return n;
}

static void test_resampling_density(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  srail_spec sp = default_spec();
  sp.w1_mm = 1.0;
  sp.w2_mm = 3.0;
  sp.sigma_mm = 0;
  sp.outlier_frac = 0;
  static rw_pt2 even[NMAX], dense[NMAX], al[NMAX];
  srail_make(nom, &sp, even, NULL);
  size_t ne = sp.n;
  size_t nd = dense_corner(nom, &sp, dense, NMAX);
  assert_true(nd > 900 && nd < NMAX);
  fit_err er[2][2];
  size_t used[2][2];
  for (int rs = 0; rs < 2; rs++) {
    rw_fit_opts o;
    rw_fit_opts_init(&o);
    o.mode = RW_FIT_AB;
    o.resample_mm = rs ? 1.0 : 0.0;
    rw_fitter *f = NULL;
    rw_error e;
    if (rw_fitter_open(nom, &o, &f, &e)) fail_msg("open: %s", e.msg);
    for (int d = 0; d < 2; d++) {
      rw_fit_result r;
      if (rw_fit_profile(f, d ? dense : even, d ? nd : ne, &r, al, NMAX, &e))
        fail_msg("fit: %s", e.msg);
      assert_true(r.quality != RW_FITQ_FAILED);
      er[rs][d] = transform_error(nom, r.xf, sp.m);
      used[rs][d] = r.n_used;
      print_message("  resample %.1f %s: %zu of %zu points used, crown dz %.4f gauge dy %.4f\n",
                    o.resample_mm, d ? "dense corner" : "even", r.n_used, d ? nd : ne,
                    er[rs][d].crown_dz, er[rs][d].gauge_dy);
    }
    rw_fitter_close(f);
  }
  /* without resampling the dense corner pulls the ab fit ... */
  double d0 = fabs(er[0][1].gauge_dy - er[0][0].gauge_dy) + fabs(er[0][1].crown_dz - er[0][0].crown_dz);
  /* ... with it both samplings agree */
  double d1 = fabs(er[1][1].gauge_dy - er[1][0].gauge_dy) + fabs(er[1][1].crown_dz - er[1][0].crown_dz);
  print_message("  density effect: %.4f mm without resampling, %.4f mm with\n", d0, d1);
  /* measured: 0.580 mm without, 0.018 mm with 1 mm leaves */
  assert_true(d0 > 0.3);
  assert_true(d1 < 0.1 * d0);
  /* 1 mm leaves on a 220 mm arc: about one point per mm on either profile
  ** (236 and 239 measured) */
  assert_true(used[1][0] > 150 && used[1][0] < 350);
  assert_true(used[1][1] + 30 > used[1][0] && used[1][1] < used[1][0] + 30);
  rw_nominal_close(nom);
}

/* A pose beyond the A/B search range (15 degrees): the coarse guess is
** poor, ICP runs and the fit still converges to the truth. */
static void test_big_rotation_uses_icp(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  for (int mode = RW_FIT_AB; mode <= RW_FIT_UNWORN; mode++) {
    srail_spec sp = default_spec();
    sp.m = (rw_xform2){15.0 * DEG, 30.0, -20.0};
    rw_fit_opts o;
    rw_fit_opts_init(&o);
    o.mode = (rw_fit_mode)mode;
    run_out r = run_fit(nom, &o, &sp);
    assert_int_equal(r.res.coarse_poor, 1); /* refined (robust pre-fit or ICP) */
    if (mode == RW_FIT_UNWORN)
      assert_close(&r, 0.06, 0.08, 1.5e-3);
    else
      assert_close(&r, 0.15, 0.3, 6e-3);
    /* PCL ICP alone (forced) from the same poor guess converges as well */
    o.icp = RW_ICP_ALWAYS;
    r = run_fit(nom, &o, &sp);
    assert_int_equal(r.res.icp_used, 1);
    if (mode == RW_FIT_UNWORN)
      assert_close(&r, 0.06, 0.08, 1.5e-3);
    else
      assert_close(&r, 0.15, 0.3, 6e-3);
  }
  rw_nominal_close(nom);
}

/* Options: Cauchy loss, the PCL outlier filter, ICP forced, all points
** written out.  The aligned points of a noise-free profile must lie on the
** nominal (an independent check: distance by the profile module), and the
** outliers of a noisy one must be flagged in the ALL output. */
static void test_options_and_output(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  const rw_profile *np = rw_nominal_profile(nom);
  srail_spec sp = default_spec();
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_UNWORN;
  o.loss = RW_LOSS_CAUCHY;
  o.loss_scale_mm = 0.3;
  o.outlier = RW_OUTLIER_PCL;
  o.icp = RW_ICP_ALWAYS;
  o.output = RW_FIT_OUT_ALL;
  run_out r = run_fit(nom, &o, &sp);
  assert_int_equal(r.res.icp_used, 1);
  assert_close(&r, 0.06, 0.08, 1.5e-3);
  assert_int_equal(r.res.n_aligned, sp.n);
  /* noise-free: every aligned point on the nominal */
  sp.sigma_mm = 0;
  sp.outlier_frac = 0;
  static rw_pt2 pts[NMAX], al[NMAX];
  srail_make(nom, &sp, pts, NULL);
  rw_fitter *f = NULL;
  rw_error e;
  o.outlier = RW_OUTLIER_ORDERED;
  o.icp = RW_ICP_AUTO;
  o.output = RW_FIT_OUT_KEPT;
  assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_OK);
  rw_fit_result res;
  assert_int_equal(rw_fit_profile(f, pts, sp.n, &res, al, sp.n, &e), RW_OK);
  assert_int_equal(res.n_aligned, sp.n);
  double dmax = 0;
  for (size_t i = 0; i < res.n_aligned; i++) {
    double d = fabs(rw_profile_project(np, al[i], NULL, NULL));
    if (d > dmax) dmax = d;
  }
  assert_true(dmax < 2e-3);
  /* the same fitter again (workspace reuse) gives the same answer */
  rw_fit_result res2;
  assert_int_equal(rw_fit_profile(f, pts, sp.n, &res2, NULL, 0, &e), RW_OK);
  assert_near(res2.xf.theta_rad, res.xf.theta_rad, 1e-12);
  assert_near(res2.xf.ty_mm, res.xf.ty_mm, 1e-9);
  rw_fitter_close(f);
  /* options are checked */
  o.loss_scale_mm = -1;
  assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_EINVAL);
  rw_nominal_close(nom);
}

/* Points in random order (an exporter that does not keep the profile
** order): the ordered outlier scan sees no neighbours, the fitter falls
** back to PCL's order-free filter and must fit as well as on ordered
** input; no point may be called an order outlier. */
static void test_unordered_input(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  srail_spec sp = default_spec();
  static rw_pt2 pts[NMAX];
  static unsigned char isout[NMAX];
  size_t nout = srail_make(nom, &sp, pts, isout);
  srail_rng r = {2024};
  for (size_t i = sp.n - 1; i > 0; i--) { /* Fisher-Yates */
    size_t j = (size_t)(srail_u01(&r) * (double)(i + 1));
    if (j > i) j = i;
    rw_pt2 t = pts[i];
    pts[i] = pts[j];
    pts[j] = t;
  }
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_UNWORN;
  rw_fitter *f = NULL;
  rw_error e;
  rw_fit_result res;
  assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_OK);
  assert_int_equal(rw_fit_profile(f, pts, sp.n, &res, NULL, 0, &e), RW_OK);
  run_out ro;
  memset(&ro, 0, sizeof ro);
  ro.res = res;
  ro.err = transform_error(nom, res.xf, sp.m);
  assert_close(&ro, 0.06, 0.1, 2.5e-3);
  assert_int_equal(res.n_order_outliers, 0);
  assert_true(res.n_outliers + 2 >= nout && res.n_outliers <= nout + 3);
  rw_fitter_close(f);
  rw_nominal_close(nom);
}

/* Other rail types: 54E1 measured, 54E1 nominal. */
static void test_54e1(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_54E1);
  srail_spec sp = default_spec();
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_UNWORN;
  run_out r = run_fit(nom, &o, &sp);
  assert_close(&r, 0.06, 0.08, 1.5e-3);
  rw_nominal_close(nom);
}

/* Worn 54E1 heads built by the synth module (an independent generator:
** cos^2 wear bumps on crown, gauge corner and face, field-side flow; the
** recording-car coverage: field side to 40 mm, gauge side to 50 mm below the
** top), posed like the synth campaigns (1:20 inclination, roll, sensor
** offsets), sigma 0.2 mm, 2 % vertical outliers.  Unworn mode must stay at
** the noise floor (W1/W2 points within 0.07 mm each, mean below 0.03 mm)
** and its noise estimate must find the 0.2 mm; ab mode must sit higher and
** further to the gauge side than the truth by the hidden wear. */
/* A 54E1 nominal, a synth head on it and an unworn-mode fitter. */
static void open_synth_unworn(rw_nominal **nom, rw_synth_head **h, rw_fitter **fu) {
  rw_error e;
  *nom = open_nominal(RW_PTYPE_54E1);
  *h = NULL;
  *fu = NULL;
  assert_int_equal(rw_synth_head_open(*nom, NULL, h, &e), RW_OK);
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_UNWORN;
  assert_int_equal(rw_fitter_open(*nom, &o, fu, &e), RW_OK);
}

static void test_synth_worn_heads(void **st) {
  (void)st;
  rw_nominal *nom;
  rw_synth_head *h;
  rw_fitter *fu, *fa = NULL;
  open_synth_unworn(&nom, &h, &fu);
  rw_error e;
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  o.mode = RW_FIT_AB;
  assert_int_equal(rw_fitter_open(nom, &o, &fa, &e), RW_OK);
  enum { NS = 16 };
  static rw_pt2 clean[500], pts[500];
  srail_rng r = {31337};
  double s1 = 0, s2 = 0;
  for (int k = 0; k < NS; k++) {
    rw_synth_shape sh = {0.3 + 1.7 * srail_u01(&r), 0.5 + 3.5 * srail_u01(&r), 0,
                         1.0 * srail_u01(&r)};
    sh.face_mm = 0.6 * sh.corner_mm;
    assert_int_equal(rw_synth_head_points(h, &sh, 500, clean, &e), RW_OK);
    rw_xform2 m = {-atan(1.0 / 20.0) + 0.5 * DEG * srail_gauss(&r),
                   25.0 + 8.0 * (2 * srail_u01(&r) - 1), -60.0 + 5.0 * (2 * srail_u01(&r) - 1)};
    for (int j = 0; j < 500; j++) {
      rw_pt2 p = rw_xform2_apply(m, clean[j]);
      p.y += 0.2 * srail_gauss(&r);
      p.z += 0.2 * srail_gauss(&r);
      if (srail_u01(&r) < 0.02) p.z += (srail_u01(&r) < 0.5 ? -1 : 1) * (3.0 + 7.0 * srail_u01(&r));
      pts[j] = p;
    }
    rw_fit_result ru, ra;
    assert_int_equal(rw_fit_profile(fu, pts, 500, &ru, NULL, 0, &e), RW_OK);
    fit_err eu = transform_error(nom, ru.xf, m);
    assert_int_equal(ru.quality, RW_FITQ_GOOD);
    assert_near(eu.crown_dz, 0, 0.07);
    assert_near(eu.gauge_dy, 0, 0.07);
    assert_near(ru.noise_mm, 0.2, 0.03);
    s1 += fabs(eu.crown_dz);
    s2 += fabs(eu.gauge_dy);
    assert_int_equal(rw_fit_profile(fa, pts, 500, &ra, NULL, 0, &e), RW_OK);
    fit_err ea = transform_error(nom, ra.xf, m);
    assert_true(ra.quality != RW_FITQ_FAILED);
    /* lower bound: the worn top and gauge face are pulled towards the
    ** nominal (a little noise allowed when the wear is slight) */
    assert_true(ea.crown_dz > -0.05);
    assert_true(ea.gauge_dy > -0.1);
    assert_true(ea.crown_dz < sh.top_mm + 0.1);
  }
  print_message("  synth heads, unworn: mean |W1 err| %.4f, |W2 err| %.4f mm\n", s1 / NS, s2 / NS);
  assert_true(s1 / NS < 0.03);
  assert_true(s2 / NS < 0.03);
  rw_fitter_close(fu);
  rw_fitter_close(fa);
  rw_synth_head_close(h);
  rw_nominal_close(nom);
}

/* Deep gauge-face wear at a sparse sampling (250 points, 0.76 mm, the
** fixtures/demo density): the points on the steep flanks of a 9 mm face
** bump lie up to 2.6x the median spacing apart and are real surface, not
** outliers; the real outliers (3..10 mm off) are still found. */
static void test_deep_wear_sparse_flanks(void **st) {
  (void)st;
  rw_nominal *nom;
  rw_synth_head *h;
  rw_fitter *f;
  open_synth_unworn(&nom, &h, &f);
  rw_error e;
  enum { N = 250 };
  static rw_pt2 clean[N], pts[N];
  static unsigned char isout[N];
  rw_synth_shape sh = {0.4, 6.0, 9.0, 0.0};
  assert_int_equal(rw_synth_head_points(h, &sh, N, clean, &e), RW_OK);
  rw_xform2 m = {-atan(1.0 / 20.0), 25.0, -60.0};
  srail_rng r = {4242};
  size_t nout = 0;
  for (int j = 0; j < N; j++) {
    pts[j] = rw_xform2_apply(m, clean[j]);
    isout[j] = j % 25 == 7; /* 10 outliers, 3..10 mm along the sensor z */
    if (isout[j]) {
      pts[j].z += (srail_u01(&r) < 0.5 ? -1 : 1) * (3.0 + 7.0 * srail_u01(&r));
      nout++;
    }
  }
  rw_fit_result res;
  assert_int_equal(rw_fit_profile(f, pts, N, &res, NULL, 0, &e), RW_OK);
  size_t hit = 0, false_pos = 0;
  for (int j = 0; j < N; j++) {
    int flagged = (res.flags[j] & RW_FITPT_OUTLIER) != 0;
    hit += flagged && isout[j];
    false_pos += flagged && !isout[j];
  }
  print_message("  deep face wear, 250 points: %zu of %zu outliers found, %zu surface points "
                "flagged\n", hit, nout, false_pos);
  assert_int_equal(hit, nout);
  assert_int_equal(false_pos, 0);
  assert_int_equal(res.quality, RW_FITQ_GOOD);
  fit_err er = transform_error(nom, res.xf, m);
  assert_near(er.crown_dz, 0, 0.02);
  assert_near(er.gauge_dy, 0, 0.02);
  rw_fitter_close(f);
  rw_synth_head_close(h);
  rw_nominal_close(nom);
}

/* Real data nobody here made: the Manchester benchmark UIC60 rail
** (fixtures/fit/MBench_UIC60_v3.ban, MiniProf: X lateral, Y depth below
** the top), canted 1:40.  Read as (y, z) = (+-X, -Y), both mirror images.
** ab: the recovered rotation is the cant, atan(1/40) = 0.02500 rad, with
** the sign of the mirror, and the profile matches 60E1 closely (REFERENCE
** section 2 reports 0.03 mm RMS over the top 14 mm).  unworn: the file has
** no under-head, so the 1:20 faces alone cannot pin the vertical: the
** fitter must say so (ILL_POSED), not return a confident answer. */
static void test_real_benchmark_rail(void **st) {
  (void)st;
  FILE *fp = fopen(rwt_fixture("fit/MBench_UIC60_v3.ban"), "r");
  assert_non_null(fp);
  static rw_pt2 raw[NMAX], pts[NMAX];
  size_t n = 0;
  char line[256];
  int data = 0;
  while (fgets(line, sizeof line, fp)) {
    if (!data) {
      if (line[0] == '\n' || line[0] == '\r') data = 1; /* empty line ends the header */
      continue;
    }
    const char *q = line;
    while (*q == ' ' || *q == '\t') q++;
    if (*q == '"') continue; /* commented-out point */
    double x, y;
    if (sscanf(q, "%lf %lf", &x, &y) == 2 && n < NMAX) raw[n++] = (rw_pt2){x, y};
  }
  fclose(fp);
  assert_int_equal(n, 476);
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  rw_error e;
  for (int mirror = 0; mirror < 2; mirror++) {
    for (size_t i = 0; i < n; i++)
      pts[i] = (rw_pt2){mirror ? -raw[i].y : raw[i].y, -raw[i].z};
    rw_fit_opts o;
    rw_fit_opts_init(&o);
    rw_fitter *f = NULL;
    rw_fit_result r;
    assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_OK);
    assert_int_equal(rw_fit_profile(f, pts, n, &r, NULL, 0, &e), RW_OK);
    print_message("  benchmark rail%s ab: theta %.5f rad rms %.4f mm\n", mirror ? " (mirrored)" : "",
                  r.xf.theta_rad, r.rms_mm);
    assert_int_equal(r.quality, RW_FITQ_GOOD);
    assert_near(fabs(r.xf.theta_rad), atan(1.0 / 40.0), 1e-3);
    assert_true(mirror ? r.xf.theta_rad < 0 : r.xf.theta_rad > 0);
    assert_true(r.rms_mm < 0.05);
    assert_int_equal(r.n_outliers, 0);
    rw_fitter_close(f);
    o.mode = RW_FIT_UNWORN;
    assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_OK);
    assert_int_equal(rw_fit_profile(f, pts, n, &r, NULL, 0, &e), RW_OK);
    print_message("  benchmark rail unworn: %s (%s), dop %.2f sd %.3f mm\n",
                  rw_fit_quality_name(r.quality), rw_fit_reason_name(r.reason), r.dop, r.sd_mm);
    assert_true(r.quality != RW_FITQ_GOOD);
    assert_int_equal(r.reason, RW_FITR_ILL_POSED);
    rw_fitter_close(f);
  }
  rw_nominal_close(nom);
}

/* Failure cases: a verdict FAILED with a reason, never a crash. */
static void test_failures(void **st) {
  (void)st;
  rw_nominal *nom = open_nominal(RW_PTYPE_60E1);
  rw_fitter *f = NULL;
  rw_error e;
  rw_fit_opts o;
  rw_fit_opts_init(&o);
  assert_int_equal(rw_fitter_open(nom, &o, &f, &e), RW_OK);
  rw_fit_result res;
  static rw_pt2 pts[NMAX], al[NMAX];
  /* too few points */
  srail_spec sp = default_spec();
  sp.n = 20;
  srail_make(nom, &sp, pts, NULL);
  assert_int_equal(rw_fit_profile(f, pts, sp.n, &res, NULL, 0, &e), RW_OK);
  assert_int_equal(res.quality, RW_FITQ_FAILED);
  assert_int_equal(res.reason, RW_FITR_TOO_FEW_POINTS);
  assert_int_equal(rw_fit_profile(f, pts, 0, &res, NULL, 0, &e), RW_OK);
  assert_int_equal(res.quality, RW_FITQ_FAILED);
  /* uniform random garbage in a 100 mm box, dense enough to pass step 1 */
  srail_rng r = {777};
  for (size_t i = 0; i < 1500; i++)
    pts[i] = (rw_pt2){100.0 * srail_u01(&r) - 50.0, 100.0 * srail_u01(&r) - 80.0};
  assert_int_equal(rw_fit_profile(f, pts, 1500, &res, al, NMAX, &e), RW_OK);
  print_message("  garbage: %s (%s)\n", rw_fit_quality_name(res.quality), rw_fit_reason_name(res.reason));
  assert_int_equal(res.quality, RW_FITQ_FAILED);
  assert_true(res.reason != RW_FITR_NONE);
  /* a straight line */
  for (size_t i = 0; i < 400; i++) pts[i] = (rw_pt2){-60.0 + 0.3 * (double)i, 5.0};
  assert_int_equal(rw_fit_profile(f, pts, 400, &res, al, NMAX, &e), RW_OK);
  print_message("  line: %s (%s)\n", rw_fit_quality_name(res.quality), rw_fit_reason_name(res.reason));
  assert_int_equal(res.quality, RW_FITQ_FAILED);
  /* a wheel (S1002 tread and flange) offered to the rail fitter */
  rw_nominal *wh = open_nominal(RW_PTYPE_S1002);
  const rw_profile *wp = rw_nominal_profile(wh);
  size_t m = rw_profile_resample(wp, rw_profile_length_mm(wp) / 499.0, pts, NMAX);
  assert_int_equal(rw_fit_profile(f, pts, m, &res, al, NMAX, &e), RW_OK);
  print_message("  wheel: %s (%s)\n", rw_fit_quality_name(res.quality), rw_fit_reason_name(res.reason));
  assert_int_equal(res.quality, RW_FITQ_FAILED);
  /* a non-finite coordinate is an argument error */
  pts[3].z = NAN;
  assert_int_equal(rw_fit_profile(f, pts, m, &res, NULL, 0, &e), RW_ERANGE);
  /* cap too small */
  sp = default_spec();
  srail_make(nom, &sp, pts, NULL);
  assert_int_equal(rw_fit_profile(f, pts, sp.n, &res, al, 10, &e), RW_EINVAL);
  rw_fitter_close(f);
  rw_fitter_close(NULL);
  /* a wheel nominal cannot be a rail fitter's reference */
  assert_int_equal(rw_fitter_open(wh, &o, &f, &e), RW_EINVAL);
  assert_null(f);
  rw_nominal_close(wh);
  rw_nominal_close(nom);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_both_modes),
      cmocka_unit_test(test_noise_outliers_both_modes),
      cmocka_unit_test(test_worn_unworn_vs_ab),
      cmocka_unit_test(test_resampling_density),
      cmocka_unit_test(test_big_rotation_uses_icp),
      cmocka_unit_test(test_options_and_output),
      cmocka_unit_test(test_unordered_input),
      cmocka_unit_test(test_54e1),
      cmocka_unit_test(test_synth_worn_heads),
      cmocka_unit_test(test_deep_wear_sparse_flanks),
      cmocka_unit_test(test_real_benchmark_rail),
      cmocka_unit_test(test_failures),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
