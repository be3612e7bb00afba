/*
** railwear/fit.h: align a measured rail profile onto its nominal profile.
**
** A recording car sees the rail in its own sensor frame: rotated by the rail
** inclination, the cant and the body roll (a few degrees), shifted by the
** sensor position (tens of mm), with noise (about +-0.5 mm) and outliers.
** rw_fit_profile finds the rigid transform (rw_xform2) that maps the
** MEASURED frame onto the NOMINAL frame (gauge side positive, origin at the
** nominal crown, z up; railwear/common.h) so that the wear module can compare
** the two profiles.  The measured points must already have the gauge side at
** +y (importers mirror left/right rails).
**
** Pipeline per profile (doc/fit.md gives the sources):
**   1. outlier removal: a point with fewer than outlier_min_neighbours other
**      points within outlier_radius_mm is dropped (radius outlier removal,
**      PCL or an equivalent O(n) scan along the point order);
**   2. coarse alignment: rough de-rotation from the rail centre line
**      (midpoints of the lower head faces), then the A/B points (A the
**      highest point, B 14 mm below A on the gauge face) onto the nominal
**      crown and gauge point;
**   3. PCL ICP (point-to-point, 2-D) when the coarse guess is poor;
**   4. robust least squares (Ceres, Huber or Cauchy loss, 3 parameters:
**      rotation and two translations, point-to-curve distance with the
**      analytic Jacobian from the foot-point normal) over the fit zone of
**      the chosen mode, repeated with the zone re-selected until it
**      settles;
**   5. order outliers: points displaced along the surface (on the nominal
**      but out of sequence) are flagged and left out of the output.
**
** Modes:
**   RW_FIT_AB      paper 001 section 2.5 / EN 13674-style alignment over the
**                  neighbourhoods of A and B; fitting on worn surface hides
**                  part of the wear: the wear is a LOWER BOUND.
**   RW_FIT_UNWORN  fit only on surfaces that do not wear (lower head faces
**                  more than unworn_depth_mm below the crown, fillets,
**                  under-head slopes, web): ABSOLUTE wear.  Needs the
**                  under-head or web in the measurement.
**
** Threads: a fitter holds a reusable workspace; use one fitter per thread.
** The fitter copies what it needs of the nominal at open.
*/
#ifndef RAILWEAR_FIT_H
#define RAILWEAR_FIT_H

#include "railwear/common.h"
#include "railwear/nominal.h"
#include "railwear/profile.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rw_fit_mode {
  RW_FIT_AB = 0,   /* A/B alignment (lower bound of wear) */
  RW_FIT_UNWORN    /* alignment on unworn zones (absolute wear) */
} rw_fit_mode;

typedef enum rw_fit_loss {
  RW_LOSS_HUBER = 0,
  RW_LOSS_CAUCHY,
  RW_LOSS_NONE     /* plain least squares */
} rw_fit_loss;

/* Outlier filter implementation (same rule, see step 1 above). */
typedef enum rw_fit_outlier {
  RW_OUTLIER_ORDERED = 0, /* O(n) scan of +-outlier_window neighbours along
                          ** the point order (importers deliver ordered
                          ** profiles); no allocation */
  RW_OUTLIER_PCL,         /* PCL RadiusOutlierRemoval with a k-d tree: any
                          ** point order, slower */
  RW_OUTLIER_OFF
} rw_fit_outlier;

/* When to run PCL ICP after the coarse A/B alignment. */
typedef enum rw_fit_icp {
  RW_ICP_AUTO = 0, /* only when the coarse guess is poor (see icp_*) */
  RW_ICP_ALWAYS,
  RW_ICP_NEVER
} rw_fit_icp;

