/* railwear io: the run-CSV reader and writer (doc/format-run-csv.md). */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "io_internal.h"

#define RW__MIN_POINTS 10
#define RW__DUP_TOL_KM (0.0005 + 1e-9)

/* ---- duplicate-location set ------------------------------------------------ */

typedef struct dup_ent {
  int64_t bucket; /* floor(km / 0.5 m) */
  int side;       /* 0 empty, else rw_side */
  double km;
  long line;
} dup_ent;

typedef struct dup_set {
  dup_ent *t;
  size_t cap, n;
} dup_set;

static uint64_t dup_hash(int64_t b, int side) {
  uint64_t h = (uint64_t)b * UINT64_C(0x9E3779B97F4A7C15) ^ (uint64_t)side;
  return h ^ (h >> 29);
}

static dup_ent *dup_find(dup_set *s, int64_t b, int side) {
  if (!s->cap) return NULL;
  size_t i = (size_t)dup_hash(b, side) & (s->cap - 1);
  while (s->t[i].side) {
    if (s->t[i].bucket == b && s->t[i].side == side) return &s->t[i];
    i = (i + 1) & (s->cap - 1);
  }
  return NULL;
}

static int dup_insert(dup_set *s, int64_t b, int side, double km, long line) {
  if (2 * (s->n + 1) > s->cap) {
    size_t nc = s->cap ? 2 * s->cap : 1024;
    dup_ent *nt = calloc(nc, sizeof *nt);
    if (!nt) return -1;
    for (size_t i = 0; i < s->cap; i++) {
      if (!s->t[i].side) continue;
      size_t j = (size_t)dup_hash(s->t[i].bucket, s->t[i].side) & (nc - 1);
      while (nt[j].side) j = (j + 1) & (nc - 1);
      nt[j] = s->t[i];
    }
    free(s->t);
    s->t = nt;
    s->cap = nc;
  }
  size_t i = (size_t)dup_hash(b, side) & (s->cap - 1);
  while (s->t[i].side) i = (i + 1) & (s->cap - 1);
  s->t[i] = (dup_ent){b, side, km, line};
  s->n++;
  return 0;
}

/* ---- reader ------------------------------------------------------------------ */

typedef struct rcsv {
  rw__ctx *c;
  rw__lr *lr;
  int wide;
  double scale;   /* to mm */
  int frame;      /* 0 sensor, 1 rail, 2 vehicle */
  rw_profile_type type;
  rw__pts pts;
  rw_record rec;  /* current profile */
  long prev_idx;
  int open;       /* a profile is being collected */
  char pref[64];  /* "km,rail," text of the last long-layout row */
  size_t pref_len;
  dup_set dups;
} rcsv;

static rw_status header_kv(rcsv *p, char *s, rw_error *err) {
  rw__ctx *c = p->c;
  rw_file_info *fi = c->info;
  long ln = p->lr->lineno;
  char *colon = strchr(s, ':');
  if (!colon)
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: header line is not '# key: value'", c->name, ln);
  *colon = '\0';
  char *k = rw__trim(s), *v = rw__trim(colon + 1);
  if (!strcmp(k, "campaign")) rw__scopy(fi->campaign, sizeof fi->campaign, v);
  else if (!strcmp(k, "date")) {
    if (rw__iso_date(v, fi->date))
      return rw_seterr(err, RW_EPARSE, "%s:%ld: date '%s' is not YYYY-MM-DD",
                       c->name, ln, v);
  } else if (!strcmp(k, "line")) rw__scopy(fi->line, sizeof fi->line, v);
  else if (!strcmp(k, "track")) rw__scopy(fi->track, sizeof fi->track, v);
  else if (!strcmp(k, "direction")) {
    if (strcmp(v, "increasing") && strcmp(v, "decreasing"))
      return rw_seterr(err, RW_EPARSE,
                       "%s:%ld: direction '%s' is not increasing|decreasing",
                       c->name, ln, v);
    rw__scopy(fi->direction, sizeof fi->direction, v);
  } else if (!strcmp(k, "vehicle")) rw__scopy(fi->vehicle, sizeof fi->vehicle, v);
  else if (!strcmp(k, "units")) {
    if (strcmp(v, "mm") && strcmp(v, "m"))
      return rw_seterr(err, RW_ERANGE, "%s:%ld: wrong units '%s' (mm or m)",
                       c->name, ln, v);
    rw__scopy(fi->units, sizeof fi->units, v);
  } else if (!strcmp(k, "frame")) {
    if (strcmp(v, "sensor") && strcmp(v, "rail") && strcmp(v, "vehicle"))
      return rw_seterr(err, RW_EPARSE,
                       "%s:%ld: frame '%s' is not sensor|rail|vehicle", c->name,
                       ln, v);
    rw__scopy(fi->frame, sizeof fi->frame, v);
  } else if (!strcmp(k, "rail_type")) {
    rw_profile_type t = rw_profile_type_parse(v);
    if (t == RW_PTYPE_UNKNOWN)
      return rw_seterr(err, RW_ERANGE, "%s:%ld: unknown rail type '%s'",
                       c->name, ln, v);
    fi->type = t;
  }
  /* other keys: campaign metadata, ignored */
  return RW_OK;
}

