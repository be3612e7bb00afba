/*
** nominal.c: nominal rail (EN 13674-1) and wheel (EN 13715 S1002) profiles
** generated from their geometric definition.
**
** Rails: the gauge-side half is built as an exact chain of tangent lines and
** circular arcs from the crown (0,0) down to the foot bottom (0,-H), then
** mirrored for the field side.  Radii, tangent positions, slopes and heights
** are those of EN 13674-1 as collected in REFERENCE.md section 2 and in the
** public EN 13674 geometry library (rohrbecka/EN13674); every centre and
** tangent point is DERIVED here from tangency (doc/nominal.md lists them).
**
** S1002: the piecewise F(S) definition of EN 13715 / REFERENCE.md section 3
** (DLR coefficient set).  Circle and line sections become exact arcs and
** lines; the two polynomial sections keep their polynomial and get an
** arc-length table (8-point Gauss-Legendre) so that evaluation by arc
** length is exact to ~1e-12 mm.
**
** Everything is allocated in rw_nominal_open; evaluation allocates nothing.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/nominal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ------------------------------------------------------------------------ */
/* small vector helpers                                                      */

static rw_pt2 v2(double y, double z) { return (rw_pt2){y, z}; }
static rw_pt2 vadd(rw_pt2 a, rw_pt2 b) { return v2(a.y + b.y, a.z + b.z); }
static rw_pt2 vsub(rw_pt2 a, rw_pt2 b) { return v2(a.y - b.y, a.z - b.z); }
static rw_pt2 vmul(rw_pt2 a, double k) { return v2(a.y * k, a.z * k); }
static double vdot(rw_pt2 a, rw_pt2 b) { return a.y * b.y + a.z * b.z; }
static double vcross(rw_pt2 a, rw_pt2 b) { return a.y * b.z - a.z * b.y; }
static double vlen(rw_pt2 a) { return hypot(a.y, a.z); }
static rw_pt2 vunit(rw_pt2 a) { return vmul(a, 1.0 / vlen(a)); }
/* Left normal of a walking direction: out of the material (air side). */
static rw_pt2 vleft(rw_pt2 d) { return v2(-d.z, d.y); }
static rw_pt2 vmirror(rw_pt2 a) { return v2(0.0 - a.y, a.z); } /* no -0 */

/* ------------------------------------------------------------------------ */
/* primitives                                                                */

enum { PR_LINE = RW_NSEG_LINE, PR_ARC = RW_NSEG_ARC, PR_POLY = RW_NSEG_POLY };

#define RW__POLY_MAXDEG 8
#define RW__MAXPRIM 64

typedef struct rw__prim {
  int kind;
  int side;
  const char *label;
  double s0, len;
  /* line: p0 + u d */
  rw_pt2 p0, d;
  /* arc: c + r (cos a, sin a), a = a0 + sense u / r; sense +1 is counter-
  ** clockwise (concave for a right-hand-material chain), -1 clockwise */
  rw_pt2 c;
  double r, a0;
  int sense;
  /* poly: point (-S, -F(S)), F(S) = sum cf[k] S^k, S from u0 to u1 */
  double cf[RW__POLY_MAXDEG + 1];
  int deg;
  double u0, u1;
  size_t tab0, ntab; /* nodes tab_u/tab_s[tab0 .. tab0+ntab-1] */
} rw__prim;

struct rw_nominal {
  rw_profile_type type;
  rw__prim prim[RW__MAXPRIM];
  size_t nprim;
  double *tab_u, *tab_s; /* polynomial arc-length tables (owned) */
  size_t ntab;
  double length;
  rw_profile *prof;
  rw_pt2 np[RW_NP_COUNT];
  double np_s[RW_NP_COUNT];
  unsigned np_have; /* bit i set when named point i exists */
  double s_crown, s_head0, s_head1, s_face_g0, s_face_f1;
  double crown_r;
};

static rw__prim mk_line(rw_pt2 a, rw_pt2 b, const char *label) {
  rw__prim p;
  memset(&p, 0, sizeof p);
  p.kind = PR_LINE;
  p.label = label;
  p.p0 = a;
  p.len = vlen(vsub(b, a));
  p.d = p.len > 0 ? vmul(vsub(b, a), 1.0 / p.len) : v2(1, 0);
  return p;
}

/* Arc around c of radius r from a to b (both on the circle) turning in the
** given sense (+1 ccw, -1 cw); sweeps less than a full turn. */
static rw__prim mk_arc(rw_pt2 c, double r, rw_pt2 a, rw_pt2 b, int sense,
                       const char *label) {
  rw__prim p;
  memset(&p, 0, sizeof p);
  p.kind = PR_ARC;
  p.label = label;
  p.c = c;
  p.r = r;
  p.sense = sense;
  p.a0 = atan2(a.z - c.z, a.y - c.y);
  double a1 = atan2(b.z - c.z, b.y - c.y);
  double sw = (a1 - p.a0) * sense;
  while (sw < 0) sw += 2 * M_PI;
  while (sw >= 2 * M_PI) sw -= 2 * M_PI;
  p.len = r * sw;
  p.p0 = a;
  return p;
}

static double poly_F(const rw__prim *p, double S, double *d1, double *d2) {
  double f = 0, f1 = 0, f2 = 0;
  for (int k = p->deg; k >= 0; k--) {
    f2 = f2 * S + 2 * f1;
    f1 = f1 * S + f;
    f = f * S + p->cf[k];
  }
  if (d1) *d1 = f1;
  if (d2) *d2 = f2;
  return f;
}

static double poly_speed(const rw__prim *p, double S) {
  double f1;
  poly_F(p, S, &f1, NULL);
  return sqrt(1.0 + f1 * f1);
}

