/* railwear io: MiniProf (.ban/.whl Key=Value, old MINIPROF, multi-part .mpt)
** and SIMPACK (.prr/.prw) profile files.  See doc/formats.md. */
#include <ctype.h>
#include <math.h>
#include <string.h>

#include "io_internal.h"

#define RW__MIN_POINTS 10

/* Metadata of one MiniProf profile (file keys overlaid by section keys). */
typedef struct mp_meta {
  rw_location loc;
  rw_profile_type type;
  int kind;            /* -1 unknown */
  double xoff, yoff;   /* XOffset / YOffset, mm */
  int col_x, col_y;    /* column indices of X and Y (0-based) */
  int ncols_min;       /* at least this many numbers a row */
  long xypoints;       /* XYPoints, -1 absent */
} mp_meta;

static int at_end_ws(const char *e) {
  while (*e == ' ' || *e == '\t') e++;
  return *e == '\0';
}

static void meta_init(mp_meta *m) {
  memset(m, 0, sizeof *m);
  m->loc.km = NAN;
  m->kind = -1;
  m->col_x = 0;
  m->col_y = 1;
  m->ncols_min = 2;
  m->xypoints = -1;
}

/* Strip MiniProf comments: everything after ", ! or %; a line whose first
** non-blank character is # is a comment. */
static char *strip_comment(char *s) {
  char *t = s;
  while (*t == ' ' || *t == '\t') t++;
  if (*t == '#') {
    *t = '\0';
    return t;
  }
  for (char *p = t; *p; p++)
    if (*p == '"' || *p == '!' || *p == '%') {
      *p = '\0';
      break;
    }
  return rw__trim(t);
}

/* "12+345.6" -> 12.3456; "12.3456" -> 12.3456.  Returns 0 on success. */
static int parse_km(const char *v, double *km) {
  const char *e;
  double a = rw__parse_double(v, &e);
  if (e == v || !isfinite(a)) return -1;
  if (*e == '+') {
    const char *f = e + 1, *g;
    double m = rw__parse_double(f, &g);
    if (g == f || !isfinite(m)) return -1;
    e = g;
    a = a + m / 1000.0;
  }
  while (*e == ' ') e++;
  if (*e && !rw__ieq(e, "km")) return -1;
  *km = a;
  return 0;
}

/* Profile type from a free-form name: "UIC60", "60E1", "UIC60.ban",
** "60E1 1:40" ... (first word, extension stripped). */
static rw_profile_type type_from(const char *v) {
  char b[64];
  size_t i = 0;
  while (*v == ' ') v++;
  while (v[i] && !isspace((unsigned char)v[i]) && v[i] != '.' && v[i] != '_' &&
         i + 1 < sizeof b) {
    b[i] = v[i];
    i++;
  }
  b[i] = '\0';
  return b[0] ? rw_profile_type_parse(b) : RW_PTYPE_UNKNOWN;
}

