/* Synthetic measured rail profiles with known truth for the fit tests and
** the fit benchmark.  Independent of the fitter: points come from the exact
** nominal definition (rw_nominal_eval), a wear model with known depths, a
** known rigid transform, seeded Gaussian noise and seeded outliers. */
#ifndef RW_TEST_SYNTH_RAIL_H
#define RW_TEST_SYNTH_RAIL_H

#include <math.h>
#include <stdint.h>
#include <stddef.h>

#include "railwear/nominal.h"
#include "railwear/profile.h"

typedef struct srail_rng {
  uint64_t s;
} srail_rng;

/* xorshift64* (Vigna 2016): reproducible on every platform. */
static inline double srail_u01(srail_rng *r) {
  r->s ^= r->s >> 12;
  r->s ^= r->s << 25;
  r->s ^= r->s >> 27;
  return (double)((r->s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* standard normal, Box-Muller */
static inline double srail_gauss(srail_rng *r) {
  double u = srail_u01(r), v = srail_u01(r);
  if (u < 1e-300) u = 1e-300;
  return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

typedef struct srail_spec {
  double half_arc_mm;   /* measured arc length each side of the crown */
  size_t n;             /* number of points */
  double w1_mm;         /* crown wear: the top flattened at z = -w1 */
  double w2_mm;         /* gauge wear at the gauge point (see below) */
  double sigma_mm;      /* Gaussian noise per coordinate */
  double outlier_frac;  /* fraction of points displaced by 3..10 mm */
  rw_xform2 m;          /* NOMINAL -> MEASURED transform applied */
  uint64_t seed;
} srail_spec;

/* Gauge wear model: material beyond the line through (yG - w2, zG) leaning
** 20 degrees from the vertical (outwards going down) is removed; points
** beyond it move horizontally onto it.  With w2 = 3 mm the worn zone ends
** about 8 mm below the gauge point (z ~ -22 mm). */
static inline rw_pt2 srail_wear(const srail_spec *sp, rw_pt2 gauge, rw_pt2 p) {
  if (sp->w1_mm > 0 && p.z > -sp->w1_mm) p.z = -sp->w1_mm;
  if (sp->w2_mm > 0 && p.y > 0 && p.z > -40.0) {
    double ycut = gauge.y - sp->w2_mm + (gauge.z - p.z) * tan(20.0 * M_PI / 180.0);
    if (p.y > ycut) p.y = ycut;
  }
  return p;
}

/* Fill out[0..sp->n-1]; returns the number of outliers placed and marks
** them in is_outlier (may be NULL). */
static inline size_t srail_make(const rw_nominal *nom, const srail_spec *sp,
                                rw_pt2 *out, unsigned char *is_outlier) {
  srail_rng r = {sp->seed ? sp->seed : 88172645463325252ULL};
  double s_c;
  rw_pt2 crown, gauge;
  rw_nominal_point(nom, RW_NP_CROWN, &crown, &s_c, NULL);
  rw_nominal_point(nom, RW_NP_GAUGE, &gauge, NULL, NULL);
  size_t nout = 0;
  for (size_t i = 0; i < sp->n; i++) {
    double s = s_c - sp->half_arc_mm + 2.0 * sp->half_arc_mm * (double)i / (double)(sp->n - 1);
    rw_pt2 p;
    rw_nominal_eval(nom, s, &p, NULL, NULL, NULL);
    p = srail_wear(sp, gauge, p);
    p.y += sp->sigma_mm * srail_gauss(&r);
    p.z += sp->sigma_mm * srail_gauss(&r);
    int o = srail_u01(&r) < sp->outlier_frac;
    if (o) {
      double a = 2.0 * M_PI * srail_u01(&r), d = 3.0 + 7.0 * srail_u01(&r);
      p.y += d * cos(a);
      p.z += d * sin(a);
      nout++;
    }
    if (is_outlier) is_outlier[i] = (unsigned char)o;
    out[i] = rw_xform2_apply(sp->m, p);
  }
  return nout;
}

#endif