/* Remove blanks (for the column line). */
static void squeeze(char *s) {
  char *d = s;
  for (; *s; s++)
    if (*s != ' ' && *s != '\t') *d++ = *s;
  *d = '\0';
}

static rw_status finish_profile(rcsv *p, rw_error *err) {
  if (!p->open) return RW_OK;
  p->open = 0;
  rw_record *r = &p->rec;
  if (p->pts.n < RW__MIN_POINTS)
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: %s profile at km %.4f has %zu point%s (at least "
                     "%d needed)",
                     p->c->name, r->source_line, rw_side_name(r->loc.side),
                     r->loc.km, p->pts.n, p->pts.n == 1 ? "" : "s",
                     RW__MIN_POINTS);
  const rw_import_opts *o = p->c->o;
  rw__orient_in oi = {.kind = RW_KIND_RAIL,
                      .side = r->loc.side,
                      .mirror_y = o->mirror_y,
                      .mirror_z = o->mirror_z,
                      .side_mirrors_y = 0,
                      .detect_z = 0};
  if (oi.mirror_y == RW_MIRROR_AUTO) /* the frame tells */
    oi.mirror_y = p->frame == 2 && r->loc.side == RW_SIDE_RIGHT ? RW_MIRROR_YES
                                                                : RW_MIRROR_NO;
  if (o->kind == RW_KIND_WHEEL) oi.kind = RW_KIND_WHEEL;
  r->kind = oi.kind;
  r->orient = rw__orient(p->pts.p, p->pts.n, &oi);
  p->c->info->orient |= r->orient;
  r->pts = p->pts.p;
  r->n = p->pts.n;
  return rw__emit(p->c, r, err);
}

static rw_status start_profile(rcsv *p, double km, rw_side side, rw_error *err) {
  rw_status s = finish_profile(p, err);
  if (s) return s;
  long ln = p->lr->lineno;
  int64_t b = (int64_t)floor(km / 0.0005);
  for (int64_t d = -1; d <= 1; d++) {
    dup_ent *e = dup_find(&p->dups, b + d, (int)side);
    if (e && fabs(e->km - km) <= RW__DUP_TOL_KM)
      return rw_seterr(err, RW_EDUP,
                       "%s:%ld: duplicate location: %s rail at km %.4f already "
                       "measured at km %.4f (line %ld)",
                       p->c->name, ln, rw_side_name(side), km, e->km, e->line);
  }
  if (dup_insert(&p->dups, b, (int)side, km, ln))
    return rw_seterr(err, RW_ENOMEM, "%s:%ld: out of memory", p->c->name, ln);
  rw_file_info *fi = p->c->info;
  rw_record *r = &p->rec;
  memset(r, 0, sizeof *r);
  r->type = p->type;
  r->loc.km = km;
  r->loc.side = side;
  rw__scopy(r->loc.line, sizeof r->loc.line, fi->line);
  rw__scopy(r->loc.track, sizeof r->loc.track, fi->track);
  rw__scopy(r->loc.date, sizeof r->loc.date, fi->date);
  rw__scopy(r->loc.campaign, sizeof r->loc.campaign, fi->campaign);
  r->source_line = ln;
  p->pts.n = 0;
  p->prev_idx = -1;
  p->open = 1;
  return RW_OK;
}

static const char *colname(rcsv *p, int i) {
  static const char *lng[] = {"km", "rail", "point_index", "y", "z"};
  static const char *wd[] = {"km", "rail", "n", "points"};
  return p->wide ? wd[i] : lng[i];
}

