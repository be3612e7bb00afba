/*
** railwear: the import -> fit -> measure -> store job
** (include/railwear/pipeline.h).
*/
#include "railwear/pipeline.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Handles kept per nominal type. */
typedef struct rw__per_type {
  rw_nominal *nom;
  rw_fitter *fit;     /* in the configured mode */
  rw_fitter *fit_ab;  /* AB fallback, created on first need */
  rw_wear *wear;
} rw__per_type;

struct rw_pipeline {
  rw_store *st;
  rw_pipeline_opts o;
  rw__per_type types[RW_PTYPE_COUNT];
  rw_pt2 *aligned;    /* buffer for the aligned points */
  rw_pt2 *fallback;   /* the same for the AB fallback fit (swapped in) */
  rw_pt2 *flip;       /* a profile mirrored in y (lateral sense retry) */
  size_t aligned_cap; /* of all three */
};

/* State of one file's import, passed to the record callback. */
typedef struct rw__job {
  rw_pipeline *p;
  rw_import_stats *stats;
  rw_error *err;
  rw_status st;       /* first error inside the callback */
} rw__job;

void rw_pipeline_opts_init(rw_pipeline_opts *o) {
  memset(o, 0, sizeof *o);
  rw_import_opts_init(&o->import);
  rw_fit_opts_init(&o->fit);
  o->fit.mode = RW_FIT_UNWORN;
  /* wear: the library defaults, i.e. est = AUTO: the noise-robust
  ** estimators whenever the profile's own noise estimate exceeds 0.02 mm
  ** (every recording-car profile), the exact point reading otherwise;
  ** accuracy on synthetic campaigns in doc/wear.md, "Measured accuracy" */
  rw_wear_opts_default(&o->wear);
  o->wear.est = RW_WEAR_EST_AUTO;
  o->ab_fallback = 1;
}

rw_status rw_pipeline_open(rw_store *st, const rw_pipeline_opts *o,
                           rw_pipeline **out, rw_error *err) {
  if (!st || !out) return rw_seterr(err, RW_EINVAL, "rw_pipeline_open: NULL argument");
  rw_pipeline *p = calloc(1, sizeof *p);
  if (!p) return rw_seterr(err, RW_ENOMEM, "out of memory");
  p->st = st;
  if (o)
    p->o = *o;
  else
    rw_pipeline_opts_init(&p->o);
  *out = p;
  return RW_OK;
}

void rw_pipeline_close(rw_pipeline *p) {
  if (!p) return;
  for (int t = 0; t < RW_PTYPE_COUNT; t++) {
    rw_fitter_close(p->types[t].fit);
    rw_fitter_close(p->types[t].fit_ab);
    rw_wear_close(p->types[t].wear);
    rw_nominal_close(p->types[t].nom);
  }
  free(p->aligned);
  free(p->fallback);
  free(p->flip);
  free(p);
}

/* The handles for rail type t, created on first use. */
static rw_status per_type(rw_pipeline *p, rw_profile_type t, rw__per_type **out,
                          rw_error *err) {
  assert(t > RW_PTYPE_UNKNOWN && t < RW_PTYPE_COUNT);
  rw__per_type *h = &p->types[t];
  rw_status s = RW_OK;
  if (!h->nom) {
    s = rw_nominal_open(t, 0, &h->nom, err);
    if (s == RW_OK) s = rw_fitter_open(h->nom, &p->o.fit, &h->fit, err);
    if (s == RW_OK) s = rw_wear_open(h->nom, &p->o.wear, &h->wear, err);
    if (s != RW_OK) {
      rw_fitter_close(h->fit);
      rw_wear_close(h->wear);
      rw_nominal_close(h->nom);
      memset(h, 0, sizeof *h);
      return s;
    }
  }
  *out = h;
  return RW_OK;
}

static void map_fit(const rw_fit_result *r, rw_fit_mode mode, rw_stored_fit *f) {
  f->theta_rad = r->xf.theta_rad;
  f->ty_mm = r->xf.ty_mm;
  f->tz_mm = r->xf.tz_mm;
  f->rms_mm = r->rms_mm;
  f->inliers = (int64_t)r->n_inliers;
  f->n_used = (int64_t)r->n_zone;
  f->quality = (int)r->quality;
  f->mode = (int)mode;
  f->reason = (int)r->reason;
}

static void map_wear(const rw_rail_wear *w, rw_stored_wear *s) {
  s->w1_mm = w->w1_mm;
  s->w2_mm = w->w2_mm;
  s->w3_mm = w->w3_mm;
  s->area_gauge_mm2 = w->area_gauge_mm2;
  s->area_field_mm2 = w->area_field_mm2;
  s->area_total_mm2 = w->area_total_mm2;
  s->gain_gauge_mm2 = w->gain_gauge_mm2;
  s->gain_field_mm2 = w->gain_field_mm2;
  s->gain_total_mm2 = w->gain_total_mm2;
  s->flags = (int64_t)w->flags;
}