/* One Key=Value line into m (and file-wide fields of info). */
static rw_status meta_kv(rw__ctx *c, long ln, mp_meta *m, char *s, rw_error *err) {
  char *eq = strchr(s, '=');
  *eq = '\0';
  char *k = rw__trim(s), *v = rw__trim(eq + 1);
  rw_file_info *fi = c->info;
  if (rw__ieq(k, "Line")) {
    rw__scopy(m->loc.line, sizeof m->loc.line, v);
  } else if (rw__ieq(k, "Track")) {
    rw__scopy(m->loc.track, sizeof m->loc.track, v);
  } else if (rw__ieq(k, "Chainage") || rw__ieq(k, "KP") || rw__ieq(k, "Mileage")) {
    if (!v[0]) return RW_OK;
    double km;
    if (parse_km(v, &km))
      return rw_seterr(err, RW_EPARSE, "%s:%ld: %s '%s' is not a number",
                       c->name, ln, k, v);
    m->loc.km = rw__ieq(k, "Mileage") ? km * 1.609344 : km;
  } else if (rw__ieq(k, "Rail") || rw__ieq(k, "Side")) {
    rw_side sd = rw_side_parse(v);
    if (sd != RW_SIDE_UNKNOWN) m->loc.side = sd;
  } else if (rw__ieq(k, "Date")) {
    char d[16];
    if (v[0] && !rw__iso_date(v, d)) rw__scopy(m->loc.date, sizeof m->loc.date, d);
  } else if (rw__ieq(k, "Direction")) {
    rw__scopy(fi->direction, sizeof fi->direction, v);
  } else if (rw__ieq(k, "ReferenceProfile") || rw__ieq(k, "RailType") ||
             rw__ieq(k, "Profile")) {
    rw_profile_type t = type_from(v);
    if (t != RW_PTYPE_UNKNOWN) m->type = t;
  } else if (rw__ieq(k, "XOffset") || rw__ieq(k, "YOffset")) {
    if (!v[0]) return RW_OK;
    const char *e;
    double x = rw__parse_double(v, &e);
    if (e == v || !at_end_ws(e))
      return rw_seterr(err, RW_EPARSE, "%s:%ld: %s '%s' is not a number",
                       c->name, ln, k, v);
    if (!isfinite(x))
      return rw_seterr(err, RW_ERANGE, "%s:%ld: %s is NaN or infinite", c->name, ln, k);
    if (toupper((unsigned char)k[0]) == 'X') m->xoff = x;
    else m->yoff = x;
  } else if (rw__ieq(k, "XYPoints")) {
    const char *e;
    double x = rw__parse_double(v, &e);
    if (e != v && x >= 0 && x < 1e9) m->xypoints = (long)x; /* (long) of a huge x is UB */
  } else if (rw__ieq(k, "ColumnDef")) {
    int ix = -1, iy = -1, n = 0;
    for (char *p = v; *p;) {
      while (*p == ' ' || *p == ',') p++;
      if (!*p) break;
      char *q = p;
      while (*q && *q != ',' && *q != ' ') q++;
      if (q - p == 1 && toupper((unsigned char)*p) == 'X') ix = n;
      if (q - p == 1 && toupper((unsigned char)*p) == 'Y') iy = n;
      n++;
      p = q;
    }
    if (ix < 0 || iy < 0)
      return rw_seterr(err, RW_EPARSE, "%s:%ld: ColumnDef '%s' lacks X or Y",
                       c->name, ln, v);
    m->col_x = ix;
    m->col_y = iy;
    m->ncols_min = (ix > iy ? ix : iy) + 1;
  } else if (rw__ieq(k, "Sd") || rw__ieq(k, "Sh") || rw__ieq(k, "qR") ||
             rw__ieq(k, "WheelID") || rw__ieq(k, "DiameterTaperline")) {
    m->kind = RW_KIND_WHEEL;
  }
  return RW_OK;
}

/* Parse one data row into up to 8 numbers; returns count, -1 non-numeric
** (at *bad). */
static int parse_row(char *s, double *v, int cap, const char **bad) {
  int n = 0;
  const char *p = s, *e;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == ';') p++;
    if (!*p) return n;
    double x = rw__parse_double(p, &e);
    if (e == p) {
      *bad = p;
      return -1;
    }
    if (n < cap) v[n] = x;
    n++;
    p = e;
    if (*p && *p != ' ' && *p != '\t' && *p != ',' && *p != ';') {
      *bad = p;
      return -1;
    }
  }
}

typedef struct mp {
  rw__ctx *c;
  rw__lr *lr;
  rw_kind file_kind;
  mp_meta file, cur;
  rw__pts pts;
  long start_line;     /* first data line of the current profile */
  long n_commented;    /* commented-out data rows */
} mp;