static rw_status bad_num(rcsv *p, int col, const char *at, rw_error *err) {
  char tok[32];
  size_t k = 0;
  while (at[k] && at[k] != ',' && at[k] != ';' && k + 1 < sizeof tok) {
    tok[k] = at[k];
    k++;
  }
  tok[k] = '\0';
  return rw_seterr(err, RW_EPARSE, "%s:%ld: column %s: '%s' is not a number",
                   p->c->name, p->lr->lineno, colname(p, col), tok);
}

static rw_status nonfinite(rcsv *p, int col, rw_error *err) {
  return rw_seterr(err, RW_ERANGE, "%s:%ld: column %s: NaN or infinite value",
                   p->c->name, p->lr->lineno, colname(p, col));
}

/* Parse "left"/"right" followed by ','. */
static int parse_rail(const char **pp, rw_side *side) {
  const char *s = *pp;
  while (*s == ' ') s++;
  const char *e = strchr(s, ',');
  if (!e) return -1;
  size_t n = (size_t)(e - s);
  while (n && s[n - 1] == ' ') n--;
  if (n == 4 && !strncmp(s, "left", 4)) *side = RW_SIDE_LEFT;
  else if (n == 5 && !strncmp(s, "right", 5)) *side = RW_SIDE_RIGHT;
  else return -1;
  *pp = e + 1;
  return 0;
}

static int at_end(const char *e) {
  while (*e == ' ' || *e == '\t') e++;
  return *e == '\0';
}

static rw_status row_points(rcsv *p, const char *s, double km, rw_side side,
                            rw_error *err);
static rw_status row_wide(rcsv *p, const char *s, double km, rw_side side,
                          rw_error *err);

static rw_status row(rcsv *p, char *line, size_t len, rw_error *err) {
  const char *s = line, *e;
  /* Long layout: rows of one profile repeat "km,rail,"; when this row starts
  ** with the previous row's prefix, its km and rail are the current ones. */
  if (!p->wide && p->open && p->pref_len && len > p->pref_len &&
      !memcmp(line, p->pref, p->pref_len))
    return row_points(p, line + p->pref_len, p->rec.loc.km, p->rec.loc.side, err);
  double km = rw__parse_double(s, &e);
  if (e == s || *e != ',') return e == s ? bad_num(p, 0, s, err)
      : rw_seterr(err, RW_EPARSE, "%s:%ld: column km: expected ',' after the number",
                  p->c->name, p->lr->lineno);
  if (!isfinite(km)) return nonfinite(p, 0, err);
  if (fabs(km) > 1e6) /* also keeps the duplicate buckets' int64 finite */
    return rw_seterr(err, RW_ERANGE, "%s:%ld: column km: %g km is out of range",
                     p->c->name, p->lr->lineno, km);
  s = e + 1;
  rw_side side;
  if (parse_rail(&s, &side)) {
    const char *t = s;
    while (*t == ' ') t++;
    if (!strchr(t, ','))
      return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated row (%s)", p->c->name,
                       p->lr->lineno, "missing columns");
    return rw_seterr(err, RW_EPARSE, "%s:%ld: column rail: not 'left' or 'right'",
                     p->c->name, p->lr->lineno);
  }
  if (!p->wide) {
    size_t pl = (size_t)(s - line);
    rw_status st = row_points(p, s, km, side, err);
    if (!st && pl < sizeof p->pref && p->open) { /* remember the prefix */
      memcpy(p->pref, line, pl);
      p->pref_len = pl;
    }
    return st;
  }
  return row_wide(p, s, km, side, err);
}