/* 8-point Gauss-Legendre on [a, b] of the speed |dP/dS|. */
static double poly_arclen(const rw__prim *p, double a, double b) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290,
                              0.7966664774136267, 0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873,
                              0.2223810344533745, 0.1012285362903763};
  double m = 0.5 * (a + b), h = 0.5 * (b - a), sum = 0;
  for (int i = 0; i < 4; i++)
    sum += w[i] * (poly_speed(p, m - h * x[i]) + poly_speed(p, m + h * x[i]));
  return sum * h;
}

/* S of a polynomial primitive at local arc length u (0..len). */
static double poly_S_at(const rw_nominal *n, const rw__prim *p, double u) {
  const double *tu = n->tab_u + p->tab0, *ts = n->tab_s + p->tab0;
  size_t lo = 0, hi = p->ntab - 1;
  if (u <= 0) return tu[0];
  if (u >= ts[hi]) return tu[hi];
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (ts[mid] <= u) lo = mid; else hi = mid;
  }
  double a = tu[lo], b = tu[hi], target = u - ts[lo];
  double S = a + (b - a) * target / (ts[hi] - ts[lo]);
  for (int it = 0; it < 8; it++) {
    double g = poly_arclen(p, a, S) - target;
    if (fabs(g) < 1e-14) break;
    S -= g / poly_speed(p, S);
    if (S < a) S = a;
    if (S > b) S = b;
  }
  return S;
}

/* Point, tangent and signed curvature (convex > 0) at local u of p. */
static void prim_eval(const rw_nominal *n, const rw__prim *p, double u,
                      rw_pt2 *pt, rw_pt2 *t, double *k) {
  if (u < 0) u = 0;
  if (u > p->len) u = p->len;
  switch (p->kind) {
  case PR_LINE:
    *pt = vadd(p->p0, vmul(p->d, u));
    *t = p->d;
    *k = 0;
    break;
  case PR_ARC: {
    double a = p->a0 + p->sense * u / p->r;
    *pt = v2(p->c.y + p->r * cos(a), p->c.z + p->r * sin(a));
    *t = v2(-p->sense * sin(a), p->sense * cos(a));
    /* material on the right: a clockwise (sense -1) arc is convex */
    *k = -p->sense / p->r;
    break;
  }
  default: {
    double S = poly_S_at(n, p, u), f1, f2;
    double F = poly_F(p, S, &f1, &f2);
    double sp = sqrt(1.0 + f1 * f1);
    *pt = v2(-S, -F);
    *t = v2(-1.0 / sp, -f1 / sp);
    /* curve (y, z) = (-S, -F(S)) walked with increasing S: the
    ** counter-clockwise curvature is F''/sp^3, convex is its negative */
    *k = -f2 / (sp * sp * sp);
    break;
  }
  }
}

/* ------------------------------------------------------------------------ */
/* construction helpers (all geometry derived from tangency)                 */

/* Intersection of the lines p + t d and q + s e. */
static rw_pt2 line_meet(rw_pt2 p, rw_pt2 d, rw_pt2 q, rw_pt2 e) {
  double den = vcross(d, e);
  double t = vcross(vsub(q, p), e) / den;
  return vadd(p, vmul(d, t));
}

/* Foot of c on the line p + t d (d unit). */
static rw_pt2 line_foot(rw_pt2 p, rw_pt2 d, rw_pt2 c) {
  return vadd(p, vmul(d, vdot(vsub(c, p), d)));
}

/* Fillet of radius r between line 1 (p1, d1), walked first, and line 2
** (p2, d2).  sense -1: convex fillet (centre on the material side), +1
** concave.  Gives the centre and the two tangent points. */
static void fillet_ll(rw_pt2 p1, rw_pt2 d1, rw_pt2 p2, rw_pt2 d2, double r,
                      int sense, rw_pt2 *c, rw_pt2 *t1, rw_pt2 *t2) {
  rw_pt2 o1 = vadd(p1, vmul(vleft(d1), sense * r));
  rw_pt2 o2 = vadd(p2, vmul(vleft(d2), sense * r));
  *c = line_meet(o1, d1, o2, d2);
  *t1 = line_foot(p1, d1, *c);
  *t2 = line_foot(p2, d2, *c);
}

/* Sweep (in the given sense) from a to b around c, in [0, 2 pi). */
static double sweep(rw_pt2 c, rw_pt2 a, rw_pt2 b, int sense) {
  double s = (atan2(b.z - c.z, b.y - c.y) - atan2(a.z - c.z, a.y - c.y)) * sense;
  while (s < 0) s += 2 * M_PI;
  while (s >= 2 * M_PI) s -= 2 * M_PI;
  return s;
}

/* Fillet of radius r (same sense as the circle, inside it) between a line
** (p, d) and the circle (c0, R0).  line_first: the line is walked before the
** circle.  Of the two solutions the one with the smaller fillet sweep is
** the smooth one.  Gives the fillet centre, the tangent point on the line
** and the one on the circle. */
static void fillet_lc(rw_pt2 p, rw_pt2 d, rw_pt2 c0, double R0, double r,
                      int sense, int line_first, rw_pt2 *c, rw_pt2 *tl,
                      rw_pt2 *tc) {
  rw_pt2 o = vadd(p, vmul(vleft(d), sense * r));
  double Rp = R0 - r;
  /* |o + t d - c0| = Rp */
  rw_pt2 w = vsub(o, c0);
  double b = vdot(w, d), cc = vdot(w, w) - Rp * Rp;
  double disc = sqrt(fmax(0.0, b * b - cc));
  double best = 1e300;
  for (int k = -1; k <= 1; k += 2) {
    double t = -b + k * disc;
    rw_pt2 cf = vadd(o, vmul(d, t));
    rw_pt2 a = line_foot(p, d, cf);
    rw_pt2 e = vadd(c0, vmul(vunit(vsub(cf, c0)), R0));
    double sw = line_first ? sweep(cf, a, e, sense) : sweep(cf, e, a, sense);
    if (sw < best) {
      best = sw;
      *c = cf;
      *tl = a;
      *tc = e;
    }
  }
}