static rw_status mp_emit(mp *p, rw_error *err) {
  rw__ctx *c = p->c;
  const rw_import_opts *o = c->o;
  mp_meta *m = &p->cur;
  if (p->pts.n == 0)
    return rw_seterr(err, RW_EPARSE, "%s:%ld: empty profile (no data rows)",
                     c->name, p->start_line ? p->start_line : p->lr->lineno);
  if (m->xypoints >= 0 && (long)p->pts.n + p->n_commented < m->xypoints)
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: truncated file: XYPoints=%ld but %zu data rows",
                     c->name, p->lr->lineno, m->xypoints,
                     p->pts.n + (size_t)p->n_commented);
  if (p->pts.n < RW__MIN_POINTS)
    return rw_seterr(err, RW_EPARSE,
                     "%s:%ld: profile has %zu point%s (at least %d needed)",
                     c->name, p->start_line, p->pts.n, p->pts.n == 1 ? "" : "s",
                     RW__MIN_POINTS);
  rw_record r;
  memset(&r, 0, sizeof r);
  r.loc = m->loc;
  r.type = m->type;
  r.kind = o->kind >= 0 ? (rw_kind)o->kind
           : m->kind >= 0 ? (rw_kind)m->kind : p->file_kind;
  r.source_line = p->start_line;
  rw__orient_in oi = {.kind = r.kind,
                      .side = r.loc.side != RW_SIDE_UNKNOWN ? r.loc.side : o->side,
                      .mirror_y = o->mirror_y,
                      .mirror_z = o->mirror_z,
                      .side_mirrors_y = 1,
                      .detect_z = 1};
  r.orient = rw__orient(p->pts.p, p->pts.n, &oi);
  c->info->orient |= r.orient;
  if (r.kind == RW_KIND_WHEEL) {
    /* MiniProf measures a wheel from its inner (flange-back) face, x = 0
    ** (EN 15313's reference: the tread datum lies 70 mm from that face).
    ** After the orientation the inner face is at y = 0; the wheel frame
    ** (doc/conventions.md) has its origin on the tread datum, so the inner
    ** face moves to y = +70 mm. */
    for (size_t i = 0; i < p->pts.n; i++) p->pts.p[i].y += 70.0;
  }
  r.pts = p->pts.p;
  r.n = p->pts.n;
  return rw__emit(c, &r, err);
}

static rw_status mp_data(mp *p, char *raw, char *s, rw_error *err) {
  rw__ctx *c = p->c;
  double v[8];
  const char *bad = NULL;
  if (!*s) {
    /* a commented-out data row counts towards XYPoints */
    const char *t = raw;
    while (*t == ' ' || *t == '\t') t++;
    if (*t == '"' || *t == '!' || *t == '%') {
      const char *e;
      rw__parse_double(t + 1, &e);
      if (e != t + 1) p->n_commented++;
    }
    return RW_OK;
  }
  int n = parse_row(s, v, 8, &bad);
  if (n < 0) {
    char tok[24];
    size_t k = 0;
    while (bad[k] && !isspace((unsigned char)bad[k]) && k + 1 < sizeof tok) {
      tok[k] = bad[k];
      k++;
    }
    tok[k] = '\0';
    return rw_seterr(err, RW_EPARSE, "%s:%ld: '%s' is not a number", c->name,
                     p->lr->lineno, tok);
  }
  if (n < p->cur.ncols_min)
    return rw_seterr(err, RW_EPARSE, "%s:%ld: %d column%s, expected at least %d%s",
                     c->name, p->lr->lineno, n, n == 1 ? "" : "s",
                     p->cur.ncols_min, p->lr->last_eol ? "" : " (truncated file)");
  double x = v[p->cur.col_x], y = v[p->cur.col_y];
  if (!isfinite(x) || !isfinite(y))
    return rw_seterr(err, RW_ERANGE, "%s:%ld: NaN or infinite value", c->name,
                     p->lr->lineno);
  if (p->pts.n == 0) p->start_line = p->lr->lineno;
  if (rw__pts_push(&p->pts, x + p->cur.xoff, y + p->cur.yoff))
    return rw_seterr(err, RW_ENOMEM, "%s:%ld: out of memory", c->name, p->lr->lineno);
  return RW_OK;
}

static void file_meta_to_info(mp *p) {
  rw_file_info *fi = p->c->info;
  mp_meta *m = &p->file;
  rw__scopy(fi->line, sizeof fi->line, m->loc.line);
  rw__scopy(fi->track, sizeof fi->track, m->loc.track);
  rw__scopy(fi->date, sizeof fi->date, m->loc.date);
  fi->type = m->type;
}

static int ends_with_ci(const char *s, const char *suf) {
  size_t a = strlen(s), b = strlen(suf);
  return a >= b && rw__ieq(s + a - b, suf);
}

static int is_section(const char *s, const char *suffix, long *num) {
  /* [ProfileNInfo] / [ProfileNPoints] */
  if (strncmp(s, "[Profile", 8)) return 0;
  const char *q = s + 8;
  long n = 0;
  int any = 0;
  while (isdigit((unsigned char)*q)) n = n * 10 + (*q++ - '0'), any = 1;
  if (!any) n = 1;
  size_t ls = strlen(suffix);
  if (strncmp(q, suffix, ls) || q[ls] != ']') return 0;
  *num = n;
  return 1;
}

