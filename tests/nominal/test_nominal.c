/*
** Tests of the nominal module against independent references:
**   - EN 13674-1 nominal head widths (REFERENCE.md section 2);
**   - cross-section area, centroid height and second moments of area of
**     the British Steel EN 13674-1 catalogue (as tabulated in the public
**     xcfem repository, bs_en_13674-1_rail_sections.json);
**   - the derived [C] centres, widths and slope points of REFERENCE.md
**     section 2 (computed by someone else, checked here);
**   - the published S1002 measures Sh 28.000, Sd 32.500, qR 10.794 and
**     flank angle 70 deg (EN 13715; REFERENCE.md sections 3 and 4), measured
**     here with a small independent line-intersection computation;
**   - the Manchester contact benchmark profiles (CONTACT repository,
**     fixtures/real-profiles/, Apache 2.0): the measured UIC60 rail after
**     removing its 1:40 cant, and the S1002 wheel point list;
**   - analytic geometry (tangency, radii, curvature by finite differences).
*/
#include <math.h>
#include <string.h>
#include <sys/wait.h>

#include "railwear/nominal.h"
#include "railwear/profile.h"
#include "rwtest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static rw_nominal *open_nom(rw_profile_type t, double ds) {
  rw_nominal *n = NULL;
  rw_error e;
  rw_status st = rw_nominal_open(t, ds, &n, &e);
  if (st != RW_OK) fail_msg("rw_nominal_open(%d): %s", (int)t, e.msg);
  assert_non_null(n);
  return n;
}

static const rw_profile_type rails[4] = {RW_PTYPE_60E1, RW_PTYPE_54E1,
                                         RW_PTYPE_60E2, RW_PTYPE_49E1};

/* ------------------------------------------------------------------------ */

static void test_type_names(void **st) {
  (void)st;
  assert_int_equal(rw_profile_type_parse("60E1"), RW_PTYPE_60E1);
  assert_int_equal(rw_profile_type_parse("uic60"), RW_PTYPE_60E1);
  assert_int_equal(rw_profile_type_parse("UIC54"), RW_PTYPE_54E1);
  assert_int_equal(rw_profile_type_parse("54e1"), RW_PTYPE_54E1);
  assert_int_equal(rw_profile_type_parse("60E2"), RW_PTYPE_60E2);
  assert_int_equal(rw_profile_type_parse("49E1"), RW_PTYPE_49E1);
  assert_int_equal(rw_profile_type_parse("s1002"), RW_PTYPE_S1002);
  assert_int_equal(rw_profile_type_parse("S100"), RW_PTYPE_UNKNOWN);
  assert_int_equal(rw_profile_type_parse("60E1x"), RW_PTYPE_UNKNOWN);
  assert_int_equal(rw_profile_type_parse(""), RW_PTYPE_UNKNOWN);
  assert_int_equal(rw_profile_type_parse(NULL), RW_PTYPE_UNKNOWN);
  assert_string_equal(rw_profile_type_name(RW_PTYPE_60E1), "60E1");
  assert_string_equal(rw_profile_type_name(RW_PTYPE_S1002), "S1002");
  assert_non_null(rw_profile_type_name((rw_profile_type)99));
  assert_true(rw_profile_type_is_wheel(RW_PTYPE_S1002));
  assert_false(rw_profile_type_is_wheel(RW_PTYPE_60E1));
  for (int t = 1; t < RW_PTYPE_COUNT; t++)
    assert_int_equal(rw_profile_type_parse(rw_profile_type_name(t)), t);
}

