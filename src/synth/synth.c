/*
** railwear: synthetic recording-car campaigns with known truth
** (include/railwear/synth.h; doc/wear.md, "Synthetic campaigns").
**
** The truth is computed here from the construction only: W1 and W3 are the
** depths of the bumps centred on the crown and on the 45-degree point, W2
** is the outermost crossing of the offset curve P(s) - d(s) n(s) with
** the line z = -14 (scan of the gauge side, then bisection; doc/synth.md),
** W2, W3 and the gauge area NAN where the offset folds (kappa d >= 1);
** the areas are int d (1 - kappa d / 2) ds (area between a curve and its
** offset of depth d; kappa the nominal curvature)
** by composite Simpson over pieces where kappa is constant and d smooth.
** The measure module is never called.
*/
#include "railwear/synth.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)
#define VIEW_FIELD_MM 40.0 /* depth below the top the profile reaches, field side */
#define VIEW_GAUGE_MM 50.0 /* ... gauge side */
#define W2_STEP_MM 0.1     /* scan step of the W2 truth crossing, mm of s */

void rw_synth_law_default(rw_synth_law *l) {
  if (!l) return;
  l->top_mm_per_100mgt = 0.5;
  l->top_low_km = 1.5;
  l->top_high_km = 0.3;
  l->corner_mm_km_per_100mgt = 4.0;
  l->face_ratio = 0.6;
  l->flow_mm_km_per_100mgt = 1.0;
  l->scatter = 0.15;
  l->top_halfwidth_mm = 15.0;
  l->corner_halfwidth_mm = 9.0;
  l->face_halfwidth_mm = 6.0;
  l->flow_halfwidth_mm = 5.0;
}

void rw_synth_law_shape(const rw_synth_law *law, double kappa_per_km,
                        rw_synth_role role, double mgt,
                        const rw_synth_factors *f, rw_synth_shape *out) {
  rw_synth_law dl;
  if (!law) {
    rw_synth_law_default(&dl);
    law = &dl;
  }
  rw_synth_factors one = {1, 1, 1, 1};
  if (!f) f = &one;
  double k = fabs(kappa_per_km), t = mgt / 100.0;
  double top = law->top_mm_per_100mgt;
  if (role == RW_SYNTH_LOW) top *= 1.0 + law->top_low_km * k;
  if (role == RW_SYNTH_HIGH) top *= 1.0 + law->top_high_km * k;
  out->top_mm = top * t * f->top;
  out->corner_mm = role == RW_SYNTH_HIGH ? law->corner_mm_km_per_100mgt * k * t * f->corner : 0.0;
  out->face_mm = role == RW_SYNTH_HIGH
                     ? law->face_ratio * law->corner_mm_km_per_100mgt * k * t * f->face
                     : 0.0;
  out->flow_mm = role == RW_SYNTH_LOW ? law->flow_mm_km_per_100mgt * k * t * f->flow : 0.0;
}

/* ---- worn head ------------------------------------------------------------ */

#define MAX_PIECES 64

struct rw_synth_head {
  const rw_nominal *nom;
  rw_synth_law law;
  double s_crown, s_g45, s_f45, s_gauge, s_g70, s_f70, s_lo, s_hi;
  rw_pt2 p_gauge;
  /* curvature pieces over the head: [brk[i], brk[i+1]) has kap[i] */
  size_t nbrk;
  double brk[MAX_PIECES + 1];
  double kap[MAX_PIECES];
};

static double slope_at(const rw_nominal *n, double s) {
  rw_pt2 t;
  rw_nominal_eval(n, s, NULL, &t, NULL, NULL);
  return atan2(t.z, t.y);
}

/* s of the field-side point of slope +a (radians), walking from s0 down. */
static int field_slope(const rw_nominal *n, double s0, double a, double *out) {
  double lo = s0, f_lo = slope_at(n, lo) - a;
  for (int k = 0; k < 2000; k++) {
    double s = s0 - 0.05 * (k + 1);
    if (s < 0) return -1;
    double f = slope_at(n, s) - a;
    if ((f >= 0) != (f_lo >= 0)) {
      double hi = lo, l2 = s;
      for (int it = 0; it < 60; it++) {
        double m = 0.5 * (l2 + hi);
        if ((slope_at(n, m) - a >= 0) == (f >= 0)) l2 = m; else hi = m;
      }
      *out = 0.5 * (l2 + hi);
      return 0;
    }
    lo = s;
    f_lo = f;
  }
  return -1;
}

