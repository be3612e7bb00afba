/*
** railwear: alignment of a measured rail profile onto its nominal
** (include/railwear/fit.h; method and sources in doc/fit.md).
**
**  1. radius outlier removal (Rusu and Cousins 2011, PCL), here either
**     through PCL or by the same rule restricted to an index window;
**  2. coarse A/B alignment (paper 001, Meghoe et al. 2017, section 2.5,
**     after Vermeulen, Beltman and Nauw 2016; EN 13674-1 gauge point 14 mm
**     below the top): the rotation theta is the root of
**       g(theta) = angle(G - C) - angle(B(theta) - A(theta)),
**     A(theta) the highest point and B(theta) the gauge-face point ab_depth
**     below it, both taken after rotating the measurement by theta; C and G
**     the nominal crown and gauge point.  The translation maps the midpoint
**     of A, B onto that of C, G (two-point least squares);
**  3. PCL ICP (Besl and McKay 1992) when the coarse guess is poor;
**  4. robust point-to-curve least squares (Ceres, Huber or Cauchy loss)
**     over the fit zone; the residual is the signed distance to the
**     nominal polyline, whose gradient with respect to the point is the unit
**     foot-point normal (q - foot)/d (the distance function's gradient;
**     e.g. Pottmann and Hofer, "Geometry of the squared distance function to
**     curves and surfaces", 2003), giving the analytic Jacobian.  The zone
**     is re-selected with the new transform until the transform settles.
*/
#include "railwear/fit.h"
#include "common/rw_util.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "adapters/ceres_adapter.h"
#include "adapters/pcl_adapter.h"

#define DEG (M_PI / 180.0)

struct rw_fitter {
  rw_fit_opts o;
  rw_profile *ref;        /* own resampled copy of the reference */
  const rw_pt2 *rp;       /* its points (rn of them, ref_step_mm apart) */
  size_t rn;
  rw_pt2 crown, gauge;    /* named points on ref */
  double s_crown, s_gauge, ref_len;
  rw__pcl *pcl;
  rw__lsq3 *lsq;
  /* workspace, capacity cap points */
  size_t cap;
  uint8_t *flags;
  unsigned char *keep;
  size_t *kept_idx;       /* input index of kept point k */
  rw_pt2 *kept;           /* kept points, measured frame */
  size_t *used_idx;       /* index into kept of used point j */
  size_t *cand;           /* kept indices that may be used (resampling) */
  rw_pt2 *used;           /* used points, measured frame */
  rw_pt2 *q;              /* used points in the current nominal-frame guess */
  double *d, *s;          /* signed distance and foot arc length of q */
  rw_pt2 *gr;             /* unit distance gradient (foot normal) at q */
  double *zy;             /* zone z values of q (foot z) */
  size_t *useg;           /* reference segment of the foot of used point j */
  size_t *zone;           /* indices into used */
  size_t *zone2;          /* the next round's zone */
  size_t *zseg;           /* segment hint of zone point i (solver) */
  rw_pt2 *zq;             /* zone points handed to the solver */
  rw_pt2 c;               /* rotation centre of the solver increment */
  double last_th, last_c, last_s; /* cached cos/sin of the solver's theta */
  double spacing;         /* median point spacing of the current profile */
  double band;            /* half-height of the A/B and face bands, mm */
};

void rw_fit_opts_init(rw_fit_opts *o) {
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->mode = RW_FIT_AB;
  o->loss = RW_LOSS_HUBER;
  o->loss_scale_mm = 0.5;
  o->outlier = RW_OUTLIER_ORDERED;
  o->outlier_radius_mm = 1.5;
  o->outlier_min_neighbours = 2;
  o->outlier_window = 8;
  o->max_fit_points = 0;
  o->resample_mm = 0;
  o->ref_step_mm = 0.3;
  o->ab_depth_mm = 14.0;
  o->max_rot_rad = 8.0 * DEG;
  o->icp = RW_ICP_AUTO;
  o->icp_dist_mm = 3.0;
  o->icp_min_frac = 0.6;
  o->icp_max_iter = 30;
  o->icp_max_points = 120;
  o->ab_crown_half_mm = 26.0;
  o->ab_gauge_half_mm = 8.0;
  o->unworn_depth_mm = 25.0;
  o->zone_max_dist_mm = 3.0;
  o->min_match_frac = 0.4;
  o->max_iter = 10;
  o->max_rounds = 5;
  o->inlier_mm = 1.0;
  o->min_points = 30;
  o->min_zone_points = 20;
  o->rms_poor_mm = 0.6;
  o->rms_fail_mm = 1.5;
  o->inlier_frac_poor = 0.8;
  o->inlier_frac_fail = 0.5;
  o->sd_poor_mm = 0.06;
  o->sd_fail_mm = 0.3;
  o->dop_poor = 0.5;
  o->output = RW_FIT_OUT_KEPT;
  o->smooth_mm = 3.0;
}

const char *rw_fit_reason_name(rw_fit_reason r) {
  switch (r) {
    case RW_FITR_NONE: return "none";
    case RW_FITR_TOO_FEW_POINTS: return "too few points";
    case RW_FITR_NO_AB: return "A/B points not found";
    case RW_FITR_ICP_FAILED: return "ICP did not converge";
    case RW_FITR_ZONE_EMPTY: return "too few points in the fit zone";
    case RW_FITR_SOLVER: return "least-squares solver failed";
    case RW_FITR_HIGH_RMS: return "high RMS residual";
    case RW_FITR_FEW_INLIERS: return "too few inliers in the fit zone";
    case RW_FITR_ILL_POSED: return "fit zone does not pin the transform";
    case RW_FITR_NOT_CONVERGED: return "zone selection did not settle";
    case RW_FITR_NO_MATCH: return "profile does not match the nominal";
  }
  return "unknown";
}

const char *rw_fit_quality_name(rw_fit_quality q) {
  switch (q) {
    case RW_FITQ_GOOD: return "good";
    case RW_FITQ_POOR: return "poor";
    case RW_FITQ_FAILED: return "failed";
  }
  return "unknown";
}

static rw_status check_opts(const rw_fit_opts *o, rw_error *err) {
  if (o->mode != RW_FIT_AB && o->mode != RW_FIT_UNWORN)
    return rw_seterr(err, RW_EINVAL, "fit: unknown mode %d", (int)o->mode);
  if ((unsigned)o->output > RW_FIT_OUT_SMOOTH || !(o->smooth_mm > 0))
    return rw_seterr(err, RW_EINVAL, "fit: bad output option");
  if ((unsigned)o->loss > RW_LOSS_NONE)
    return rw_seterr(err, RW_EINVAL, "fit: unknown loss %d", (int)o->loss);
  if (o->loss != RW_LOSS_NONE && !(o->loss_scale_mm > 0))
    return rw_seterr(err, RW_EINVAL, "fit: loss_scale_mm must be > 0");
  if (!(o->outlier_radius_mm > 0) || o->outlier_min_neighbours < 0 ||
      o->outlier_window < 1)
    return rw_seterr(err, RW_EINVAL, "fit: bad outlier options");
  if (!(o->resample_mm >= 0 && o->resample_mm <= 10))
    return rw_seterr(err, RW_EINVAL, "fit: resample_mm must be in [0, 10]");
  if (!(o->ref_step_mm > 0) || !(o->ab_depth_mm > 0) || !(o->max_rot_rad > 0) ||
      !(o->icp_dist_mm > 0) || !(o->zone_max_dist_mm > 0) || !(o->inlier_mm > 0))
    return rw_seterr(err, RW_EINVAL, "fit: a length or angle option is <= 0");
  if (o->max_iter < 1 || o->max_rounds < 1 || o->min_points < 3 ||
      o->min_zone_points < 3)
    return rw_seterr(err, RW_EINVAL, "fit: iteration or point-count option too small");
  return RW_OK;
}