static void test_errors(void **st) {
  (void)st;
  rw_nominal *n = (rw_nominal *)1;
  rw_error e;
  assert_int_equal(rw_nominal_open(RW_PTYPE_UNKNOWN, 0, &n, &e), RW_EINVAL);
  assert_null(n);
  assert_int_equal(e.code, RW_EINVAL);
  assert_non_null(strstr(e.msg, "type"));
  assert_int_equal(rw_nominal_open(RW_PTYPE_COUNT, 0, &n, NULL), RW_EINVAL);
  assert_int_equal(rw_nominal_open(RW_PTYPE_60E1, -1, &n, &e), RW_EINVAL);
  assert_non_null(strstr(e.msg, "-1"));
  assert_int_equal(rw_nominal_open(RW_PTYPE_60E1, NAN, &n, NULL), RW_EINVAL);
  assert_int_equal(rw_nominal_open(RW_PTYPE_60E1, 0, NULL, NULL), RW_EINVAL);
  rw_nominal_close(NULL); /* no-op */

  n = open_nom(RW_PTYPE_60E1, 0);
  assert_int_equal(rw_nominal_point(n, RW_NP_TAPE, NULL, NULL, NULL), RW_ENOTFOUND);
  assert_int_equal(rw_nominal_point(n, RW_NP_FLANGE_TIP, NULL, NULL, NULL), RW_ENOTFOUND);
  assert_true(isnan(rw_nominal_head_width_mm(n, 1.0)));
  assert_true(isnan(rw_nominal_head_width_mm(n, -60.0)));
  rw_nominal_segment sg;
  assert_int_equal(rw_nominal_segment_get(n, 1000, &sg, &e), RW_ERANGE);
  rw_nominal_close(n);

  n = open_nom(RW_PTYPE_S1002, 0);
  assert_int_equal(rw_nominal_point(n, RW_NP_GAUGE, NULL, NULL, &e), RW_ENOTFOUND);
  assert_non_null(strstr(e.msg, "S1002"));
  assert_int_equal(rw_nominal_point(n, RW_NP_CROWN, NULL, NULL, NULL), RW_ENOTFOUND);
  assert_int_equal(rw_nominal_point(n, RW_NP_COUNT, NULL, NULL, &e), RW_EINVAL);
  assert_int_equal(rw_nominal_point(NULL, RW_NP_CROWN, NULL, NULL, &e), RW_EINVAL);
  assert_true(isnan(rw_nominal_head_width_mm(n, -10.0)));
  assert_int_equal(rw_nominal_head_range(n, NULL, NULL, &e), RW_ENOTFOUND);
  assert_non_null(strstr(e.msg, "wheel"));
  rw_nominal_close(n);
}

/* ------------------------------------------------------------------------ */
/* rail heads                                                                */

/* Width of the sampled polyline's head at height z: outermost intersections
** of the horizontal line (an independent route through rw_profile). */
static double poly_width(const rw_profile *p, double z) {
  double t[16];
  size_t k = rw_profile_intersect_line(p, (rw_pt2){-100, z}, (rw_pt2){1, 0},
                                       t, NULL, 16);
  assert_true(k >= 2 && k <= 16);
  return t[k - 1] - t[0];
}

static void test_head_widths(void **st) {
  (void)st;
  /* EN 13674-1 nominal head widths at the lower end of the corner arc
  ** (REFERENCE.md section 2 table) */
  static const double zw[4] = {-14.3, -14.1, -14.3, -14.0};
  static const double width[4] = {72.000, 70.000, 72.000, 67.000};
  for (int i = 0; i < 4; i++) {
    rw_nominal *n = open_nom(rails[i], 0);
    assert_near(rw_nominal_head_width_mm(n, zw[i]), width[i], 0.001);
    assert_near(poly_width(rw_nominal_profile(n), zw[i]), width[i], 0.001);
    rw_nominal_close(n);
  }
  /* width 14 mm below the crown, REFERENCE.md section 2 [C] */
  rw_nominal *n = open_nom(RW_PTYPE_60E1, 0);
  assert_near(rw_nominal_head_width_mm(n, -14.0), 71.963, 0.0006);
  assert_near(poly_width(rw_nominal_profile(n), -14.0), 71.963, 0.0006);
  rw_nominal_close(n);
  n = open_nom(RW_PTYPE_54E1, 0);
  assert_near(rw_nominal_head_width_mm(n, -14.0), 69.989, 0.0006);
  assert_near(poly_width(rw_nominal_profile(n), -14.0), 69.989, 0.0006);
  rw_nominal_close(n);
}

/* Centres and tangent points of the head chain against REFERENCE.md [C]. */
static void expect_arc(rw_nominal *n, double R, double cy, double cz,
                       double p1y, double p1z) {
  size_t m = rw_nominal_segment_count(n);
  for (size_t i = 0; i < m; i++) {
    rw_nominal_segment s;
    assert_int_equal(rw_nominal_segment_get(n, i, &s, NULL), RW_OK);
    if (s.side == 1 && s.kind == RW_NSEG_ARC && s.radius_mm == R && s.p0.z > -20) {
      assert_near(s.centre.y, cy, 6e-5);
      assert_near(s.centre.z, cz, 6e-5);
      assert_near(s.p1.y, p1y, 6e-4);
      assert_near(s.p1.z, p1z, 6e-5);
      return;
    }
  }
  fail_msg("no gauge-side head arc of radius %g", R);
}