/* Internal tangent point of two same-sense circles (small inside big). */
static rw_pt2 tangent_cc(rw_pt2 cbig, double Rbig, rw_pt2 csmall) {
  return vadd(cbig, vmul(vunit(vsub(csmall, cbig)), Rbig));
}

/* ------------------------------------------------------------------------ */
/* rail definitions (EN 13674-1; REFERENCE.md section 2; doc/nominal.md)     */

typedef struct rw__webel {
  int is_line;   /* 1: vertical web line y = w */
  double r;      /* arc radius (concave) */
  rw_pt2 c;      /* arc centre */
  double w;      /* web half thickness for the line */
} rw__webel;

typedef struct rw__raildef {
  int narc;
  double R[4];       /* head arcs from the crown outwards */
  double X[3];       /* tangent y between arc i and i+1 */
  double face;       /* side face inclination 1:face (dy/dz = 1/face) */
  double r_corner;   /* convex fillet side face -> under-head */
  double uh;         /* under-head slope 1:uh */
  double uh_z0;      /* under-head line meets the centre line at z = uh_z0 */
  double r_uh;       /* concave fillet under-head -> web */
  int nweb;
  rw__webel web[6];
  double r_foot0;    /* concave fillet web -> foot slope 1 */
  double fs1, fz1;   /* foot slope 1: 1:fs1 through (0, fz1) */
  double r_foot1;    /* concave fillet foot slope 1 -> foot slope 2 */
  double fs2;        /* foot slope 2: 1:fs2 through (B/2, -H + t_edge) */
  double half_b, t_edge, H;
  double r_edge_top, r_edge_bot; /* convex fillets at the foot edge */
} rw__raildef;

/* Centre of a concave arc of radius r with centre height zc, internally
** tangent to the concave circle (cbig, Rbig), on the web side. */
static rw_pt2 centre_tangent_to(rw_pt2 cbig, double Rbig, double r, double zc) {
  double dz = zc - cbig.z;
  return v2(cbig.y - sqrt((Rbig - r) * (Rbig - r) - dz * dz), zc);
}

/* Dimensions per profile.  Head arcs, tangent y, side-face inclination,
** under-head slope and its centre-line height, heights and widths: EN 13674-1
** (REFERENCE.md section 2).  Fillet radii, web arcs and foot slopes: the
** EN 13674-1 drawings as encoded in rohrbecka/EN13674 (doc/nominal.md);
** checked through the British Steel catalogue's area and moments. */
static int rail_def(rw_profile_type t, rw__raildef *d) {
  memset(d, 0, sizeof *d);
  switch (t) {
  case RW_PTYPE_60E1:
  case RW_PTYPE_60E2: {
    if (t == RW_PTYPE_60E1) {
      d->narc = 3;
      d->R[0] = 300; d->R[1] = 80; d->R[2] = 13;
      d->X[0] = 20.456 / 2; d->X[1] = 52.053 / 2;
    } else {
      d->narc = 4;
      d->R[0] = 200; d->R[1] = 70; d->R[2] = 16; d->R[3] = 8;
      d->X[0] = 23.778 / 2; d->X[1] = 48.913 / 2; d->X[2] = 70.774 / 2;
    }
    d->face = 20; d->r_corner = 3; d->uh = 2.75; d->uh_z0 = -51; d->r_uh = 7;
    /* web: R35 / R120 / straight 16.5 / R120 / R35, heights from the foot
    ** bottom: 31.5 + 28.75 (lower tangent), +32 (upper), R35 centres 19.5
    ** beyond the R120 tangent heights */
    double H = 172, zlo = -H + 31.5 + 28.75, zhi = zlo + 32, w = 8.25;
    rw_pt2 cu = v2(w + 120, zhi), cl = v2(w + 120, zlo);
    d->nweb = 5;
    d->web[0] = (rw__webel){0, 35, centre_tangent_to(cu, 120, 35, zhi + 19.5), 0};
    d->web[1] = (rw__webel){0, 120, cu, 0};
    d->web[2] = (rw__webel){1, 0, v2(0, 0), w};
    d->web[3] = (rw__webel){0, 120, cl, 0};
    d->web[4] = (rw__webel){0, 35, centre_tangent_to(cl, 120, 35, zlo - 19.5), 0};
    d->r_foot0 = 7; d->fs1 = 2.75; d->fz1 = -H + 31.5; d->r_foot1 = 40;
    d->fs2 = 14; d->half_b = 75; d->t_edge = 11.5; d->H = H;
    d->r_edge_top = 4; d->r_edge_bot = 2;
    return 1;
  }
  case RW_PTYPE_54E1: {
    d->narc = 3;
    d->R[0] = 300; d->R[1] = 80; d->R[2] = 13;
    d->X[0] = 20.024 / 2; d->X[1] = 49.727 / 2;
    d->face = 20; d->r_corner = 3; d->uh = 2.75; d->uh_z0 = -49.4; d->r_uh = 8;
    double H = 159;
    rw_pt2 cw = v2(516, -H + 76.2); /* R508 web arc: web 16.0 at z = -82.8 */
    d->nweb = 2;
    d->web[0] = (rw__webel){0, 22, centre_tangent_to(cw, 508, 22, -H + 76.2 + 25.4), 0};
    d->web[1] = (rw__webel){0, 508, cw, 0};
    d->r_foot0 = 16; d->fs1 = 2.75; d->fz1 = -H + 30.2; d->r_foot1 = 20;
    d->fs2 = 10; d->half_b = 70; d->t_edge = 11; d->H = H;
    d->r_edge_top = 3; d->r_edge_bot = 2;
    return 1;
  }
  case RW_PTYPE_49E1: {
    d->narc = 3;
    d->R[0] = 300; d->R[1] = 80; d->R[2] = 13;
    d->X[0] = 15.267 / 2; d->X[1] = 46.835 / 2;
    d->face = 17.2; d->r_corner = 2; d->uh = 3; d->uh_z0 = -51.5; d->r_uh = 7;
    double H = 149, w = 7;
    d->nweb = 3;
    d->web[0] = (rw__webel){0, 80, v2(w + 80, -67), 0};
    d->web[1] = (rw__webel){1, 0, v2(0, 0), w};
    d->web[2] = (rw__webel){0, 120, v2(w + 120, -97), 0};
    d->r_foot0 = 7; d->fs1 = 3; d->fz1 = -121.5; d->r_foot1 = 40;
    d->fs2 = 7.81; d->half_b = 62.5; d->t_edge = 10.5; d->H = H;
    d->r_edge_top = 3; d->r_edge_bot = 1.5;
    return 1;
  }
  default:
    return 0;
  }
}