void rw_fitter_close(rw_fitter *f) {
  if (!f) return;
  rw_profile_close(f->ref);
  rw__pcl_close(f->pcl);
  rw__lsq3_close(f->lsq);
  free(f->flags);
  free(f->keep);
  free(f->kept_idx);
  free(f->kept);
  free(f->used_idx);
  free(f->cand);
  free(f->used);
  free(f->q);
  free(f->d);
  free(f->s);
  free(f->gr);
  free(f->zy);
  free(f->zone);
  free(f->zone2);
  free(f->useg);
  free(f->zseg);
  free(f->zq);
  free(f);
}

static rw_status grow(rw_fitter *f, size_t n) {
  if (n <= f->cap) return RW_OK;
  size_t c = n < 512 ? 512 : n;
#define RW__GROW(p)                                      \
  do {                                                   \
    void *t_ = realloc((p), c * sizeof *(p));            \
    if (!t_) return RW_ENOMEM;                           \
    (p) = t_;                                            \
  } while (0)
  RW__GROW(f->flags);
  RW__GROW(f->keep);
  RW__GROW(f->kept_idx);
  RW__GROW(f->kept);
  RW__GROW(f->used_idx);
  RW__GROW(f->cand);
  RW__GROW(f->used);
  RW__GROW(f->q);
  RW__GROW(f->d);
  RW__GROW(f->s);
  RW__GROW(f->gr);
  RW__GROW(f->zy);
  RW__GROW(f->zone);
  RW__GROW(f->zone2);
  RW__GROW(f->useg);
  RW__GROW(f->zseg);
  RW__GROW(f->zq);
#undef RW__GROW
  f->cap = c;
  return RW_OK;
}

rw_status rw_fitter_open_ref(const rw_profile *ref, rw_pt2 crown, rw_pt2 gauge,
                             const rw_fit_opts *o, rw_fitter **out,
                             rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_fitter_open: out is NULL");
  *out = NULL;
  if (!ref) return rw_seterr(err, RW_EINVAL, "rw_fitter_open: reference is NULL");
  rw_fit_opts def;
  if (!o) {
    rw_fit_opts_init(&def);
    o = &def;
  }
  rw_status st = check_opts(o, err);
  if (st) return st;
  if (!(gauge.y > crown.y) || !(gauge.z < crown.z))
    return rw_seterr(err, RW_EINVAL,
                     "rw_fitter_open: gauge point (%g, %g) must lie on the +y side "
                     "below the crown (%g, %g)", gauge.y, gauge.z, crown.y, crown.z);
  rw_fitter *f = calloc(1, sizeof *f);
  if (!f) return rw_seterr(err, RW_ENOMEM, "out of memory");
  f->o = *o;
  size_t m = rw_profile_resample(ref, o->ref_step_mm, NULL, 0);
  rw_pt2 *tmp = malloc((m ? m : 1) * sizeof *tmp);
  if (!tmp) {
    rw_fitter_close(f);
    return rw_seterr(err, RW_ENOMEM, "out of memory");
  }
  rw_profile_resample(ref, o->ref_step_mm, tmp, m);
  st = rw_profile_open(tmp, m, &f->ref, err);
  free(tmp);
  /* the ICP target: the reference every 0.5 mm */
  size_t mt = rw_profile_resample(ref, 0.5, NULL, 0);
  tmp = st ? NULL : malloc((mt ? mt : 1) * sizeof *tmp);
  if (!st && !tmp) st = rw_seterr(err, RW_ENOMEM, "out of memory");
  if (!st) {
    rw_profile_resample(ref, 0.5, tmp, mt);
    st = rw__pcl_open(tmp, mt, &f->pcl, err);
  }
  free(tmp);
  if (!st) st = rw__lsq3_open(512, &f->lsq, err);
  if (!st && grow(f, 512)) st = rw_seterr(err, RW_ENOMEM, "out of memory");
  if (st) {
    rw_fitter_close(f);
    return st;
  }
  f->ref_len = rw_profile_length_mm(f->ref);
  f->rp = rw_profile_points(f->ref);
  f->rn = rw_profile_count(f->ref);
  f->last_th = 0;
  f->last_c = 1;
  f->last_s = 0;
  rw_profile_project(f->ref, crown, &f->s_crown, &f->crown);
  rw_profile_project(f->ref, gauge, &f->s_gauge, &f->gauge);
  *out = f;
  return RW_OK;
}

rw_status rw_fitter_open(const rw_nominal *nom, const rw_fit_opts *o,
                         rw_fitter **out, rw_error *err) {
  if (out) *out = NULL;
  if (!nom || !out) return rw_seterr(err, RW_EINVAL, "rw_fitter_open: NULL argument");
  rw_profile_type t = rw_nominal_type(nom);
  if (rw_profile_type_is_wheel(t))
    return rw_seterr(err, RW_EINVAL, "rw_fitter_open: %s is a wheel profile, the fitter "
                     "aligns rails", rw_profile_type_name(t));
  rw_pt2 crown, gauge;
  rw_status st = rw_nominal_point(nom, RW_NP_CROWN, &crown, NULL, NULL);
  if (!st) st = rw_nominal_point(nom, RW_NP_GAUGE, &gauge, NULL, NULL);
  if (st)
    return rw_seterr(err, st, "rw_fitter_open: nominal %s has no crown or gauge point",
                     rw_profile_type_name(t));
  return rw_fitter_open_ref(rw_nominal_profile(nom), crown, gauge, o, out, err);
}

const rw_fit_opts *rw_fitter_opts(const rw_fitter *f) { return f ? &f->o : NULL; }

/* ---- step 1: outliers ------------------------------------------------- */

static void outliers_ordered(const rw_fit_opts *o, double radius, const rw_pt2 *p,
                             size_t n, unsigned char *keep) {
  double r2 = radius * radius;
  size_t w = (size_t)o->outlier_window;
  for (size_t i = 0; i < n; i++) {
    size_t lo = i > w ? i - w : 0, hi = i + w < n ? i + w : n - 1;
    int cnt = 0;
    for (size_t j = lo; j <= hi && cnt < o->outlier_min_neighbours; j++) {
      if (j == i) continue;
      double dy = p[j].y - p[i].y, dz = p[j].z - p[i].z;
      if (dy * dy + dz * dz <= r2) cnt++;
    }
    keep[i] = cnt >= o->outlier_min_neighbours;
  }
}

/* ---- step 2: coarse A/B ---------------------------------------------- */

static inline rw_pt2 rot(double c, double s, rw_pt2 p) {
  return (rw_pt2){c * p.y - s * p.z, s * p.y + c * p.z};
}

static double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