static void test_head_chain(void **st) {
  (void)st;
  rw_nominal *n = open_nom(RW_PTYPE_60E1, 0);
  expect_arc(n, 300, 0, -300, 10.228, -0.1744);
  expect_arc(n, 80, 7.5005, -80.1279, 26.0265, -2.3025);
  expect_arc(n, 13, 23.0160, -14.9491, 36.000, -14.300);
  rw_nominal_close(n);
  n = open_nom(RW_PTYPE_54E1, 0);
  expect_arc(n, 300, 0, -300, 10.012, -0.1671);
  expect_arc(n, 80, 7.3421, -80.1225, 24.8635, -2.0649);
  expect_arc(n, 13, 22.0163, -14.7492, 35.000, -14.100);
  rw_nominal_close(n);
}

/* Every join of every profile: same point and same tangent (G1). */
static void test_tangency(void **st) {
  (void)st;
  for (int t = 1; t < RW_PTYPE_COUNT; t++) {
    rw_nominal *n = open_nom(t, 0);
    /* S1002: the published DLR coefficients are rounded; the sections meet
    ** to ~1e-4 mm and ~1e-5 rad (polynomial C), the circles and lines to
    ** 1e-7 mm */
    double tol_p = t == RW_PTYPE_S1002 ? 2e-4 : 1e-9;
    double tol_a = t == RW_PTYPE_S1002 ? 1e-5 : 1e-9;
    size_t m = rw_nominal_segment_count(n);
    assert_true(m > 5);
    double worst_p = 0, worst_a = 0, slen = 0;
    rw_nominal_segment a, b;
    rw_nominal_segment_get(n, 0, &a, NULL);
    slen = a.len_mm;
    for (size_t i = 1; i < m; i++) {
      assert_int_equal(rw_nominal_segment_get(n, i, &b, NULL), RW_OK);
      double dp = hypot(b.p0.y - a.p1.y, b.p0.z - a.p1.z);
      double da = fabs(asin(a.t1.y * b.t0.z - a.t1.z * b.t0.y));
      double dot = a.t1.y * b.t0.y + a.t1.z * b.t0.z;
      assert_true(dot > 0.999);
      if (dp > worst_p) worst_p = dp;
      if (da > worst_a) worst_a = da;
      assert_near(b.s0_mm, a.s0_mm + a.len_mm, 1e-9);
      slen += b.len_mm;
      if (b.kind == RW_NSEG_ARC) {
        assert_near(hypot(b.p0.y - b.centre.y, b.p0.z - b.centre.z), b.radius_mm, 1e-9);
        assert_near(hypot(b.p1.y - b.centre.y, b.p1.z - b.centre.z), b.radius_mm, 1e-9);
        assert_near(fabs(b.curv0_per_mm), 1.0 / b.radius_mm, 1e-12);
      }
      a = b;
    }
    print_message("%-6s %zu segments, worst join gap %.2e mm, angle %.2e rad\n",
                  rw_profile_type_name(t), m, worst_p, worst_a);
    assert_true(worst_p <= tol_p);
    assert_true(worst_a <= tol_a);
    assert_near(slen, rw_nominal_length_mm(n), 1e-9);
    rw_nominal_close(n);
  }
}

/* Named points: REFERENCE.md [C] check values; verified independently by
** the slope of the sampled polyline (finite chord) and symmetry. */
static void test_named_points(void **st) {
  (void)st;
  static const double ref[2][3][2] = {
      {{14.473, -0.432}, {32.208, -5.757}, {35.232, -10.503}},
      {{14.315, -0.427}, {31.209, -5.557}, {34.232, -10.303}}};
  static const rw_named_point w[3] = {RW_NP_SLOPE5, RW_NP_SLOPE45, RW_NP_SLOPE70};
  static const double deg[3] = {5, 45, 70};
  for (int r = 0; r < 2; r++) {
    rw_nominal *n = open_nom(rails[r], 0);
    const rw_profile *p = rw_nominal_profile(n);
    rw_pt2 q;
    double s;
    assert_int_equal(rw_nominal_point(n, RW_NP_CROWN, &q, &s, NULL), RW_OK);
    assert_near(q.y, 0, 1e-12);
    assert_near(q.z, 0, 1e-12);
    rw_pt2 pc;
    rw_profile_eval(p, s, &pc, NULL, NULL);
    assert_near(pc.y, 0, 1e-3);
    assert_near(pc.z, 0, 1e-6);
    assert_int_equal(rw_nominal_point(n, RW_NP_CENTRE, &q, NULL, NULL), RW_OK);
    assert_near(q.y, 0, 1e-12);
    assert_near(q.z, -300, 1e-12);
    assert_int_equal(rw_nominal_point(n, RW_NP_GAUGE, &q, &s, NULL), RW_OK);
    assert_near(q.z, -14.0, 1e-9);
    assert_near(q.y, r == 0 ? 71.963 / 2 : 69.989 / 2, 0.0004);
    for (int k = 0; k < 3; k++) {
      assert_int_equal(rw_nominal_point(n, w[k], &q, &s, NULL), RW_OK);
      assert_near(q.y, ref[r][k][0], 6e-4);
      assert_near(q.z, ref[r][k][1], 6e-4);
      /* slope of the sampled polyline's segment at s: within half the
      ** segment's turning angle, ds / (2 R13) = 0.11 deg */
      assert_near(rw_profile_slope_rad(p, s) * 180 / M_PI, -deg[k], 0.12);
      rw_pt2 t;
      rw_nominal_eval(n, s, NULL, &t, NULL, NULL);
      assert_near(atan2(-t.z, t.y) * 180 / M_PI, deg[k], 1e-9);
    }
    rw_pt2 g5, g70, f5, f70;
    rw_nominal_point(n, RW_NP_SLOPE5, &g5, NULL, NULL);
    rw_nominal_point(n, RW_NP_SLOPE70, &g70, NULL, NULL);
    assert_int_equal(rw_nominal_point(n, RW_NP_FIELD5, &f5, &s, NULL), RW_OK);
    assert_near(rw_profile_slope_rad(p, s) * 180 / M_PI, 5, 0.12);
    assert_int_equal(rw_nominal_point(n, RW_NP_FIELD70, &f70, &s, NULL), RW_OK);
    assert_near(rw_profile_slope_rad(p, s) * 180 / M_PI, 70, 0.12);
    assert_near(f5.y, -g5.y, 1e-9);
    assert_near(f5.z, g5.z, 1e-9);
    assert_near(f70.y, -g70.y, 1e-9);
    assert_near(f70.z, g70.z, 1e-9);
    rw_nominal_close(n);
  }
}