rw_status rw__miniprof_read(rw__ctx *c, rw__lr *lr, rw_import_format fmt,
                            rw_error *err) {
  mp p;
  memset(&p, 0, sizeof p);
  p.c = c;
  p.lr = lr;
  meta_init(&p.file);
  p.file_kind = ends_with_ci(c->path, ".whl") ? RW_KIND_WHEEL : RW_KIND_RAIL;
  char *line;
  size_t len;
  int r;
  rw_status s = RW_OK;
  int in_data = 0;
  /* mpt: 0 none, 1 FileInfo, 2 ProfileInfo, 3 ProfilePoints */
  int sect = 0;
  while ((r = rw__lr_next(lr, &line, &len, err)) > 0) {
    if (fmt == RW_FMT_MINIPROF_OLD && lr->lineno <= 3 && strstr(line, "MINIWHEELPROF"))
      p.file_kind = RW_KIND_WHEEL;
    char raw[64];
    rw__scopy(raw, sizeof raw, line);
    int blank = 1;
    for (const char *t = line; *t; t++)
      if (*t != ' ' && *t != '\t') {
        blank = 0;
        break;
      }
    char *st = strip_comment(line);
    if (fmt == RW_FMT_MINIPROF_MPT) {
      long num;
      if (st[0] == '[') {
        if (sect == 3 && (s = mp_emit(&p, err))) goto out;
        if (!strcmp(st, "[FileInfo]")) {
          sect = 1;
        } else if (is_section(st, "Info", &num)) {
          sect = 2;
          p.cur = p.file;
        } else if (is_section(st, "Points", &num)) {
          if (sect != 2) p.cur = p.file;
          sect = 3;
          p.pts.n = 0;
          p.n_commented = 0;
          p.start_line = 0;
        } else {
          sect = 0; /* unknown section: ignored */
        }
        continue;
      }
      if (!st[0]) {
        if (sect == 3 && (s = mp_data(&p, raw, st, err))) goto out;
        continue;
      }
      if (sect == 1 || sect == 2) {
        if (!strchr(st, '=')) continue; /* free text in an info section */
        if ((s = meta_kv(c, lr->lineno, sect == 1 ? &p.file : &p.cur, st, err)))
          goto out;
        if (sect == 1) file_meta_to_info(&p);
      } else if (sect == 3) {
        if (strchr(st, '=')) {
          if ((s = meta_kv(c, lr->lineno, &p.cur, st, err))) goto out;
        } else if ((s = mp_data(&p, raw, st, err))) {
          goto out;
        }
      }
      continue;
    }
    if (!in_data) {
      if (blank) {
        in_data = 1;
        p.cur = p.file;
        continue;
      }
      if (!st[0]) continue;
      if (strchr(st, '=')) {
        if ((s = meta_kv(c, lr->lineno, &p.file, st, err))) goto out;
        file_meta_to_info(&p);
        continue;
      }
      if (fmt == RW_FMT_MINIPROF_OLD) continue; /* free header text */
      /* Key=Value file whose data follow without an empty line */
      double v[8];
      const char *bad;
      char tmp[256];
      rw__scopy(tmp, sizeof tmp, st);
      if (parse_row(tmp, v, 8, &bad) < 2) continue; /* free header text */
      in_data = 1;
      p.cur = p.file;
    }
    if (strchr(st, '=')) {
      if ((s = meta_kv(c, lr->lineno, &p.cur, st, err))) goto out;
      continue;
    }
    if ((s = mp_data(&p, raw, st, err))) goto out;
  }
  if (r < 0) {
    s = err ? err->code : RW_EIO;
    goto out;
  }
  if (fmt == RW_FMT_MINIPROF_MPT) {
    if (sect == 3) s = mp_emit(&p, err);
    else if (c->info->n_profiles == 0)
      s = rw_seterr(err, RW_EPARSE, "%s:%ld: no [ProfileNPoints] section",
                    c->name, lr->lineno);
  } else {
    if (!in_data)
      s = rw_seterr(err, RW_EPARSE,
                    "%s:%ld: truncated file: no empty line before the data",
                    c->name, lr->lineno);
    else
      s = mp_emit(&p, err);
  }
  if (!s) c->info->kind = c->info->n_profiles ? c->info->kind : p.file_kind;
out:
  free(p.pts.p);
  return s;
}