/* s where the nominal first drops to z = zc walking from the crown in dir. */
static int s_at_depth(const rw_nominal *n, double sc, int dir, double zc, double *out) {
  double len = rw_nominal_length_mm(n);
  double prev = sc;
  for (int k = 1; k < 4000; k++) {
    double s = sc + dir * 0.05 * k;
    if (s < 0 || s > len) return -1;
    rw_pt2 p;
    rw_nominal_eval(n, s, &p, NULL, NULL, NULL);
    if (p.z <= zc) {
      double a = prev, b = s;
      for (int it = 0; it < 60; it++) {
        double m = 0.5 * (a + b);
        rw_nominal_eval(n, m, &p, NULL, NULL, NULL);
        if (p.z <= zc) b = m; else a = m;
      }
      *out = 0.5 * (a + b);
      return 0;
    }
    prev = s;
  }
  return -1;
}

void rw_synth_head_close(rw_synth_head *h) { free(h); }

rw_status rw_synth_head_open(const rw_nominal *nom, const rw_synth_law *law,
                             rw_synth_head **out, rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_synth_head_open: out is NULL");
  *out = NULL;
  if (!nom) return rw_seterr(err, RW_EINVAL, "rw_synth_head_open: nominal is NULL");
  if (rw_profile_type_is_wheel(rw_nominal_type(nom)))
    return rw_seterr(err, RW_EINVAL, "rw_synth_head_open: a wheel nominal");
  rw_synth_head *h = calloc(1, sizeof *h);
  if (!h) return rw_seterr(err, RW_ENOMEM, "out of memory");
  h->nom = nom;
  if (law)
    h->law = *law;
  else
    rw_synth_law_default(&h->law);
  rw_status st = RW_OK;
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_CROWN, NULL, &h->s_crown, NULL);
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_SLOPE45, NULL, &h->s_g45, NULL);
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_SLOPE70, NULL, &h->s_g70, NULL);
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_FIELD70, NULL, &h->s_f70, NULL);
  if (st == RW_OK) st = rw_nominal_point(nom, RW_NP_GAUGE, &h->p_gauge, &h->s_gauge, NULL);
  if (st == RW_OK && field_slope(nom, h->s_crown, 45 * DEG, &h->s_f45)) st = RW_ENOTFOUND;
  /* what a recording car's lasers see: the head down to the field-side
  ** under-head slope and, on the gauge side, down into the web, so that
  ** the fit can align on unworn surfaces */
  if (st == RW_OK && (s_at_depth(nom, h->s_crown, -1, -VIEW_FIELD_MM, &h->s_lo) ||
                      s_at_depth(nom, h->s_crown, +1, -VIEW_GAUGE_MM, &h->s_hi)))
    st = RW_ENOTFOUND;
  if (st != RW_OK) {
    free(h);
    return rw_seterr(err, RW_ENOTFOUND, "rw_synth_head_open: %s lacks a named head point",
                     rw_profile_type_name(rw_nominal_type(nom)));
  }
  /* curvature pieces from the exact definition chain */
  size_t ns = rw_nominal_segment_count(nom);
  h->nbrk = 0;
  for (size_t i = 0; i < ns; i++) {
    rw_nominal_segment sg;
    if (rw_nominal_segment_get(nom, i, &sg, NULL) != RW_OK) continue;
    double a = sg.s0_mm, b = sg.s0_mm + sg.len_mm;
    if (b <= h->s_lo - 1 || a >= h->s_hi + 1) continue;
    if (h->nbrk >= MAX_PIECES || sg.kind == RW_NSEG_POLY ||
        fabs(sg.curv0_per_mm - sg.curv1_per_mm) > 1e-12) {
      free(h);
      return rw_seterr(err, RW_EUNSUP, "rw_synth_head_open: head is not lines and arcs");
    }
    if (h->nbrk == 0) h->brk[0] = a;
    h->kap[h->nbrk] = sg.curv0_per_mm;
    h->brk[++h->nbrk] = b;
  }
  *out = h;
  return RW_OK;
}

static double bump(double s, double c, double w, double D) {
  double x = (s - c) / w;
  if (!(fabs(x) < 1.0) || D == 0) return 0.0;
  double k = cos(0.5 * M_PI * x);
  return D * k * k;
}

double rw_synth_head_depth(const rw_synth_head *h, const rw_synth_shape *sh, double s) {
  const rw_synth_law *l = &h->law;
  return bump(s, h->s_crown, l->top_halfwidth_mm, sh->top_mm) +
         bump(s, h->s_g45, l->corner_halfwidth_mm, sh->corner_mm) +
         bump(s, h->s_gauge, l->face_halfwidth_mm, sh->face_mm) -
         bump(s, h->s_f45, l->flow_halfwidth_mm, sh->flow_mm);
}