/* Fit pts[0..n-1] in the configured mode, with the AB fallback (module
** doc above); the aligned points end in p->aligned.  *fell_back = 1 when
** the AB fit was taken. */
static rw_status fit_with_fallback(rw_pipeline *p, rw__job *job, rw__per_type *h,
                                   const rw_pt2 *pts, size_t n, rw_fit_result *fr,
                                   rw_fit_mode *mode, int *fell_back) {
  *mode = p->o.fit.mode;
  *fell_back = 0;
  rw_status s = rw_fit_profile(h->fit, pts, n, fr, p->aligned, p->aligned_cap, job->err);
  if (s != RW_OK) return s;
  /* AB fallback: the unworn fit failed, or its zone does not pin the
  ** transform (e.g. a profile that ends above the under-head: only the
  ** vertical side faces are unworn, the height floats) */
  int ill = fr->quality == RW_FITQ_POOR && fr->reason == RW_FITR_ILL_POSED;
  if ((fr->quality == RW_FITQ_FAILED || ill) && *mode == RW_FIT_UNWORN && p->o.ab_fallback) {
    if (!h->fit_ab) {
      rw_fit_opts ab = p->o.fit;
      ab.mode = RW_FIT_AB;
      s = rw_fitter_open(h->nom, &ab, &h->fit_ab, job->err);
      if (s != RW_OK) return s;
    }
    rw_fit_result fa;
    s = rw_fit_profile(h->fit_ab, pts, n, &fa, p->fallback, p->aligned_cap, job->err);
    if (s != RW_OK) return s;
    /* an ill-posed unworn fit is kept unless the AB fit does better */
    if (!ill || (fa.quality != RW_FITQ_FAILED &&
                 !(fa.quality == RW_FITQ_POOR && fa.reason == RW_FITR_ILL_POSED))) {
      *fr = fa;
      rw_pt2 *t = p->aligned;
      p->aligned = p->fallback;
      p->fallback = t;
      *mode = RW_FIT_AB;
      *fell_back = 1;
    }
  }
  return RW_OK;
}

/* Fit and measure one rail profile; *fit_ok = 0 when no usable fit.
** *mirrored = 1 when only the profile mirrored in y fitted: its points are
** then in p->flip (the ones to store). */
static rw_status fit_and_measure(rw_pipeline *p, rw__job *job, const rw_record *r,
                                 rw_stored_fit *sf, rw_stored_wear *sw, int *fit_ok,
                                 int *mirrored) {
  rw__per_type *h;
  *mirrored = 0;
  rw_status s = per_type(p, r->type, &h, job->err);
  if (s != RW_OK) return s;
  if (p->aligned_cap < r->n) {
    free(p->aligned);
    free(p->fallback);
    free(p->flip);
    p->aligned_cap = r->n + r->n / 2;
    p->aligned = malloc(p->aligned_cap * sizeof *p->aligned);
    p->fallback = malloc(p->aligned_cap * sizeof *p->fallback);
    p->flip = malloc(p->aligned_cap * sizeof *p->flip);
    if (!p->aligned || !p->fallback || !p->flip) {
      free(p->aligned);
      free(p->fallback);
      free(p->flip);
      p->aligned = p->fallback = p->flip = NULL;
      p->aligned_cap = 0;
      return rw_seterr(job->err, RW_ENOMEM, "out of memory");
    }
  }
  rw_fit_result fr;
  rw_fit_mode mode;
  int fb;
  s = fit_with_fallback(p, job, h, r->pts, r->n, &fr, &mode, &fb);
  if (s != RW_OK) return s;
  /* the lateral sense was only assumed (MiniProf convention) or is unknown,
  ** and no fit holds: try the profile mirrored in y (and reversed, to run
  ** field -> gauge again); take it when it fits */
  if (fr.quality == RW_FITQ_FAILED && (r->orient & (RW_ORIENT_Y_ASSUMED | RW_ORIENT_Y_UNKNOWN))) {
    for (size_t i = 0; i < r->n; i++)
      p->flip[r->n - 1 - i] = (rw_pt2){-r->pts[i].y, r->pts[i].z};
    rw_fit_result f2;
    rw_fit_mode m2;
    int fb2;
    s = fit_with_fallback(p, job, h, p->flip, r->n, &f2, &m2, &fb2);
    if (s != RW_OK) return s;
    if (f2.quality != RW_FITQ_FAILED) {
      fr = f2;
      mode = m2;
      fb = fb2;
      *mirrored = 1;
      job->stats->mirrored_y++;
    }
  }
  if (fb) job->stats->fit_fallback++;
  map_fit(&fr, mode, sf);
  if (fr.quality == RW_FITQ_GOOD)
    job->stats->fit_good++;
  else if (fr.quality == RW_FITQ_POOR)
    job->stats->fit_poor++;
  else
    job->stats->fit_failed++;
  *fit_ok = fr.quality != RW_FITQ_FAILED && fr.n_aligned >= 2;
  if (*fit_ok) {
    /* a denser profile than the wear workspace takes: a handle with room
    ** for it and half as much again (rare; then reused) */
    if (fr.n_aligned > rw_wear_capacity(h->wear)) {
      rw_wear_opts wo = p->o.wear;
      wo.max_points = fr.n_aligned + fr.n_aligned / 2;
      rw_wear *bigger = NULL;
      s = rw_wear_open(h->nom, &wo, &bigger, job->err);
      if (s != RW_OK) return s;
      rw_wear_close(h->wear);
      h->wear = bigger;
    }
    rw_rail_wear w;
    s = rw_wear_rail(h->wear, p->aligned, fr.n_aligned, &w, job->err);
    if (s != RW_OK) return s;
    map_wear(&w, sw);
  }
  return RW_OK;
}