/* ---- SIMPACK ---------------------------------------------------------------- */

rw_status rw__simpack_read(rw__ctx *c, rw__lr *lr, rw_error *err) {
  const rw_import_opts *o = c->o;
  char *line;
  size_t len;
  int r;
  rw_status s = RW_OK;
  int block = 0; /* 1 header, 2 spline, 3 points */
  int ptype = -1, done = 0;
  double lenf = 1000.0;
  rw__pts pts = {0};
  long start = 0;
  if (ends_with_ci(c->path, ".prw")) ptype = 1;
  else if (ends_with_ci(c->path, ".prr")) ptype = 0;
  while ((r = rw__lr_next(lr, &line, &len, err)) > 0) {
    char *bang = strchr(line, '!');
    if (bang) *bang = '\0';
    char *st = rw__trim(line);
    if (!st[0]) continue;
    if (!strcmp(st, "header.begin")) { block = 1; continue; }
    if (!strcmp(st, "spline.begin")) { block = 2; continue; }
    if (!strcmp(st, "point.begin")) { block = 3; start = 0; pts.n = 0; continue; }
    if (!strcmp(st, "point.end")) { block = 2; done = 1; continue; }
    if (!strcmp(st, "header.end") || !strcmp(st, "spline.end")) { block = 0; continue; }
    if (block == 1 || block == 2) {
      char *eq = strchr(st, '=');
      if (!eq) continue;
      *eq = '\0';
      char *k = rw__trim(st), *v = rw__trim(eq + 1);
      const char *e;
      double x = rw__parse_double(v, &e);
      if (block == 1 && !strcmp(k, "type") && e != v) ptype = x != 0.0;
      if (block == 2 && !strcmp(k, "units.len.f")) {
        if (e == v || !isfinite(x) || x <= 0) {
          s = rw_seterr(err, RW_ERANGE, "%s:%ld: wrong units: units.len.f '%s'",
                        c->name, lr->lineno, v);
          goto out;
        }
        lenf = x;
      }
      continue;
    }
    if (block == 3) {
      double v[3];
      const char *bad = NULL;
      int n = parse_row(st, v, 3, &bad);
      if (n < 0) {
        s = rw_seterr(err, RW_EPARSE, "%s:%ld: '%.20s' is not a number", c->name,
                      lr->lineno, bad);
        goto out;
      }
      if (n < 2) {
        s = rw_seterr(err, RW_EPARSE, "%s:%ld: a point needs y and z", c->name,
                      lr->lineno);
        goto out;
      }
      if (!isfinite(v[0]) || !isfinite(v[1])) {
        s = rw_seterr(err, RW_ERANGE, "%s:%ld: NaN or infinite value", c->name,
                      lr->lineno);
        goto out;
      }
      if (!start) start = lr->lineno;
      if (rw__pts_push(&pts, v[0] * 1000.0 / lenf, v[1] * 1000.0 / lenf)) {
        s = rw_seterr(err, RW_ENOMEM, "%s: out of memory", c->name);
        goto out;
      }
    }
  }
  if (r < 0) {
    s = err ? err->code : RW_EIO;
    goto out;
  }
  if (!done) {
    s = rw_seterr(err, RW_EPARSE, "%s:%ld: truncated file: no point.end",
                  c->name, lr->lineno);
    goto out;
  }
  if (pts.n < RW__MIN_POINTS) {
    s = rw_seterr(err, RW_EPARSE, "%s:%ld: profile has %zu points (at least %d needed)",
                  c->name, start ? start : lr->lineno, pts.n, RW__MIN_POINTS);
    goto out;
  }
  rw_record rec;
  memset(&rec, 0, sizeof rec);
  rec.loc.km = NAN;
  rec.kind = o->kind >= 0 ? (rw_kind)o->kind
             : ptype == 1 ? RW_KIND_WHEEL : RW_KIND_RAIL;
  rec.source_line = start;
  rw__orient_in oi = {.kind = rec.kind, .side = o->side, .mirror_y = o->mirror_y,
                      .mirror_z = o->mirror_z, .side_mirrors_y = 0, .detect_z = 1};
  rec.orient = rw__orient(pts.p, pts.n, &oi);
  c->info->orient |= rec.orient;
  rec.pts = pts.p;
  rec.n = pts.n;
  s = rw__emit(c, &rec, err);
out:
  free(pts.p);
  return s;
}