static const char *const head_label_300[3] = {"R300 crown arc", "R80 head arc",
                                              "R13 corner arc"};
static const char *const head_label_200[4] = {"R200 crown arc", "R70 head arc",
                                              "R16 corner arc", "R8 corner arc"};

/* Build the gauge-side half from (0,0) to (0,-H).  Returns the number of
** primitives written to h (at most cap); *i_corner_end is the index of the
** last primitive of the head (the convex corner fillet) and *i_face the
** index of the side-face line. */
static size_t rail_half(const rw__raildef *d, rw__prim *h, size_t cap,
                        size_t *i_corner_end, size_t *i_face) {
  size_t n = 0;
  (void)cap;
  /* head arcs: crown centre (0,-R0); each next centre lies on the radius
  ** through the tangent point (internal tangency). */
  rw_pt2 c = v2(0, -d->R[0]), a = v2(0, 0);
  for (int i = 0; i < d->narc; i++) {
    rw_pt2 b;
    rw_pt2 cn = c;
    if (i < d->narc - 1) {
      double y = d->X[i];
      b = v2(y, c.z + sqrt(d->R[i] * d->R[i] - (y - c.y) * (y - c.y)));
      cn = vadd(b, vmul(vsub(c, b), d->R[i + 1] / d->R[i]));
    } else {
      /* last arc ends where its tangent is the side face direction */
      rw_pt2 df = vunit(v2(1, -d->face));
      b = vadd(c, vmul(vleft(df), d->R[i]));
    }
    h[n++] = mk_arc(c, d->R[i], a, b, -1,
                    d->narc == 3 ? head_label_300[i] : head_label_200[i]);
    a = b;
    c = cn;
  }
  /* side face (1:face) -> convex corner fillet -> under-head line */
  rw_pt2 df = vunit(v2(1, -d->face));
  rw_pt2 duh = vunit(v2(-d->uh, -1)), puh = v2(0, d->uh_z0);
  rw_pt2 cf, t1, t2;
  fillet_ll(a, df, puh, duh, d->r_corner, -1, &cf, &t1, &t2);
  *i_face = n;
  h[n++] = mk_line(a, t1, "side face");
  h[n++] = mk_arc(cf, d->r_corner, t1, t2, -1, "head corner fillet");
  *i_corner_end = n - 1;
  a = t2;
  /* under-head line -> concave fillet -> first web element */
  const rw__webel *w0 = &d->web[0];
  rw_pt2 tl, tc;
  fillet_lc(puh, duh, w0->c, w0->r, d->r_uh, +1, 1, &cf, &tl, &tc);
  h[n++] = mk_line(a, tl, "under-head slope");
  h[n++] = mk_arc(cf, d->r_uh, tl, tc, +1, "head-web fillet");
  a = tc;
  /* web elements, each tangent to the next */
  for (int i = 0; i < d->nweb; i++) {
    const rw__webel *e = &d->web[i];
    if (e->is_line) {
      /* vertical line y = w between the neighbouring arcs' tangent points
      ** (an arc of centre (w + R, zc) touches it at (w, zc)) */
      const rw__webel *nx = &d->web[i + 1];
      rw_pt2 b = v2(e->w, nx->c.z);
      h[n++] = mk_line(a, b, "web");
      a = b;
      continue;
    }
    if (i == d->nweb - 1) break; /* last arc: ends at the foot fillet */
    const rw__webel *nx = &d->web[i + 1];
    rw_pt2 b;
    if (nx->is_line)
      b = v2(nx->w, e->c.z);
    else if (nx->r > e->r)
      b = tangent_cc(nx->c, nx->r, e->c);
    else
      b = tangent_cc(e->c, e->r, nx->c);
    h[n++] = mk_arc(e->c, e->r, a, b, +1, "web arc");
    a = b;
  }
  /* last web arc -> concave fillet -> foot slope 1 */
  const rw__webel *wl = &d->web[d->nweb - 1];
  rw_pt2 dfs1 = vunit(v2(d->fs1, -1)), pfs1 = v2(0, d->fz1);
  fillet_lc(pfs1, dfs1, wl->c, wl->r, d->r_foot0, +1, 0, &cf, &tl, &tc);
  h[n++] = mk_arc(wl->c, wl->r, a, tc, +1, "web arc");
  h[n++] = mk_arc(cf, d->r_foot0, tc, tl, +1, "web-foot fillet");
  a = tl;
  /* foot slope 1 -> concave fillet -> foot slope 2 */
  rw_pt2 dfs2 = vunit(v2(d->fs2, -1)), pfs2 = v2(d->half_b, -d->H + d->t_edge);
  fillet_ll(pfs1, dfs1, pfs2, dfs2, d->r_foot1, +1, &cf, &t1, &t2);
  h[n++] = mk_line(a, t1, "foot slope");
  h[n++] = mk_arc(cf, d->r_foot1, t1, t2, +1, "foot fillet");
  a = t2;
  /* foot slope 2 -> convex fillet -> vertical foot edge */
  rw_pt2 dv = v2(0, -1), pv = v2(d->half_b, 0);
  fillet_ll(pfs2, dfs2, pv, dv, d->r_edge_top, -1, &cf, &t1, &t2);
  h[n++] = mk_line(a, t1, "foot top");
  h[n++] = mk_arc(cf, d->r_edge_top, t1, t2, -1, "foot edge fillet");
  a = t2;
  /* vertical edge -> convex fillet -> foot bottom */
  rw_pt2 db = v2(-1, 0), pb = v2(0, -d->H);
  fillet_ll(pv, dv, pb, db, d->r_edge_bot, -1, &cf, &t1, &t2);
  h[n++] = mk_line(a, t1, "foot edge");
  h[n++] = mk_arc(cf, d->r_edge_bot, t1, t2, -1, "foot bottom fillet");
  h[n++] = mk_line(t2, pb, "foot bottom");
  return n;
}