static int on_record(void *ud, const rw_record *r) {
  rw__job *job = ud;
  rw_pipeline *p = job->p;
  rw_stored_fit sf;
  rw_stored_wear sw;
  int fit_ok = 0, mirrored = 0;
  rw_status s = RW_OK;
  if (r->kind == RW_KIND_RAIL) {
    job->stats->rails++;
    if (r->type == RW_PTYPE_UNKNOWN || rw_profile_type_is_wheel(r->type)) {
      s = rw_seterr(job->err, RW_ERANGE,
                    "%s:%ld: no rail type for this profile (give --rail-type, e.g. 54E1)",
                    r->source ? r->source : "?", r->source_line);
    } else {
      s = fit_and_measure(p, job, r, &sf, &sw, &fit_ok, &mirrored);
    }
  } else {
    job->stats->wheels++;
  }
  rw_record rm; /* the profile as fitted: mirrored in y when that fitted */
  if (mirrored) {
    rm = *r;
    rm.pts = p->flip;
    r = &rm;
  }
  if (s == RW_OK)
    s = rw_store_add_profile(p->st, r, r->kind == RW_KIND_RAIL ? &sf : NULL,
                             fit_ok ? &sw : NULL, NULL, job->err);
  if (s != RW_OK) {
    job->st = s;
    return 1;
  }
  job->stats->profiles++;
  return 0;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* First non-empty of a and b. */
static const char *pick(const char *a, const char *b) { return a && a[0] ? a : b; }

rw_status rw_pipeline_import(rw_pipeline *p, const char *path,
                             rw_import_stats *stats, rw_error *err) {
  rw_import_stats local;
  if (!stats) stats = &local;
  memset(stats, 0, sizeof *stats);
  if (!p || !path) return rw_seterr(err, RW_EINVAL, "rw_pipeline_import: NULL argument");
  double t0 = now_s();
  rw_file_info info;
  /* the hash pass reads the file fast and shows no progress: the bar is
  ** drawn once, by the import pass */
  rw_import_opts hash_opts = p->o.import;
  hash_opts.progress = NULL;
  rw_status s = rw_import_file_info(path, &hash_opts, &info, err);
  if (s != RW_OK) return s;
  memcpy(stats->hash_hex, info.hash_hex, sizeof stats->hash_hex);
  const rw_import_opts *io = &p->o.import;
  rw_import_source src = {
      .file_name = path,
      .hash_hex = info.hash_hex,
      .campaign = pick(info.campaign, io->campaign),
      .date = pick(info.date, io->date),
      .line = pick(info.line, io->line),
      .track = pick(info.track, io->track),
      .direction = info.direction,
      .vehicle = info.vehicle,
      .kind = rw_import_format_name(info.format),
  };
  static const char *const need[][2] = {
      {"campaign", "--campaign"}, {"date", "--date"}, {"line", "--line"}, {"track", "--track"}};
  const char *val[4] = {src.campaign, src.date, src.line, src.track};
  for (int i = 0; i < 4; i++)
    if (!val[i] || !val[i][0])
      return rw_seterr(err, RW_EINVAL, "%s: the file gives no %s: use %s", path,
                       need[i][0], need[i][1]);
  snprintf(stats->campaign, sizeof stats->campaign, "%s", src.campaign);
  s = rw_store_begin_import(p->st, &src, &stats->already, err);
  if (s != RW_OK) return s;
  if (stats->already) {
    stats->seconds = now_s() - t0;
    return RW_OK;
  }
  /* the campaign's values are the defaults for records lacking them */
  rw_import_opts o = p->o.import;
  snprintf(o.campaign, sizeof o.campaign, "%s", src.campaign);
  snprintf(o.date, sizeof o.date, "%s", src.date);
  snprintf(o.line, sizeof o.line, "%s", src.line);
  snprintf(o.track, sizeof o.track, "%s", src.track);
  rw_error cb_err; /* the importer rewrites err when the callback stops it */
  rw_clearerr(&cb_err);
  rw__job job = {p, stats, &cb_err, RW_OK};
  s = rw_import_file(path, &o, on_record, &job, err);
  if (s != RW_OK && job.st != RW_OK) { /* the callback's own error wins */
    s = job.st;
    if (err) *err = cb_err;
  }
  if (s == RW_OK) s = rw_store_commit_import(p->st, err);
  if (s != RW_OK) {
    rw_store_rollback_import(p->st);
    stats->profiles = 0; /* nothing of the file stays */
  }
  stats->seconds = now_s() - t0;
  return s;
}