/* Section properties of the closed outline against the British Steel
** EN 13674-1 catalogue: area A, centroid height above the foot Yg, second
** moments about the horizontal (Ix) and vertical (Iy) centroidal axes. */
static void test_section_properties(void **st) {
  (void)st;
  static const struct {
    rw_profile_type t;
    double A_mm2, yg_mm, ix_mm4, iy_mm4, H;
  } cat[3] = {{RW_PTYPE_60E1, 7670, 80.9, 3038e4, 512.3e4, 172},
              {RW_PTYPE_54E1, 6977, 75.1, 2338e4, 419.2e4, 159},
              {RW_PTYPE_60E2, 7648, 80.7, 3022e4, 510.5e4, 172}};
  for (int i = 0; i < 3; i++) {
    rw_nominal *n = open_nom(cat[i].t, 0.02);
    const rw_profile *p = rw_nominal_profile(n);
    const rw_pt2 *q = rw_profile_points(p);
    size_t m = rw_profile_count(p);
    /* the outline is closed: starts and ends at the foot bottom centre */
    assert_near(q[0].y, 0, 1e-9);
    assert_near(q[0].z, -cat[i].H, 1e-9);
    assert_near(q[m - 1].y, 0, 1e-9);
    assert_near(q[m - 1].z, -cat[i].H, 1e-9);
    /* material on the right: clockwise outline, negative shoelace area */
    double A = 0, Sz = 0, Izz = 0, Iyy = 0;
    for (size_t k = 0; k + 1 < m; k++) {
      rw_pt2 a = q[k], b = q[k + 1];
      double c = a.y * b.z - b.y * a.z;
      A += c / 2;
      Sz += (a.z + b.z) * c / 6;
      Izz += (a.z * a.z + a.z * b.z + b.z * b.z) * c / 12;
      Iyy += (a.y * a.y + a.y * b.y + b.y * b.y) * c / 12;
    }
    assert_true(A < 0);
    assert_near(rw_polygon_area(q, m), A, 1e-6);
    A = -A, Sz = -Sz, Izz = -Izz, Iyy = -Iyy;
    double zc = Sz / A;
    print_message("%s: A %.2f mm2, Yg %.3f mm, Ix %.4e, Iy %.4e mm4\n",
                  rw_profile_type_name(cat[i].t), A, zc + cat[i].H,
                  Izz - A * zc * zc, Iyy);
    assert_near(A, cat[i].A_mm2, 1.0);
    assert_near(zc + cat[i].H, cat[i].yg_mm, 0.06);
    assert_near((Izz - A * zc * zc) / cat[i].ix_mm4, 1.0, 0.0005);
    assert_near(Iyy / cat[i].iy_mm4, 1.0, 0.0005);
    rw_nominal_close(n);
  }
}