void rw_synth_head_range(const rw_synth_head *h, double *s0, double *s1) {
  if (s0) *s0 = h->s_lo;
  if (s1) *s1 = h->s_hi;
}

static rw_pt2 worn_pt(const rw_synth_head *h, const rw_synth_shape *sh, double s) {
  rw_pt2 p, n;
  rw_nominal_eval(h->nom, s, &p, NULL, &n, NULL);
  double d = rw_synth_head_depth(h, sh, s);
  return (rw_pt2){p.y - d * n.y, p.z - d * n.z};
}

rw_status rw_synth_head_points(const rw_synth_head *h, const rw_synth_shape *sh,
                               size_t n, rw_pt2 *out, rw_error *err) {
  if (!h || !sh || !out) return rw_seterr(err, RW_EINVAL, "rw_synth_head_points: NULL");
  if (n < 2) return rw_seterr(err, RW_EINVAL, "rw_synth_head_points: n < 2");
  for (size_t i = 0; i < n; i++)
    out[i] = worn_pt(h, sh, h->s_lo + (h->s_hi - h->s_lo) * (double)i / (double)(n - 1));
  return RW_OK;
}

static double kap_at(const rw_synth_head *h, double s) {
  for (size_t i = 0; i < h->nbrk; i++)
    if (s < h->brk[i + 1]) return h->kap[i];
  return h->kap[h->nbrk - 1];
}

/* int over [a, b] of max(sign d, 0) (1 - kappa d / 2) ds, sign = +1 loss,
** -1 gain (returned positive), by Simpson on smooth pieces. */
static double region_area(const rw_synth_head *h, const rw_synth_shape *sh, double a,
                          double b, int sign) {
  const rw_synth_law *l = &h->law;
  double cut[MAX_PIECES + 16];
  int nc = 0;
  cut[nc++] = a;
  cut[nc++] = b;
  for (size_t i = 0; i <= h->nbrk; i++)
    if (h->brk[i] > a && h->brk[i] < b) cut[nc++] = h->brk[i];
  double c[4] = {h->s_crown, h->s_g45, h->s_gauge, h->s_f45};
  double w[4] = {l->top_halfwidth_mm, l->corner_halfwidth_mm, l->face_halfwidth_mm,
                 l->flow_halfwidth_mm};
  for (int k = 0; k < 4; k++) {
    double e[3] = {c[k] - w[k], c[k], c[k] + w[k]};
    for (int j = 0; j < 3; j++)
      if (e[j] > a && e[j] < b) cut[nc++] = e[j];
  }
  for (int i = 1; i < nc; i++) /* insertion sort */
    for (int j = i; j > 0 && cut[j] < cut[j - 1]; j--) {
      double t = cut[j];
      cut[j] = cut[j - 1];
      cut[j - 1] = t;
    }
  double total = 0;
  enum { N = 64 };
  for (int i = 0; i + 1 < nc; i++) {
    double s0 = cut[i], s1 = cut[i + 1];
    if (s1 - s0 < 1e-12) continue;
    double kap = kap_at(h, 0.5 * (s0 + s1)), hh = (s1 - s0) / N, sum = 0;
    for (int j = 0; j <= N; j++) {
      double d = rw_synth_head_depth(h, sh, s0 + j * hh) * sign;
      double f = d > 0 ? d * (1.0 - 0.5 * kap * d * sign) : 0.0;
      sum += f * (j == 0 || j == N ? 1 : (j % 2 ? 4 : 2));
    }
    total += sum * hh / 3.0;
  }
  return total;
}

