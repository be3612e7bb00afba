/*
** railwear: rail wear figures W1, W2, W3, worn area and material gain
** (include/railwear/measure.h).  Definitions and sources: doc/wear.md.
**
** Method
** ------
** Every measured point q is expressed in the nominal's normal coordinates
** (s, h): s the arc length of its closest nominal point, h the signed normal
** distance (positive in the air).  The bounding lines of the worn-area
** region (nominal normals at the field and gauge bound points) and the
** centre line (the nominal normal at the crown, through the crown centre)
** are then lines s = const, so clipping is exact and trivial.
**
** Area: in normal coordinates the area element is (1 + kappa(s) h) dh ds,
** kappa the nominal's curvature (positive convex).  By Green's theorem the
** area between the nominal (h = 0) and the measured curve equals the line
** integral of F(s, h) = h + kappa h^2 / 2 along the measured curve (the
** closing pieces along h = 0 and s = const contribute nothing), which holds
** also where the measured curve folds back.  For an offset curve h = -d(s)
** this is the area between a curve and its parallel curve (Steiner),
** A = integral d (1 - kappa d / 2) ds.  The measured
** polyline is subdivided to <= 0.3 mm, each piece is linear in (s, h), and
** the integral over a piece is exact for piecewise-constant kappa (lines and
** arcs: every EN 13674-1 head, REFERENCE sec. 2): pieces are split at the
** curvature breaks, at the bounds, at the centre line and where h changes
** sign (loss / gain are kept apart, never netted).
**
** Lines W1, W2, W3: the crossings of the raw measured polyline with the
** line o + t d (d pointing out of the material) are collected; the figure is
** -t of the outermost crossing (the material surface seen from the air).
**
** Noise-robust estimators (option est, doc/wear.md "Noise-robust
** estimators" gives the derivations):
**   noise    sigma-hat = 1.4826 median |r_i| / sqrt(1 + a^2 + b^2), r_i the
**            residual of h_i from the linear interpolation a h_{i-1} +
**            b h_{i+1} of its neighbours (a + b = 1): for i.i.d. noise of
**            sigma normal to the surface Var r_i = (1 + a^2 + b^2) sigma^2,
**            and 1.4826 median|.| is the MAD estimate of a Gaussian sigma
**            (Hampel 1974; Rousseeuw & Croux 1993); the wear shape's own
**            curvature adds h'' ds^2 / 4 < 1e-3 mm at recording-car spacing.
**   W1/W3    -h(s0) at the nominal arc length s0 of the line (the W1 and W3
**            lines are nominal normals, i.e. lines s = s0 in normal
**            coordinates), h(s0) from a local polynomial regression of the
**            kept points' h on s - s0 over +-line_window_mm with tricube
**            weights (Cleveland 1979, LOESS; window line_window_mm for W1,
**            gauge_window_mm for W3) and Huber reweighting at
**            2.5 sigma-hat (Huber 1964), 3 IRLS rounds.  Standard error
**            sigma sqrt(sum l_j^2) (l the equivalent kernel of the local
**            polynomial, Fan & Gijbels 1996, sec. 3.2.2): 1.19 sigma /
**            sqrt(N) for degree 1 and 1.69 sigma / sqrt(N) for degree 2
**            with N points in the window (tricube weights, uniform design;
**            computed from the kernel, checked in tests/golden).  Degree 2
**            (default) has no bias from the wear shape's curvature h''; its
**            bias is h'''' order, about -0.01 mm for a 1 mm crown bump of
**            15 mm half-width at +-10 mm.
**   windows  line_window_mm and gauge_window_mm, scaled by
**            (sigma^2 ds / (0.2^2 0.38))^(1/7) clamped to [0.5, 1]
**            (window_scale, doc/wear.md).
**   W2       the same regression around the nominal gauge point; the
**            fitted curve P(s) + h(s) n(s) is intersected with the W2
**            line by bisection.
**   areas    zones: h~ = local linear tricube smoothing of h over
**            +-zone_window_mm and its standard error se from the
**            equivalent kernel; a zone core is where |h~| > zone_k se, and
**            a zone is its cores dilated by +-zone_window_mm of s (no sign
**            test in the dilation: it would select noise of the zone's
**            sign).  Loss = net integral of F over s (quadrature of the
**            despiked points' h, each run sorted by s; not the polyline's
**            line integral, whose noise cross terms grow with density)
**            over the loss zones, gain likewise over the gain zones, 0
**            elsewhere.  Net integration is unbiased for int d (1 - kappa
**            d / 2) ds over a zone (E h = -d); outside the zones nothing is
**            counted, so pure noise on an unworn surface reads 0.  Exact
**            on noiseless data only through est = AUTO (noise below
**            noise_floor_mm -> the exact point reading above).
**
** Nothing here allocates per profile: the handle holds a sampled copy of
** the head (0.1 mm), the curvature breaks and a workspace of max_points
** points; closest points are found by a local walk along that polyline
** from the previous point's foot.
*/
#include "railwear/measure.h"
#include "common/rw_util.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HEAD_DS 0.1       /* sampling step of the head copy, mm */
#define SUB_STEP 0.3      /* measured segments are subdivided to this, mm */
#define MAX_BRK 64        /* curvature breaks kept */
#define DEF_LINE_WIN 10.0 /* default line_window_mm (doc/wear.md) */
#define DEF_GAUGE_WIN 6.0 /* default gauge_window_mm */
#define DEF_ZONE_WIN 4.0  /* default zone_window_mm */
#define LINE_TMIN (-30.0) /* crossings of the W lines farther than this .. */
#define LINE_TMAX 20.0    /* .. are not the rail head */

/* A point in the nominal's normal coordinates: arc length s of its foot,
** signed normal distance h (positive in the air). */
typedef struct mapped {
  double s, h;
} mapped;

struct rw_wear {
  const rw_nominal *nom;
  rw_wear_opts o;
  /* sampled head: m points at s = s0 + i*HEAD_DS */
  size_t m;
  double s0;
  rw_pt2 *hp;
  /* named positions */
  double s_crown, s_fb, s_gb, s_w3, s_gauge;
  rw_pt2 p_crown, p_fb, p_gb, p_w3, n_w3, p_gauge, d_centre;
  /* curvature: kap[k] holds on (brk[k-1], brk[k]) */
  size_t nbrk;
  int kap_continuous; /* too many breaks: evaluate the nominal instead */
  double brk[MAX_BRK];
  double kap[MAX_BRK + 1];
  /* workspace of cap points (one profile at a time: one handle per thread) */
  size_t cap;
  struct mapped *wm;
  rw_pt2 *wraw, *wout;
  double *whs, *wse, *wtmp;
  int *wrun;
  signed char *wlab;
};

void rw_wear_opts_default(rw_wear_opts *o) {
  if (!o) return;
  o->w2_ref = RW_W2_REF_NOMINAL_TOP;
  o->w2_depth_mm = 14.0;
  o->w3_angle_deg = 45.0;
  o->gauge_bound_deg = 70.0;
  o->field_bound_deg = 70.0;
  o->max_gap_mm = 3.0;
  o->despike_mm = 1.5;
  o->smooth_mm = 0.0;
  o->est = RW_WEAR_EST_AUTO;
  o->noise_floor_mm = 0.02;
  o->line_window_mm = DEF_LINE_WIN;
  o->gauge_window_mm = DEF_GAUGE_WIN;
  o->line_degree = 2;
  o->zone_window_mm = DEF_ZONE_WIN;
  o->adapt_windows = 1;
  o->zone_k = 3.0;
  o->max_points = 4096;
}