/* What rw_fit_profile writes to aligned_out. */
typedef enum rw_fit_output {
  RW_FIT_OUT_KEPT = 0, /* the points not flagged RW_FITPT_OUTLIER, in
                       ** input order, transformed to the nominal frame */
  RW_FIT_OUT_ALL,      /* all n input points transformed (outliers too;
                       ** rw_fit_result.flags tells which) */
  RW_FIT_OUT_SMOOTH    /* the used points (= the kept ones unless
                       ** max_fit_points subsamples) not flagged as
                       ** outliers, in input order,
                       ** transformed, with their deviation from the
                       ** nominal smoothed along the nominal arc length:
                       ** each point moves along its foot normal to the
                       ** local-linear (tricube kernel, +-smooth_mm)
                       ** estimate of the deviation; the nominal geometry
                       ** itself is never smoothed.  Cuts the noise the wear
                       ** figures see by about sqrt(points in the window). */
} rw_fit_output;

typedef struct rw_fit_opts {
  rw_fit_mode mode;
  rw_fit_loss loss;
  double loss_scale_mm;        /* Huber/Cauchy scale (default 0.5 mm) */
  /* step 1 */
  rw_fit_outlier outlier;
  double outlier_radius_mm;    /* neighbour radius (default 1.5 mm; raised to
                               ** 3 x the median point spacing, at most
                               ** 2.5 mm, for sparse profiles) */
  int outlier_min_neighbours;  /* fewer neighbours -> outlier (default 2) */
  int outlier_window;          /* RW_OUTLIER_ORDERED: +-index window (8) */
  double resample_mm;          /* > 0: resample the kept points with PCL's
                               ** uniform sampling (one point per leaf of this
                               ** size, the one nearest the leaf centre) for
                               ** steps 3-4, so that every mm of surface
                               ** weighs the same in the fit whatever the
                               ** sensor's point density (default 0 = off:
                               ** evenly sampled profiles gain nothing and
                               ** lose points; doc/fit.md) */
  size_t max_fit_points;       /* subsample the kept points evenly to at most
                               ** this many for steps 3-4 (default 0 = all:
                               ** the fit's noise falls as 1/sqrt(points),
                               ** tests/golden; 300 is ~15 % faster than 500
                               ** and ~25 % noisier) */
  double ref_step_mm;          /* resampling step of the fitter's private copy
                               ** of the nominal polyline (default 0.3 mm:
                               ** chord error 0.004 mm on an R3 fillet) */
  /* step 2 */
  double ab_depth_mm;          /* B lies this far below A (default 14 mm) */
  double max_rot_rad;          /* A/B search range +- (default 8 deg) */
  /* step 3 */
  rw_fit_icp icp;
  double icp_dist_mm;          /* the coarse guess is poor when fewer than
                               ** icp_min_frac of the points lie within
                               ** icp_dist_mm of the nominal (3 mm, 0.6) */
  double icp_min_frac;
  int icp_max_iter;            /* iterations of the first ICP stage (30; the
                               ** second, finer stage gets half) */
  size_t icp_max_points;       /* ICP source subsample (default 120) */
  /* step 4: zones (nominal frame) */
  double ab_crown_half_mm;     /* RW_FIT_AB: foot points within this arc
                               ** length of the crown (default 26 mm: the
                               ** running surface, R300 + R80 of 60E1) ... */
  double ab_gauge_half_mm;     /* ... or of the gauge point (default 8 mm) */
  double unworn_depth_mm;      /* RW_FIT_UNWORN: foot points more than this
                               ** below the crown (default 25 mm) */
  double zone_max_dist_mm;     /* points farther than this from the nominal
                               ** never enter the zone (default 3 mm) */
  double min_match_frac;       /* after the fit, fewer than this fraction of
                               ** the used points within zone_max_dist_mm of
                               ** the nominal -> FAILED (wrong profile type,
                               ** garbage; default 0.4) */
  int max_iter;                /* Ceres iterations per round (default 10) */
  int max_rounds;              /* zone re-selection rounds: the fit ends when
                               ** a round changes at most 1 % of the zone
                               ** (2 points at least; default 5) */
  /* inliers and quality */
  double inlier_mm;            /* |residual| <= inlier_mm is an inlier (1 mm) */
  size_t min_points;           /* fewer input points -> FAILED (default 30) */
  size_t min_zone_points;      /* fewer zone inliers -> FAILED (default 20) */
  double rms_poor_mm;          /* RMS above -> POOR (default 0.6 mm) */
  double rms_fail_mm;          /* RMS above -> FAILED (default 1.5 mm) */
  double inlier_frac_poor;     /* zone inlier fraction below -> POOR (0.8) */
  double inlier_frac_fail;     /* ... below -> FAILED (default 0.5) */
  double sd_poor_mm;           /* rw_fit_result.sd_mm above -> POOR
                               ** (default 0.06 mm) */
  double sd_fail_mm;           /* ... above -> FAILED (default 0.3 mm) */
  double dop_poor;             /* rw_fit_result.dop above -> POOR (0.5):
                               ** the zone's geometry pins the wear points
                               ** too weakly whatever the noise */
  rw_fit_output output;
  double smooth_mm;            /* RW_FIT_OUT_SMOOTH half-window (3 mm) */
} rw_fit_opts;

