/*
** railwear/measure.h: wear figures of a measured rail profile against its
** nominal (W1, W2, W3, worn area gauge/field, material gain) and the wheel
** flange measures Sh, Sd, qR.  Definitions, drawings and sources:
** doc/wear.md.
**
** Input frame: the measured profile must already be ALIGNED into the
** nominal's frame (railwear/common.h, gauge side positive, origin at the
** nominal crown top, uncanted), e.g. by applying the transform rw_fit found.
** Points ordered field side -> crown -> gauge side (material on the right,
** railwear/profile.h); a profile given the other way round is detected and
** handled.
**
** Sign rule for every figure: positive = material lost.  Material gain
** (lipping, plastic flow: the measured profile outside the nominal) is
** reported separately.  The exact (point) reading never nets loss against
** gain; the noise-robust reading nets the raw offset inside each worn or
** flowed zone, so that noise does not read as loss and gain at once
** (doc/wear.md, "Noise-robust estimators").
**
** Usage:
**   rw_wear *w;  rw_wear_open(nominal, NULL, &w, &err);   once per nominal
**   rw_wear_rail(w, pts, n, &figures, &err);              once per profile
**   rw_wear_close(w);
** rw_wear_rail allocates nothing: it works in a fixed workspace held by the
** handle (sized by rw_wear_opts.max_points at open), so use one handle per
** thread.
*/
#ifndef RAILWEAR_MEASURE_H
#define RAILWEAR_MEASURE_H

#include "railwear/common.h"
#include "railwear/nominal.h"
#include "railwear/profile.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Height reference of W2 (MiniProf offers both, REFERENCE sec. 5). */
typedef enum rw_w2_ref {
  RW_W2_REF_NOMINAL_TOP = 0, /* w2_depth_mm below the nominal crown top (z=0) */
  RW_W2_REF_MEASURED_TOP     /* w2_depth_mm below the measured crown on the
                             ** centre line (z = -W1) */
} rw_w2_ref;

/* Which estimators rw_wear_rail uses (doc/wear.md). */
typedef enum rw_wear_est {
  RW_WEAR_EST_AUTO = 0, /* ROBUST when the noise estimated from the profile
                        ** itself exceeds noise_floor_mm, else POINT */
  RW_WEAR_EST_POINT,    /* exact reading: W1/W2/W3 at the outermost crossing
                        ** of the (smooth_mm-averaged) polyline, loss and
                        ** gain by the sign of each point's offset */
  RW_WEAR_EST_ROBUST    /* W1/W2/W3 from a local robust quadratic regression
                        ** of the normal offset over +-line_window_mm; areas
                        ** as net integrals of the raw offset over zones
                        ** found on a +-zone_window_mm smoothed offset */
} rw_wear_est;

/* Options of the rail wear figures; rw_wear_opts_default fills the
** defaults given in brackets. */
typedef struct rw_wear_opts {
  rw_w2_ref w2_ref;       /* [RW_W2_REF_NOMINAL_TOP] */
  double w2_depth_mm;     /* [14] W2 height below the top (gauge point) */
  double w3_angle_deg;    /* [45] slope of the nominal point W3 is taken at */
  double gauge_bound_deg; /* [70] gauge-side area bound: nominal normal at the
                          ** gauge-side point of this slope */
  double field_bound_deg; /* [70] field-side area bound, same on the field
                          ** side (5 = the stricter reading of paper 001,
                          ** doc/wear.md) */
  double max_gap_mm;      /* [3] two consecutive measured points further apart
                          ** than this leave a gap: no figure and no area is
                          ** computed across it */
  double despike_mm;      /* [1.5] a point farther than this (normal to the
                          ** nominal) from the median of its two neighbours
                          ** on each side is an outlier and skipped; 0 keeps
                          ** every point */
  double smooth_mm;       /* [0] > 0: average the normal distances of the kept
                          ** points over +-smooth_mm of nominal arc length
                          ** (within runs without gaps) before any figure;
                          ** for noisy recording-car data 1.0 (doc/wear.md).
                          ** POINT reading only (ROBUST has its own windows) */
  rw_wear_est est;        /* [RW_WEAR_EST_AUTO] */
  double noise_floor_mm;  /* [0.02] AUTO: estimated noise sigma at or below
                          ** this -> POINT (exact on noiseless data) */
  double line_window_mm;  /* [10] ROBUST: half-width (nominal arc length) of
                          ** the regression window of W1 (broad crown wear) */
  double gauge_window_mm; /* [6] ROBUST: the same for W2 and W3 (narrower
                          ** gauge-corner and gauge-face wear) */
  int line_degree;        /* [2] ROBUST: degree of that local polynomial (1 or
                          ** 2; 2 has no bias from the curvature of the wear
                          ** shape, 1 has 2.25 x less variance) */
  int adapt_windows;      /* [1] ROBUST: scale both windows by
                          ** (sigma^2 ds / (0.2^2 0.38))^(1/7), sigma the
                          ** estimated noise and ds the median point spacing
                          ** (clamped to 0.5..1: denser or cleaner data get
                          ** narrower windows; doc/wear.md); 0: as given */
  double zone_window_mm;  /* [4] ROBUST: half-width of the smoothing that
                          ** finds the worn / flowed zones, and of the
                          ** dilation of their cores */
  double zone_k;          /* [3] ROBUST: a zone needs a smoothed offset
                          ** beyond zone_k standard errors somewhere */
  size_t max_points;      /* [4096] workspace capacity: longer profiles give
                          ** RW_ERANGE */
} rw_wear_opts;

/* Fill o with the defaults above.  NULL is a no-op. */
void rw_wear_opts_default(rw_wear_opts *o);