rw_status rw_synth_head_truth(const rw_synth_head *h, const rw_synth_shape *sh,
                              rw_synth_truth *out, rw_error *err) {
  if (!h || !sh || !out) return rw_seterr(err, RW_EINVAL, "rw_synth_head_truth: NULL");
  memset(out, 0, sizeof *out);
  /* W1, W3: only the crown (corner) bump is non-zero on the centre line
  ** (45-degree normal), and the bump is centred there, so the offset point
  ** lies on the line at depth D */
  out->w1_mm = rw_synth_head_depth(h, sh, h->s_crown);
  out->w3_mm = rw_synth_head_depth(h, sh, h->s_g45);
  /* W2: the outermost (largest y) crossing of the offset curve with the
  ** line z = z_gauge on the gauge side, as the measure module reads the
  ** outermost crossing.  Deep gauge wear may carry the worn corner below
  ** the line well above the nominal gauge point, so the whole gauge side
  ** (crown to the end of the range) is scanned in steps of W2_STEP_MM and
  ** every sign change refined by bisection.  No crossing at all: W2 is
  ** missing, NAN, as the measure module reports it (RW_WEAR_W2_MISSING). */
  double zg = h->p_gauge.z, best = -INFINITY;
  long nstep = (long)ceil((h->s_hi - h->s_crown) / W2_STEP_MM);
  if (nstep < 1) nstep = 1;
  double sa = h->s_crown, fa = worn_pt(h, sh, sa).z - zg;
  for (long i = 1; i <= nstep; i++) {
    double sb = h->s_crown + (h->s_hi - h->s_crown) * (double)i / (double)nstep;
    double fb = worn_pt(h, sh, sb).z - zg;
    if ((fa > 0) != (fb > 0)) {
      double lo = sa, hi = sb; /* f(lo) and f(hi) of opposite signs */
      int up = fa > 0;
      for (int it = 0; it < 60; it++) {
        double m = 0.5 * (lo + hi);
        if ((worn_pt(h, sh, m).z - zg > 0) == up) lo = m; else hi = m;
      }
      double y = worn_pt(h, sh, 0.5 * (lo + hi)).y;
      if (y > best) best = y;
    }
    sa = sb;
    fa = fb;
  }
  out->w2_mm = isfinite(best) ? h->p_gauge.y - best : NAN;
  /* fold: where kappa d >= 1 (wear deeper than the local radius, i.e. the
  ** R13 gauge corner) the offset curve folds back on itself (a
  ** swallowtail that lies on the removed side); it is then no worn head,
  ** and W2, W3 and the gauge-side area are undefined: NAN */
  for (long i = 0; i <= nstep && !out->folded; i++) {
    double s = h->s_crown + (h->s_hi - h->s_crown) * (double)i / (double)nstep;
    if (kap_at(h, s) * rw_synth_head_depth(h, sh, s) >= 1.0) out->folded = 1;
  }
  out->area_gauge_mm2 = region_area(h, sh, h->s_crown, h->s_g70, +1);
  out->area_field_mm2 = region_area(h, sh, h->s_f70, h->s_crown, +1);
  out->gain_gauge_mm2 = region_area(h, sh, h->s_crown, h->s_g70, -1);
  out->gain_field_mm2 = region_area(h, sh, h->s_f70, h->s_crown, -1);
  if (out->folded) out->w2_mm = out->w3_mm = out->area_gauge_mm2 = NAN;
  out->area_total_mm2 = out->area_gauge_mm2 + out->area_field_mm2;
  out->gain_total_mm2 = out->gain_gauge_mm2 + out->gain_field_mm2;
  return RW_OK;
}

/* ---- layout ----------------------------------------------------------------- */

typedef struct elem {
  double km0, km1; /* on the 3 km base layout */
  int kind;        /* 0 straight, 1 transition, 2 curve */
  double radius_m, cant_mm;
} elem;

/* The base line: curves of the paper 001 case study (R = 1500, -1800,
** 2500 m) with 100 m transitions, scaled to the requested length. */
static const elem base_layout[] = {
    {0.000, 0.300, 0, 0, 0},       {0.300, 0.400, 1, 1500, 100},
    {0.400, 0.900, 2, 1500, 100},  {0.900, 1.000, 1, 1500, 100},
    {1.000, 1.200, 0, 0, 0},       {1.200, 1.300, 1, -1800, 80},
    {1.300, 1.800, 2, -1800, 80},  {1.800, 1.900, 1, -1800, 80},
    {1.900, 2.100, 0, 0, 0},       {2.100, 2.200, 1, 2500, 60},
    {2.200, 2.700, 2, 2500, 60},   {2.700, 2.800, 1, 2500, 60},
    {2.800, 3.000, 0, 0, 0}};
#define N_ELEM (sizeof base_layout / sizeof base_layout[0])
#define BASE_KM 3.0