/* End point of a primitive. */
static rw_pt2 prim_end(const rw_nominal *n, const rw__prim *p) {
  rw_pt2 pt, t;
  double k;
  prim_eval(n, p, p->len, &pt, &t, &k);
  return pt;
}

/* Mirrored and reversed copy (field side from the gauge side). */
static rw__prim prim_mirror_rev(const rw__prim *p) {
  rw__prim q = *p;
  q.side = -1;
  if (p->kind == PR_LINE) {
    rw_pt2 e = vadd(p->p0, vmul(p->d, p->len));
    q.p0 = vmirror(e);
    q.d = v2(p->d.y, -p->d.z); /* mirror(-d) */
  } else { /* arc */
    double a_end = p->a0 + p->sense * p->len / p->r;
    q.c = vmirror(p->c);
    q.a0 = M_PI - a_end;
    q.p0 = v2(q.c.y + q.r * cos(q.a0), q.c.z + q.r * sin(q.a0));
  }
  return q;
}

/* ------------------------------------------------------------------------ */
/* S1002 (EN 13715; REFERENCE.md section 3, DLR coefficient set)             */

static const double s1002_b[9] = {0.0,           -3.358537058e-2, 1.565681624e-3,
                                  -2.810427944e-5, 5.844240864e-8, -1.562379023e-8,
                                  5.309217349e-15, -5.957839843e-12, 2.646656573e-13};
static const double s1002_c[8] = {4.320221063e3, 1.038384026e3, 1.065501873e2,
                                  6.051367875,   2.054332446e-1, 4.169739389e-3,
                                  4.687195829e-5, 2.252755540e-7};
/* section boundaries in S */
#define S1002_SA 60.0
#define S1002_SAB 32.15796
#define S1002_SBC (-26.0)
#define S1002_SCD (-35.0)
#define S1002_SDE (-38.426669071)
#define S1002_SEF (-39.764473993)
#define S1002_SFG (-49.662510381)
#define S1002_SGH (-62.764705882)
#define S1002_SH (-70.0)
#define S1002_BACK_MM 10.0 /* height of the flange back face kept above the
                           ** end of arc H (doc/nominal.md) */

static double s1002_circ_F(double S, double F0, double R, double S0, int up) {
  double q = R * R - (S + S0) * (S + S0);
  return F0 + up * sqrt(q > 0 ? q : 0);
}

/* Point (y, z) = (-S, -F) of the circle sections. */
static rw_pt2 s1002_pt(double S, double F) { return v2(-S, -F); }