/* Head slope at s: angle of the tangent (field -> gauge) against +y. */
static double slope_at(const rw_nominal *n, double s) {
  rw_pt2 t;
  rw_nominal_eval(n, s, NULL, &t, NULL, NULL);
  return atan2(t.z, t.y);
}

/* Walk from s_start in direction dir (+1 gauge-wards, -1 field-wards) until
** the slope reaches target (radians; gauge side negative), then bisect.
** Returns 0 and *s_out on success. */
static int find_slope(const rw_nominal *n, double s_start, int dir,
                      double target, double s_len, double *s_out) {
  double step = 0.05, a = s_start;
  double fa = slope_at(n, a) - target;
  for (int k = 0; k < 4000; k++) {
    double b = a + dir * step;
    if (b < 0 || b > s_len) return -1;
    double fb = slope_at(n, b) - target;
    if ((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) {
      double lo = a, hi = b, flo = fa;
      for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi), fm = slope_at(n, mid) - target;
        if ((flo <= 0 && fm <= 0) || (flo >= 0 && fm >= 0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      *s_out = 0.5 * (lo + hi);
      return 0;
    }
    a = b;
    fa = fb;
  }
  return -1;
}

static double curv_at(const rw_nominal *n, double s) {
  double k;
  rw_nominal_eval(n, s, NULL, NULL, NULL, &k);
  return k;
}

/* Crossing of the horizontal line z = zg with the sampled head on the gauge
** side: largest y.  NAN when none. */
static double head_gauge_y(const rw_wear *w, double zg) {
  double best = NAN;
  for (size_t i = 0; i + 1 < w->m; i++) {
    rw_pt2 a = w->hp[i], b = w->hp[i + 1];
    if ((a.z - zg) * (b.z - zg) > 0 || a.z == b.z) continue;
    double u = (zg - a.z) / (b.z - a.z);
    double y = a.y + u * (b.y - a.y);
    if (y > w->p_crown.y && !(y <= best)) best = y;
  }
  return best;
}

size_t rw_wear_capacity(const rw_wear *w) { return w ? w->cap : 0; }

void rw_wear_close(rw_wear *w) {
  if (!w) return;
  free(w->hp);
  free(w->wm);
  free(w->wraw);
  free(w->wout);
  free(w->whs);
  free(w->wse);
  free(w->wtmp);
  free(w->wrun);
  free(w->wlab);
  free(w);
}

rw_status rw_wear_open(const rw_nominal *nom, const rw_wear_opts *opts,
                       rw_wear **out, rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_wear_open: out is NULL");
  *out = NULL;
  if (!nom) return rw_seterr(err, RW_EINVAL, "rw_wear_open: nominal is NULL");
  if (rw_profile_type_is_wheel(rw_nominal_type(nom)))
    return rw_seterr(err, RW_EINVAL, "rw_wear_open: %s is a wheel profile",
                     rw_profile_type_name(rw_nominal_type(nom)));
  rw_wear_opts o;
  if (opts)
    o = *opts;
  else
    rw_wear_opts_default(&o);
  if (!(o.w2_depth_mm > 0 && o.w2_depth_mm < 40) ||
      !(o.w3_angle_deg > 0 && o.w3_angle_deg < 89) ||
      !(o.gauge_bound_deg > 0 && o.gauge_bound_deg < 89) ||
      !(o.field_bound_deg > 0 && o.field_bound_deg < 89) || !(o.max_gap_mm > 0) ||
      !(o.despike_mm >= 0) || !(o.smooth_mm >= 0 && o.smooth_mm <= 10) ||
      (o.est != RW_WEAR_EST_AUTO && o.est != RW_WEAR_EST_POINT &&
       o.est != RW_WEAR_EST_ROBUST) ||
      !(o.noise_floor_mm >= 0) || !(o.line_window_mm > 0 && o.line_window_mm <= 30) ||
      !(o.gauge_window_mm > 0 && o.gauge_window_mm <= 30) ||
      (o.line_degree != 1 && o.line_degree != 2) ||
      !(o.zone_window_mm > 0 && o.zone_window_mm <= 30) || !(o.zone_k >= 0) ||
      o.max_points < 2 || o.max_points > 1000000 ||
      (o.w2_ref != RW_W2_REF_NOMINAL_TOP && o.w2_ref != RW_W2_REF_MEASURED_TOP))
    return rw_seterr(err, RW_EINVAL, "rw_wear_open: option out of range");

  rw_wear *w = calloc(1, sizeof *w);
  if (!w) return rw_seterr(err, RW_ENOMEM, "out of memory");
  w->nom = nom;
  w->o = o;
  w->cap = o.max_points;
  w->wm = malloc(w->cap * sizeof *w->wm);
  w->wraw = malloc(w->cap * sizeof *w->wraw);
  w->wout = malloc(w->cap * sizeof *w->wout);
  w->whs = malloc(w->cap * sizeof *w->whs);
  w->wse = malloc(w->cap * sizeof *w->wse);
  w->wtmp = malloc(w->cap * sizeof *w->wtmp);
  w->wrun = malloc(w->cap * sizeof *w->wrun);
  w->wlab = malloc(w->cap * sizeof *w->wlab);
  if (!w->wm || !w->wraw || !w->wout || !w->whs || !w->wse || !w->wtmp || !w->wrun ||
      !w->wlab) {
    rw_wear_close(w);
    return rw_seterr(err, RW_ENOMEM, "out of memory");
  }
  const rw_profile *np = rw_nominal_profile(nom);
  double len = rw_profile_length_mm(np);

  rw_pt2 centre;
  rw_status st = rw_nominal_point(nom, RW_NP_CROWN, &w->p_crown, &w->s_crown, NULL);
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_CENTRE, &centre, NULL, NULL);
  if (st != RW_OK) {
    rw_wear_close(w);
    return rw_seterr(err, RW_ENOTFOUND, "rw_wear_open: nominal %s has no crown point",
                     rw_profile_type_name(rw_nominal_type(nom)));
  }
  {
    double dy = w->p_crown.y - centre.y, dz = w->p_crown.z - centre.z;
    double l = hypot(dy, dz);
    w->d_centre = l > 0 ? (rw_pt2){dy / l, dz / l} : (rw_pt2){0, 1};
  }
  const double deg = M_PI / 180.0;
  if (find_slope(nom, w->s_crown, +1, -o.gauge_bound_deg * deg, len, &w->s_gb) ||
      find_slope(nom, w->s_crown, -1, +o.field_bound_deg * deg, len, &w->s_fb) ||
      find_slope(nom, w->s_crown, +1, -o.w3_angle_deg * deg, len, &w->s_w3)) {
    rw_wear_close(w);
    return rw_seterr(err, RW_ENOTFOUND,
                     "rw_wear_open: nominal %s has no point of the requested slope",
                     rw_profile_type_name(rw_nominal_type(nom)));
  }
  rw_nominal_eval(nom, w->s_gb, &w->p_gb, NULL, NULL, NULL);
  rw_nominal_eval(nom, w->s_fb, &w->p_fb, NULL, NULL, NULL);
  rw_nominal_eval(nom, w->s_w3, &w->p_w3, NULL, &w->n_w3, NULL);

  /* head copy: from the crown outwards until 45 mm below the top, or until
  ** the surface turns back under the head */
  double lo = w->s_crown, hi = w->s_crown;
  while (lo - HEAD_DS > 0) {
    rw_pt2 p, t;
    rw_nominal_eval(nom, lo - HEAD_DS, &p, &t, NULL, NULL);
    if (p.z < w->p_crown.z - 45.0 || t.z < 0) break;
    lo -= HEAD_DS;
  }
  while (hi + HEAD_DS < len) {
    rw_pt2 p, t;
    rw_nominal_eval(nom, hi + HEAD_DS, &p, &t, NULL, NULL);
    if (p.z < w->p_crown.z - 45.0 || t.z > 0) break;
    hi += HEAD_DS;
  }
  if (lo > w->s_fb - 1.0 || hi < w->s_gb + 1.0) {
    rw_wear_close(w);
    return rw_seterr(err, RW_EINTERNAL, "rw_wear_open: nominal head too short");
  }
  w->s0 = lo;
  w->m = (size_t)floor((hi - lo) / HEAD_DS + 0.5) + 1;
  w->hp = malloc(w->m * sizeof *w->hp);
  if (!w->hp) {
    rw_wear_close(w);
    return rw_seterr(err, RW_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < w->m; i++)
    rw_nominal_eval(nom, lo + HEAD_DS * (double)i, &w->hp[i], NULL, NULL, NULL);

  /* curvature breaks over the head copy */
  double kprev = curv_at(nom, lo);
  for (size_t i = 1; i < w->m && !w->kap_continuous; i++) {
    double a = lo + HEAD_DS * (double)(i - 1), b = lo + HEAD_DS * (double)i;
    double kb = curv_at(nom, b);
    if (fabs(kb - kprev) > 1e-9 + 1e-6 * fabs(kprev)) {
      if (w->nbrk == MAX_BRK) {
        w->kap_continuous = 1;
        break;
      }
      for (int it = 0; it < 50; it++) {
        double mid = 0.5 * (a + b);
        double km = curv_at(nom, mid);
        if (fabs(km - kprev) > 1e-9 + 1e-6 * fabs(kprev))
          b = mid;
        else
          a = mid;
      }
      w->brk[w->nbrk++] = 0.5 * (a + b);
    }
    kprev = kb;
  }
  if (!w->kap_continuous) {
    for (size_t k = 0; k <= w->nbrk; k++) {
      double a = k == 0 ? lo - 1.0 : w->brk[k - 1];
      double b = k == w->nbrk ? hi + 1.0 : w->brk[k];
      w->kap[k] = curv_at(nom, 0.5 * (a + b));
    }
  }

  /* nominal gauge-face point at the W2 height below the nominal top */
  double zg = w->p_crown.z - o.w2_depth_mm;
  double yg = head_gauge_y(w, zg);
  if (isnan(yg)) {
    rw_wear_close(w);
    return rw_seterr(err, RW_ENOTFOUND, "rw_wear_open: no nominal gauge face at z = %g", zg);
  }
  w->p_gauge = (rw_pt2){yg, zg};
  w->s_gauge = NAN;
  for (size_t i = 0; i + 1 < w->m; i++) {
    rw_pt2 a = w->hp[i], b = w->hp[i + 1];
    if ((a.z - zg) * (b.z - zg) <= 0 && a.z != b.z && a.y > w->p_crown.y) {
      double u = (zg - a.z) / (b.z - a.z);
      if (fabs(a.y + u * (b.y - a.y) - yg) < 1e-12) w->s_gauge = lo + HEAD_DS * (i + u);
    }
  }
  *out = w;
  return RW_OK;
}

rw_status rw_wear_point(const rw_wear *w, rw_named_point which, rw_pt2 *pt,
                        double *s_mm) {
  if (!w) return RW_EINVAL;
  rw_pt2 p;
  double s;
  switch (which) {
  case RW_NP_CROWN: p = w->p_crown; s = w->s_crown; break;
  case RW_NP_SLOPE45: p = w->p_w3; s = w->s_w3; break;
  case RW_NP_SLOPE70: p = w->p_gb; s = w->s_gb; break;
  case RW_NP_FIELD70: p = w->p_fb; s = w->s_fb; break;
  case RW_NP_GAUGE: p = w->p_gauge; s = w->s_gauge; break;
  default: return RW_ENOTFOUND;
  }
  if (pt) *pt = p;
  if (s_mm) *s_mm = s;
  return RW_OK;
}

/* ---- per profile --------------------------------------------------------- */


/* Squared distance from q to head segment i (points i, i+1). */
static double hseg_d2(const rw_wear *w, size_t i, rw_pt2 q, double *u) {
  rw_pt2 a = w->hp[i], b = w->hp[i + 1];
  double dy = b.y - a.y, dz = b.z - a.z;
  double t = ((q.y - a.y) * dy + (q.z - a.z) * dz) / (dy * dy + dz * dz);
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  double ey = a.y + t * dy - q.y, ez = a.z + t * dz - q.z;
  *u = t;
  return ey * ey + ez * ez;
}

static double pt_d2(rw_pt2 a, rw_pt2 b) {
  return (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z);
}

/* Normal coordinates of q.  *hint is a head vertex index near the answer
** (SIZE_MAX: unknown, search all); it is updated. */
static mapped map_pt(const rw_wear *w, rw_pt2 q, size_t *hint) {
  size_t i = *hint;
  if (i >= w->m) {
    double best = DBL_MAX;
    for (size_t k = 0; k < w->m; k += 4) {
      double d2 = pt_d2(q, w->hp[k]);
      if (d2 < best) {
        best = d2;
        i = k;
      }
    }
  }
  /* walk downhill on the vertex distances */
  double di = pt_d2(q, w->hp[i]);
  for (;;) {
    if (i + 1 < w->m) {
      double dn = pt_d2(q, w->hp[i + 1]);
      if (dn < di) {
        i++;
        di = dn;
        continue;
      }
    }
    if (i > 0) {
      double dp = pt_d2(q, w->hp[i - 1]);
      if (dp < di) {
        i--;
        di = dp;
        continue;
      }
    }
    break;
  }
  *hint = i;
  /* best of the two adjacent segments */
  size_t seg = i > 0 ? i - 1 : 0;
  double u, best = hseg_d2(w, seg, q, &u);
  if (i + 1 < w->m && i > 0) {
    double u2, d2 = hseg_d2(w, i, q, &u2);
    if (d2 < best) {
      best = d2;
      seg = i;
      u = u2;
    }
  }
  rw_pt2 a = w->hp[seg], b = w->hp[seg + 1];
  rw_pt2 f = {a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
  double ty = b.y - a.y, tz = b.z - a.z;
  if (u >= 1.0 && seg + 2 < w->m) {
    ty += w->hp[seg + 2].y - b.y;
    tz += w->hp[seg + 2].z - b.z;
  } else if (u <= 0.0 && seg > 0) {
    ty += a.y - w->hp[seg - 1].y;
    tz += a.z - w->hp[seg - 1].z;
  }
  double cross = ty * (q.z - f.z) - tz * (q.y - f.y);
  double d = sqrt(best);
  mapped r = {w->s0 + HEAD_DS * ((double)seg + u), cross >= 0 ? d : -d};
  return r;
}

static double kappa(const rw_wear *w, double s) {
  if (w->kap_continuous) return curv_at(w->nom, s);
  size_t k = 0;
  while (k < w->nbrk && w->brk[k] <= s) k++;
  return w->kap[k];
}

/* Running sums of one walk. */
typedef struct acc {
  double neg_g, pos_g, neg_f, pos_f; /* signed line integrals */
  double gap_g, gap_f;               /* uncovered arc length */
  double smin, smax;                 /* range of s covered */
  /* line crossings: best t and whether it lies on a gap segment */
  double t_best[3];
  int t_gap[3];
  int t_have[3];
} acc;

static void sort_small(double *v, int n) {
  for (int i = 1; i < n; i++) {
    double x = v[i];
    int j = i - 1;
    while (j >= 0 && v[j] > x) {
      v[j + 1] = v[j];
      j--;
    }
    v[j + 1] = x;
  }
}

/* How integrate_piece books a piece: by the sign of its offset (exact
** reading), or wholly as loss / gain (net, inside a zone of the robust
** reading), or not at all (outside every zone). */
enum { ZM_SIGN = 0, ZM_LOSS, ZM_GAIN, ZM_NONE };

/* Integral of F = h + kappa h^2/2 over the (s,h)-linear piece a -> b,
** split and sorted into the four sums.  chord = 1: the piece is a straight
** chord of the measured polyline (the point reading's line integral, with
** the chord correction below); 0: h is linear in s by construction (the
** robust reading's quadrature over s). */
static void integrate_piece(const rw_wear *w, mapped a, mapped b, acc *A, int zm, int chord) {
  if (zm == ZM_NONE) return;
  double ds = b.s - a.s, dh = b.h - a.h;
  if (ds == 0) return;
  double smin = fmin(a.s, b.s), smax = fmax(a.s, b.s);
  if (smax <= w->s_fb || smin >= w->s_gb) return;
  double u[MAX_BRK + 8];
  int nu = 0;
  u[nu++] = 0;
  u[nu++] = 1;
  double cuts[3] = {w->s_fb, w->s_crown, w->s_gb};
  for (int k = 0; k < 3; k++)
    if (cuts[k] > smin && cuts[k] < smax) u[nu++] = (cuts[k] - a.s) / ds;
  if (!w->kap_continuous)
    for (size_t k = 0; k < w->nbrk; k++)
      if (w->brk[k] > smin && w->brk[k] < smax) u[nu++] = (w->brk[k] - a.s) / ds;
  if ((a.h < 0 && b.h > 0) || (a.h > 0 && b.h < 0)) u[nu++] = -a.h / dh;
  sort_small(u, nu);
  for (int k = 0; k + 1 < nu; k++) {
    double u0 = u[k], u1 = u[k + 1];
    if (u1 <= u0) continue;
    double um = 0.5 * (u0 + u1);
    double sm = a.s + um * ds;
    if (sm < w->s_fb || sm > w->s_gb) continue;
    double h0 = a.h + u0 * dh, h1 = a.h + u1 * dh, hm = a.h + um * dh;
    double dss = (u1 - u0) * ds;
    double kap = kappa(w, sm);
    /* exact for h linear in s ... */
    double F = dss * (0.5 * (h0 + h1) + 0.5 * kap * (h0 * h0 + h0 * h1 + h1 * h1) / 3.0);
    /* ... but a straight piece is not straight in (s, h): seen from the
    ** curved frame it bends with d2h/ds2 = kappa (1 + kappa h), a sagitta
    ** of kappa (1 + kappa h) ds^2 / 8 below the linear interpolation, which
    ** changes the line integral by -(1 + kappa h)^2 kappa ds^3 / 12 (the
    ** circular-segment area of a chord: the nominal's own chords give the
    ** exact l^3 kappa / 12 loss) */
    double jh = chord ? 1.0 + kap * hm : 0.0;
    F -= jh * jh * kap * dss * dss * dss / 12.0;
    int gauge = sm >= w->s_crown;
    /* loss or gain by the true mid-point of the piece */
    int loss = zm == ZM_SIGN ? hm - jh * kap * dss * dss / 8.0 < 0 : zm == ZM_LOSS;
    if (loss) {
      if (gauge) A->neg_g += F; else A->neg_f += F;
    } else {
      if (gauge) A->pos_g += F; else A->pos_f += F;
    }
  }
}

/* Length of [a,b] inside the gauge and field regions. */
static void add_gap(const rw_wear *w, double a, double b, acc *A) {
  if (a > b) {
    double t = a;
    a = b;
    b = t;
  }
  double f = fmin(b, w->s_crown) - fmax(a, w->s_fb);
  double g = fmin(b, w->s_gb) - fmax(a, w->s_crown);
  if (f > 0) A->gap_f += f;
  if (g > 0) A->gap_g += g;
}

/* Crossing of segment p->q with the line o + t d: updates the best t. */
static void cross_line(rw_pt2 p, rw_pt2 q, rw_pt2 o, rw_pt2 d, int is_gap,
                       acc *A, int slot) {
  double ey = q.y - p.y, ez = q.z - p.z;
  double den = d.y * ez - d.z * ey;
  if (den == 0) return;
  double wy = p.y - o.y, wz = p.z - o.z;
  double t = (wy * ez - wz * ey) / den;
  double u = (wy * d.z - wz * d.y) / den;
  if (u < 0 || u > 1) return;
  if (t < LINE_TMIN || t > LINE_TMAX) return;
  if (!A->t_have[slot] || t > A->t_best[slot]) {
    A->t_best[slot] = t;
    A->t_gap[slot] = is_gap;
    A->t_have[slot] = 1;
  }
}

/* Cache of mapped points for the despike window. */
enum { RING = 8 };
typedef struct ring {
  size_t idx[RING];
  mapped v[RING];
  size_t hint;
} ring;

static mapped ring_get(const rw_wear *w, ring *r, const rw_pt2 *pts, size_t i) {
  size_t k = i % RING;
  if (r->idx[k] != i) {
    r->v[k] = map_pt(w, pts[i], &r->hint);
    r->idx[k] = i;
  }
  return r->v[k];
}

static double median4(double *v, int n) {
  sort_small(v, n);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Point i is an outlier when its normal distance h, or its position s along
** the nominal, is off the median of its two neighbours on each side by more
** than despike_mm (for s: plus half the neighbours' own spread, the point
** spacing).  The median of four neighbours equals the middle value on any
** locally linear shape, so wear flanks are kept. */
static int is_spike(const rw_wear *w, ring *r, const rw_pt2 *pts, size_t n, size_t i,
                    int despike) {
  if (!despike || w->o.despike_mm <= 0) return 0;
  double hv[4], sv[4];
  int nh = 0;
  double lim2 = 16.0 * w->o.max_gap_mm * w->o.max_gap_mm;
  for (int dk = -2; dk <= 2; dk++) {
    if (dk == 0) continue;
    if ((dk < 0 && i < (size_t)-dk) || i + dk >= n) continue;
    if (pt_d2(pts[i + dk], pts[i]) > lim2) continue;
    mapped q = ring_get(w, r, pts, i + dk);
    hv[nh] = q.h;
    sv[nh] = q.s;
    nh++;
  }
  if (nh < 2) return 0;
  mapped c = ring_get(w, r, pts, i);
  if (fabs(c.h - median4(hv, nh)) > w->o.despike_mm) return 1;
  /* sv is sorted by median4: the spread of the middle two */
  double ms = median4(sv, nh);
  double spread = nh >= 2 ? sv[nh / 2] - sv[(nh - 1) / 2] : 0.0;
  if (nh == 4) spread = sv[2] - sv[1];
  return fabs(c.s - ms) > w->o.despike_mm + 0.5 * spread;
}

/* One walk over the measured points.  lines[0..2] are W1, W2, W3 (o, d). */
static void walk(const rw_wear *w, const rw_pt2 *pts, size_t n, const rw_pt2 lines[3][2],
                 int do_area, int despike, acc *A, unsigned *n_spikes, double *dir) {
  ring r;
  for (int k = 0; k < RING; k++) r.idx[k] = SIZE_MAX;
  r.hint = SIZE_MAX;
  memset(A, 0, sizeof *A);
  A->smin = DBL_MAX;
  A->smax = -DBL_MAX;
  double gap2 = w->o.max_gap_mm * w->o.max_gap_mm;
  int have_prev = 0;
  rw_pt2 qp = {0, 0};
  mapped mp = {0, 0}, mfirst = {0, 0};
  unsigned spikes = 0;
  for (size_t i = 0; i < n; i++) {
    if (is_spike(w, &r, pts, n, i, despike)) {
      spikes++;
      continue;
    }
    rw_pt2 q = pts[i];
    mapped mq = ring_get(w, &r, pts, i);
    if (mq.s < A->smin) A->smin = mq.s;
    if (mq.s > A->smax) A->smax = mq.s;
    if (have_prev) {
      double l2 = pt_d2(qp, q);
      int is_gap = l2 > gap2;
      for (int k = 0; k < 3; k++)
        if (lines[k][1].y != 0 || lines[k][1].z != 0)
          cross_line(qp, q, lines[k][0], lines[k][1], is_gap, A, k);
      if (do_area) {
        if (is_gap) {
          add_gap(w, mp.s, mq.s, A);
        } else {
          int nsub = (int)ceil(sqrt(l2) / SUB_STEP);
          if (nsub < 1) nsub = 1;
          mapped a = mp;
          size_t hint = r.hint;
          for (int k = 1; k <= nsub; k++) {
            mapped b;
            if (k == nsub) {
              b = mq;
            } else {
              double u = (double)k / nsub;
              rw_pt2 x = {qp.y + u * (q.y - qp.y), qp.z + u * (q.z - qp.z)};
              b = map_pt(w, x, &hint);
            }
            integrate_piece(w, a, b, A, ZM_SIGN, 1);
            a = b;
          }
        }
      }
    } else {
      mfirst = mq;
    }
    qp = q;
    mp = mq;
    have_prev = 1;
  }
  if (n_spikes) *n_spikes = spikes;
  *dir = (have_prev && mp.s < mfirst.s) ? -1.0 : 1.0;
  if (do_area) {
    if (A->smin > A->smax) {
      add_gap(w, w->s_fb, w->s_gb, A);
    } else {
      if (A->smin > w->s_fb) add_gap(w, w->s_fb, A->smin, A);
      if (A->smax < w->s_gb) add_gap(w, A->smax, w->s_gb, A);
    }
  }
}

/* The points of pts[0..n-1] that are not spikes, in input order: normal
** coordinates to mp[], the points themselves to raw[]; returns their count
** and the number skipped in *n_spikes. */
static size_t despike_map(const rw_wear *w, const rw_pt2 *pts, size_t n, mapped *mp,
                          rw_pt2 *raw, unsigned *n_spikes) {
  ring r;
  for (int k = 0; k < RING; k++) r.idx[k] = SIZE_MAX;
  r.hint = SIZE_MAX;
  size_t m = 0;
  unsigned spikes = 0;
  for (size_t i = 0; i < n; i++) {
    if (is_spike(w, &r, pts, n, i, 1)) {
      spikes++;
      continue;
    }
    mp[m] = ring_get(w, &r, pts, i);
    raw[m] = pts[i];
    m++;
  }
  *n_spikes = spikes;
  return m;
}

/* Smoothing (smooth_mm > 0): the kept points' normal distances h are
** averaged over +-smooth_mm of nominal arc length within each run without
** gaps, and the points rebuilt as P(s) + h n(s) on the head copy.  Writes
** the smoothed points to out[] (workspace, n <= max_points) and returns their count. */
static size_t smooth_points(const rw_wear *w, const rw_pt2 *pts, size_t n, mapped *mp,
                            rw_pt2 *raw, rw_pt2 *out, unsigned *n_spikes) {
  size_t m = despike_map(w, pts, n, mp, raw, n_spikes);
  double gap2 = w->o.max_gap_mm * w->o.max_gap_mm, half = w->o.smooth_mm;
  double s_end = w->s0 + HEAD_DS * (double)(w->m - 1);
  size_t run0 = 0;
  while (run0 < m) {
    size_t run1 = run0 + 1; /* one past the run's end */
    while (run1 < m && pt_d2(raw[run1 - 1], raw[run1]) <= gap2) run1++;
    size_t lo = run0, hi = run0; /* window [lo, hi) */
    double sum = 0;
    for (size_t i = run0; i < run1; i++) {
      while (hi < run1 && mp[hi].s <= mp[i].s + half) sum += mp[hi++].h;
      while (lo < hi && mp[lo].s < mp[i].s - half) sum -= mp[lo++].h;
      double si = mp[i].s;
      if (hi <= lo || si <= w->s0 + 1e-9 || si >= s_end - 1e-9 || hi - lo < 1) {
        out[i] = raw[i];
        continue;
      }
      double hs = sum / (double)(hi - lo);
      double u = (si - w->s0) / HEAD_DS;
      size_t k = (size_t)u;
      if (k + 1 >= w->m) k = w->m - 2;
      u -= (double)k;
      rw_pt2 a = w->hp[k], b = w->hp[k + 1];
      double ty = b.y - a.y, tz = b.z - a.z, l = hypot(ty, tz);
      out[i] = (rw_pt2){a.y + u * ty - hs * tz / l, a.z + u * tz + hs * ty / l};
    }
    run0 = run1;
  }
  return m;
}

static double line_fig(const acc *A, int k, unsigned *flags, unsigned flag) {
  if (!A->t_have[k] || A->t_gap[k]) {
    *flags |= flag;
    return NAN;
  }
  return -A->t_best[k];
}

/* ---- noise-robust reading (est ROBUST / AUTO) ------------------------------ */

/* Kept (despiked) points in normal coordinates, in walking order field ->
** gauge, with the index of their run without gaps.  Returns the count. */
static size_t collect(const rw_wear *w, const rw_pt2 *pts, size_t n, unsigned *n_spikes) {
  size_t m = despike_map(w, pts, n, w->wm, w->wraw, n_spikes);
  if (m >= 2 && w->wm[m - 1].s < w->wm[0].s) /* reversed profile */
    for (size_t i = 0; i < m / 2; i++) {
      mapped t = w->wm[i];
      w->wm[i] = w->wm[m - 1 - i];
      w->wm[m - 1 - i] = t;
      rw_pt2 q = w->wraw[i];
      w->wraw[i] = w->wraw[m - 1 - i];
      w->wraw[m - 1 - i] = q;
    }
  double gap2 = w->o.max_gap_mm * w->o.max_gap_mm;
  int run = 0;
  for (size_t i = 0; i < m; i++) {
    if (i > 0 && pt_d2(w->wraw[i - 1], w->wraw[i]) > gap2) run++;
    w->wrun[i] = run;
  }
  /* order each run by s: noise along the surface swaps neighbours at dense
  ** sampling, and every robust reading below treats h as a function of s
  ** (insertion sort: the walk order is almost sorted, O(m) then) */
  for (size_t i = 1; i < m; i++) {
    mapped x = w->wm[i];
    rw_pt2 q = w->wraw[i];
    size_t j = i;
    while (j > 0 && w->wrun[j - 1] == w->wrun[i] && w->wm[j - 1].s > x.s) {
      w->wm[j] = w->wm[j - 1];
      w->wraw[j] = w->wraw[j - 1];
      j--;
    }
    w->wm[j] = x;
    w->wraw[j] = q;
  }
  return m;
}


/* Noise sigma normal to the surface from the second differences (module
** comment): NAN when fewer than 10 usable triples. */
static double noise_sigma(const rw_wear *w, size_t m) {
  const mapped *p = w->wm;
  double slo = w->s0 + 1.0, shi = w->s0 + HEAD_DS * (double)(w->m - 1) - 1.0;
  size_t k = 0;
  for (size_t i = 1; i + 1 < m; i++) {
    if (w->wrun[i - 1] != w->wrun[i + 1]) continue;
    double s0 = p[i - 1].s, s1 = p[i].s, s2 = p[i + 1].s;
    if (!(s0 < s1 && s1 < s2) || s0 < slo || s2 > shi) continue;
    double a = (s2 - s1) / (s2 - s0), b = 1.0 - a;
    double r = p[i].h - a * p[i - 1].h - b * p[i + 1].h;
    w->wtmp[k++] = fabs(r) / sqrt(1.0 + a * a + b * b);
  }
  if (k < 10) return NAN;
  return 1.4826 * rw__select_k(w->wtmp, k, k / 2);
}

static double tricube(double u) {
  double a = fabs(u);
  if (a >= 1.0) return 0.0;
  double t = 1.0 - a * a * a;
  return t * t * t;
}

/* Solve the symmetric system A x = b (n = 2 or 3) by Gaussian elimination
** with partial pivoting.  Returns -1 when singular. */
static int solve3(double A[3][3], double b[3], int n, double x[3]) {
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (fabs(A[piv][c]) < 1e-12) return -1;
    if (piv != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c][k];
        A[c][k] = A[piv][k];
        A[piv][k] = t;
      }
      double t = b[c];
      b[c] = b[piv];
      b[piv] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k < n; k++) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; r--) {
    double v = b[r];
    for (int k = r + 1; k < n; k++) v -= A[r][k] * x[k];
    x[r] = v / A[r][r];
  }
  return 0;
}

/* Local robust polynomial of h(s) around s0 (module comment): coef[0..2]
** of h(s) = c0 + c1 u + c2 u^2, u = (s - s0) / L.  Returns -1
** when the window holds fewer than two points on either side, when the
** nearest points on the two sides lie in different runs (a gap across the
** line), or the system is singular. */
static int locpoly(const rw_wear *w, size_t m, double s0, double L, double sigma,
                   double coef[3]) {
  const int np = w->o.line_degree + 1;
  const mapped *p = w->wm;
  size_t i0 = SIZE_MAX, i1 = 0, nl = 0, nr = 0, il = SIZE_MAX, ir = SIZE_MAX;
  for (size_t i = 0; i < m; i++) {
    double u = (p[i].s - s0) / L;
    if (fabs(u) >= 1.0) continue;
    if (i0 == SIZE_MAX) i0 = i;
    i1 = i;
    if (u < 0) {
      nl++;
      if (il == SIZE_MAX || p[i].s > p[il].s) il = i;
    } else {
      nr++;
      if (ir == SIZE_MAX || p[i].s < p[ir].s) ir = i;
    }
  }
  if (i0 == SIZE_MAX || nl < 2 || nr < 2 || nl + nr < (size_t)np + 2) return -1;
  /* a gap across the line itself gives no figure (as the point reading);
  ** a gap elsewhere in the window only removes data */
  if (w->wrun[il] != w->wrun[ir]) return -1;
  double c = 2.5 * (sigma > 0 ? sigma : 1e-12); /* Huber constant */
  coef[0] = coef[1] = coef[2] = 0;
  for (int it = 0; it < 4; it++) {
    double A[3][3] = {{0}}, b[3] = {0}, x[3] = {0};
    for (size_t i = i0; i <= i1; i++) {
      double u = (p[i].s - s0) / L, wt = tricube(u);
      if (wt == 0) continue;
      if (it > 0) {
        double r = fabs(p[i].h - (coef[0] + coef[1] * u + coef[2] * u * u));
        if (r > c) wt *= c / r;
      }
      double bas[3] = {1.0, u, u * u};
      for (int a = 0; a < np; a++) {
        b[a] += wt * bas[a] * p[i].h;
        for (int k = 0; k < np; k++) A[a][k] += wt * bas[a] * bas[k];
      }
    }
    if (solve3(A, b, np, x)) return -1;
    coef[0] = x[0];
    coef[1] = x[1];
    coef[2] = np > 2 ? x[2] : 0.0;
  }
  return 0;
}

/* Window scale of the design (module comment, "windows"): the defaults
** line_window_mm / gauge_window_mm are the mean-square-error optimum for
** noise REF_SIGMA at spacing REF_STEP (a 500-point recording-car profile,
** tests/golden); for local quadratics the optimum half-width scales as
** (sigma^2 ds)^(1/(2p+3)) = ^(1/7) (Fan & Gijbels 1996, sec. 3.2.3: bias
** O(L^(p+1)), variance O(sigma^2 ds / L)), clamped to [0.5, 1]: sparser
** or noisier data keep the default windows, since a wider window buys
** scatter with bias, and bias is what per-km medians and trends keep. */
#define REF_SIGMA 0.2
#define REF_STEP 0.38
static double window_scale(const rw_wear *w, size_t m, double sigma) {
  if (!w->o.adapt_windows || !(sigma > 0) || m < 8) return 1.0;
  size_t k = 0;
  for (size_t i = 0; i + 1 < m; i++)
    if (w->wrun[i] == w->wrun[i + 1]) w->wtmp[k++] = w->wm[i + 1].s - w->wm[i].s;
  if (k < 4) return 1.0;
  double ds = rw__select_k(w->wtmp, k, k / 2);
  if (!(ds > 0)) return 1.0;
  double f = pow(sigma * sigma * ds / (REF_SIGMA * REF_SIGMA * REF_STEP), 1.0 / 7.0);
  return f < 0.5 ? 0.5 : (f > 1.0 ? 1.0 : f);
}

/* Nominal point and unit left normal at s, from the head copy. */
static void head_eval(const rw_wear *w, double s, rw_pt2 *pt, rw_pt2 *nr) {
  double u = (s - w->s0) / HEAD_DS;
  if (u < 0) u = 0;
  size_t k = (size_t)u;
  if (k + 1 >= w->m) k = w->m - 2;
  u -= (double)k;
  rw_pt2 a = w->hp[k], b = w->hp[k + 1];
  double ty = b.y - a.y, tz = b.z - a.z, l = hypot(ty, tz);
  *pt = (rw_pt2){a.y + u * ty, a.z + u * tz};
  *nr = (rw_pt2){-tz / l, ty / l};
}

/* s of the gauge-side nominal crossing of z = zg (largest y); NAN if none. */
static double head_gauge_s(const rw_wear *w, double zg) {
  double best_y = -DBL_MAX, best_s = NAN;
  for (size_t i = 0; i + 1 < w->m; i++) {
    rw_pt2 a = w->hp[i], b = w->hp[i + 1];
    if ((a.z - zg) * (b.z - zg) > 0 || a.z == b.z) continue;
    double u = (zg - a.z) / (b.z - a.z), y = a.y + u * (b.y - a.y);
    if (y > w->p_crown.y && y > best_y) {
      best_y = y;
      best_s = w->s0 + HEAD_DS * ((double)i + u);
    }
  }
  return best_s;
}

/* Robust W2 at height zg against the nominal gauge y yg: regression around
** the nominal crossing, then the crossing of the fitted curve with z = zg
** (bisection), re-centred once.  NAN when there is no support. */
static double robust_w2(const rw_wear *w, size_t m, double zg, double yg, double sigma,
                        double L) {
  double sc = head_gauge_s(w, zg);
  if (isnan(sc)) return NAN;
  double ycross = NAN;
  /* the window starts at the nominal gauge point; under deep gauge-corner
  ** wear the worn face crosses the W2 line farther along the profile: the
  ** window then moves by half its width towards the crossing (at most a
  ** few times) until the fitted curve brackets it */
  int moves = 0;
  for (int pass = 0; pass < 2; pass++) {
    double c[3];
    if (locpoly(w, m, sc, L, sigma, c)) return NAN;
    /* z along the fitted curve decreases with s on the gauge face */
    double lo = sc - L, hi = sc + L;
    rw_pt2 p, nr;
    double u = -1.0, zlo, zhi;
    head_eval(w, lo, &p, &nr);
    zlo = p.z + (c[0] + c[1] * u + c[2] * u * u) * nr.z;
    u = 1.0;
    head_eval(w, hi, &p, &nr);
    zhi = p.z + (c[0] + c[1] * u + c[2] * u * u) * nr.z;
    if (!(zlo > zg && zhi < zg)) {
      if (moves++ >= 8 || (zlo > zg) == (zhi < zg)) return NAN; /* no sense to follow */
      sc += zlo > zg ? 0.5 * L : -0.5 * L; /* both above: crossing lies farther on */
      if (sc < w->s0 || sc > w->s0 + HEAD_DS * (double)(w->m - 1)) return NAN;
      pass--;
      continue;
    }
    double sm = sc;
    for (int it = 0; it < 50; it++) {
      sm = 0.5 * (lo + hi);
      u = (sm - sc) / L;
      head_eval(w, sm, &p, &nr);
      double z = p.z + (c[0] + c[1] * u + c[2] * u * u) * nr.z;
      if (z > zg) lo = sm; else hi = sm;
    }
    u = (sm - sc) / L;
    head_eval(w, sm, &p, &nr);
    ycross = p.y + (c[0] + c[1] * u + c[2] * u * u) * nr.y;
    if (fabs(sm - sc) < 0.25 * L) break;
    sc = sm;
  }
  return yg - ycross;
}

/* Smoothed offset h~ and its standard error at every kept point (local
** linear, tricube weights, +-zone_window_mm, within the point's run). */
static void zone_smooth(const rw_wear *w, size_t m, double sigma) {
  const double L = w->o.zone_window_mm;
  const mapped *p = w->wm;
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < m; i++) {
    while (lo < i && (w->wrun[lo] != w->wrun[i] || p[lo].s < p[i].s - L)) lo++;
    if (hi < i) hi = i;
    while (hi + 1 < m && w->wrun[hi + 1] == w->wrun[i] && p[hi + 1].s <= p[i].s + L) hi++;
    double S0 = 0, S1 = 0, S2 = 0, T0 = 0, T1 = 0, Q0 = 0, Q1 = 0, Q2 = 0;
    for (size_t j = lo; j <= hi; j++) {
      double x = p[j].s - p[i].s, wt = tricube(x / L);
      S0 += wt;
      S1 += wt * x;
      S2 += wt * x * x;
      T0 += wt * p[j].h;
      T1 += wt * x * p[j].h;
      Q0 += wt * wt;
      Q1 += wt * wt * x;
      Q2 += wt * wt * x * x;
    }
    double D = S0 * S2 - S1 * S1;
    if (hi - lo < 3 || !(D > 1e-12 * S0 * S0 * L * L)) {
      w->whs[i] = p[i].h;
      w->wse[i] = sigma;
      continue;
    }
    w->whs[i] = (S2 * T0 - S1 * T1) / D;
    double sl2 = (S2 * S2 * Q0 - 2 * S1 * S2 * Q1 + S1 * S1 * Q2) / (D * D);
    w->wse[i] = sigma * sqrt(sl2 > 0 ? sl2 : 0);
  }
  /* labels: cores where |h~| > zone_k se */
  for (size_t i = 0; i < m; i++) {
    double t = w->o.zone_k * w->wse[i];
    w->wlab[i] = w->whs[i] < -t ? -1 : (w->whs[i] > t ? 1 : 0);
  }
  /* zones: every core point claims the points within +-L (the smoothing
  ** half-width, which is the reach of the noise a core decision depends
  ** on) that no core claims; no sign test there, so the extension does
  ** not select noise of the zone's sign (extending to the zero crossings
  ** of h~ did: +0.3 mm^2 bias per profile, doc/wear.md) */
  /* two linear passes: the nearest core on each side within reach; the
  ** nearer one wins */
  for (size_t i = 0; i < m; i++) w->wtmp[i] = DBL_MAX;
  {
    double last_s = -DBL_MAX;
    int last_lab = 0, last_run = -1;
    for (size_t i = 0; i < m; i++) { /* forward: distance to the core before */
      if (w->wlab[i]) {
        last_s = p[i].s;
        last_lab = w->wlab[i];
        last_run = w->wrun[i];
        continue;
      }
      if (last_lab && last_run == w->wrun[i] && p[i].s - last_s <= L) {
        w->wtmp[i] = p[i].s - last_s;
        w->whs[i] = last_lab; /* h~ is no longer needed here: pending label */
      } else {
        w->whs[i] = 0;
      }
    }
    last_s = DBL_MAX;
    last_lab = 0;
    last_run = -1;
    for (size_t i = m; i-- > 0;) { /* backward: the core after, if nearer */
      if (w->wlab[i]) {
        last_s = p[i].s;
        last_lab = w->wlab[i];
        last_run = w->wrun[i];
        continue;
      }
      double d = last_s - p[i].s;
      if (last_lab && last_run == w->wrun[i] && d <= L && d < w->wtmp[i]) w->whs[i] = last_lab;
    }
    for (size_t i = 0; i < m; i++)
      if (!w->wlab[i]) w->wlab[i] = (signed char)w->whs[i];
  }
}