/* Flags of rw_rail_wear.flags: a figure that could not be computed (it is
** then NAN) or an area that is incomplete (it then covers only the parts
** with data and is a lower bound). */
enum {
  RW_WEAR_W1_MISSING = 1u << 0,   /* no measured surface on the centre line */
  RW_WEAR_W2_MISSING = 1u << 1,   /* profile does not reach the W2 height on
                                  ** the gauge face, or a gap there */
  RW_WEAR_W3_MISSING = 1u << 2,   /* no measured surface on the W3 line */
  RW_WEAR_GAUGE_GAP = 1u << 3,    /* part of the gauge-side region lacks data */
  RW_WEAR_FIELD_GAP = 1u << 4     /* part of the field-side region lacks data */
};

/* Wear figures of one rail profile (doc/wear.md). */
typedef struct rw_rail_wear {
  double w1_mm;          /* vertical wear on the centre line y = 0 */
  double w2_mm;          /* horizontal gauge-face wear at the W2 height */
  double w3_mm;          /* wear along the nominal normal at the 45-deg point */
  double area_gauge_mm2; /* material lost, centre line .. gauge bound */
  double area_field_mm2; /* material lost, field bound .. centre line */
  double area_total_mm2; /* gauge + field */
  double gain_gauge_mm2; /* material gained (outside the nominal), gauge side */
  double gain_field_mm2;
  double gain_total_mm2;
  double gap_gauge_mm;   /* nominal arc length of the gauge region without
                         ** measured data (0 when complete) */
  double gap_field_mm;
  double w2_height_mm;   /* z at which W2 was taken (nominal frame) */
  unsigned flags;        /* RW_WEAR_* */
  unsigned n_spikes;     /* points skipped as outliers */
  double noise_mm;       /* noise sigma normal to the surface estimated from
                         ** the profile's second differences (robust MAD) */
  int robust;            /* 1: the ROBUST estimators gave these figures */
} rw_rail_wear;

typedef struct rw_wear rw_wear;

/* Prepare the wear figures against a rail nominal: locates the bounding and
** W3 points (slope search on the exact nominal), samples the head, and
** records the curvature breaks.  nom must outlive the handle (it is not
** copied); opts NULL means the defaults.  Errors: RW_EINVAL (NULL argument,
** a wheel nominal, an option out of range), RW_ENOTFOUND (the nominal has
** no point of the requested slope), RW_ENOMEM. */
rw_status rw_wear_open(const rw_nominal *nom, const rw_wear_opts *opts,
                       rw_wear **out, rw_error *err);

/* Free the handle.  NULL is a no-op. */
void rw_wear_close(rw_wear *w);

/* Points a profile may have at most: the workspace's capacity
** (rw_wear_opts.max_points).  0 for NULL. */
size_t rw_wear_capacity(const rw_wear *w);

/* The nominal points the figures use (nominal frame, mm) and their arc
** lengths on the nominal: which = RW_NP_CROWN, RW_NP_SLOPE45 (the W3 point
** at w3_angle_deg), RW_NP_SLOPE70 (gauge bound), RW_NP_FIELD70 (field
** bound), RW_NP_GAUGE (nominal gauge-face point at the W2 height below the
** nominal top).  Either out pointer may be NULL.  Errors: RW_EINVAL,
** RW_ENOTFOUND for other points. */
rw_status rw_wear_point(const rw_wear *w, rw_named_point which, rw_pt2 *pt,
                        double *s_mm);

/* Wear figures of one aligned measured profile pts[0..n-1] (caller-owned,
** mm, nominal frame) with the estimators chosen by opts.est.  Allocates
** nothing (works in the handle's workspace: one handle per thread).
** Figures that cannot be computed are NAN with their flag set; that is not
** an error.  Errors: RW_EINVAL (NULL argument, n < 2), RW_ERANGE (a
** non-finite coordinate, n > opts.max_points). */
rw_status rw_wear_rail(rw_wear *w, const rw_pt2 *pts, size_t n,
                       rw_rail_wear *out, rw_error *err);

/* Same for an rw_profile. */
rw_status rw_wear_rail_profile(rw_wear *w, const rw_profile *p,
                               rw_rail_wear *out, rw_error *err);

/* Wheel flange measures (EN 15313 as used by MiniProf, REFERENCE sec. 4;
** doc/wear.md).  Wheel frame of railwear/common.h: y towards the flange,
** z up, origin on the rolling circle, which the frame puts 70 mm from the
** flange back (inner face at y = 70 mm); the flange points down. */
typedef struct rw_wheel_meas {
  double sh_mm;   /* flange height: tread datum (y = 0) to flange tip */
  double sd_mm;   /* flange thickness: inner face to flank, 10 mm above the
                  ** datum towards the tip */
  double qr_mm;   /* flank slope measure: horizontal distance from the Sd
                  ** point to the flank point 2 mm from the tip */
  double tip_y_mm, tip_z_mm; /* the flange tip found */
  unsigned flags; /* RW_WHEEL_* */
} rw_wheel_meas;

enum {
  RW_WHEEL_NO_DATUM = 1u << 0, /* no surface at y = 0: Sh, Sd, qR NAN */
  RW_WHEEL_NO_SD = 1u << 1,    /* no flank at the Sd height: Sd, qR NAN */
  RW_WHEEL_NO_QR = 1u << 2     /* no flank at the qR height: qR NAN */
};

/* Sh, Sd, qR of a wheel profile pts[0..n-1] (caller-owned, mm, wheel frame,
** any point order).  Allocates nothing.  Missing figures are NAN with their
** flag.  Errors: RW_EINVAL (NULL argument, n < 3), RW_ERANGE (non-finite
** coordinate). */
rw_status rw_wheel_measures(const rw_pt2 *pts, size_t n, rw_wheel_meas *out,
                            rw_error *err);

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_MEASURE_H */