void rw_synth_layout_at(double length_km, double km, double *curv, double *cant) {
  double x = km * BASE_KM / length_km, c = 0, h = 0;
  for (size_t i = 0; i < N_ELEM; i++) {
    const elem *e = &base_layout[i];
    if (x < e->km0 || (x >= e->km1 && i + 1 < N_ELEM)) continue;
    if (e->kind == 2) {
      c = 1000.0 / e->radius_m;
      h = e->cant_mm;
    } else if (e->kind == 1) {
      /* clothoid: linear from the neighbour before to the one after */
      double u = (x - e->km0) / (e->km1 - e->km0);
      int into = i + 1 < N_ELEM && base_layout[i + 1].kind == 2;
      double full = 1000.0 / e->radius_m;
      c = into ? u * full : (1 - u) * full;
      h = into ? u * e->cant_mm : (1 - u) * e->cant_mm;
    }
    break;
  }
  if (curv) *curv = c;
  if (cant) *cant = h;
}

static int write_layout(const char *path, const rw_synth_opts *o) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  double sc = o->length_km / BASE_KM;
  fprintf(f, "# railwear-layout 1\n# line: %s\n# track: %s\n", o->line, o->track);
  fprintf(f, "km_start,km_end,kind,radius_m,cant_mm\n");
  static const char *kinds[] = {"straight", "transition", "curve"};
  for (size_t i = 0; i < N_ELEM; i++) {
    const elem *e = &base_layout[i];
    if (e->kind == 0)
      fprintf(f, "%.4f,%.4f,straight,,0\n", e->km0 * sc, e->km1 * sc);
    else
      fprintf(f, "%.4f,%.4f,%s,%g,%g\n", e->km0 * sc, e->km1 * sc, kinds[e->kind],
              e->radius_m, e->cant_mm);
  }
  return fclose(f) ? -1 : 0;
}

/* ---- random numbers (splitmix64) ---------------------------------------------- */

static uint64_t mix64(uint64_t z) {
  z += UINT64_C(0x9E3779B97F4A7C15);
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return z ^ (z >> 31);
}

typedef struct rng {
  uint64_t s;
} rng;

static rng rng_for(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  rng r = {mix64(mix64(mix64(seed ^ UINT64_C(0x5DEECE66D)) ^ a) ^ (b << 20 ^ c))};
  return r;
}