static int zm_of(signed char lab) { return lab < 0 ? ZM_LOSS : (lab > 0 ? ZM_GAIN : ZM_NONE); }

/* Integral over kept points i, i+1 of one run (sorted by s): h linear in s
** between them, the half next to each point booked by that point's zone.
** A quadrature of h over s, not the line integral along the measured
** polyline: with noise both along and across the surface the polyline's
** zig-zag adds cross terms e_s e_h whose variance grows with the point
** density (sigma^2 sqrt(N / 2) for N points in a zone), while this sum has
** the variance sigma^2 sum w_i^2 ~ sigma^2 ds L of a quadrature. */
static void robust_segment(const rw_wear *w, size_t i, acc *A) {
  mapped a = w->wm[i], b = w->wm[i + 1];
  int za = zm_of(w->wlab[i]), zb = zm_of(w->wlab[i + 1]);
  if (za == ZM_NONE && zb == ZM_NONE) return;
  mapped mid = {0.5 * (a.s + b.s), 0.5 * (a.h + b.h)};
  integrate_piece(w, a, mid, A, za, 0);
  integrate_piece(w, mid, b, A, zb, 0);
}

static void robust_figures(const rw_wear *w, size_t m, double sigma, rw_rail_wear *out) {
  unsigned flags = 0;
  double c[3];
  double f = window_scale(w, m, sigma);
  double Ll = f * w->o.line_window_mm, Lg = f * w->o.gauge_window_mm;
  out->w1_mm = locpoly(w, m, w->s_crown, Ll, sigma, c) ? NAN : -c[0];
  if (isnan(out->w1_mm)) flags |= RW_WEAR_W1_MISSING;
  out->w3_mm = locpoly(w, m, w->s_w3, Lg, sigma, c) ? NAN : -c[0];
  if (isnan(out->w3_mm)) flags |= RW_WEAR_W3_MISSING;
  double zg = w->p_gauge.z, yg = w->p_gauge.y;
  if (w->o.w2_ref == RW_W2_REF_MEASURED_TOP) {
    zg = isnan(out->w1_mm) ? NAN : w->p_crown.z - out->w1_mm - w->o.w2_depth_mm;
    yg = isnan(zg) ? NAN : head_gauge_y(w, zg);
  }
  out->w2_height_mm = zg;
  out->w2_mm = isnan(yg) ? NAN : robust_w2(w, m, zg, yg, sigma, Lg);
  if (isnan(out->w2_mm)) flags |= RW_WEAR_W2_MISSING;

  zone_smooth(w, m, sigma);
  acc A;
  memset(&A, 0, sizeof A);
  double smin = DBL_MAX, smax = -DBL_MAX;
  for (size_t i = 0; i < m; i++) {
    if (w->wm[i].s < smin) smin = w->wm[i].s;
    if (w->wm[i].s > smax) smax = w->wm[i].s;
    if (i + 1 < m) {
      if (w->wrun[i] != w->wrun[i + 1])
        add_gap(w, w->wm[i].s, w->wm[i + 1].s, &A);
      else
        robust_segment(w, i, &A);
    }
  }
  if (smin > smax) {
    add_gap(w, w->s_fb, w->s_gb, &A);
  } else {
    if (smin > w->s_fb) add_gap(w, w->s_fb, smin, &A);
    if (smax < w->s_gb) add_gap(w, smax, w->s_gb, &A);
  }
  /* net integrals over the zones (walking order is field -> gauge) */
  out->area_gauge_mm2 = fmax(0.0, -A.neg_g);
  out->area_field_mm2 = fmax(0.0, -A.neg_f);
  out->gain_gauge_mm2 = fmax(0.0, A.pos_g);
  out->gain_field_mm2 = fmax(0.0, A.pos_f);
  out->area_total_mm2 = out->area_gauge_mm2 + out->area_field_mm2;
  out->gain_total_mm2 = out->gain_gauge_mm2 + out->gain_field_mm2;
  out->gap_gauge_mm = A.gap_g;
  out->gap_field_mm = A.gap_f;
  if (A.gap_g > 1e-9) flags |= RW_WEAR_GAUGE_GAP;
  if (A.gap_f > 1e-9) flags |= RW_WEAR_FIELD_GAP;
  out->flags = flags;
  out->robust = 1;
}