static size_t s1002_build(rw__prim *h, rw__prim *polyB, rw__prim *polyC) {
  size_t n = 0;
  /* H: F = 9.519259302 + sqrt(20.5^2 - (S + 49.5)^2) */
  double FH0 = s1002_circ_F(S1002_SH, 9.519259302, 20.5, 49.5, 1);
  rw_pt2 pH0 = s1002_pt(S1002_SH, FH0);
  h[n++] = mk_line(v2(pH0.y, pH0.z + S1002_BACK_MM), pH0, "flange back face");
  double FGH = s1002_circ_F(S1002_SGH, 9.519259302, 20.5, 49.5, 1);
  h[n++] = mk_arc(v2(49.5, -9.519259302), 20.5, pH0, s1002_pt(S1002_SGH, FGH), -1,
                  "H flange back arc R20.5");
  /* G: F = 16 + sqrt(12^2 - (S + 55)^2) */
  double FG0 = s1002_circ_F(S1002_SGH, 16, 12, 55, 1);
  double FG1 = s1002_circ_F(S1002_SFG, 16, 12, 55, 1);
  h[n++] = mk_arc(v2(55, -16), 12, s1002_pt(S1002_SGH, FG0), s1002_pt(S1002_SFG, FG1),
                  -1, "G flange tip arc R12");
  /* F: F = 8.834924130 + sqrt(20^2 - (S + 58.558326413)^2) */
  double FF0 = s1002_circ_F(S1002_SFG, 8.834924130, 20, 58.558326413, 1);
  double FF1 = s1002_circ_F(S1002_SEF, 8.834924130, 20, 58.558326413, 1);
  h[n++] = mk_arc(v2(58.558326413, -8.834924130), 20, s1002_pt(S1002_SFG, FF0),
                  s1002_pt(S1002_SEF, FF1), -1, "F flank arc R20");
  /* E: F = -93.576667419 - 2.747477419 S */
  h[n++] = mk_line(s1002_pt(S1002_SEF, -93.576667419 - 2.747477419 * S1002_SEF),
                   s1002_pt(S1002_SDE, -93.576667419 - 2.747477419 * S1002_SDE),
                   "E flank line");
  /* D: F = 16.446 - sqrt(13^2 - (S + 26.210665)^2) (concave) */
  double FD0 = s1002_circ_F(S1002_SDE, 16.446, 13, 26.210665, -1);
  double FD1 = s1002_circ_F(S1002_SCD, 16.446, 13, 26.210665, -1);
  h[n++] = mk_arc(v2(26.210665, -16.446), 13, s1002_pt(S1002_SDE, FD0),
                  s1002_pt(S1002_SCD, FD1), +1, "D flange root arc R13");
  /* C: F = -(c0 + c1 S + ... + c7 S^7) */
  rw__prim p;
  memset(&p, 0, sizeof p);
  p.kind = PR_POLY;
  p.label = "C flange root polynomial";
  p.deg = 7;
  for (int k = 0; k < 8; k++) p.cf[k] = -s1002_c[k];
  p.u0 = S1002_SCD;
  p.u1 = S1002_SBC;
  *polyC = p;
  h[n++] = p;
  /* B: tread polynomial of degree 8 */
  memset(&p, 0, sizeof p);
  p.kind = PR_POLY;
  p.label = "B tread polynomial";
  p.deg = 8;
  for (int k = 0; k < 9; k++) p.cf[k] = s1002_b[k];
  p.u0 = S1002_SBC;
  p.u1 = S1002_SAB;
  *polyB = p;
  h[n++] = p;
  /* A: F = 1.364323640 - 0.066666667 S (field-side tread, 1:15) */
  h[n++] = mk_line(s1002_pt(S1002_SAB, 1.364323640 - 0.066666667 * S1002_SAB),
                   s1002_pt(S1002_SA, 1.364323640 - 0.066666667 * S1002_SA),
                   "A field-side tread line");
  return n;
}

/* ------------------------------------------------------------------------ */
/* names                                                                     */

static const char *const type_names[RW_PTYPE_COUNT] = {"unknown", "60E1", "54E1",
                                                       "60E2", "49E1", "S1002"};

static int ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++) {
    int x = (unsigned char)*a, y = (unsigned char)*b;
    if (x >= 'a' && x <= 'z') x -= 32;
    if (y >= 'a' && y <= 'z') y -= 32;
    if (x != y) return 0;
  }
  return *a == *b;
}

rw_profile_type rw_profile_type_parse(const char *name) {
  if (!name) return RW_PTYPE_UNKNOWN;
  for (int t = 1; t < RW_PTYPE_COUNT; t++)
    if (ieq(name, type_names[t])) return (rw_profile_type)t;
  if (ieq(name, "UIC60")) return RW_PTYPE_60E1;
  if (ieq(name, "UIC54")) return RW_PTYPE_54E1;
  return RW_PTYPE_UNKNOWN;
}

const char *rw_profile_type_name(rw_profile_type t) {
  if ((int)t <= 0 || t >= RW_PTYPE_COUNT) return type_names[0];
  return type_names[t];
}

int rw_profile_type_is_wheel(rw_profile_type t) { return t == RW_PTYPE_S1002; }

/* ------------------------------------------------------------------------ */
/* evaluation                                                                */

static size_t prim_find(const rw_nominal *n, double s) {
  size_t lo = 0, hi = n->nprim;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (n->prim[mid].s0 <= s) lo = mid; else hi = mid;
  }
  return lo;
}

void rw_nominal_eval(const rw_nominal *n, double s_mm, rw_pt2 *pt,
                     rw_pt2 *tangent, rw_pt2 *normal, double *curv_per_mm) {
  if (!n) return;
  if (!(s_mm > 0)) s_mm = 0; /* also NaN */
  if (s_mm > n->length) s_mm = n->length;
  const rw__prim *p = &n->prim[prim_find(n, s_mm)];
  rw_pt2 q, t;
  double k;
  prim_eval(n, p, s_mm - p->s0, &q, &t, &k);
  if (pt) *pt = q;
  if (tangent) *tangent = t;
  if (normal) *normal = vleft(t);
  if (curv_per_mm) *curv_per_mm = k;
}

static rw_pt2 eval_pt(const rw_nominal *n, double s) {
  rw_pt2 p;
  rw_nominal_eval(n, s, &p, NULL, NULL, NULL);
  return p;
}

/* Bisection for f(s) = 0 on [a, b] where f(a) and f(b) differ in sign. */
typedef double (*rw__sfun)(const rw_nominal *n, double s, double arg);