static double uni(rng *r) { /* (0, 1) */
  r->s = mix64(r->s);
  return ((double)(r->s >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(rng *r) {
  double u = uni(r), v = uni(r);
  return sqrt(-2.0 * log(u)) * cos(2 * M_PI * v);
}

/* ---- campaigns ------------------------------------------------------------------ */

void rw_synth_opts_default(rw_synth_opts *o) {
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->line = "SYNTH-1";
  o->track = "1";
  o->start_date = "2024-03-01";
  o->length_km = 3.0;
  o->campaigns = 4;
  o->interval_months = 6.0;
  o->seed = 1;
  o->noise_mm = 0.2;
  o->outliers = 0.02;
  o->points = 500;
  o->rail_type = RW_PTYPE_54E1;
  o->spacing_m = 3.0;
  o->mgt_per_year = 25.0;
  o->age_mgt = 50.0;
  o->inclination = 20.0;
  o->decimals = 3;
  rw_synth_law_default(&o->law);
}

/* days since 1970-01-01 of a proleptic Gregorian date, and back */
static long days_of(int y, int m, int d) {
  y -= m <= 2;
  long era = (y >= 0 ? y : y - 399) / 400;
  long yoe = y - era * 400;
  long doy = (153L * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

static void date_of(long z, int *y, int *m, int *d) {
  z += 719468;
  long era = (z >= 0 ? z : z - 146096) / 146097;
  long doe = z - era * 146097;
  long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  long mp = (5 * doy + 2) / 153;
  *d = (int)(doy - (153 * mp + 2) / 5 + 1);
  *m = (int)(mp < 10 ? mp + 3 : mp - 9);
  *y = (int)(yoe + era * 400 + (*m <= 2));
}

typedef struct campaign_files {
  FILE *run, *truth;
} campaign_files;

static const char *side_name(int right) { return right ? "right" : "left"; }

/* Path of an output file: kind 0 layout.csv, 1 campaign-K.csv, 2 truth-K.csv;
** tmp adds ".tmp" (the name written to until the whole set is done). */
static void out_path(char *buf, size_t cap, const char *dir, int kind, int k, int tmp) {
  const char *sfx = tmp ? ".tmp" : "";
  if (kind == 0)
    snprintf(buf, cap, "%s/layout.csv%s", dir, sfx);
  else
    snprintf(buf, cap, "%s/%s-%d.csv%s", dir, kind == 1 ? "campaign" : "truth", k, sfx);
}

/* Remove the temporary files of campaigns 1..n and of the layout (unlink:
** never a directory of that name). */
static void remove_tmp(const char *dir, int n) {
  char p[4096];
  out_path(p, sizeof p, dir, 0, 0, 1);
  unlink(p);
  for (int k = 1; k <= n; k++)
    for (int kind = 1; kind <= 2; kind++) {
      out_path(p, sizeof p, dir, kind, k, 1);
      unlink(p);
    }
}

/* Rename the temporary files of the layout and campaigns 1..n to their
** final names.  0 or -1 (errno set, path of the failing file in bad). */
static int commit_tmp(const char *dir, int n, char *bad, size_t cap) {
  char a[4096], b[4096];
  for (int k = 0; k <= n; k++)
    for (int kind = k ? 1 : 0; kind <= (k ? 2 : 0); kind++) {
      out_path(a, sizeof a, dir, kind, k, 1);
      out_path(b, sizeof b, dir, kind, k, 0);
      if (rename(a, b)) {
        snprintf(bad, cap, "%s", b);
        return -1;
      }
    }
  return 0;
}

rw_status rw_synth_run(const rw_synth_opts *o, rw_synth_progress_cb cb, void *ud,
                       rw_error *err) {
  if (!o || !o->out_dir || !o->line || !o->track || !o->start_date)
    return rw_seterr(err, RW_EINVAL, "rw_synth_run: out_dir, line, track and date are required");
  int y0, m0, d0;
  if (sscanf(o->start_date, "%d-%d-%d", &y0, &m0, &d0) != 3 || m0 < 1 || m0 > 12 ||
      d0 < 1 || d0 > 31)
    return rw_seterr(err, RW_EINVAL, "rw_synth_run: start date '%s' is not YYYY-MM-DD",
                     o->start_date);
  const char *bad = NULL;
  if (!(o->length_km > 0.05 && o->length_km <= 1000)) bad = "length_km (0.05 < X <= 1000)";
  else if (o->campaigns < 1 || o->campaigns > 100) bad = "campaigns (1..100)";
  else if (!(o->noise_mm >= 0)) bad = "noise_mm (>= 0)";
  else if (!(o->outliers >= 0 && o->outliers < 0.5)) bad = "outliers (0 <= X < 0.5)";
  else if (o->points < 10 || o->points > 100000) bad = "points (10..100000)";
  else if (!(o->spacing_m >= 1.0)) bad = "spacing_m (>= 1)";
  else if (!(o->mgt_per_year >= 0)) bad = "mgt_per_year (>= 0)";
  else if (!(o->age_mgt >= 0)) bad = "age_mgt (>= 0)";
  else if (!(o->inclination >= 5)) bad = "inclination (1:N, N >= 5)";
  else if (!(o->interval_months > 0)) bad = "interval_months (> 0)";
  else if (o->decimals < 1 || o->decimals > 9) bad = "decimals (1..9)";
  if (bad) return rw_seterr(err, RW_EINVAL, "rw_synth_run: option %s out of range", bad);
  const rw_synth_law *lw = &o->law;
  if (!(lw->top_mm_per_100mgt >= 0) || !(lw->top_low_km >= 0) || !(lw->top_high_km >= 0) ||
      !(lw->corner_mm_km_per_100mgt >= 0) || !(lw->face_ratio >= 0) ||
      !(lw->flow_mm_km_per_100mgt >= 0) || !(lw->scatter >= 0 && lw->scatter <= 1) ||
      !(lw->top_halfwidth_mm > 0) || !(lw->corner_halfwidth_mm > 0) ||
      !(lw->face_halfwidth_mm > 0) || !(lw->flow_halfwidth_mm > 0))
    return rw_seterr(err, RW_EINVAL, "rw_synth_run: a wear-law coefficient is out of range");
  if (mkdir(o->out_dir, 0777) && errno != EEXIST)
    return rw_seterr(err, RW_EIO, "%s: cannot create directory: %s", o->out_dir, strerror(errno));

  char path[4096];
  out_path(path, sizeof path, o->out_dir, 0, 0, 1);
  if (write_layout(path, o)) {
    unlink(path);
    return rw_seterr(err, RW_EIO, "%s: cannot write", path);
  }

  rw_nominal *nom = NULL;
  rw_synth_head *head = NULL;
  rw_status st = rw_nominal_open(o->rail_type, 0, &nom, err);
  if (st == RW_OK) st = rw_synth_head_open(nom, &o->law, &head, err);
  rw_pt2 *pts = st == RW_OK ? malloc((size_t)o->points * sizeof *pts) : NULL;
  if (st == RW_OK && !pts) st = rw_seterr(err, RW_ENOMEM, "out of memory");

  long nloc = (long)floor(o->length_km * 1000.0 / o->spacing_m + 1e-9) + 1;
  long total = nloc * 2L * o->campaigns, done = 0;
  const char *type = rw_profile_type_name(o->rail_type);
  const rw_synth_law *L = &o->law;
  double incl = atan(1.0 / o->inclination);
  double jitter_m = fmin(0.4, 0.15 * o->spacing_m);

  for (int k = 0; st == RW_OK && k < o->campaigns; k++) {
    double mgt = o->age_mgt + k * o->interval_months / 12.0 * o->mgt_per_year;
    int y, m, d;
    date_of(days_of(y0, m0, d0) + lround(k * o->interval_months * 30.436875), &y, &m, &d);
    char date[16], camp[96];
    snprintf(date, sizeof date, "%04d-%02d-%02d", y, m, d);
    snprintf(camp, sizeof camp, "%s-C%d", o->line, k + 1);
    campaign_files cf = {NULL, NULL};
    out_path(path, sizeof path, o->out_dir, 1, k + 1, 1);
    cf.run = fopen(path, "w");
    char tpath[4096];
    out_path(tpath, sizeof tpath, o->out_dir, 2, k + 1, 1);
    cf.truth = fopen(tpath, "w");
    if (!cf.run || !cf.truth) {
      st = rw_seterr(err, RW_EIO, "%s: cannot write", cf.run ? tpath : path);
      if (cf.run) fclose(cf.run);
      if (cf.truth) fclose(cf.truth);
      break;
    }
    /* run CSV header (doc/format-run-csv.md); the extra keys are campaign
    ** metadata for the forecast (tonnage) */
    fprintf(cf.run,
            "# railwear-run-csv 1\n# campaign: %s\n# date: %s\n# line: %s\n# track: %s\n"
            "# direction: increasing\n# vehicle: SYNTH-UFM\n# units: mm\n# frame: sensor\n"
            "# rail_type: %s\n# mgt: %.6g\n# mgt_per_year: %.6g\n"
            "# generator: railwear synth seed %llu (truth in truth-%d.csv)\n"
            "km,rail,point_index,y_mm,z_mm\n",
            camp, date, o->line, o->track, type, mgt, o->mgt_per_year,
            (unsigned long long)o->seed, k + 1);
    fprintf(cf.truth,
            "# railwear-synth-truth 1\n# campaign: %s\n# date: %s\n# line: %s\n# track: %s\n"
            "# rail_type: %s\n# mgt: %.6g\n# mgt_per_year: %.6g\n# age_mgt: %.6g\n"
            "# seed: %llu\n# points: %d\n# noise_mm: %g\n# outliers: %g\n# inclination: 1:%g\n"
            "# law (doc/wear.md): top_mm_per_100mgt %g, top_low_km %g, top_high_km %g,"
            " corner_mm_km_per_100mgt %g,"
            " face_ratio %g, flow_mm_km_per_100mgt %g, scatter %g,"
            " halfwidths top %g corner %g face %g flow %g mm\n"
            "# transform: sensor = R(theta) rail + (ty, tz); rail frame as doc/conventions.md\n"
            "# figures: doc/wear.md defaults, for the continuous worn curve\n"
            "km,rail,loc,role,curv_per_km,cant_mm,theta_rad,ty_mm,tz_mm,top_mm,corner_mm,"
            "face_mm,flow_mm,w1_mm,w2_mm,w3_mm,area_gauge_mm2,area_field_mm2,area_total_mm2,"
            "gain_gauge_mm2,gain_field_mm2,gain_total_mm2,n_outliers\n",
            camp, date, o->line, o->track, type, mgt, o->mgt_per_year, o->age_mgt,
            (unsigned long long)o->seed, o->points, o->noise_mm, o->outliers, o->inclination,
            L->top_mm_per_100mgt, L->top_low_km, L->top_high_km, L->corner_mm_km_per_100mgt,
            L->face_ratio, L->flow_mm_km_per_100mgt, L->scatter, L->top_halfwidth_mm,
            L->corner_halfwidth_mm, L->face_halfwidth_mm, L->flow_halfwidth_mm);
    double ph1 = 2 * M_PI * uni(&(rng){mix64(o->seed * 7 + k)});
    double ph2 = 2 * M_PI * uni(&(rng){mix64(o->seed * 11 + k + 1000)});
    for (long i = 0; st == RW_OK && i < nloc; i++) {
      rng rj = rng_for(o->seed, 1000 + (uint64_t)k, (uint64_t)i, 0);
      double km = (i * o->spacing_m + (2 * uni(&rj) - 1) * jitter_m) / 1000.0;
      if (km < 0) km = 0;
      if (km > o->length_km) km = o->length_km;
      char kms[32];
      snprintf(kms, sizeof kms, "%.4f", km);
      km = atof(kms); /* the truth is for the km as written */
      double curv, cant;
      rw_synth_layout_at(o->length_km, km, &curv, &cant);
      for (int right = 0; right < 2 && st == RW_OK; right++) {
        rw_synth_role role = RW_SYNTH_STRAIGHT;
        if (fabs(curv) > 1e-6)
          role = (curv > 0) == (right == 1) ? RW_SYNTH_HIGH : RW_SYNTH_LOW;
        /* per-location factors: the same for every campaign */
        rng rf = rng_for(o->seed, 7, (uint64_t)i, (uint64_t)right);
        double sg = L->scatter, fac[4];
        for (int q = 0; q < 4; q++) fac[q] = exp(sg * gauss(&rf) - 0.5 * sg * sg);
        rw_synth_factors f = {fac[0], fac[1], fac[2], fac[3]};
        rw_synth_shape shape;
        rw_synth_law_shape(L, curv, role, mgt, &f, &shape);
        rw_synth_truth tr;
        st = rw_synth_head_truth(head, &shape, &tr, err);
        if (st == RW_OK) st = rw_synth_head_points(head, &shape, (size_t)o->points, pts, err);
        if (st != RW_OK) break;
        /* frame: inclination towards the track centre, body roll (cant
        ** dependent part plus random), sensor offsets drifting along km */
        rng rp = rng_for(o->seed, 2000 + (uint64_t)k, (uint64_t)i, (uint64_t)right);
        double phi = atan(cant / 1500.0);
        double roll = 0.1 * phi + 0.5 * DEG * gauss(&rp);
        rw_xform2 x;
        x.theta_rad = -incl + (right ? 1.0 : -1.0) * roll;
        x.ty_mm = (right ? 22.0 : 28.0) + 8.0 * sin(2 * M_PI * km / 1.3 + ph1) + 0.5 * gauss(&rp);
        x.tz_mm = -60.0 + 5.0 * sin(2 * M_PI * km / 0.9 + ph2) + 0.5 * gauss(&rp);
        int nout = 0;
        for (int j = 0; j < o->points; j++) {
          rw_pt2 p = rw_xform2_apply(x, pts[j]);
          if (o->noise_mm > 0) {
            p.y += o->noise_mm * gauss(&rp);
            p.z += o->noise_mm * gauss(&rp);
          }
          if (o->outliers > 0 && uni(&rp) < o->outliers) {
            double a = 3.0 + 7.0 * uni(&rp);
            p.z += uni(&rp) < 0.5 ? -a : a;
            nout++;
          }
          fprintf(cf.run, "%s,%s,%d,%.*f,%.*f\n", kms, side_name(right), j, o->decimals,
                  p.y, o->decimals, p.z);
        }
        static const char *roles[] = {"straight", "high", "low"};
        fprintf(cf.truth,
                "%s,%s,%ld,%s,%.6f,%.3f,%.9f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,"
                "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d\n",
                kms, side_name(right), i, roles[role], curv, cant, x.theta_rad, x.ty_mm,
                x.tz_mm, shape.top_mm, shape.corner_mm, shape.face_mm, shape.flow_mm,
                tr.w1_mm, tr.w2_mm, tr.w3_mm, tr.area_gauge_mm2, tr.area_field_mm2,
                tr.area_total_mm2, tr.gain_gauge_mm2, tr.gain_field_mm2, tr.gain_total_mm2,
                nout);
        done++;
        if (cb) cb(ud, done, total);
      }
    }
    int e1 = ferror(cf.run) | fclose(cf.run), e2 = ferror(cf.truth) | fclose(cf.truth);
    if (st == RW_OK && (e1 || e2)) st = rw_seterr(err, RW_EIO, "%s: write failed", path);
  }
  free(pts);
  rw_synth_head_close(head);
  rw_nominal_close(nom);
  if (st == RW_OK && commit_tmp(o->out_dir, o->campaigns, path, sizeof path))
    st = rw_seterr(err, RW_EIO, "%s: cannot rename into place: %s", path, strerror(errno));
  if (st != RW_OK) remove_tmp(o->out_dir, o->campaigns);
  return st;
}
