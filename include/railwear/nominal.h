/*
** railwear/nominal.h: nominal rail and wheel profiles generated from their
** geometric definition (EN 13674-1 rail heads, EN 13715 S1002 wheel), never
** from copied point lists.  Sources: doc/nominal.md.
**
** A nominal profile is an exact piecewise curve (lines, circular arcs and,
** for S1002, polynomials) together with a densely sampled rw_profile of it.
** Frames and orientation as in railwear/common.h and railwear/profile.h:
**   rails  - gauge-side-positive frame, origin at the crown top, z up,
**            uncanted (the 1:20 / 1:40 inclination is NOT applied);
**            ordered field side -> crown -> gauge side.
**   wheels - y towards the flange, z up, origin on the rolling circle
**            (70 mm from the flange back for S1002), ordered flange back ->
**            flange -> field-side tread.
**
** Ownership: rw_nominal_open allocates; rw_nominal_close frees (NULL is a
** no-op); pointers returned by the accessors live as long as the handle.
*/
#ifndef RAILWEAR_NOMINAL_H
#define RAILWEAR_NOMINAL_H

#include "railwear/common.h"
#include "railwear/profile.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rw_profile_type {
  RW_PTYPE_UNKNOWN = 0,
  RW_PTYPE_60E1,  /* UIC60 */
  RW_PTYPE_54E1,  /* UIC54 */
  RW_PTYPE_60E2,
  RW_PTYPE_49E1,
  RW_PTYPE_S1002, /* wheel */
  RW_PTYPE_COUNT
} rw_profile_type;

/* Name <-> type.  Names are "60E1", "54E1", "60E2", "49E1", "S1002"; the
** parser also takes "UIC60", "UIC54" and ignores case.  Unknown names give
** RW_PTYPE_UNKNOWN; rw_profile_type_name never returns NULL. */
rw_profile_type rw_profile_type_parse(const char *name);
const char *rw_profile_type_name(rw_profile_type t);

/* Non-zero for wheel types. */
int rw_profile_type_is_wheel(rw_profile_type t);

typedef struct rw_nominal rw_nominal;

/* Named points of a nominal profile. */
typedef enum rw_named_point {
  RW_NP_CROWN = 0,   /* rails: top of the crown (0, 0) */
  RW_NP_GAUGE,       /* rails: gauge-face point 14 mm below the top */
  RW_NP_SLOPE5,      /* rails: gauge-side point where the slope is 5 deg */
  RW_NP_SLOPE45,     /* rails: ... 45 deg */
  RW_NP_SLOPE70,     /* rails: ... 70 deg */
  RW_NP_FIELD5,      /* rails: field-side point where the slope is 5 deg */
  RW_NP_FIELD70,     /* rails: field-side point where the slope is 70 deg */
  RW_NP_CENTRE,      /* rails: centre of the crown arc (0, -R_crown); the line
                     ** through it and the crown is the rail centre line that
                     ** splits gauge-side from field-side worn area */
  RW_NP_TAPE,        /* wheels: rolling-circle point (0, 0) */
  RW_NP_FLANGE_TIP,  /* wheels: lowest point of the flange */
  RW_NP_COUNT
} rw_named_point;

/* Build the nominal profile of type t sampled every ds_mm of arc length
** (0 gives the default 0.05 mm).  Rails cover the whole head down to the
** under-head slope at least, and the web and foot where the definition is
** known.  Errors: RW_EINVAL (unknown type, ds_mm < 0), RW_ENOMEM. */
rw_status rw_nominal_open(rw_profile_type t, double ds_mm, rw_nominal **out,
                          rw_error *err);
/* Free a nominal and its sampled profile.  NULL is a no-op. */
void rw_nominal_close(rw_nominal *n);

/* The type the nominal was built for; RW_PTYPE_UNKNOWN for NULL. */
rw_profile_type rw_nominal_type(const rw_nominal *n);