static double bisect(const rw_nominal *n, rw__sfun f, double arg, double a,
                     double b) {
  double fa = f(n, a, arg);
  for (int it = 0; it < 200 && b - a > 1e-13; it++) {
    double m = 0.5 * (a + b), fm = f(n, m, arg);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

static double f_z(const rw_nominal *n, double s, double z) {
  return eval_pt(n, s).z - z;
}

/* Slope angle of the tangent against +y folded into (-pi/2, pi/2]. */
static double slope_of(rw_pt2 t) {
  double a = atan2(t.z, t.y);
  if (a > M_PI / 2) a -= M_PI;
  if (a <= -M_PI / 2) a += M_PI;
  return a;
}

static double f_slope(const rw_nominal *n, double s, double target) {
  rw_pt2 t;
  rw_nominal_eval(n, s, NULL, &t, NULL, NULL);
  return slope_of(t) - target;
}

/* ------------------------------------------------------------------------ */
/* open / close                                                              */

static void set_np(rw_nominal *n, rw_named_point w, double s) {
  n->np_s[w] = s;
  n->np[w] = eval_pt(n, s);
  n->np[w].y += 0.0; /* no negative zero in printouts */
  n->np[w].z += 0.0;
  n->np_have |= 1u << w;
}

rw_status rw_nominal_open(rw_profile_type t, double ds_mm, rw_nominal **out,
                          rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_nominal_open: out is NULL");
  *out = NULL;
  if ((int)t <= 0 || t >= RW_PTYPE_COUNT)
    return rw_seterr(err, RW_EINVAL, "rw_nominal_open: unknown profile type %d",
                     (int)t);
  if (!(ds_mm >= 0) || ds_mm > 100 || (ds_mm > 0 && ds_mm < 0.001))
    return rw_seterr(err, RW_EINVAL, "rw_nominal_open: sampling step ds %g mm "
                     "outside 0 (default) or [0.001, 100]", ds_mm);
  if (ds_mm == 0) ds_mm = 0.05;

  rw_nominal *n = calloc(1, sizeof *n);
  if (!n) return rw_seterr(err, RW_ENOMEM, "rw_nominal_open: out of memory");
  n->type = t;

  if (t == RW_PTYPE_S1002) {
    rw__prim pb, pc;
    n->nprim = s1002_build(n->prim, &pb, &pc);
    /* arc-length tables of the two polynomial sections */
    size_t need = 0;
    for (size_t i = 0; i < n->nprim; i++)
      if (n->prim[i].kind == PR_POLY)
        need += (size_t)ceil((n->prim[i].u1 - n->prim[i].u0) / 0.25) + 1;
    n->tab_u = malloc(need * sizeof *n->tab_u);
    n->tab_s = malloc(need * sizeof *n->tab_s);
    if (!n->tab_u || !n->tab_s) {
      rw_nominal_close(n);
      return rw_seterr(err, RW_ENOMEM, "rw_nominal_open: out of memory");
    }
    size_t k = 0;
    for (size_t i = 0; i < n->nprim; i++) {
      rw__prim *p = &n->prim[i];
      if (p->kind != PR_POLY) continue;
      size_t m = (size_t)ceil((p->u1 - p->u0) / 0.25);
      p->tab0 = k;
      p->ntab = m + 1;
      double acc = 0;
      for (size_t j = 0; j <= m; j++) {
        double u = p->u0 + (p->u1 - p->u0) * (double)j / (double)m;
        if (j > 0) acc += poly_arclen(p, n->tab_u[k - 1], u);
        n->tab_u[k] = u;
        n->tab_s[k] = acc;
        k++;
      }
      p->len = acc;
      double F = poly_F(p, p->u0, NULL, NULL);
      p->p0 = v2(-p->u0, -F);
    }
    n->ntab = k;
  } else {
    rw__raildef d;
    rail_def(t, &d);
    rw__prim half[RW__MAXPRIM / 2];
    size_t ice, iface;
    size_t nh = rail_half(&d, half, RW__MAXPRIM / 2, &ice, &iface);
    for (size_t i = 0; i < nh; i++) {
      n->prim[i] = prim_mirror_rev(&half[nh - 1 - i]);
    }
    for (size_t i = 0; i < nh; i++) {
      n->prim[nh + i] = half[i];
      n->prim[nh + i].side = 1;
    }
    n->nprim = 2 * nh;
    n->crown_r = d.R[0];
    /* arc lengths assigned below; remember indices */
    double s = 0;
    for (size_t i = 0; i < n->nprim; i++) {
      n->prim[i].s0 = s;
      s += n->prim[i].len;
    }
    n->length = s;
    n->s_crown = n->prim[nh].s0;
    n->s_head1 = n->prim[nh + ice].s0 + n->prim[nh + ice].len;
    n->s_head0 = n->prim[nh - 1 - ice].s0;
    n->s_face_g0 = n->prim[nh + iface].s0;                      /* end of last head arc */
    n->s_face_f1 = n->prim[nh - 1 - iface].s0 + n->prim[nh - 1 - iface].len;
  }
  if (t == RW_PTYPE_S1002) {
    double s = 0;
    for (size_t i = 0; i < n->nprim; i++) {
      n->prim[i].s0 = s;
      s += n->prim[i].len;
    }
    n->length = s;
  }

  /* sampled polyline: every primitive split into equal steps <= ds */
  size_t np = 1;
  for (size_t i = 0; i < n->nprim; i++) {
    double m = ceil(n->prim[i].len / ds_mm);
    np += (size_t)(m < 1 ? 1 : m);
  }
  rw_pt2 *pts = malloc(np * sizeof *pts);
  if (!pts) {
    rw_nominal_close(n);
    return rw_seterr(err, RW_ENOMEM, "rw_nominal_open: out of memory");
  }
  size_t k = 0;
  for (size_t i = 0; i < n->nprim; i++) {
    const rw__prim *p = &n->prim[i];
    size_t m = (size_t)ceil(p->len / ds_mm);
    if (m < 1) m = 1;
    for (size_t j = (i == 0 ? 0 : 1); j <= m; j++) {
      rw_pt2 q, tg;
      double kk;
      prim_eval(n, p, p->len * (double)j / (double)m, &q, &tg, &kk);
      pts[k++] = q; /* the next primitive starts (to ~1e-9) where this one ends */
    }
  }
  rw_status st = rw_profile_open(pts, k, &n->prof, err);
  free(pts);
  if (st != RW_OK) {
    rw_nominal_close(n);
    return st;
  }

  /* named points */
  if (t == RW_PTYPE_S1002) {
    /* tape circle: S = 0 on the tread polynomial */
    for (size_t i = 0; i < n->nprim; i++) {
      const rw__prim *p = &n->prim[i];
      if (p->kind == PR_POLY && p->u0 <= 0 && p->u1 >= 0) {
        double ds = 0;
        const double *tu = n->tab_u + p->tab0, *ts = n->tab_s + p->tab0;
        for (size_t j = 0; j + 1 < p->ntab; j++)
          if (tu[j] <= 0 && tu[j + 1] >= 0) ds = ts[j] + poly_arclen(p, tu[j], 0.0);
        set_np(n, RW_NP_TAPE, p->s0 + ds);
      }
      /* flange tip: the lowest point, the bottom of the tip arc */
      if (p->kind == PR_ARC && p->sense < 0) {
        double sw = sweep(p->c, p->p0, prim_end(n, p), -1);
        double to_bottom = sweep(p->c, p->p0, v2(p->c.y, p->c.z - p->r), -1);
        if (to_bottom <= sw) set_np(n, RW_NP_FLANGE_TIP, p->s0 + p->r * to_bottom);
      }
    }
  } else {
    set_np(n, RW_NP_CROWN, n->s_crown);
    n->np[RW_NP_CROWN] = v2(0, 0);
    set_np(n, RW_NP_GAUGE, bisect(n, f_z, -14.0, n->s_crown, n->s_head1));
    static const double deg[3] = {5, 45, 70};
    static const rw_named_point gw[3] = {RW_NP_SLOPE5, RW_NP_SLOPE45, RW_NP_SLOPE70};
    for (int i = 0; i < 3; i++)
      set_np(n, gw[i], bisect(n, f_slope, -deg[i] * M_PI / 180, n->s_crown, n->s_face_g0));
    set_np(n, RW_NP_FIELD5, bisect(n, f_slope, 5 * M_PI / 180, n->s_face_f1, n->s_crown));
    set_np(n, RW_NP_FIELD70, bisect(n, f_slope, 70 * M_PI / 180, n->s_face_f1, n->s_crown));
    n->np[RW_NP_CENTRE] = v2(0, -n->crown_r);
    n->np_s[RW_NP_CENTRE] = NAN;
    n->np_have |= 1u << RW_NP_CENTRE;
  }
  *out = n;
  return RW_OK;
}

void rw_nominal_close(rw_nominal *n) {
  if (!n) return;
  rw_profile_close(n->prof);
  free(n->tab_u);
  free(n->tab_s);
  free(n);
}

rw_profile_type rw_nominal_type(const rw_nominal *n) {
  return n ? n->type : RW_PTYPE_UNKNOWN;
}

const rw_profile *rw_nominal_profile(const rw_nominal *n) {
  return n ? n->prof : NULL;
}

double rw_nominal_length_mm(const rw_nominal *n) { return n ? n->length : 0.0; }

rw_status rw_nominal_point(const rw_nominal *n, rw_named_point which,
                           rw_pt2 *pt, double *s_mm, rw_error *err) {
  if (!n) return rw_seterr(err, RW_EINVAL, "rw_nominal_point: NULL handle");
  if ((int)which < 0 || which >= RW_NP_COUNT)
    return rw_seterr(err, RW_EINVAL, "rw_nominal_point: no named point %d", (int)which);
  if (!(n->np_have & (1u << which)))
    return rw_seterr(err, RW_ENOTFOUND, "rw_nominal_point: %s has no named point %d",
                     rw_profile_type_name(n->type), (int)which);
  if (pt) *pt = n->np[which];
  if (s_mm) *s_mm = n->np_s[which];
  return RW_OK;
}

double rw_nominal_head_width_mm(const rw_nominal *n, double z_mm) {
  if (!n || rw_profile_type_is_wheel(n->type)) return NAN;
  double zmin = eval_pt(n, n->s_head1).z;
  if (!(z_mm <= 0 && z_mm >= zmin)) return NAN;
  double sg = bisect(n, f_z, z_mm, n->s_crown, n->s_head1);
  double sf = bisect(n, f_z, z_mm, n->s_head0, n->s_crown);
  return eval_pt(n, sg).y - eval_pt(n, sf).y;
}

rw_status rw_nominal_head_range(const rw_nominal *n, double *s_field_mm,
                                double *s_gauge_mm, rw_error *err) {
  if (!n) return rw_seterr(err, RW_EINVAL, "rw_nominal_head_range: NULL handle");
  if (rw_profile_type_is_wheel(n->type))
    return rw_seterr(err, RW_ENOTFOUND, "rw_nominal_head_range: %s is a wheel",
                     rw_profile_type_name(n->type));
  if (s_field_mm) *s_field_mm = n->s_head0;
  if (s_gauge_mm) *s_gauge_mm = n->s_head1;
  return RW_OK;
}

size_t rw_nominal_segment_count(const rw_nominal *n) { return n ? n->nprim : 0; }

rw_status rw_nominal_segment_get(const rw_nominal *n, size_t i,
                                 rw_nominal_segment *out, rw_error *err) {
  if (!n || !out)
    return rw_seterr(err, RW_EINVAL, "rw_nominal_segment_get: NULL argument");
  if (i >= n->nprim)
    return rw_seterr(err, RW_ERANGE, "rw_nominal_segment_get: index %zu >= %zu "
                     "segments", i, n->nprim);
  const rw__prim *p = &n->prim[i];
  memset(out, 0, sizeof *out);
  out->kind = (rw_nominal_segkind)p->kind;
  out->side = p->side;
  out->label = p->label;
  out->s0_mm = p->s0;
  out->len_mm = p->len;
  prim_eval(n, p, 0, &out->p0, &out->t0, &out->curv0_per_mm);
  prim_eval(n, p, p->len, &out->p1, &out->t1, &out->curv1_per_mm);
  if (p->kind == PR_ARC) {
    out->centre = p->c;
    out->radius_mm = p->r;
  }
  return RW_OK;
}