/* Fill o with the defaults above (mode AB, Huber 0.5 mm). */
void rw_fit_opts_init(rw_fit_opts *o);

typedef enum rw_fit_quality {
  RW_FITQ_GOOD = 0,
  RW_FITQ_POOR,    /* usable with care: see reason */
  RW_FITQ_FAILED   /* no usable transform: see reason */
} rw_fit_quality;

typedef enum rw_fit_reason {
  RW_FITR_NONE = 0,
  RW_FITR_TOO_FEW_POINTS,  /* fewer than min_points (after outliers) */
  RW_FITR_NO_AB,           /* A or B not found; coarse guess from ICP */
  RW_FITR_ICP_FAILED,      /* ICP did not converge */
  RW_FITR_ZONE_EMPTY,      /* fewer than min_zone_points in the fit zone */
  RW_FITR_SOLVER,          /* Ceres reported a failure */
  RW_FITR_HIGH_RMS,        /* RMS above rms_poor_mm / rms_fail_mm */
  RW_FITR_FEW_INLIERS,     /* zone inlier fraction too low */
  RW_FITR_ILL_POSED,       /* zone does not pin the transform (sd) */
  RW_FITR_NOT_CONVERGED,   /* zone rounds did not settle */
  RW_FITR_NO_MATCH         /* most points far from the nominal: wrong
                           ** profile type or garbage */
} rw_fit_reason;

/* Short English text of a reason ("too few points" ...); static, never
** NULL. */
const char *rw_fit_reason_name(rw_fit_reason r);
/* Short English name of a quality grade; static, never NULL. */
const char *rw_fit_quality_name(rw_fit_quality q);

/* Bits of rw_fit_result.flags[i] for input point i. */
#define RW_FITPT_OUTLIER 0x01u /* removed by the outlier filter (step 1) or
                               ** as an order outlier after the fit */
#define RW_FITPT_USED    0x02u /* in the subsample used by steps 3-4 */
#define RW_FITPT_ZONE    0x04u /* in the final fit zone */
#define RW_FITPT_INLIER  0x08u /* in the zone and |residual| <= inlier_mm */