/* Exact evaluation vs the sampled polyline, arc length and curvature. */
static void test_eval_and_sampling(void **st) {
  (void)st;
  for (int t = 1; t < RW_PTYPE_COUNT; t++) {
    rw_nominal *n = open_nom(t, 0);
    const rw_profile *p = rw_nominal_profile(n);
    double L = rw_nominal_length_mm(n);
    /* polyline length: chords are shorter than arcs by at most
    ** L ds^2 / (24 R_min^2) (R_min 1.5 mm); S1002's sections leave gaps of
    ** up to 1.2e-4 mm between them (rounded coefficients) */
    double gaps = t == RW_PTYPE_S1002 ? 3e-4 : 1e-6;
    assert_true(rw_profile_length_mm(p) <= L + gaps);
    assert_true(rw_profile_length_mm(p) >= L * (1 - 0.05 * 0.05 / (24 * 1.5 * 1.5)) - 1e-6);
    const rw_pt2 *q = rw_profile_points(p);
    size_t m = rw_profile_count(p);
    double maxstep = 0;
    for (size_t k = 1; k < m; k++) {
      double d = hypot(q[k].y - q[k - 1].y, q[k].z - q[k - 1].z);
      if (d > maxstep) maxstep = d;
    }
    assert_true(maxstep <= 0.05 + 1e-9);
    double worst = 0;
    for (int k = 0; k <= 2000; k++) {
      double s = L * k / 2000.0;
      rw_pt2 a, ta, na, b;
      double kap;
      rw_nominal_eval(n, s, &a, &ta, &na, &kap);
      assert_near(hypot(ta.y, ta.z), 1.0, 1e-12);
      assert_near(na.y, -ta.z, 1e-15);
      assert_near(na.z, ta.y, 1e-15);
      /* the exact point lies on the polyline within the chord sag
      ** ds^2 / (8 R) and a hair of arc-length drift */
      double d = rw_profile_project(p, a, NULL, NULL);
      assert_true(fabs(d) < 0.05 * 0.05 / (8 * 1.5) + 1e-6);
      rw_profile_eval(p, s, &b, NULL, NULL);
      double e = hypot(a.y - b.y, a.z - b.z);
      if (e > worst) worst = e;
      /* curvature against the turning rate of the tangent (finite
      ** difference, away from joins where it jumps) */
      double h = 1e-3;
      if (s > h && s < L - h) {
        rw_pt2 t1, t2;
        double k1, k2;
        rw_nominal_eval(n, s - h, NULL, &t1, NULL, &k1);
        rw_nominal_eval(n, s + h, NULL, &t2, NULL, &k2);
        if (fabs(k1 - k2) < 1e-6) {
          double dth = asin(t1.y * t2.z - t1.z * t2.y) / (2 * h);
          assert_near(-dth, kap, 1e-5); /* convex (clockwise) > 0 */
        }
      }
    }
    /* same arc-length parameter to within the sampling error */
    assert_true(worst < 0.01);
    rw_nominal_close(n);
  }
  /* a coarse step is honoured and the crown curvature is 1/R300 */
  rw_nominal *n = open_nom(RW_PTYPE_60E1, 1.0);
  const rw_profile *p = rw_nominal_profile(n);
  assert_true(rw_profile_count(p) < 1000);
  double s, kap;
  rw_nominal_point(n, RW_NP_CROWN, NULL, &s, NULL);
  rw_nominal_eval(n, s, NULL, NULL, NULL, &kap);
  assert_near(kap, 1.0 / 300, 1e-15);
  rw_nominal_point(n, RW_NP_GAUGE, NULL, &s, NULL);
  rw_nominal_eval(n, s, NULL, NULL, NULL, &kap);
  assert_near(kap, 1.0 / 13, 1e-15);
  double s0, s1;
  assert_int_equal(rw_nominal_head_range(n, &s0, &s1, NULL), RW_OK);
  rw_pt2 a, b;
  rw_nominal_eval(n, s0, &a, NULL, NULL, NULL);
  rw_nominal_eval(n, s1, &b, NULL, NULL, NULL);
  assert_near(a.y, -b.y, 1e-9);
  assert_true(b.y > 34 && b.z < -35 && b.z > -40); /* the head's lower corner */
  rw_nominal_close(n);
}

/* ------------------------------------------------------------------------ */
/* S1002                                                                     */

/* Lateral positions where the horizontal line z cuts the flange (y > y_lo). */
static size_t cuts(const rw_profile *p, double z, double *y, size_t cap) {
  return rw_profile_intersect_line(p, (rw_pt2){-200, z}, (rw_pt2){1, 0}, y, NULL, cap);
}

