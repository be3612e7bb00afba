/* railwear io: chunked line reader, number parser, orientation, helpers. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "io_internal.h"

/* ---- line reader ---------------------------------------------------------- */

rw_status rw__lr_open(rw__lr *r, const char *path, int hash,
                      const rw_import_opts *o, rw_error *err) {
  memset(r, 0, sizeof *r);
  r->path = path;
  r->f = fopen(path, "rb");
  if (!r->f)
    return rw_seterr(err, RW_EIO, "%s: cannot open: %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(r->f), &st) == 0 && S_ISREG(st.st_mode))
    r->total = (uint64_t)st.st_size;
  r->cap = RW__CHUNK + 1;
  r->buf = malloc(r->cap);
  if (!r->buf) {
    fclose(r->f);
    r->f = NULL;
    return rw_seterr(err, RW_ENOMEM, "%s: out of memory", path);
  }
  if (hash) {
    r->xx = XXH3_createState();
    if (!r->xx) {
      rw__lr_close(r);
      return rw_seterr(err, RW_ENOMEM, "%s: out of memory", path);
    }
    XXH3_128bits_reset(r->xx);
  }
  if (o) {
    r->progress = o->progress;
    r->pud = o->progress_ud;
  }
  return RW_OK;
}

void rw__lr_close(rw__lr *r) {
  if (r->f) fclose(r->f);
  free(r->buf);
  if (r->xx) XXH3_freeState(r->xx);
  memset(r, 0, sizeof *r);
}

/* Read more bytes after the unconsumed tail; 0 ok (maybe eof), -1 error. */
static int lr_fill(rw__lr *r, rw_error *err) {
  if (r->pos > 0) {
    memmove(r->buf, r->buf + r->pos, r->len - r->pos);
    r->len -= r->pos;
    r->pos = 0;
  }
  if (r->cap - 1 - r->len < RW__CHUNK / 2) { /* a very long line: grow */
    size_t nc = 2 * r->cap;
    char *nb = realloc(r->buf, nc);
    if (!nb) {
      rw_seterr(err, RW_ENOMEM, "%s:%ld: out of memory", r->path, r->lineno + 1);
      return -1;
    }
    r->buf = nb;
    r->cap = nc;
  }
  size_t want = r->cap - 1 - r->len;
  size_t got = fread(r->buf + r->len, 1, want, r->f);
  if (got < want) {
    if (ferror(r->f)) {
      rw_seterr(err, RW_EIO, "%s: read error: %s", r->path, strerror(errno));
      return -1;
    }
    r->eof = 1;
  }
  if (got) {
    if (r->xx) XXH3_128bits_update(r->xx, r->buf + r->len, got);
    r->len += got;
    r->done += got;
  }
  if (r->progress && (got || r->eof)) r->progress(r->pud, r->done, r->total);
  return 0;
}

int rw__lr_next(rw__lr *r, char **line, size_t *len, rw_error *err) {
  for (;;) {
    char *start = r->buf + r->pos;
    size_t avail = r->len - r->pos;
    char *nl = avail ? memchr(start, '\n', avail) : NULL;
    if (nl || (r->eof && avail)) {
      size_t l = nl ? (size_t)(nl - start) : avail;
      r->last_eol = nl != NULL;
      r->pos += l + (nl ? 1 : 0);
      if (l && start[l - 1] == '\r') l--;
      start[l] = '\0'; /* overwrites '\n' (or the spare byte at the end) */
      r->lineno++;
      if (r->lineno == 1 && l >= 3 && !memcmp(start, "\xEF\xBB\xBF", 3)) {
        start += 3; /* UTF-8 byte order mark */
        l -= 3;
      }
      *line = start;
      *len = l;
      return 1;
    }
    if (r->eof) return 0;
    if (lr_fill(r, err) < 0) return -1;
  }
}

rw_status rw__lr_drain(rw__lr *r, rw_error *err) {
  while (!r->eof) {
    r->pos = r->len; /* discard */
    if (lr_fill(r, err) < 0) return err ? err->code : RW_EIO;
  }
  return RW_OK;
}

void rw__lr_hash(rw__lr *r, char hex[33]) {
  hex[0] = '\0';
  if (!r->xx) return;
  XXH128_hash_t h = XXH3_128bits_digest(r->xx);
  snprintf(hex, 33, "%016llx%016llx", (unsigned long long)h.high64,
           (unsigned long long)h.low64);
}

rw_status rw_file_hash_hex(const char *path, char hex[33], rw_error *err) {
  if (!path || !hex) return rw_seterr(err, RW_EINVAL, "rw_file_hash_hex: NULL argument");
  rw__lr r;
  rw_status s = rw__lr_open(&r, path, 1, NULL, err);
  if (s) return s;
  s = rw__lr_drain(&r, err);
  if (!s) rw__lr_hash(&r, hex);
  rw__lr_close(&r);
  return s;
}

/* ---- numbers -------------------------------------------------------------- */

static const double p10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                             1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                             1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

double rw__parse_double(const char *s, const char **end) {
  const char *p = s;
  while (*p == ' ' || *p == '\t') p++;
  const char *start = p;
  int neg = 0;
  if (*p == '-' || *p == '+') neg = *p++ == '-';
  uint64_t m = 0;
  int nd = 0, exp10 = 0, any = 0, overflow = 0;
  while (*p >= '0' && *p <= '9') {
    any = 1;
    if (nd < 19) {
      m = m * 10 + (uint64_t)(*p - '0');
      if (m) nd++;
    } else {
      overflow = 1;
      exp10++;
    }
    p++;
  }
  if (*p == '.') {
    p++;
    while (*p >= '0' && *p <= '9') {
      any = 1;
      if (nd < 19) {
        m = m * 10 + (uint64_t)(*p - '0');
        if (m) nd++;
        exp10--;
      } else {
        overflow = 1;
      }
      p++;
    }
  }
  if (!any) {
    /* nan, inf or garbage: let strtod decide */
    char *e;
    double v = strtod(start, &e);
    *end = e == start ? s : e;
    return e == start ? 0.0 : v;
  }
  if (*p == 'e' || *p == 'E') {
    const char *q = p + 1;
    int eneg = 0, ev = 0, edig = 0;
    if (*q == '-' || *q == '+') eneg = *q++ == '-';
    while (*q >= '0' && *q <= '9') {
      if (ev < 10000) ev = ev * 10 + (*q - '0');
      q++;
      edig = 1;
    }
    if (edig) {
      exp10 += eneg ? -ev : ev;
      p = q;
    }
  }
  *end = p;
  if (!overflow && m <= (UINT64_C(1) << 53) && exp10 >= -22 && exp10 <= 22) {
    double v = (double)m;
    v = exp10 < 0 ? v / p10[-exp10] : v * p10[exp10];
    return neg ? -v : v;
  }
  char *e;
  double v = strtod(start, &e);
  *end = e;
  return v;
}

/* ---- strings ---------------------------------------------------------------- */

int rw__ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) return 0;
  return *a == *b;
}