/* B for the top A in rotated points r: the median lateral position of the
** points within +-1 mm of z_A - depth on the gauge side (y > y_A + 10 mm).
** Returns -1 when there is none. */
static int find_b(const rw_pt2 *r, size_t n, rw_pt2 A, double depth, double band,
                  rw_pt2 *B) {
  double zb = A.z - depth;
  enum { NB = 64 };
  double ys[NB];
  size_t nb = 0;
  for (size_t i = 0; i < n && nb < NB; i++)
    if (fabs(r[i].z - zb) <= band && r[i].y > A.y + 10.0) ys[nb++] = r[i].y;
  if (nb == 0) return -1;
  /* median by insertion sort (nb <= 64) */
  for (size_t i = 1; i < nb; i++) {
    double v = ys[i];
    size_t j = i;
    while (j > 0 && ys[j - 1] > v) {
      ys[j] = ys[j - 1];
      j--;
    }
    ys[j] = v;
  }
  *B = (rw_pt2){nb & 1 ? ys[nb / 2] : 0.5 * (ys[nb / 2 - 1] + ys[nb / 2]), zb};
  return 0;
}

/* A and B of points p rotated by theta (no translation); r is scratch for
** n points.  A: vertex of a weighted least-squares parabola z = a + b u +
** e u^2 (Tukey biweight in u over +-12 mm around the current estimate),
** started at the highest point and re-centred on its vertex until it moves
** less than 0.01 mm (the crown is flat, R300: the highest single point of
** a noisy profile wanders by +-10 mm, the vertex of the fitted crown does
** not); the highest point itself when the parabola is not concave.  B: median lateral
** position of the points within +-1 mm of z_A - depth on the gauge side
** (y > y_A + 10 mm).  Returns 0 and g(theta) in *g, or -1 when B does not
** exist. */
static int ab_eval(const rw_fitter *f, const rw_pt2 *p, size_t n, double theta,
                   rw_pt2 *r, rw_pt2 *A, rw_pt2 *B, double *g) {
  double c = cos(theta), s = sin(theta);
  size_t imax = 0;
  double zmax = -DBL_MAX;
  for (size_t i = 0; i < n; i++) {
    r[i] = rot(c, s, p[i]);
    if (r[i].z > zmax) {
      zmax = r[i].z;
      imax = i;
    }
  }
  *A = r[imax];
  double yc = r[imax].y;
  const double W = 12.0; /* half-width of the crown window, mm */
  for (int it = 0; it < 8; it++) {
    /* weighted least squares with Tukey biweight weights in u, so that the
    ** vertex (and hence g) varies continuously with theta */
    double S[5] = {0}, T[3] = {0};
    size_t cnt = 0;
    for (size_t i = 0; i < n; i++) {
      double u = r[i].y - yc;
      if (fabs(u) >= W || r[i].z < zmax - 8.0) continue;
      double w = 1.0 - (u / W) * (u / W);
      w *= w;
      double u2 = u * u;
      S[0] += w;
      S[1] += w * u;
      S[2] += w * u2;
      S[3] += w * u2 * u;
      S[4] += w * u2 * u2;
      T[0] += w * r[i].z;
      T[1] += w * u * r[i].z;
      T[2] += w * u2 * r[i].z;
      cnt++;
    }
    if (cnt < 6) break;
    /* 3x3 normal equations by Cramer's rule */
    double M[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
    double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                 M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    if (!(fabs(det) > 1e-12)) break;
    double x[3];
    for (int k = 0; k < 3; k++) {
      double N[3][3];
      memcpy(N, M, sizeof N);
      for (int q = 0; q < 3; q++) N[q][k] = T[q];
      x[k] = (N[0][0] * (N[1][1] * N[2][2] - N[1][2] * N[2][1]) -
              N[0][1] * (N[1][0] * N[2][2] - N[1][2] * N[2][0]) +
              N[0][2] * (N[1][0] * N[2][1] - N[1][1] * N[2][0])) / det;
    }
    if (!(x[2] < -1e-5)) break;
    double uv = -x[1] / (2 * x[2]);
    if (uv > 0.5 * W) uv = 0.5 * W;   /* move at most half a window a step */
    if (uv < -0.5 * W) uv = -0.5 * W;
    *A = (rw_pt2){yc + uv, x[0] + x[1] * uv + x[2] * uv * uv};
    yc += uv;
    if (fabs(uv) < 0.01) break;
  }
  if (find_b(r, n, *A, f->o.ab_depth_mm, f->band, B)) return -1;
  double an = atan2(f->gauge.z - f->crown.z, f->gauge.y - f->crown.y);
  double am = atan2(B->z - A->z, B->y - A->y);
  *g = wrap(an - am);
  return 0;
}

/* Transform of the A/B pair at rotation theta: rotate, then move the
** midpoint of A, B onto that of the nominal crown C and gauge point G (the
** two-point least-squares fit). */
static rw_xform2 ab_xform(const rw_fitter *f, double theta, rw_pt2 A, rw_pt2 B) {
  return (rw_xform2){theta, 0.5 * (f->crown.y + f->gauge.y) - 0.5 * (A.y + B.y),
                     0.5 * (f->crown.z + f->gauge.z) - 0.5 * (A.z + B.z)};
}

/* Share of every 4th point within icp_dist_mm of the reference under xf. */
static double close_frac(const rw_fitter *f, const rw_pt2 *p, size_t n, rw_xform2 xf) {
  size_t m = 0, c = 0;
  for (size_t i = 0; i < n; i += 4, m++)
    if (fabs(rw_profile_project(f->ref, rw_xform2_apply(xf, p[i]), NULL, NULL)) <=
        f->o.icp_dist_mm)
      c++;
  return m ? (double)c / (double)m : 0;
}

/* Median of v[0..n-1] (sorted in place, n <= 64). */
static double median_small(double *v, size_t n) {
  for (size_t i = 1; i < n; i++) {
    double x = v[i];
    size_t j = i;
    while (j > 0 && v[j - 1] > x) {
      v[j] = v[j - 1];
      j--;
    }
    v[j] = x;
  }
  return n & 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Midpoint between the field and gauge faces at height zl (rotated points
** r): medians of the points within +-1 mm of zl left and right of the
** middle of their lateral extent.  Returns -1 unless both faces have 3
** points and lie 40..120 mm apart. */
static int face_mid(const rw_pt2 *r, size_t n, double zl, double band, double *ymid) {
  double lo = DBL_MAX, hi = -DBL_MAX;
  for (size_t i = 0; i < n; i++)
    if (fabs(r[i].z - zl) <= band) {
      if (r[i].y < lo) lo = r[i].y;
      if (r[i].y > hi) hi = r[i].y;
    }
  if (!(hi - lo >= 40.0 && hi - lo <= 120.0)) return -1;
  double split = 0.5 * (lo + hi);
  enum { NB = 64 };
  double a[NB], b[NB];
  size_t na = 0, nb = 0;
  for (size_t i = 0; i < n; i++)
    if (fabs(r[i].z - zl) <= band) {
      if (r[i].y < split && na < NB) a[na++] = r[i].y;
      if (r[i].y >= split && nb < NB) b[nb++] = r[i].y;
    }
  if (na < 3 || nb < 3) return -1;
  double ya = median_small(a, na), yb = median_small(b, nb);
  if (!(yb - ya >= 40.0)) return -1;
  *ymid = 0.5 * (ya + yb);
  return 0;
}

/* Rough de-rotation from the rail centre line: the midpoints between the
** field and gauge faces 20 and 30 mm below the top lie on a vertical line
** in the rail frame (the heads are symmetric, EN 13674-1) and these lower
** faces rarely wear (side wear reaches about 20 mm below the top).  Three
** fixed-point steps; returns -1 when the faces are not found. */
static int centreline_rot(const rw_pt2 *p, size_t n, double max_rot, double band,
                          rw_pt2 *r, double *theta,
                          double *ymid20) {
  double th = 0;
  for (int it = 0; it < 4; it++) {
    double c = cos(th), s = sin(th), zmax = -DBL_MAX;
    for (size_t i = 0; i < n; i++) {
      r[i] = rot(c, s, p[i]);
      if (r[i].z > zmax) zmax = r[i].z;
    }
    double m20, m30;
    if (face_mid(r, n, zmax - 20.0, band, &m20) || face_mid(r, n, zmax - 30.0, band, &m30))
      return -1;
    double d = atan2(m20 - m30, 10.0);
    th += d;
    *ymid20 = m20;
    if (fabs(d) < 1e-4) break;
  }
  if (!(fabs(th) <= max_rot)) return -1;
  *theta = th;
  return 0;
}

/* Coarse transform after the centre-line de-rotation theta: A = the
** vertex of the crown (as in ab_eval; the centre-line top when the crown is
** worn flat) goes onto the crown height; laterally the centre line (the
** midpoint of the lower faces) goes onto the nominal's, which passes
** through the crown point (symmetric heads).  B, the gauge face 14 mm below
** A, is not used here: gauge-face wear moves it inwards by W2, which would
** shift the whole guess by W2; A's lateral position on a flat crown is
** ill-defined.  B must exist all the same (a rail head with a gauge face). */
static int coarse_centreline(const rw_fitter *f, const rw_pt2 *p, size_t n, rw_pt2 *r,
                             rw_xform2 *xf) {
  double th, ym;
  if (centreline_rot(p, n, f->o.max_rot_rad, f->band, r, &th, &ym)) return -1;
  rw_pt2 A, B;
  double g;
  if (ab_eval(f, p, n, th, r, &A, &B, &g)) return -1;
  if (fabs(A.y - ym) > 15.0) {
    /* flat crown: the top on the centre line */
    enum { NB = 64 };
    double z[NB];
    size_t nz = 0;
    for (size_t i = 0; i < n && nz < NB; i++)
      if (fabs(r[i].y - ym) <= 2.0 && r[i].z > A.z - 5.0) z[nz++] = r[i].z;
    if (nz == 0) return -1;
    A = (rw_pt2){ym, median_small(z, nz)};
    if (find_b(r, n, A, f->o.ab_depth_mm, f->band, &B)) return -1;
  }
  *xf = (rw_xform2){th, f->crown.y - ym, f->crown.z - A.z};
  return 0;
}

/* Coarse transform from A/B.  g is swept over +-max_rot in 1-degree steps;
** every sign change is refined by the Illinois variant of regula falsi and
** kept when |g| reaches 1e-5 rad or the bracket shrinks below 1e-5 rad with
** |g| < 1 deg (a jump of g, e.g. where A moves from one side of a worn
** crown to the other, brackets no root and is dropped).
** When several roots remain, the one whose transform puts most points on
** the nominal wins.  Returns 0 on success, -1 when no root was found (then
** *xf is the best guess: smallest |g|, or the highest point put on the
** crown when no B exists). */
static int coarse_ab(const rw_fitter *f, const rw_pt2 *p, size_t n,
                     rw_pt2 *r, rw_xform2 *xf) {
  enum { MAXB = 6 };
  double blo[MAXB], bhi[MAXB], bglo[MAXB], bghi[MAXB];
  int nbr = 0;
  double step = 1.0 * DEG;
  int K = (int)ceil(f->o.max_rot_rad / step);
  double prev_t = 0, prev_g = 0;
  int have_prev = 0;
  double best_abs = DBL_MAX, best_t = 0;
  rw_pt2 A, B;
  for (int k = -K; k <= K; k++) {
    double t = k * step, g;
    if (ab_eval(f, p, n, t, r, &A, &B, &g)) {
      have_prev = 0;
      continue;
    }
    if (fabs(g) < best_abs) {
      best_abs = fabs(g);
      best_t = t;
    }
    if (have_prev && nbr < MAXB && ((prev_g < 0 && g >= 0) || (prev_g > 0 && g <= 0))) {
      blo[nbr] = prev_t;
      bglo[nbr] = prev_g;
      bhi[nbr] = t;
      bghi[nbr] = g;
      nbr++;
    }
    prev_t = t;
    prev_g = g;
    have_prev = 1;
  }
  int found = 0;
  double best_frac = -1;
  for (int b = 0; b < nbr; b++) {
    double lo = blo[b], hi = bhi[b], glo = bglo[b], ghi = bghi[b];
    double theta = lo, g = glo;
    int side = 0, ok = 0;
    for (int it = 0; it < 50; it++) {
      double t = (glo == ghi) ? 0.5 * (lo + hi) : hi - ghi * (hi - lo) / (ghi - glo);
      if (ab_eval(f, p, n, t, r, &A, &B, &g)) break;
      theta = t;
      if (fabs(g) < 1e-5) {
        ok = 1;
        break;
      }
      /* g can jump a little (points enter and leave the crown window):
      ** a bracket shrunk to 1e-5 rad with a jump below 1 deg is a root */
      if (hi - lo < 1e-5) {
        ok = fabs(g) < 1.0 * DEG;
        break;
      }
      if ((g > 0) == (ghi > 0)) {
        hi = t;
        ghi = g;
        if (side == -1) glo *= 0.5;
        side = -1;
      } else {
        lo = t;
        glo = g;
        if (side == 1) ghi *= 0.5;
        side = 1;
      }
    }
    if (!ok) continue;
    rw_xform2 cand = ab_xform(f, theta, A, B);
    double fr = nbr > 1 ? close_frac(f, p, n, cand) : 1.0;
    if (fr > best_frac) {
      best_frac = fr;
      *xf = cand;
      found = 1;
    }
  }
  if (found) return 0;
  double g;
  if (ab_eval(f, p, n, best_t, r, &A, &B, &g)) {
    /* no B at all: rotate by 0 and put the highest point on the crown */
    double zmax = -DBL_MAX;
    rw_pt2 top = {0, 0};
    for (size_t i = 0; i < n; i++)
      if (p[i].z > zmax) {
        zmax = p[i].z;
        top = p[i];
      }
    *xf = (rw_xform2){0, f->crown.y - top.y, f->crown.z - top.z};
    return -1;
  }
  *xf = ab_xform(f, best_t, A, B);
  return -1;
}

/* ---- step 4: robust least squares ------------------------------------ */

/* Squared distance from q to reference segment i (points i, i+1); *u gets
** the segment parameter in [0, 1]. */
static inline double seg_d2(const rw_pt2 *P, size_t i, rw_pt2 q, double *u) {
  double dy = P[i + 1].y - P[i].y, dz = P[i + 1].z - P[i].z;
  double l2 = dy * dy + dz * dz;
  double t = l2 > 0 ? ((q.y - P[i].y) * dy + (q.z - P[i].z) * dz) / l2 : 0;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  double ey = P[i].y + t * dy - q.y, ez = P[i].z + t * dz - q.z;
  *u = t;
  return ey * ey + ez * ez;
}

/* Closest point of the reference by a local walk from segment *k (updated):
** move to the neighbouring segment while it is closer.  Used inside the
** solver, where the foot moves by small steps from the exact (global)
** foot found at zone selection.  Returns the signed distance as
** rw_profile_project does (positive in the air; at a vertex the averaged
** direction decides) and the unit gradient of the distance in *grad. */
static double proj_local(const rw_fitter *f, rw_pt2 q, size_t *k, rw_pt2 *grad,
                         double *s_out) {
  const rw_pt2 *P = f->rp;
  size_t m = f->rn, i = *k;
  if (i + 2 > m) i = m - 2;
  double u, best = seg_d2(P, i, q, &u);
  for (;;) {
    double u2, d2;
    if (i > 0 && (d2 = seg_d2(P, i - 1, q, &u2)) < best) {
      best = d2;
      u = u2;
      i--;
      continue;
    }
    if (i + 2 < m && (d2 = seg_d2(P, i + 1, q, &u2)) < best) {
      best = d2;
      u = u2;
      i++;
      continue;
    }
    break;
  }
  *k = i;
  rw_pt2 a = P[i], b = P[i + 1];
  if (s_out) {
    double s0 = rw_profile_s_at(f->ref, i);
    *s_out = s0 + u * (rw_profile_s_at(f->ref, i + 1) - s0);
  }
  rw_pt2 foot = {a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
  double ty = b.y - a.y, tz = b.z - a.z;
  if (u >= 1.0 && i + 2 < m) {
    ty += P[i + 2].y - b.y;
    tz += P[i + 2].z - b.z;
  } else if (u <= 0.0 && i > 0) {
    ty += a.y - P[i - 1].y;
    tz += a.z - P[i - 1].z;
  }
  double cross = ty * (q.z - foot.z) - tz * (q.y - foot.y);
  double d = sqrt(best);
  if (cross < 0) d = -d;
  if (fabs(d) > 1e-9) {
    *grad = (rw_pt2){(q.y - foot.y) / d, (q.z - foot.z) / d};
  } else {
    double l = hypot(b.y - a.y, b.z - a.z);
    *grad = (rw_pt2){-(b.z - a.z) / l, (b.y - a.y) / l}; /* left normal */
  }
  return d;
}

static inline size_t seg_of(const rw_fitter *f, double s) {
  double x = s / f->o.ref_step_mm;
  size_t k = x > 0 ? (size_t)x : 0;
  return k + 2 > f->rn ? f->rn - 2 : k;
}

/* Residual of zone point i under the increment x = (dtheta, dty, dtz)
** about the centre c: q' = R(dtheta)(q - c) + c + dt; r = signed distance
** of q' to the reference, dr/dq' = unit foot normal, so
** dr/dx = (n . dR/dtheta (q - c), n_y, n_z). */
static int residual_fn(void *user, size_t i, const double *x, double *r,
                       double *jac) {
  rw_fitter *f = user;
  rw_pt2 q = f->zq[i];
  if (x[0] != f->last_th) {
    f->last_th = x[0];
    f->last_c = cos(x[0]);
    f->last_s = sin(x[0]);
  }
  double cs = f->last_c, sn = f->last_s;
  double vy = q.y - f->c.y, vz = q.z - f->c.z;
  rw_pt2 qq = {cs * vy - sn * vz + f->c.y + x[1], sn * vy + cs * vz + f->c.z + x[2]};
  rw_pt2 nrm;
  *r = proj_local(f, qq, &f->zseg[i], &nrm, NULL);
  if (jac) {
    jac[0] = nrm.y * (-sn * vy - cs * vz) + nrm.z * (cs * vy - sn * vz);
    jac[1] = nrm.y;
    jac[2] = nrm.z;
  }
  return 0;
}

/* Project the used points under xf: q, d, s, foot z and segment.
** local = 1: by the local walk from each point's last foot (solver rounds).
** local = 0: the first point exactly (rw_profile_project), then each point
** by the local walk from the previous point's foot (the points run along the
** profile); a result farther than 2 mm from the reference is redone exactly.
** Within 2 mm the local minimum is the global one: no two parts of a rail
** section come that close to a point, and the concave fillets have radii
** above 2 mm. */
static void project_used(rw_fitter *f, size_t nu, rw_xform2 xf, int local) {
  size_t hint = 0;
  double c = cos(xf.theta_rad), sn = sin(xf.theta_rad);
  for (size_t j = 0; j < nu; j++) {
    rw_pt2 p = f->used[j];
    f->q[j] = (rw_pt2){c * p.y - sn * p.z + xf.ty_mm, sn * p.y + c * p.z + xf.tz_mm};
    rw_pt2 g;
    if (!local) f->useg[j] = hint;
    double d = NAN;
    if (local || j > 0) d = proj_local(f, f->q[j], &f->useg[j], &g, &f->s[j]);
    if (!local && !(fabs(d) <= 2.0)) {
      double s;
      rw_profile_project(f->ref, f->q[j], &s, NULL);
      f->useg[j] = seg_of(f, s);
      d = proj_local(f, f->q[j], &f->useg[j], &g, &f->s[j]); /* same foot, and grad */
    }
    f->d[j] = d;
    f->gr[j] = g;
    hint = f->useg[j];
    f->zy[j] = f->q[j].z - d * g.z; /* foot = q - d grad */
  }
}

static int in_zone(const rw_fitter *f, size_t j) {
  const rw_fit_opts *o = &f->o;
  double s = f->s[j];
  if (s < 0.5 || s > f->ref_len - 0.5) return 0; /* beyond the reference */
  if (!(fabs(f->d[j]) <= o->zone_max_dist_mm)) return 0;
  if (o->mode == RW_FIT_AB)
    return fabs(s - f->s_crown) <= o->ab_crown_half_mm ||
           fabs(s - f->s_gauge) <= o->ab_gauge_half_mm;
  return f->zy[j] <= f->crown.z - o->unworn_depth_mm;
}

static size_t select_zone(const rw_fitter *f, size_t nu, size_t *zone) {
  size_t nz = 0;
  for (size_t j = 0; j < nu; j++)
    if (in_zone(f, j)) zone[nz++] = j;
  return nz;
}

/* Standard error of the alignment at the crown (vertical) and the gauge
** point (lateral), the larger, from the Gauss-Newton covariance
** sigma^2 (J^T J)^-1 of the zone inliers (sigma: the noise estimate). */
static double crown_sd(const rw_fitter *f, size_t nz, double sigma) {
  double N[3][3] = {{0}};
  rw_pt2 c = {0, 0};
  size_t m = 0;
  for (size_t k = 0; k < nz; k++) {
    size_t j = f->zone[k];
    if (fabs(f->d[j]) > f->o.inlier_mm) continue;
    c.y += f->q[j].y;
    c.z += f->q[j].z;
    m++;
  }
  if (m < 3) return HUGE_VAL;
  c.y /= (double)m;
  c.z /= (double)m;
  for (size_t k = 0; k < nz; k++) {
    size_t j = f->zone[k];
    if (fabs(f->d[j]) > f->o.inlier_mm) continue;
    rw_pt2 nrm;
    size_t seg = f->useg[j];
    proj_local(f, f->q[j], &seg, &nrm, NULL);
    double J[3] = {nrm.y * -(f->q[j].z - c.z) + nrm.z * (f->q[j].y - c.y), nrm.y, nrm.z};
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) N[a][b] += J[a] * J[b];
  }
  /* invert the symmetric 3x3 */
  double A = N[1][1] * N[2][2] - N[1][2] * N[2][1];
  double B = -(N[1][0] * N[2][2] - N[1][2] * N[2][0]);
  double C = N[1][0] * N[2][1] - N[1][1] * N[2][0];
  double det = N[0][0] * A + N[0][1] * B + N[0][2] * C;
  if (!(fabs(det) > 1e-12)) return HUGE_VAL;
  double I[3][3];
  I[0][0] = A / det;
  I[0][1] = -(N[0][1] * N[2][2] - N[0][2] * N[2][1]) / det;
  I[0][2] = (N[0][1] * N[1][2] - N[0][2] * N[1][1]) / det;
  I[1][0] = B / det;
  I[1][1] = (N[0][0] * N[2][2] - N[0][2] * N[2][0]) / det;
  I[1][2] = -(N[0][0] * N[1][2] - N[0][2] * N[1][0]) / det;
  I[2][0] = C / det;
  I[2][1] = -(N[0][0] * N[2][1] - N[0][1] * N[2][0]) / det;
  I[2][2] = (N[0][0] * N[1][1] - N[0][1] * N[1][0]) / det;
  /* displacement of a point p: dy = -(pz - c.z) dth + dty,
  ** dz = (py - c.y) dth + dtz; W1 reads the crown vertically, W2 the gauge
  ** point laterally */
  double ay[3] = {-(f->gauge.z - c.z), 1, 0}, az[3] = {f->crown.y - c.y, 0, 1};
  double vy = 0, vz = 0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      vy += ay[a] * I[a][b] * ay[b];
      vz += az[a] * I[a][b] * az[b];
    }
  return sigma * sqrt(fmax(fmax(vy, vz), 0));
}

static void set_quality(rw_fit_result *res, rw_fit_quality q, rw_fit_reason r) {
  /* the most severe verdict wins; among equals the first cause found */
  if (q > res->quality || (q == res->quality && res->reason == RW_FITR_NONE)) {
    res->quality = q;
    res->reason = r;
  }
}

/* RW_FIT_OUT_SMOOTH: local-linear regression (tricube kernel of half-width
** h in nominal arc length; Cleveland, "Robust locally weighted regression
** and smoothing scatterplots", JASA 74, 1979) of the deviation d(s) of the
** used points, which run along the profile so that the neighbours of j
** are found by walking the index while |s_k - s_j| < h (at most 64 each
** way).  Point j moves along its foot normal to the smoothed deviation. */
static size_t smooth_out(const rw_fitter *f, size_t nu, rw_pt2 *out) {
  double h = f->o.smooth_mm;
  size_t m = 0;
  for (size_t j = 0; j < nu; j++) {
    if (f->flags[f->kept_idx[f->used_idx[j]]] & RW_FITPT_OUTLIER) continue;
    double S0 = 0, S1 = 0, S2 = 0, T0 = 0, T1 = 0;
    for (int dir = -1; dir <= 1; dir += 2) {
      for (size_t step = dir < 0 ? 0 : 1; step <= 64; step++) {
        if (dir < 0 && step > j) break;
        size_t k = dir < 0 ? j - step : j + step;
        if (k >= nu) break;
        if (f->flags[f->kept_idx[f->used_idx[k]]] & RW_FITPT_OUTLIER) continue;
        double u = f->s[k] - f->s[j];
        if (fabs(u) >= h) {
          if (step > 2) break; /* past the window (a stray point may sit
                               ** in between: look two further) */
          continue;
        }
        double w = 1.0 - fabs(u * u * u) / (h * h * h);
        w = w * w * w;
        S0 += w;
        S1 += w * u;
        S2 += w * u * u;
        T0 += w * f->d[k];
        T1 += w * u * f->d[k];
      }
    }
    double det = S0 * S2 - S1 * S1, ds = f->d[j];
    if (S0 > 0) ds = det > 1e-12 * S0 * S0 ? (S2 * T0 - S1 * T1) / det : T0 / S0;
    out[m++] = (rw_pt2){f->q[j].y + (ds - f->d[j]) * f->gr[j].y,
                        f->q[j].z + (ds - f->d[j]) * f->gr[j].z};
  }
  return m;
}


rw_status rw_fit_profile(rw_fitter *f, const rw_pt2 *pts, size_t n,
                         rw_fit_result *res, rw_pt2 *aligned_out, size_t cap,
                         rw_error *err) {
  if (!f || !res) return rw_seterr(err, RW_EINVAL, "rw_fit_profile: NULL argument");
  if (!pts && n) return rw_seterr(err, RW_EINVAL, "rw_fit_profile: pts is NULL");
  memset(res, 0, sizeof *res);
  res->xf = RW_XFORM2_IDENTITY;
  res->xf_coarse = RW_XFORM2_IDENTITY;
  res->n_in = n;
  res->rms_mm = NAN;
  res->sd_mm = NAN;
  res->noise_mm = NAN;
  res->dop = NAN;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(pts[i].y) || !isfinite(pts[i].z))
      return rw_seterr(err, RW_ERANGE, "rw_fit_profile: point %zu is not finite", i);
  if (grow(f, n)) return rw_seterr(err, RW_ENOMEM, "out of memory");
  const rw_fit_opts *o = &f->o;
  res->flags = f->flags;
  rw_status st = RW_OK;

  /* point density: the median distance between successive points (for
  ** ordered input the sampling step; larger for unordered input) scales
  ** the neighbour radius and the bands of the coarse step, so that a
  ** profile of 500 points over the whole rail section (1.3 mm spacing)
  ** works like one over the head (0.4 mm) */
  f->spacing = 0.4;
  if (n > 2) {
    for (size_t i = 0; i + 1 < n; i++)
      f->s[i] = hypot(pts[i + 1].y - pts[i].y, pts[i + 1].z - pts[i].z);
    f->spacing = rw__select_k(f->s, n - 1, (n - 1) / 2);
  }
  /* sparse profiles: 3 x the median spacing, so that a point on a steep
  ** worn flank (the spacing stretched by sqrt(1 + h'^2), 2.6x on a 9 mm
  ** gauge-face bump of 6 mm half-width) keeps its neighbours; at most
  ** 2.5 mm, below the 3 mm of the smallest outlier this must catch */
  double radius = fmax(o->outlier_radius_mm, fmin(3.0 * f->spacing, 2.5));
  f->band = fmax(1.0, fmin(2.0 * f->spacing, 3.0));

  /* 1. outliers */
  if (n > 0) {
    if (o->outlier == RW_OUTLIER_PCL) {
      st = rw__pcl_radius_outliers(f->pcl, pts, n, radius, o->outlier_min_neighbours,
                                   f->keep, NULL, err);
      if (st) return st;
    } else if (o->outlier == RW_OUTLIER_ORDERED) {
      outliers_ordered(o, radius, pts, n, f->keep);
      /* a quarter of the points without neighbours in sequence: the input is
      ** not ordered along the profile; use the order-free PCL filter */
      size_t drop = 0;
      for (size_t i = 0; i < n; i++) drop += !f->keep[i];
      if (4 * drop > n) {
        st = rw__pcl_radius_outliers(f->pcl, pts, n, o->outlier_radius_mm,
                                     o->outlier_min_neighbours, f->keep, NULL, err);
        /* (unordered: the successive-point spacing says nothing, keep the
        ** configured radius) */
        if (st) return st;
      }
    } else {
      memset(f->keep, 1, n);
    }
  }
  size_t nk = 0;
  for (size_t i = 0; i < n; i++) {
    f->flags[i] = f->keep[i] ? 0 : RW_FITPT_OUTLIER;
    if (f->keep[i]) {
      f->kept_idx[nk] = i;
      f->kept[nk++] = pts[i];
    }
  }
  res->n_outliers = n - nk;
  rw_xform2 xf = RW_XFORM2_IDENTITY;
  int have_proj = 0; /* q, d, s, gr hold the final transform's projections */
  int ordered = 0;   /* the used points run along the profile */
  if (nk < o->min_points) {
    set_quality(res, RW_FITQ_FAILED, RW_FITR_TOO_FEW_POINTS);
    goto output;
  }
  /* resampling (optional, PCL uniform sampling): the kept indices left for
  ** steps 3-4 in cand[0..nc) (NULL: all of them); f->keep is free again */
  size_t nc = nk;
  const size_t *cand = NULL;
  if (o->resample_mm > 0) {
    size_t nkeep = 0;
    st = rw__pcl_uniform_sample(f->pcl, f->kept, nk, o->resample_mm, f->keep, &nkeep, err);
    if (st) return st;
    if (nkeep >= o->min_points) {
      nc = 0;
      for (size_t k = 0; k < nk; k++)
        if (f->keep[k]) f->cand[nc++] = k;
      cand = f->cand;
    }
  }
  /* even subsample */
  size_t nu = nc;
  if (o->max_fit_points > 0 && nc > o->max_fit_points) nu = o->max_fit_points;
  for (size_t j = 0; j < nu; j++) {
    size_t c = nu == nc ? j : (size_t)(((double)j + 0.5) * (double)nc / (double)nu);
    size_t k = cand ? cand[c] : c;
    f->used_idx[j] = k;
    f->used[j] = f->kept[k];
    f->flags[f->kept_idx[k]] |= RW_FITPT_USED;
  }
  res->n_used = nu;

  /* 2. coarse A/B */
  /* on all kept points: the face bands need the full point density */
  int ab_ok = coarse_centreline(f, f->kept, nk, f->zq, &xf) == 0 ||
              coarse_ab(f, f->kept, nk, f->zq, &xf) == 0;
  res->xf_coarse = xf;
  project_used(f, nu, xf, 0);
  size_t close = 0;
  for (size_t j = 0; j < nu; j++)
    if (fabs(f->d[j]) <= o->icp_dist_mm) close++;
  /* the A/B guess (or, without a root, the best A/B pair) is poor when too
  ** few points lie near the nominal */
  int poor = (double)close < o->icp_min_frac * (double)nu;
  int need_icp = o->icp == RW_ICP_ALWAYS || (o->icp == RW_ICP_AUTO && poor);
  if (poor && o->icp == RW_ICP_NEVER && !ab_ok) {
    set_quality(res, RW_FITQ_FAILED, RW_FITR_NO_AB);
    goto output;
  }

  /* 2b. a poor coarse guess is first refined by a cheap robust fit on every
  ** used point within 6 mm (Cauchy loss, 1 mm scale: worn and stray points
  ** get little weight), which is a point-to-curve ICP step of its own; PCL's
  ** ICP, costlier by an order of magnitude, runs only when that does not
  ** bring enough points onto the nominal.  Heavily worn rails (gauge wear of
  ** several mm biases the face midpoints of the coarse centre line) are the
  ** usual case here. */
  res->coarse_poor = poor;
  if (need_icp && o->icp == RW_ICP_AUTO) {
    size_t nz = 0;
    rw_pt2 c = {0, 0};
    for (size_t j = 0; j < nu; j++)
      if (f->s[j] >= 0.5 && f->s[j] <= f->ref_len - 0.5 && fabs(f->d[j]) <= 6.0) {
        f->zq[nz] = f->q[j];
        f->zseg[nz] = f->useg[j];
        c.y += f->q[j].y;
        c.z += f->q[j].z;
        nz++;
      }
    if (nz >= o->min_zone_points) {
      f->c = (rw_pt2){c.y / (double)nz, c.z / (double)nz};
      rw__lsq3_opts lo = {RW__LOSS_CAUCHY, 1.0, 20, 1e-8, 1e-9};
      double x[3] = {0, 0, 0};
      rw__lsq3_summary sum = {0};
      rw_error e2;
      if (rw__lsq3_solve(f->lsq, nz, residual_fn, f, &lo, x, &sum, &e2) == RW_OK) {
        double cs = cos(x[0]), sn = sin(x[0]);
        rw_xform2 delta = {x[0], f->c.y - (cs * f->c.y - sn * f->c.z) + x[1],
                           f->c.z - (sn * f->c.y + cs * f->c.z) + x[2]};
        rw_xform2 xr = rw_xform2_compose(delta, xf);
        project_used(f, nu, xr, 0);
        size_t close2 = 0;
        for (size_t j = 0; j < nu; j++)
          if (fabs(f->d[j]) <= o->icp_dist_mm) close2++;
        if ((double)close2 >= o->icp_min_frac * (double)nu) {
          xf = xr; /* good enough: no PCL ICP */
          need_icp = 0;
        } else {
          project_used(f, nu, xf, 0); /* back to the coarse guess */
        }
      }
    }
  }

  /* 3. ICP on an even subsample of the used points */
  if (need_icp) {
    int conv = 0;
    double fit = 0;
    size_t ni = nu, step = 1;
    if (o->icp_max_points > 0 && nu > o->icp_max_points) {
      step = (nu + o->icp_max_points - 1) / o->icp_max_points;
      ni = 0;
      for (size_t j = 0; j < nu; j += step) f->zq[ni++] = f->used[j];
    } else {
      memcpy(f->zq, f->used, nu * sizeof *f->zq);
    }
    res->icp_used = 1;
    st = rw__pcl_icp(f->pcl, f->zq, ni, 10.0, o->icp_max_iter, &xf, &conv, &fit, err);
    if (st) return st;
    if (!conv) {
      set_quality(res, RW_FITQ_FAILED, RW_FITR_ICP_FAILED);
      goto output;
    }
    project_used(f, nu, xf, 0);
  }

  /* 4. robust least squares over the zone, re-selected until it no longer
  ** changes */
  {
    rw__lsq3_opts lo = {
        o->loss == RW_LOSS_HUBER ? RW__LOSS_HUBER
                                 : (o->loss == RW_LOSS_CAUCHY ? RW__LOSS_CAUCHY : RW__LOSS_NONE),
        o->loss_scale_mm, o->max_iter, 1e-8, 1e-9};
    int settled = 0;
    size_t nz = select_zone(f, nu, f->zone);
    for (int round = 0; round < o->max_rounds; round++) {
      if (nz < o->min_zone_points) {
        set_quality(res, RW_FITQ_FAILED, RW_FITR_ZONE_EMPTY);
        goto output;
      }
      rw_pt2 c = {0, 0};
      for (size_t k = 0; k < nz; k++) {
        size_t j = f->zone[k];
        f->zq[k] = f->q[j];
        f->zseg[k] = f->useg[j];
        c.y += f->zq[k].y;
        c.z += f->zq[k].z;
      }
      f->c = (rw_pt2){c.y / (double)nz, c.z / (double)nz};
      double x[3] = {0, 0, 0};
      rw__lsq3_summary sum = {0};
      st = rw__lsq3_solve(f->lsq, nz, residual_fn, f, &lo, x, &sum, err);
      res->iterations += sum.iterations;
      res->rounds = round + 1;
      if (st == RW_ENOCONV) {
        st = RW_OK;
        set_quality(res, RW_FITQ_FAILED, RW_FITR_SOLVER);
        goto output;
      }
      if (st) return st;
      /* xf <- delta o xf, delta(q) = R(x0)(q - c) + c + (x1, x2) */
      double cs = cos(x[0]), sn = sin(x[0]);
      rw_xform2 delta = {x[0], f->c.y - (cs * f->c.y - sn * f->c.z) + x[1],
                         f->c.z - (sn * f->c.y + cs * f->c.z) + x[2]};
      xf = rw_xform2_compose(delta, xf);
      project_used(f, nu, xf, 1);
      size_t nz2 = select_zone(f, nu, f->zone2);
      /* settled when at most 1 % of the zone (2 points at least) came or
      ** went: points at the zone_max_dist edge of a worn zone may toggle,
      ** and moving them changes the transform by noise only */
      size_t diff = 0, a = 0, b = 0;
      while (a < nz || b < nz2) {
        if (b >= nz2 || (a < nz && f->zone[a] < f->zone2[b])) {
          diff++;
          a++;
        } else if (a >= nz || f->zone2[b] < f->zone[a]) {
          diff++;
          b++;
        } else {
          a++;
          b++;
        }
      }
      if (diff <= (nz / 100 > 2 ? nz / 100 : 2)) {
        settled = 1;
        break;
      }
      size_t *t = f->zone;
      f->zone = f->zone2;
      f->zone2 = t;
      nz = nz2;
    }
    /* statistics with exact (global) feet */
    project_used(f, nu, xf, 0);
    have_proj = 1;
    /* order outliers: a point whose foot lies far from the feet of both
    ** its neighbours while theirs are close together was displaced along
    ** the surface (e.g. vertically along a gauge face): it sits on the
    ** nominal but out of sequence and would fold the polyline the wear
    ** figures intersect.  Dropped from the output, flagged as outlier. */
    {
      /* mm: 3..4 point spacings */
      double lim = fmax(1.5, 3.0 * f->spacing) * (double)nk / (double)nu;
      /* only for input ordered along the profile (90 % of the successive
      ** feet close together) */
      size_t seq = 0;
      for (size_t j = 0; j + 1 < nu; j++) seq += fabs(f->s[j + 1] - f->s[j]) < lim;
      ordered = nu > 1 && 10 * seq >= 9 * (nu - 1);
      for (size_t j = 1; ordered && j + 1 < nu; j++) {
        double a = fabs(f->s[j] - f->s[j - 1]), b = fabs(f->s[j + 1] - f->s[j]);
        double c = fabs(f->s[j + 1] - f->s[j - 1]);
        if (a > lim && b > lim && c < lim) {
          f->flags[f->kept_idx[f->used_idx[j]]] |= RW_FITPT_OUTLIER;
          res->n_order_outliers++;
          res->n_outliers++;
        }
      }
    }
    nz = select_zone(f, nu, f->zone);
    size_t ni = 0, n_a = 0, n_b = 0;
    double ss = 0;
    for (size_t k = 0; k < nz; k++) {
      size_t j = f->zone[k];
      f->flags[f->kept_idx[f->used_idx[j]]] |= RW_FITPT_ZONE;
      if (fabs(f->d[j]) <= o->inlier_mm) {
        ni++;
        ss += f->d[j] * f->d[j];
        f->flags[f->kept_idx[f->used_idx[j]]] |= RW_FITPT_INLIER;
        if (fabs(f->s[j] - f->s_crown) <= o->ab_crown_half_mm)
          n_a++;
        else
          n_b++;
      }
    }
    size_t match = 0;
    for (size_t j = 0; j < nu; j++)
      if (fabs(f->d[j]) <= o->zone_max_dist_mm) match++;
    res->n_zone = nz;
    res->n_inliers = ni;
    res->rms_mm = ni ? sqrt(ss / (double)ni) : NAN;
    /* measurement noise from successive differences of the residuals
    ** along the profile (von Neumann et al., "The mean square successive
    ** difference", Ann. Math. Stat. 12, 1941; Rice, "Bandwidth choice for
    ** nonparametric regression", Ann. Stat. 12, 1984): smooth wear cancels,
    ** noise does not, so the estimate holds on worn zones (ab mode) too */
    {
      double sd2 = 0;
      size_t m = 0;
      for (size_t j = 0; j + 1 < nu; j++) {
        uint8_t fa = f->flags[f->kept_idx[f->used_idx[j]]];
        uint8_t fb = f->flags[f->kept_idx[f->used_idx[j + 1]]];
        if ((fa & fb & RW_FITPT_INLIER) && fabs(f->s[j + 1] - f->s[j]) < 2.0) {
          double dd = f->d[j + 1] - f->d[j];
          sd2 += dd * dd;
          m++;
        }
      }
      res->noise_mm = m >= 10 ? sqrt(sd2 / (2.0 * (double)m)) : res->rms_mm;
    }
    /* unworn: the zone residuals should be pure noise, an excess rms is a
    ** model mismatch and counts; ab: the zone is worn by design, only the
    ** noise counts */
    double sigma = res->noise_mm;
    if (o->mode == RW_FIT_UNWORN && res->rms_mm > sigma) sigma = res->rms_mm;
    res->dop = crown_sd(f, nz, 1.0);
    res->sd_mm = sigma * res->dop;
    double frac = nz ? (double)ni / (double)nz : 0;
    size_t part_min = o->min_zone_points / 4 > 5 ? o->min_zone_points / 4 : 5;
    if ((double)match < o->min_match_frac * (double)nu)
      set_quality(res, RW_FITQ_FAILED, RW_FITR_NO_MATCH);
    if (ni < o->min_zone_points ||
        (o->mode == RW_FIT_AB && (n_a < part_min || n_b < part_min)))
      set_quality(res, RW_FITQ_FAILED, RW_FITR_ZONE_EMPTY);
    if (frac < o->inlier_frac_fail) set_quality(res, RW_FITQ_FAILED, RW_FITR_FEW_INLIERS);
    if (!(res->rms_mm <= o->rms_fail_mm)) set_quality(res, RW_FITQ_FAILED, RW_FITR_HIGH_RMS);
    if (!(res->sd_mm <= o->sd_fail_mm)) set_quality(res, RW_FITQ_FAILED, RW_FITR_ILL_POSED);
    if (frac < o->inlier_frac_poor) set_quality(res, RW_FITQ_POOR, RW_FITR_FEW_INLIERS);
    if (!(res->rms_mm <= o->rms_poor_mm)) set_quality(res, RW_FITQ_POOR, RW_FITR_HIGH_RMS);
    if (!(res->sd_mm <= o->sd_poor_mm) || !(res->dop <= o->dop_poor))
      set_quality(res, RW_FITQ_POOR, RW_FITR_ILL_POSED);
    if (!settled) set_quality(res, RW_FITQ_POOR, RW_FITR_NOT_CONVERGED);
  }

output:
  res->xf = xf;
  if (aligned_out) {
    int smooth = o->output == RW_FIT_OUT_SMOOTH && have_proj && ordered;
    size_t need = o->output == RW_FIT_OUT_ALL ? n : (smooth ? res->n_used : nk);
    if (cap < need)
      return rw_seterr(err, RW_EINVAL, "rw_fit_profile: aligned_out holds %zu points, %zu needed",
                       cap, need);
    if (o->output == RW_FIT_OUT_ALL) {
      for (size_t i = 0; i < n; i++) aligned_out[i] = rw_xform2_apply(xf, pts[i]);
    } else if (smooth) {
      need = smooth_out(f, res->n_used, aligned_out);
    } else {
      need = 0;
      for (size_t k = 0; k < nk; k++)
        if (!(f->flags[f->kept_idx[k]] & RW_FITPT_OUTLIER))
          aligned_out[need++] = rw_xform2_apply(xf, f->kept[k]);
    }
    res->n_aligned = need;
  }
  return st;
}