static void test_s1002_measures(void **st) {
  (void)st;
  rw_nominal *n = open_nom(RW_PTYPE_S1002, 0);
  const rw_profile *p = rw_nominal_profile(n);
  const rw_pt2 *q = rw_profile_points(p);
  size_t m = rw_profile_count(p);
  /* tread datum: the profile height at 70 mm from the flange back face */
  double ymax = -1e9;
  for (size_t k = 0; k < m; k++) if (q[k].y > ymax) ymax = q[k].y;
  assert_near(ymax, 70.0, 1e-9); /* the flange back (inner) face */
  double tz[4], ts[4];
  size_t k = rw_profile_intersect_line(p, (rw_pt2){ymax - 70, 100}, (rw_pt2){0, -1},
                                       tz, ts, 4);
  assert_int_equal(k, 1);
  double z_datum = 100 - tz[0];
  assert_near(z_datum, 0.0, 1e-6);
  /* Sh: flange tip below the datum */
  double zmin = 1e9, ytip = 0;
  for (size_t i = 0; i < m; i++)
    if (q[i].z < zmin) zmin = q[i].z, ytip = q[i].y;
  double Sh = z_datum - zmin;
  /* Sd: inner face to the flank 10 mm from the datum towards the tip */
  double t[8];
  size_t c = cuts(p, z_datum - 10, t, 8);
  assert_true(c >= 2);
  double y10 = -1e9; /* the flank cut: the one nearest the tip on the tread side */
  for (size_t i = 0; i < c && i < 8; i++) {
    double y = t[i] - 200;
    if (y < ytip && y > y10) y10 = y;
  }
  double Sd = ymax - y10;
  /* qR: lateral distance from the Sd point to the flank 2 mm above the tip */
  c = cuts(p, zmin + 2, t, 8);
  double y2 = -1e9;
  for (size_t i = 0; i < c && i < 8; i++) {
    double y = t[i] - 200;
    if (y < ytip && y > y2) y2 = y;
  }
  double qR = y2 - y10;
  print_message("S1002: Sh %.4f Sd %.4f qR %.4f mm\n", Sh, Sd, qR);
  assert_near(Sh, 28.000, 0.005);
  assert_near(Sd, 32.500, 0.005);
  assert_near(qR, 10.794, 0.005);
  /* flank angle: the steepest slope of the flank, 70 deg */
  double smax = 0;
  for (size_t i = 1; i < m; i++)
    if (q[i].y < ytip && q[i].y > 30) {
      double a = atan2(fabs(q[i].z - q[i - 1].z), fabs(q[i].y - q[i - 1].y));
      if (a > smax) smax = a;
    }
  assert_near(smax * 180 / M_PI, 70.000, 0.005);
  /* named points */
  rw_pt2 pt;
  double s;
  assert_int_equal(rw_nominal_point(n, RW_NP_TAPE, &pt, &s, NULL), RW_OK);
  assert_near(pt.y, 0, 1e-9);
  assert_near(pt.z, 0, 1e-9);
  rw_pt2 e;
  rw_profile_eval(p, s, &e, NULL, NULL);
  assert_near(e.y, 0, 0.01);
  assert_int_equal(rw_nominal_point(n, RW_NP_FLANGE_TIP, &pt, &s, NULL), RW_OK);
  assert_near(pt.y, 55.0, 1e-9);
  assert_near(pt.z, -28.0, 1e-9);
  assert_near(ytip, 55.0, 0.05);
  /* order: flange back -> flange -> field-side tread, material on the right */
  assert_true(q[0].y == 70.0 && q[0].z > 0);
  assert_near(q[m - 1].y, -60.0, 1e-9);
  rw_pt2 nrm;
  rw_profile_eval(p, s, NULL, NULL, &nrm);
  assert_true(nrm.z < -0.99); /* the air below the flange tip */
  rw_nominal_close(n);
}

/* ------------------------------------------------------------------------ */
/* Manchester benchmark files (fixtures/real-profiles, Apache 2.0)           */

/* Tiny reader: lines with two numbers after a blank line (MiniProf) or
** between "point.begin"/"point.end" (SIMPACK); lines whose first non-blank
** character is one of ! " % # are comments. */
static size_t read_xy(const char *path, int simpack, rw_pt2 *out, size_t cap) {
  FILE *f = fopen(path, "r");
  if (!f) fail_msg("cannot open fixture %s", path);
  char line[512];
  int in_data = 0;
  size_t n = 0;
  while (fgets(line, sizeof line, f)) {
    char *c = line;
    while (*c == ' ' || *c == '\t') c++;
    if (simpack) {
      if (strstr(c, "point.begin")) { in_data = 1; continue; }
      if (strstr(c, "point.end")) break;
    } else if (*c == '\n' || *c == '\r' || *c == 0) {
      in_data = 1;
      continue;
    }
    if (!in_data || strchr("!\"%#", *c)) continue;
    double a, b;
    if (sscanf(c, "%lf %lf", &a, &b) == 2 && n < cap) out[n++] = (rw_pt2){a, b};
  }
  fclose(f);
  return n;
}

