/*
** forecast/segments.c: cut a track into forecast segments, from the layout
** file (doc/format-layout.md) or as fixed blocks.
*/
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/rw_util.h"
#include "railwear/forecast.h"

rw_status rw_fc_segments_blocks(double km_min, double km_max, double block_km,
                                rw_segment *out, size_t cap, size_t *n, rw_error *err) {
  if (!n || !(block_km > 0.0) || !isfinite(km_min) || !isfinite(km_max) || km_max < km_min)
    return rw_seterr(err, RW_EINVAL, "rw_fc_segments_blocks: bad range %g..%g or block %g km",
                     km_min, km_max, block_km);
  /* a small tolerance so that 2.000 km / 0.1 does not open a new block */
  double k0 = floor(km_min / block_km + 1e-9);
  double k1 = floor(km_max / block_km + 1e-9);
  size_t cnt = (size_t)(k1 - k0) + 1;
  if (k1 > k0 && fabs(km_max - k1 * block_km) < 1e-9) cnt--; /* ends on a boundary */
  *n = cnt;
  if (!out) return cap ? rw_seterr(err, RW_EINVAL, "rw_fc_segments_blocks: NULL out") : RW_OK;
  if (cap < cnt)
    return rw_seterr(err, RW_ERANGE, "rw_fc_segments_blocks: %zu segments, room for %zu", cnt,
                     cap);
  for (size_t i = 0; i < cnt; i++) {
    rw_segment *s = &out[i];
    memset(s, 0, sizeof *s);
    s->km_start = (k0 + (double)i) * block_km;
    s->km_end = s->km_start + block_km;
    snprintf(s->kind, sizeof s->kind, "block");
    s->radius_m = NAN;
    snprintf(s->name, sizeof s->name, "%.3f-%.3f", s->km_start, s->km_end);
  }
  return RW_OK;
}

rw_status rw_fc_segments_layout(const char *path, rw_segment *out, size_t cap, size_t *n,
                                rw_error *err) {
  if (!path || !n) return rw_seterr(err, RW_EINVAL, "rw_fc_segments_layout: NULL argument");
  FILE *fp = fopen(path, "r");
  if (!fp) return rw_seterr(err, RW_EIO, "%s: cannot open: %s", path, strerror(errno));
  char line[1024];
  long ln = 0;
  size_t cnt = 0;
  double prev_end = NAN;
  rw_status st = RW_OK;
  while (fgets(line, sizeof line, fp)) {
    ln++;
    char *s = rw__trim(line);
    if (!*s || *s == '#') continue;
    if (!strncmp(s, "km_start", 8)) continue; /* header */
    char *f[6];
    int nf = rw__split(s, ',', f, 6);
    if (nf != 5) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: expected 5 fields (km_start,km_end,kind,radius_m,"
                     "cant_mm), got %d", path, ln, nf);
      break;
    }
    char *e0, *e1;
    double a = strtod(f[0], &e0), b = strtod(f[1], &e1);
    if (*e0 || *e1 || !*f[0] || !*f[1] || !(b > a)) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: bad km range '%s'..'%s'", path, ln, f[0], f[1]);
      break;
    }
    if (strcmp(f[2], "straight") && strcmp(f[2], "transition") && strcmp(f[2], "curve")) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: unknown kind '%s'", path, ln, f[2]);
      break;
    }
    if (isfinite(prev_end) && fabs(a - prev_end) > 1e-6) {
      st = rw_seterr(err, RW_EPARSE, "%s:%ld: element starts at %.3f km, previous ended at %.3f",
                     path, ln, a, prev_end);
      break;
    }
    prev_end = b;
    double r = NAN;
    if (*f[3]) {
      char *e;
      r = strtod(f[3], &e);
      if (*e) {
        st = rw_seterr(err, RW_EPARSE, "%s:%ld: bad radius '%s'", path, ln, f[3]);
        break;
      }
    }
    if (out && cnt < cap) {
      rw_segment *sg = &out[cnt];
      memset(sg, 0, sizeof *sg);
      sg->km_start = a;
      sg->km_end = b;
      snprintf(sg->kind, sizeof sg->kind, "%s", f[2]);
      sg->radius_m = r;
      if (!strcmp(f[2], "curve") && isfinite(r))
        snprintf(sg->name, sizeof sg->name, "%.3f-%.3f R%.0f", a, b, r);
      else
        snprintf(sg->name, sizeof sg->name, "%.3f-%.3f %s", a, b, f[2]);
    }
    cnt++;
  }
  fclose(fp);
  if (st != RW_OK) return st;
  *n = cnt;
  if (cnt == 0) return rw_seterr(err, RW_EPARSE, "%s: no layout elements", path);
  if (out && cap < cnt)
    return rw_seterr(err, RW_ERANGE, "%s: %zu elements, room for %zu", path, cnt, cap);
  return RW_OK;
}

size_t rw_fc_segment_find(const rw_segment *seg, size_t n, double km) {
  if (!seg || n == 0 || !isfinite(km)) return (size_t)-1;
  size_t lo = 0, hi = n; /* first segment with km_start > km */
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (seg[mid].km_start <= km)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == 0) return (size_t)-1;
  size_t i = lo - 1;
  if (km < seg[i].km_end || (i == n - 1 && km <= seg[i].km_end + 1e-9)) return i;
  return (size_t)-1;
}