/* The sampled polyline (owned by n). */
const rw_profile *rw_nominal_profile(const rw_nominal *n);

/* Exact evaluation at arc length s_mm along the definition (the same arc
** length as the sampled polyline to within the sampling error): point, unit
** tangent, unit left normal (out of the material) and signed curvature
** (1/mm, positive where the surface is convex, e.g. a rail crown).  Out
** pointers may be NULL.  s is clamped to the profile's range. */
void rw_nominal_eval(const rw_nominal *n, double s_mm, rw_pt2 *pt,
                     rw_pt2 *tangent, rw_pt2 *normal, double *curv_per_mm);

/* A named point: position (mm) and arc length (mm); pt or s_mm may be NULL.
** Errors: RW_EINVAL (NULL handle, bad `which`), RW_ENOTFOUND when the
** point does not exist for this profile type (e.g. RW_NP_GAUGE on a wheel). */
rw_status rw_nominal_point(const rw_nominal *n, rw_named_point which,
                           rw_pt2 *pt, double *s_mm, rw_error *err);

/* Head width (gauge-side y minus field-side y) at height z_mm (negative,
** below the crown).  Rails only; NAN outside the head. */
double rw_nominal_head_width_mm(const rw_nominal *n, double z_mm);


/* ---- Additions (nominal module owner) ---------------------------------- */

/* Notes on rw_nominal_open (nominal module owner): ds_mm must be 0 or in
** [0.001, 100] (RW_EINVAL otherwise).  Rails are CLOSED outlines: they start
** and end at the foot bottom centre (0, -H), so the shoelace area of the
** sampled polyline is the cross-section; use rw_nominal_head_range for the
** head surface only.  RW_NP_CENTRE is not on the profile: its s is NaN. */

/* Total arc length of the definition, mm (s runs from 0 to this). */
double rw_nominal_length_mm(const rw_nominal *n);

/* Rails: arc-length range of the head surface, from the lower end of the
** field-side corner fillet (start of the field-side under-head slope) over
** the crown to the lower end of the gauge-side corner fillet; *s_field_mm <
** *s_gauge_mm.  Either pointer may be NULL.  Errors: RW_EINVAL (NULL
** handle), RW_ENOTFOUND for wheels. */
rw_status rw_nominal_head_range(const rw_nominal *n, double *s_field_mm,
                                double *s_gauge_mm, rw_error *err);

/* One primitive of the exact definition chain, in walking order. */
typedef enum rw_nominal_segkind {
  RW_NSEG_LINE = 0,
  RW_NSEG_ARC,
  RW_NSEG_POLY /* S1002 polynomial sections: z = -F(S), y = -S */
} rw_nominal_segkind;

typedef struct rw_nominal_segment {
  rw_nominal_segkind kind;
  int side;            /* rails: -1 field side, +1 gauge side; wheels 0 */
  const char *label;   /* static string, e.g. "R13 head arc", "1:20 face" */
  double s0_mm;        /* arc length at the start */
  double len_mm;       /* exact length */
  rw_pt2 p0, p1;       /* start and end point */
  rw_pt2 t0, t1;       /* unit tangents (walking direction) at both ends */
  rw_pt2 centre;       /* arcs: centre; otherwise (0, 0) */
  double radius_mm;    /* arcs: radius; otherwise 0 */
  double curv0_per_mm; /* signed curvature at start / end (convex > 0) */
  double curv1_per_mm;
} rw_nominal_segment;

/* Number of primitives in the chain. */
size_t rw_nominal_segment_count(const rw_nominal *n);

/* Primitive i (0-based, walking order) copied into *out (caller-owned).
** Errors: RW_EINVAL (NULL), RW_ERANGE (i >= count). */
rw_status rw_nominal_segment_get(const rw_nominal *n, size_t i,
                                 rw_nominal_segment *out, rw_error *err);

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_NOMINAL_H */