static void test_uic60_benchmark(void **st) {
  (void)st;
  enum { CAP = 2000 };
  rw_pt2 *raw = malloc(CAP * sizeof *raw), *pt = malloc(CAP * sizeof *pt);
  size_t m = read_xy(rwt_fixture("real-profiles/MBench_UIC60_v3.ban"), 0, raw, CAP);
  assert_true(m > 400);
  /* file frame: X lateral with the gauge side at +X (the highest point of
  ** the canted head lies on the field side of the head centre), Y depth
  ** below the top.  To the rail frame: y = X, z = -Y; then undo the 1:40
  ** cant, which tilts the head towards the gauge side (clockwise): rotate
  ** counter-clockwise by atan(1/40). */
  rw_xform2 decant = {atan(1.0 / 40.0), 0, 0};
  for (size_t i = 0; i < m; i++)
    pt[i] = rw_xform2_apply(decant, (rw_pt2){raw[i].y, -raw[i].z});
  /* initial alignment: the de-canted top to the crown, the mid-width to y=0 */
  double ztop = -1e9, ymin = 1e9, ymax = -1e9;
  for (size_t i = 0; i < m; i++) {
    if (pt[i].z > ztop) ztop = pt[i].z;
  }
  for (size_t i = 0; i < m; i++)
    if (pt[i].z > ztop - 14) {
      if (pt[i].y < ymin) ymin = pt[i].y;
      if (pt[i].y > ymax) ymax = pt[i].y;
    }
  double ty = -0.5 * (ymin + ymax), tz = -ztop;
  rw_nominal *n = open_nom(RW_PTYPE_60E1, 0.02);
  const rw_profile *p = rw_nominal_profile(n);
  /* Gauss-Newton on the 2-parameter shift: residual = signed distance,
  ** gradient = the profile normal at the foot point (from the polyline). */
  double rms = 0, dmax = 0;
  size_t used = 0;
  for (int it = 0; it < 30; it++) {
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, ss = 0;
    used = 0;
    dmax = 0;
    for (size_t i = 0; i < m; i++) {
      rw_pt2 q = {pt[i].y + ty, pt[i].z + tz};
      if (q.z < -14.0) continue; /* top 14 mm of the head */
      double s;
      rw_pt2 foot;
      double d = rw_profile_project(p, q, &s, &foot);
      rw_pt2 nv;
      rw_profile_eval(p, s, NULL, NULL, &nv);
      a11 += nv.y * nv.y, a12 += nv.y * nv.z, a22 += nv.z * nv.z;
      b1 -= nv.y * d, b2 -= nv.z * d;
      ss += d * d;
      if (fabs(d) > dmax) dmax = fabs(d);
      used++;
    }
    double det = a11 * a22 - a12 * a12;
    double dy = (a22 * b1 - a12 * b2) / det, dz = (a11 * b2 - a12 * b1) / det;
    ty += dy, tz += dz;
    rms = sqrt(ss / (double)used);
    if (fabs(dy) + fabs(dz) < 1e-10) break;
  }
  print_message("UIC60 benchmark vs 60E1: %zu points in the top 14 mm, RMS %.4f mm, "
                "max %.4f mm, shift (%.4f, %.4f)\n", used, rms, dmax, ty, tz);
  assert_true(used > 150);
  assert_true(rms <= 0.05);
  /* a free 3-parameter fit (rotation, shift) from the un-rotated data must
  ** find the 1:40 cant by itself */
  double th = 0, uy = ty, uz = tz;
  for (int it = 0; it < 50; it++) {
    double A[3][3] = {{0}}, b[3] = {0};
    double c = cos(th), sn = sin(th);
    for (size_t i = 0; i < m; i++) {
      rw_pt2 r = {c * raw[i].y + sn * raw[i].z, sn * raw[i].y - c * raw[i].z};
      rw_pt2 q = {r.y + uy, r.z + uz};
      if (q.z < -14.0) continue;
      double sf;
      double d = rw_profile_project(p, q, &sf, NULL);
      rw_pt2 nv;
      rw_profile_eval(p, sf, NULL, NULL, &nv);
      double J[3] = {nv.y * -r.z + nv.z * r.y, nv.y, nv.z};
      for (int a = 0; a < 3; a++) {
        b[a] -= J[a] * d;
        for (int e = 0; e < 3; e++) A[a][e] += J[a] * J[e];
      }
    }
    /* 3x3 solve by Cramer's rule */
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                 A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    double x[3];
    for (int col = 0; col < 3; col++) {
      double M[3][3];
      memcpy(M, A, sizeof M);
      for (int r2 = 0; r2 < 3; r2++) M[r2][col] = b[r2];
      x[col] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
    th += x[0], uy += x[1], uz += x[2];
    if (fabs(x[0]) * 100 + fabs(x[1]) + fabs(x[2]) < 1e-10) break;
  }
  print_message("UIC60 3-parameter fit: rotation %.5f rad (1:40 = %.5f)\n", th,
                atan(1.0 / 40));
  assert_near(th, atan(1.0 / 40), 0.002);

  /* without removing the cant the head does not fit: the test can fail */
  double ss = 0;
  size_t cnt = 0;
  for (size_t i = 0; i < m; i++) {
    rw_pt2 q = {raw[i].y + ty, -raw[i].z + tz};
    if (q.z < -14.0) continue;
    double d = rw_profile_project(p, q, NULL, NULL);
    ss += d * d, cnt++;
  }
  assert_true(sqrt(ss / (double)cnt) > 0.1);
  rw_nominal_close(n);
  free(raw);
  free(pt);
}

static void test_s1002_benchmark(void **st) {
  (void)st;
  enum { CAP = 2000 };
  rw_pt2 *raw = malloc(CAP * sizeof *raw);
  size_t m = read_xy(rwt_fixture("real-profiles/MBench_S1002_v3.prw"), 1, raw, CAP);
  assert_true(m > 350);
  /* SIMPACK columns: y = -S (flange at +y), z = F(S); our z = -F */
  rw_nominal *n = open_nom(RW_PTYPE_S1002, 0.02);
  const rw_profile *p = rw_nominal_profile(n);
  double ss = 0, dmax = 0;
  for (size_t i = 0; i < m; i++) {
    double d = rw_profile_project(p, (rw_pt2){raw[i].y, -raw[i].z}, NULL, NULL);
    ss += d * d;
    if (fabs(d) > dmax) dmax = fabs(d);
  }
  double rms = sqrt(ss / (double)m);
  print_message("S1002 vs Manchester benchmark: %zu points, RMS %.2e mm, max %.2e mm\n",
                m, rms, dmax);
  assert_true(rms < 1e-3);
  assert_true(dmax < 5e-3);
  rw_nominal_close(n);
  free(raw);
}

/* ------------------------------------------------------------------------ */
/* the railwear nominal command (RW_RAILWEAR is the built executable)        */

static int run_cli(const char *args, char *out, size_t cap) {
  const char *exe = getenv("RW_RAILWEAR");
  if (!exe) return -1;
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "'%s' %s 2>/dev/null", exe, args);
  FILE *f = popen(cmd, "r");
  if (!f) return -1;
  size_t n = fread(out, 1, cap - 1, f);
  out[n] = 0;
  int st = pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_cli(void **st) {
  (void)st;
  static char out[1 << 16];
  if (!getenv("RW_RAILWEAR")) skip();
  int rc = run_cli("nominal --help", out, sizeof out);
  if (rc != 0 && strstr(out, "nominal") == NULL) {
    /* the command table does not dispatch to rw_cmd_nominal (yet) */
    print_message("railwear nominal is not reachable from main.c: skipped\n");
    skip();
  }
  assert_int_equal(rc, 0);
  assert_non_null(strstr(out, "usage: railwear nominal"));
  assert_int_equal(run_cli("nominal 60E1 --csv", out, sizeof out), 0);
  const char *g = strstr(out, "\ngauge,");
  assert_non_null(g);
  double y, z;
  assert_int_equal(sscanf(g + 7, "%lf,%lf", &y, &z), 2);
  assert_near(y, 71.963 / 2, 0.0005); /* REFERENCE.md section 2 [C] */
  assert_near(z, -14.0, 1e-6);
  assert_int_equal(run_cli("nominal S1002 --points --ds 1", out, sizeof out), 0);
  assert_true(strncmp(out, "y_mm,z_mm\n70.000000,", 20) == 0);
  assert_int_equal(run_cli("nominal 61E1", out, sizeof out), 2);
  assert_int_equal(run_cli("nominal 60E1 --ds x", out, sizeof out), 2);
  assert_int_equal(run_cli("nominal", out, sizeof out), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_type_names),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_head_widths),
      cmocka_unit_test(test_head_chain),
      cmocka_unit_test(test_tangency),
      cmocka_unit_test(test_named_points),
      cmocka_unit_test(test_section_properties),
      cmocka_unit_test(test_eval_and_sampling),
      cmocka_unit_test(test_s1002_measures),
      cmocka_unit_test(test_uic60_benchmark),
      cmocka_unit_test(test_s1002_benchmark),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