void rw__scopy(char *dst, size_t cap, const char *src) {
  if (!cap) return;
  size_t n = strlen(src);
  if (n >= cap) n = cap - 1;
  memcpy(dst, src, n);
  dst[n] = '\0';
}

const char *rw__basename(const char *path) {
  const char *b = strrchr(path, '/');
  return b ? b + 1 : path;
}

static int is_leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int rw__iso_date(const char *s, char out[16]) {
  int a, b, c;
  char s1, s2;
  int n = 0;
  while (*s == ' ') s++;
  if (sscanf(s, "%d%c%d%c%d%n", &a, &s1, &b, &s2, &c, &n) != 5) return -1;
  if (s1 != s2 || (s1 != '-' && s1 != '/' && s1 != '.')) return -1;
  if (s[n] && s[n] != ' ' && s[n] != 'T' && s[n] != '\t') return -1;
  int y, mo, d;
  if (a > 999) {
    y = a, mo = b, d = c;
  } else if (c > 999) {
    y = c, mo = b, d = a;
  } else {
    return -1;
  }
  static const int mdays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (y < 1 || y > 9999 || mo < 1 || mo > 12 || d < 1) return -1;
  if (d > mdays[mo - 1] + (mo == 2 && is_leap(y))) return -1;
  char tmp[40];
  snprintf(tmp, sizeof tmp, "%04d-%02d-%02d", y, mo, d);
  rw__scopy(out, 16, tmp);
  return 0;
}

/* ---- orientation ------------------------------------------------------------ */

