/*
** forecast/limits.c: wear limits per rail type, speed class and figure.
**
** Built-in table (REFERENCE.md section 5; doc/forecast.md):
**   - ProRail [B]: plan = BW (assessment value), limit = VW (safety value),
**     mm.  54E1 vertical 13/15 above 40 km/h, 15/17 at or below; horizontal
**     16/18 (<= 40 km/h), 13/15 (41..100), 10/12 (101..160).  60E1 and
**     60E2 vertical 16/20 (> 40 km/h), 19/23 (<= 40); horizontal as 54E1.
**   - Bane NOR [A]: total wear t = h + s1/2 + s2/2 with t_max 60E1 20 mm,
**     54E1 14 mm, 54E2 17 mm (not a railwear type), 49E1 12..19 mm (12 mm,
**     the strict end, is used).  No plan level is published: plan = NAN.
**   - paper 001 (Meghoe et al. 2017) [A]: 12.5 mm vertical wear triggers
**     replacement of 54E1 (option, replaces the ProRail 54E1 W1 rows).
**
** File format (CSV, '#' comments, a header line is allowed):
**   rail_type,v_min_kmh,v_max_kmh,figure,plan_mm,limit_mm[,source]
** A row applies when v_min_kmh < speed <= v_max_kmh; rail_type "*" is any
** type; plan_mm may be empty.
*/
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "common/rw_util.h"
#include "railwear/forecast.h"

typedef struct lim_row {
  int any_type;
  rw_profile_type type;
  double vmin, vmax;
  rw_fc_figure fig;
  double plan, limit;
  char source[32];
} lim_row;

struct rw_limits {
  lim_row *rows;
  size_t n, cap;
};

static rw_status add_row(rw_limits *l, const lim_row *r, rw_error *err) {
  if (l->n == l->cap) {
    size_t nc = l->cap ? 2 * l->cap : 32;
    lim_row *p = realloc(l->rows, nc * sizeof *p);
    if (!p) return rw_seterr(err, RW_ENOMEM, "limits: out of memory");
    l->rows = p;
    l->cap = nc;
  }
  l->rows[l->n++] = *r;
  return RW_OK;
}

static rw_status add(rw_limits *l, rw_profile_type t, double vmin, double vmax,
                     rw_fc_figure f, double plan, double lim, const char *src,
                     rw_error *err) {
  lim_row r = {0, t, vmin, vmax, f, plan, lim, ""};
  snprintf(r.source, sizeof r.source, "%s", src);
  return add_row(l, &r, err);
}

rw_status rw_limits_open_default(int paper001_trigger, rw_limits **out, rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw_limits_open_default: NULL out");
  *out = NULL;
  rw_limits *l = calloc(1, sizeof *l);
  if (!l) return rw_seterr(err, RW_ENOMEM, "limits: out of memory");
  const double INF = INFINITY;
  rw_status st = RW_OK;
#define ADD(...)                                                                    \
  do {                                                                              \
    if (st == RW_OK) st = add(l, __VA_ARGS__, err);                                 \
  } while (0)
  /* vertical (W1) */
  if (paper001_trigger) {
    ADD(RW_PTYPE_54E1, 0, INF, RW_FIG_W1, NAN, 12.5, "paper 001");
  } else {
    ADD(RW_PTYPE_54E1, 40, INF, RW_FIG_W1, 13, 15, "ProRail");
    ADD(RW_PTYPE_54E1, 0, 40, RW_FIG_W1, 15, 17, "ProRail");
  }
  rw_profile_type big[2] = {RW_PTYPE_60E1, RW_PTYPE_60E2};
  for (int i = 0; i < 2; i++) {
    ADD(big[i], 40, INF, RW_FIG_W1, 16, 20, "ProRail");
    ADD(big[i], 0, 40, RW_FIG_W1, 19, 23, "ProRail");
  }
  /* horizontal (W2): same for 54E1, 60E1, 60E2; none published above 160 */
  rw_profile_type hz[3] = {RW_PTYPE_54E1, RW_PTYPE_60E1, RW_PTYPE_60E2};
  for (int i = 0; i < 3; i++) {
    ADD(hz[i], 0, 40, RW_FIG_W2, 16, 18, "ProRail");
    ADD(hz[i], 40, 100, RW_FIG_W2, 13, 15, "ProRail");
    ADD(hz[i], 100, 160, RW_FIG_W2, 10, 12, "ProRail");
  }
  /* total wear (Bane NOR) */
  ADD(RW_PTYPE_60E1, 0, INF, RW_FIG_TOTAL, NAN, 20, "Bane NOR");
  ADD(RW_PTYPE_54E1, 0, INF, RW_FIG_TOTAL, NAN, 14, "Bane NOR");
  ADD(RW_PTYPE_49E1, 0, INF, RW_FIG_TOTAL, NAN, 12, "Bane NOR");
#undef ADD
  if (st != RW_OK) {
    rw_limits_close(l);
    return st;
  }
  *out = l;
  return RW_OK;
}