/* Long layout: point_index,y,z after the "km,rail," prefix. */
static rw_status row_points(rcsv *p, const char *s, double km, rw_side side,
                            rw_error *err) {
  const char *e;
  {
    double idx = rw__parse_double(s, &e);
    if (e == s) return bad_num(p, 2, s, err);
    if (*e != ',')
      return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated row (missing columns)",
                       p->c->name, p->lr->lineno);
    if (!isfinite(idx)) return nonfinite(p, 2, err);
    if (idx != floor(idx) || idx < 0 || idx > 1e9)
      return rw_seterr(err, RW_EPARSE, "%s:%ld: point_index '%g' is not an integer >= 0",
                       p->c->name, p->lr->lineno, idx);
    s = e + 1;
    double y = rw__parse_double(s, &e);
    if (e == s) return bad_num(p, 3, s, err);
    if (*e != ',')
      return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated row (missing columns)",
                       p->c->name, p->lr->lineno);
    s = e + 1;
    double z = rw__parse_double(s, &e);
    if (e == s) return bad_num(p, 4, s, err);
    if (!at_end(e))
      return rw_seterr(err, RW_EPARSE, "%s:%ld: extra text after column z",
                       p->c->name, p->lr->lineno);
    if (!isfinite(y)) return nonfinite(p, 3, err);
    if (!isfinite(z)) return nonfinite(p, 4, err);
    long li = (long)idx;
    if (!p->open || km != p->rec.loc.km || side != p->rec.loc.side ||
        (li == 0 && p->pts.n > 0)) {
      if (li != 0)
        return rw_seterr(err, RW_EPARSE,
                         "%s:%ld: a profile must start at point_index 0 (got %ld)",
                         p->c->name, p->lr->lineno, li);
      rw_status st = start_profile(p, km, side, err);
      if (st) return st;
    } else if (li <= p->prev_idx) {
      return rw_seterr(err, RW_EPARSE,
                       "%s:%ld: point_index %ld not increasing (previous %ld)",
                       p->c->name, p->lr->lineno, li, p->prev_idx);
    }
    p->prev_idx = li;
    if (rw__pts_push(&p->pts, y * p->scale, z * p->scale))
      return rw_seterr(err, RW_ENOMEM, "%s:%ld: out of memory", p->c->name,
                       p->lr->lineno);
    return RW_OK;
  }
}

/* Wide layout: n,points after the "km,rail," prefix. */
static rw_status row_wide(rcsv *p, const char *s, double km, rw_side side,
                          rw_error *err) {
  const char *e;
  double nd = rw__parse_double(s, &e);
  if (e == s) return bad_num(p, 2, s, err);
  if (*e != ',')
    return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated row (missing columns)",
                     p->c->name, p->lr->lineno);
  if (!isfinite(nd) || nd != floor(nd) || nd < 0)
    return rw_seterr(err, RW_EPARSE, "%s:%ld: column n: '%g' is not a count",
                     p->c->name, p->lr->lineno, nd);
  rw_status st = start_profile(p, km, side, err);
  if (st) return st;
  s = e + 1;
  size_t n = (size_t)nd, got = 0;
  if (n == 0)
    return rw_seterr(err, RW_EPARSE, "%s:%ld: empty profile (n = 0)", p->c->name,
                     p->lr->lineno);
  for (;;) {
    while (*s == ' ') s++;
    if (!*s) break;
    double y = rw__parse_double(s, &e);
    if (e == s) return bad_num(p, 3, s, err);
    s = e;
    double z = rw__parse_double(s, &e);
    if (e == s) {
      if (!*s)
        return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated row: point %zu has no z",
                         p->c->name, p->lr->lineno, got + 1);
      return bad_num(p, 3, s, err);
    }
    if (!isfinite(y) || !isfinite(z)) return nonfinite(p, 3, err);
    if (rw__pts_push(&p->pts, y * p->scale, z * p->scale))
      return rw_seterr(err, RW_ENOMEM, "%s:%ld: out of memory", p->c->name,
                       p->lr->lineno);
    got++;
    s = e;
    while (*s == ' ') s++;
    if (*s == ';') {
      s++;
      continue;
    }
    if (*s)
      return rw_seterr(err, RW_EPARSE, "%s:%ld: column points: expected ';' after point %zu",
                       p->c->name, p->lr->lineno, got);
  }
  if (got != n)
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: %s row: n says %zu points but the row has %zu",
                     p->c->name, p->lr->lineno,
                     got < n ? "truncated" : "bad", n, got);
  return finish_profile(p, err);
}