rw_status rw_wear_rail(rw_wear *w, const rw_pt2 *pts, size_t n,
                       rw_rail_wear *out, rw_error *err) {
  if (!w || !pts || !out)
    return rw_seterr(err, RW_EINVAL, "rw_wear_rail: NULL argument");
  if (n < 2) return rw_seterr(err, RW_EINVAL, "rw_wear_rail: %zu points, need 2", n);
  if (n > w->cap)
    return rw_seterr(err, RW_ERANGE, "rw_wear_rail: %zu points, the workspace takes %zu "
                     "(rw_wear_opts.max_points)", n, w->cap);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(pts[i].y) || !isfinite(pts[i].z))
      return rw_seterr(err, RW_ERANGE, "rw_wear_rail: point %zu is not finite", i);
  memset(out, 0, sizeof *out);

  unsigned spikes = 0;
  size_t m = collect(w, pts, n, &spikes);
  double sigma = noise_sigma(w, m);
  out->noise_mm = sigma;
  int robust = w->o.est == RW_WEAR_EST_ROBUST ||
               (w->o.est == RW_WEAR_EST_AUTO && sigma > w->o.noise_floor_mm);
  if (robust && !isnan(sigma)) {
    out->n_spikes = spikes;
    robust_figures(w, m, sigma, out);
    return RW_OK;
  }

  rw_pt2 lines[3][2] = {{w->p_crown, w->d_centre},
                        {w->p_gauge, {1.0, 0.0}},
                        {w->p_w3, w->n_w3}};
  /* optional smoothing: the walk then runs on the smoothed points */
  int despike = 1;
  if (w->o.smooth_mm > 0) {
    n = smooth_points(w, pts, n, w->wm, w->wraw, w->wout, &spikes);
    if (n < 2) return rw_seterr(err, RW_EINVAL, "rw_wear_rail: fewer than 2 points kept");
    pts = w->wout;
    despike = 0;
  }
  acc A;
  double dir;
  walk(w, pts, n, (const rw_pt2(*)[2])lines, 1, despike, &A, &out->n_spikes, &dir);
  if (!despike) out->n_spikes = spikes;
  unsigned flags = 0;
  out->w1_mm = line_fig(&A, 0, &flags, RW_WEAR_W1_MISSING);
  out->w3_mm = line_fig(&A, 2, &flags, RW_WEAR_W3_MISSING);
  out->w2_height_mm = w->p_gauge.z;
  if (w->o.w2_ref == RW_W2_REF_NOMINAL_TOP) {
    out->w2_mm = line_fig(&A, 1, &flags, RW_WEAR_W2_MISSING);
  } else if (isnan(out->w1_mm)) {
    out->w2_mm = NAN;
    out->w2_height_mm = NAN;
    flags |= RW_WEAR_W2_MISSING;
  } else {
    double zg = w->p_crown.z - out->w1_mm - w->o.w2_depth_mm;
    double yg = head_gauge_y(w, zg);
    out->w2_height_mm = zg;
    if (isnan(yg)) {
      out->w2_mm = NAN;
      flags |= RW_WEAR_W2_MISSING;
    } else {
      rw_pt2 l2[3][2] = {{{0, 0}, {0, 0}}, {{yg, zg}, {1.0, 0.0}}, {{0, 0}, {0, 0}}};
      acc B;
      double d2;
      walk(w, pts, n, (const rw_pt2(*)[2])l2, 0, despike, &B, NULL, &d2);
      out->w2_mm = line_fig(&B, 1, &flags, RW_WEAR_W2_MISSING);
    }
  }
  out->area_gauge_mm2 = -dir * A.neg_g;
  out->area_field_mm2 = -dir * A.neg_f;
  out->gain_gauge_mm2 = dir * A.pos_g;
  out->gain_field_mm2 = dir * A.pos_f;
  out->area_total_mm2 = out->area_gauge_mm2 + out->area_field_mm2;
  out->gain_total_mm2 = out->gain_gauge_mm2 + out->gain_field_mm2;
  out->gap_gauge_mm = A.gap_g;
  out->gap_field_mm = A.gap_f;
  if (A.gap_g > 1e-9) flags |= RW_WEAR_GAUGE_GAP;
  if (A.gap_f > 1e-9) flags |= RW_WEAR_FIELD_GAP;
  out->flags = flags;
  return RW_OK;
}

rw_status rw_wear_rail_profile(rw_wear *w, const rw_profile *p,
                               rw_rail_wear *out, rw_error *err) {
  if (!p) return rw_seterr(err, RW_EINVAL, "rw_wear_rail_profile: profile is NULL");
  return rw_wear_rail(w, rw_profile_points(p), rw_profile_count(p), out, err);
}