unsigned rw__orient(rw_pt2 *pts, size_t n, const rw__orient_in *in) {
  unsigned fl = 0;
  if (n < 2) return 0;
  int mz = in->mirror_z == RW_MIRROR_YES;
  if (in->mirror_z == RW_MIRROR_AUTO && in->detect_z) {
    /* The profile is a bump over the chord of its end points: a rail head
    ** must bulge upwards, a wheel flange downwards. */
    double uy = pts[n - 1].y - pts[0].y, uz = pts[n - 1].z - pts[0].z;
    double L = hypot(uy, uz);
    if (L > 0) {
      double ny = -uz / L, nz = uy / L; /* left normal of the chord */
      double best = 0;
      for (size_t i = 1; i + 1 < n; i++) {
        double d = (pts[i].y - pts[0].y) * ny + (pts[i].z - pts[0].z) * nz;
        if (fabs(d) > fabs(best)) best = d;
      }
      double up = best * nz; /* > 0: the bump lies above the chord */
      if (fabs(best) > 1e-6 && fabs(nz) > 1e-9) {
        fl |= RW_ORIENT_Z_DETECTED;
        mz = in->kind == RW_KIND_RAIL ? up < 0 : up > 0;
      }
    }
  }
  if (mz) {
    for (size_t i = 0; i < n; i++) pts[i].z = -pts[i].z;
    fl |= RW_ORIENT_MIRRORED_Z;
  }
  int my = 0;
  if (in->mirror_y != RW_MIRROR_AUTO) {
    my = in->mirror_y == RW_MIRROR_YES;
    fl |= RW_ORIENT_Y_DETECTED;
  } else if (in->kind == RW_KIND_WHEEL) {
    /* the flange (lowest point) lies towards +y */
    size_t k = 0;
    double ymin = pts[0].y, ymax = pts[0].y;
    for (size_t i = 1; i < n; i++) {
      if (pts[i].z < pts[k].z) k = i;
      if (pts[i].y < ymin) ymin = pts[i].y;
      if (pts[i].y > ymax) ymax = pts[i].y;
    }
    my = pts[k].y < 0.5 * (ymin + ymax);
    fl |= RW_ORIENT_Y_DETECTED;
  } else if (in->side_mirrors_y && in->side != RW_SIDE_UNKNOWN) {
    my = in->side == RW_SIDE_RIGHT;
    fl |= RW_ORIENT_Y_DETECTED | RW_ORIENT_Y_ASSUMED;
  } else {
    fl |= RW_ORIENT_Y_UNKNOWN;
  }
  if (my) {
    for (size_t i = 0; i < n; i++) pts[i].y = -pts[i].y;
    fl |= RW_ORIENT_MIRRORED_Y;
  }
  int rev = in->kind == RW_KIND_RAIL ? pts[0].y > pts[n - 1].y
                                     : pts[0].y < pts[n - 1].y;
  if (rev) {
    for (size_t i = 0, j = n - 1; i < j; i++, j--) {
      rw_pt2 t = pts[i];
      pts[i] = pts[j];
      pts[j] = t;
    }
    fl |= RW_ORIENT_REVERSED;
  }
  return fl;
}

/* ---- record delivery ---------------------------------------------------- */

rw_status rw__emit(rw__ctx *c, rw_record *r, rw_error *err) {
  const rw_import_opts *o = c->o;
  if (r->type == RW_PTYPE_UNKNOWN) r->type = o->type;
  if (r->loc.side == RW_SIDE_UNKNOWN) r->loc.side = o->side;
  if (isnan(r->loc.km)) r->loc.km = o->km;
  if (!r->loc.line[0]) rw__scopy(r->loc.line, sizeof r->loc.line, o->line);
  if (!r->loc.track[0]) rw__scopy(r->loc.track, sizeof r->loc.track, o->track);
  if (!r->loc.date[0]) rw__scopy(r->loc.date, sizeof r->loc.date, o->date);
  if (!r->loc.campaign[0])
    rw__scopy(r->loc.campaign, sizeof r->loc.campaign, o->campaign);
  r->source = c->path;
  if (c->info) {
    if (c->info->n_profiles == 0) c->info->kind = r->kind;
    c->info->n_profiles++;
    c->info->n_points += (long)r->n;
  }
  if (c->cb && c->cb(c->ud, r))
    return rw_seterr(err, RW_EINTERNAL,
                     "%s:%ld: import stopped by the record callback", c->name,
                     r->source_line);
  return RW_OK;
}