rw_status rw__runcsv_read(rw__ctx *c, rw__lr *lr, rw_error *err) {
  rcsv p;
  memset(&p, 0, sizeof p);
  p.c = c;
  p.lr = lr;
  rw_file_info *fi = c->info;
  char *line;
  size_t len;
  int r;
  rw_status s = RW_OK;
  /* marker */
  r = rw__lr_next(lr, &line, &len, err);
  if (r < 0) return err ? err->code : RW_EIO;
  if (r == 0 || strcmp(rw__trim(line), "# railwear-run-csv 1"))
    return rw_seterr(err, RW_EPARSE,
                     "%s:1: unknown format marker (expected '# railwear-run-csv 1')",
                     c->name);
  long colline = 0;
  while ((r = rw__lr_next(lr, &line, &len, err)) > 0) {
    char *t = rw__trim(line);
    if (t[0] == '#') {
      if ((s = header_kv(&p, t + 1, err))) return s;
      continue;
    }
    if (!t[0]) continue;
    colline = lr->lineno;
    break;
  }
  if (r < 0) return err ? err->code : RW_EIO;
  if (!colline)
    return rw_seterr(err, RW_EPARSE, "%s:%ld: truncated file: no column line",
                     c->name, lr->lineno);
  static const char *req[] = {"campaign", "date", "line", "track"};
  const char *have[] = {fi->campaign, fi->date, fi->line, fi->track};
  for (int i = 0; i < 4; i++)
    if (!have[i][0])
      return rw_seterr(err, RW_EPARSE, "%s:%ld: missing required header key '%s'",
                       c->name, colline, req[i]);
  if (!fi->units[0]) rw__scopy(fi->units, sizeof fi->units, "mm");
  if (!fi->frame[0]) rw__scopy(fi->frame, sizeof fi->frame, "sensor");
  int metres = !strcmp(fi->units, "m");
  p.scale = metres ? 1000.0 : 1.0;
  p.frame = !strcmp(fi->frame, "rail") ? 1 : !strcmp(fi->frame, "vehicle") ? 2 : 0;
  p.type = fi->type;
  squeeze(line);
  if (!strcmp(line, "km,rail,point_index,y_mm,z_mm") ||
      !strcmp(line, "km,rail,point_index,y_m,z_m")) {
    int col_m = line[strlen(line) - 1] == 'm' && line[strlen(line) - 2] == '_';
    if (col_m != metres)
      return rw_seterr(err, RW_ERANGE,
                       "%s:%ld: wrong units: columns in %s but 'units: %s'",
                       c->name, colline, col_m ? "m" : "mm", fi->units);
    p.wide = 0;
  } else if (!strcmp(line, "km,rail,n,points")) {
    p.wide = 1;
  } else {
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: unknown column line '%.60s' (expected "
                     "km,rail,point_index,y_mm,z_mm or km,rail,n,points)",
                     c->name, colline, line);
  }
  if (!c->cb) return RW_OK; /* header only */
  while ((r = rw__lr_next(lr, &line, &len, err)) > 0) {
    if (!lr->last_eol) {
      s = rw_seterr(err, RW_EPARSE,
                    "%s:%ld: truncated file: the last line has no line end",
                    c->name, lr->lineno);
      goto out;
    }
    const char *t = line;
    while (*t == ' ' || *t == '\t') t++;
    if (!*t || *t == '#') continue;
    if ((s = row(&p, line, len, err))) goto out;
  }
  if (r < 0) {
    s = err ? err->code : RW_EIO;
    goto out;
  }
  if ((s = finish_profile(&p, err))) goto out;
  if (fi->n_profiles == 0)
    s = rw_seterr(err, RW_EPARSE, "%s:%ld: no profiles after the column line",
                  c->name, lr->lineno);
out:
  free(p.pts.p);
  free(p.dups.t);
  return s;
}

/* ---- writer ------------------------------------------------------------------ */

struct rw_runcsv_writer {
  FILE *f;
  char *path;
  int wide, decimals;
  double scale; /* mm -> file units */
  char *buf;    /* stdio buffer */
};

static int hdr_ok(const char *s) { return s && s[0]; }