typedef struct rw_fit_result {
  rw_xform2 xf;            /* MEASURED frame -> NOMINAL frame */
  rw_fit_quality quality;
  rw_fit_reason reason;    /* why POOR/FAILED (the first cause found) */
  double rms_mm;           /* RMS point-to-nominal distance of the zone
                           ** inliers, mm */
  double noise_mm;         /* measurement noise (normal to the profile),
                           ** estimated from successive differences of the
                           ** zone residuals, mm */
  double sd_mm;            /* standard error of the alignment where wear is
                           ** read: the larger of the vertical one at the
                           ** crown (W1) and the lateral one at the gauge
                           ** point (W2), mm: sigma * dop, sigma = noise_mm
                           ** (ab) or max(noise_mm, rms_mm) (unworn, where
                           ** excess rms means a model mismatch) */
  double dop;              /* dilution of precision: sd_mm per mm of
                           ** noise, from the zone geometry alone
                           ** (sqrt of the (J^T J)^-1 form) */
  size_t n_in;             /* input points */
  size_t n_outliers;       /* removed: step 1 plus the order outliers */
  size_t n_order_outliers; /* points on the nominal but out of sequence
                           ** (displaced along the surface), found after
                           ** the fit and left out of the output */
  size_t n_used;           /* subsample used in steps 3-4 */
  size_t n_zone;           /* final fit zone size */
  size_t n_inliers;        /* zone points with |residual| <= inlier_mm */
  size_t n_aligned;        /* points written to aligned_out */
  int iterations;          /* Ceres iterations summed over the rounds */
  int rounds;              /* zone re-selection rounds */
  int coarse_poor;         /* non-zero when the coarse A/B guess was poor:
                           ** it was refined by a robust pre-fit (Cauchy
                           ** loss on all points within 6 mm) and, where
                           ** that did not suffice, by PCL ICP */
  int icp_used;            /* non-zero when ICP ran */
  rw_xform2 xf_coarse;     /* the coarse A/B guess (before ICP) */
  const uint8_t *flags;    /* n_in RW_FITPT_* bits, owned by the fitter and
                           ** valid until its next call or close */
} rw_fit_result;

typedef struct rw_fitter rw_fitter;

/* Create a fitter for nominal rail profile nom (read during the call only:
** the fitter keeps its own resampled copy) with options o (copied; NULL =
** defaults).  Allocates the reusable workspace.  Errors: RW_EINVAL (NULL, a wheel type, bad option),
** RW_ENOTFOUND (nominal lacks the crown or gauge point), RW_ENOMEM,
** RW_EINTERNAL (adapter exception, message says which). */
rw_status rw_fitter_open(const rw_nominal *nom, const rw_fit_opts *o,
                         rw_fitter **out, rw_error *err);

/* The same for any reference rail profile (e.g. a ground or earlier
** measured profile) in the nominal frame: ref ordered field -> crown ->
** gauge (read during the call only), crown = its top of crown, gauge = its
** gauge point (on the +y side, below the crown).
** Errors as rw_fitter_open. */
rw_status rw_fitter_open_ref(const rw_profile *ref, rw_pt2 crown,
                             rw_pt2 gauge, const rw_fit_opts *o,
                             rw_fitter **out, rw_error *err);

/* Free a fitter.  NULL is a no-op. */
void rw_fitter_close(rw_fitter *f);

/* The options the fitter uses (a copy owned by f). */
const rw_fit_opts *rw_fitter_opts(const rw_fitter *f);

/* Fit one measured profile pts[0..n-1] (mm, measured frame, gauge side
** +y, ordered along the profile for RW_OUTLIER_ORDERED).  Fills *res.
** When aligned_out is not NULL the points selected by opts.output are
** written there transformed to the nominal frame (res->n_aligned of them);
** cap is its capacity in points (n always suffices).
** Returns RW_OK whenever *res holds a verdict, including quality FAILED
** (too few points, garbage, no convergence: res->reason).  Errors:
** RW_EINVAL (NULL f/res, pts NULL with n > 0, cap too small: the message
** gives the size needed), RW_ERANGE (a non-finite coordinate), RW_ENOMEM,
** RW_EINTERNAL (adapter exception).  The fitter's workspace grows only when
** n exceeds every earlier n; Ceres allocates its small problem per call and
** PCL its buffers when ICP or RW_OUTLIER_PCL runs. */
rw_status rw_fit_profile(rw_fitter *f, const rw_pt2 *pts, size_t n,
                         rw_fit_result *res, rw_pt2 *aligned_out, size_t cap,
                         rw_error *err);

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_FIT_H */