static int parse_num(const char *s, double *v, int allow_empty) {
  if (!*s) {
    if (!allow_empty) return -1;
    *v = NAN;
    return 0;
  }
  if (!strcasecmp(s, "inf")) {
    *v = INFINITY;
    return 0;
  }
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return (errno || *end) ? -1 : 0;
}

static int parse_type(const char *s, lim_row *r) {
  static const struct {
    const char *n;
    rw_profile_type t;
  } tab[] = {{"60E1", RW_PTYPE_60E1}, {"UIC60", RW_PTYPE_60E1}, {"54E1", RW_PTYPE_54E1},
             {"UIC54", RW_PTYPE_54E1}, {"60E2", RW_PTYPE_60E2}, {"49E1", RW_PTYPE_49E1}};
  if (!strcmp(s, "*")) {
    r->any_type = 1;
    return 0;
  }
  for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
    if (!strcasecmp(s, tab[i].n)) {
      r->type = tab[i].t;
      return 0;
    }
  return -1;
}

rw_status rw_limits_open_file(const char *path, rw_limits **out, rw_error *err) {
  if (!path || !out) return rw_seterr(err, RW_EINVAL, "rw_limits_open_file: NULL argument");
  *out = NULL;
  FILE *fp = fopen(path, "r");
  if (!fp) return rw_seterr(err, RW_EIO, "%s: cannot open: %s", path, strerror(errno));
  rw_limits *l = calloc(1, sizeof *l);
  if (!l) {
    fclose(fp);
    return rw_seterr(err, RW_ENOMEM, "limits: out of memory");
  }
  char line[1024];
  long ln = 0;
  rw_status st = RW_OK;
  while (st == RW_OK && fgets(line, sizeof line, fp)) {
    ln++;
    char *h = strchr(line, '#');
    if (h) *h = '\0';
    char *s = rw__trim(line);
    if (!*s) continue;
    char *fld[8];
    int nf = rw__split(s, ',', fld, 8);
    if (!strcasecmp(fld[0], "rail_type")) continue; /* header */
    if (nf < 6 || nf > 7) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: expected 6 or 7 fields, got %d", path, ln, nf);
      break;
    }
    lim_row r = {0};
    if (parse_type(fld[0], &r)) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: unknown rail type '%s'", path, ln, fld[0]);
      break;
    }
    if (parse_num(fld[1], &r.vmin, 0) || parse_num(fld[2], &r.vmax, 0) || r.vmin > r.vmax) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: bad speed range '%s'..'%s' (km/h)", path, ln,
                     fld[1], fld[2]);
      break;
    }
    if (rw_fc_figure_parse(fld[3], &r.fig, NULL) != RW_OK) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: unknown figure '%s'", path, ln, fld[3]);
      break;
    }
    if (parse_num(fld[4], &r.plan, 1) || parse_num(fld[5], &r.limit, 0) ||
        !isfinite(r.limit) || r.limit <= 0.0) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: bad plan/limit '%s','%s'", path, ln, fld[4],
                     fld[5]);
      break;
    }
    snprintf(r.source, sizeof r.source, "%s", nf == 7 ? fld[6] : path);
    st = add_row(l, &r, err);
  }
  if (st == RW_OK && ferror(fp)) st = rw_seterr(err, RW_EIO, "%s: read error", path);
  fclose(fp);
  if (st == RW_OK && l->n == 0) st = rw_seterr(err, RW_EPARSE, "%s: no limit rows", path);
  if (st != RW_OK) {
    rw_limits_close(l);
    return st;
  }
  *out = l;
  return RW_OK;
}

void rw_limits_close(rw_limits *l) {
  if (!l) return;
  free(l->rows);
  free(l);
}

rw_status rw_limits_lookup(const rw_limits *l, rw_profile_type type, double speed_kmh,
                           rw_fc_figure f, rw_fc_limit *out, rw_error *err) {
  if (!l || !out) return rw_seterr(err, RW_EINVAL, "rw_limits_lookup: NULL argument");
  out->plan = out->limit = NAN;
  out->source[0] = '\0';
  const lim_row *best = NULL;
  for (size_t i = 0; i < l->n; i++) {
    const lim_row *r = &l->rows[i];
    if (r->fig != f || (!r->any_type && r->type != type)) continue;
    if (isfinite(speed_kmh)) {
      if (speed_kmh > r->vmin && speed_kmh <= r->vmax) {
        best = r;
        break;
      }
    } else if (!best || r->limit < best->limit) {
      best = r; /* unknown speed: the strictest row */
    }
  }
  if (!best)
    return rw_seterr(err, RW_ENOTFOUND, "no %s limit for rail type %d at %g km/h",
                     rw_fc_figure_name(f), (int)type, speed_kmh);
  out->plan = best->plan;
  out->limit = best->limit;
  snprintf(out->source, sizeof out->source, "%s", best->source);
  return RW_OK;
}