rw_status rw_runcsv_writer_open(const char *path, const rw_runcsv_header *h,
                                const rw_runcsv_wopts *wo,
                                rw_runcsv_writer **out, rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_runcsv_writer_open: out is NULL");
  *out = NULL;
  if (!path || !h)
    return rw_seterr(err, RW_EINVAL, "rw_runcsv_writer_open: NULL argument");
  if (!hdr_ok(h->campaign) || !hdr_ok(h->date) || !hdr_ok(h->line) ||
      !hdr_ok(h->track))
    return rw_seterr(err, RW_EINVAL,
                     "%s: header needs campaign, date, line and track", path);
  int metres = hdr_ok(h->units) && !strcmp(h->units, "m");
  if (hdr_ok(h->units) && !metres && strcmp(h->units, "mm"))
    return rw_seterr(err, RW_EINVAL, "%s: units '%s' (mm or m)", path, h->units);
  rw_runcsv_writer *w = calloc(1, sizeof *w);
  if (!w) return rw_seterr(err, RW_ENOMEM, "%s: out of memory", path);
  w->path = strdup(path);
  w->buf = malloc(1 << 16);
  w->f = fopen(path, "wb");
  if (!w->f || !w->path || !w->buf) {
    rw_status st = w->f ? rw_seterr(err, RW_ENOMEM, "%s: out of memory", path)
                        : rw_seterr(err, RW_EIO, "%s: cannot create: %s", path,
                                    strerror(errno));
    if (w->f) fclose(w->f);
    free(w->path);
    free(w->buf);
    free(w);
    return st;
  }
  setvbuf(w->f, w->buf, _IOFBF, 1 << 16);
  w->wide = wo ? wo->wide : 0;
  w->decimals = wo ? wo->decimals : 0;
  w->scale = metres ? 1e-3 : 1.0;
  fprintf(w->f, "# railwear-run-csv 1\n# campaign: %s\n# date: %s\n# line: %s\n# track: %s\n",
          h->campaign, h->date, h->line, h->track);
  if (hdr_ok(h->direction)) fprintf(w->f, "# direction: %s\n", h->direction);
  if (hdr_ok(h->vehicle)) fprintf(w->f, "# vehicle: %s\n", h->vehicle);
  fprintf(w->f, "# units: %s\n", metres ? "m" : "mm");
  if (hdr_ok(h->frame)) fprintf(w->f, "# frame: %s\n", h->frame);
  if (hdr_ok(h->rail_type)) fprintf(w->f, "# rail_type: %s\n", h->rail_type);
  if (w->wide) fputs("km,rail,n,points\n", w->f);
  else fputs(metres ? "km,rail,point_index,y_m,z_m\n" : "km,rail,point_index,y_mm,z_mm\n", w->f);
  *out = w;
  return RW_OK;
}

/* Write one number: exact (%.17g) or fixed decimals. */
static int put_num(char *b, size_t cap, double v, int dec) {
  return dec > 0 ? snprintf(b, cap, "%.*f", dec, v) : snprintf(b, cap, "%.17g", v);
}

rw_status rw_runcsv_write(rw_runcsv_writer *w, const rw_record *r, rw_error *err) {
  if (!w || !r) return rw_seterr(err, RW_EINVAL, "rw_runcsv_write: NULL argument");
  if (r->loc.side != RW_SIDE_LEFT && r->loc.side != RW_SIDE_RIGHT)
    return rw_seterr(err, RW_EINVAL, "%s: record side must be left or right", w->path);
  if (!r->n || !r->pts || !isfinite(r->loc.km))
    return rw_seterr(err, RW_EINVAL, "%s: record needs points and a finite km", w->path);
  const char *rail = r->loc.side == RW_SIDE_LEFT ? "left" : "right";
  char km[40], y[40], z[40];
  /* km to the 0.1 mm so that the profile grouping reads it back exactly */
  snprintf(km, sizeof km, w->decimals > 0 ? "%.7f" : "%.17g", r->loc.km);
  if (w->wide) {
    fprintf(w->f, "%s,%s,%zu,", km, rail, r->n);
    for (size_t i = 0; i < r->n; i++) {
      put_num(y, sizeof y, r->pts[i].y * w->scale, w->decimals);
      put_num(z, sizeof z, r->pts[i].z * w->scale, w->decimals);
      fprintf(w->f, i ? ";%s %s" : "%s %s", y, z);
    }
    fputc('\n', w->f);
  } else {
    for (size_t i = 0; i < r->n; i++) {
      put_num(y, sizeof y, r->pts[i].y * w->scale, w->decimals);
      put_num(z, sizeof z, r->pts[i].z * w->scale, w->decimals);
      fprintf(w->f, "%s,%s,%zu,%s,%s\n", km, rail, i, y, z);
    }
  }
  if (ferror(w->f)) return rw_seterr(err, RW_EIO, "%s: write error", w->path);
  return RW_OK;
}

rw_status rw_runcsv_writer_close(rw_runcsv_writer *w, rw_error *err) {
  if (!w) return RW_OK;
  rw_status s = RW_OK;
  if (fclose(w->f) != 0) s = rw_seterr(err, RW_EIO, "%s: write error on close", w->path);
  free(w->buf);
  free(w->path);
  free(w);
  return s;
}
