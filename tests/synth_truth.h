/*
** Reader of the truth files `railwear synth` writes beside its campaigns
** (truth-K.csv, doc/synth.md): '#' comment lines, one header line naming
** the columns, then one row per profile.  Shared by the tests that compare
** measured figures with the construction truth (tests/synth,
** tests/pipeline).  Each row keeps km, rail and role, and every column as
** a double at its position (text columns read 0, "nan" reads NAN);
** st_col finds a column by name.
*/
#ifndef RW_SYNTH_TRUTH_H
#define RW_SYNTH_TRUTH_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rwtest.h"

enum { ST_MAXCOL = 32 };

typedef struct st_row {
  double km;
  int right;           /* 1 right rail, 0 left */
  char role[16];       /* straight / high / low */
  double v[ST_MAXCOL]; /* every column by position */
} st_row;

typedef struct st_header {
  int ncol;
  char name[ST_MAXCOL][32];
} st_header;

/* Index of column `name`, or -1. */
static inline int st_col(const st_header *h, const char *name) {
  for (int k = 0; k < h->ncol; k++)
    if (!strcmp(h->name[k], name)) return k;
  return -1;
}

/* Read up to cap rows of path; fails the test on a missing file, a row
** before the header, or a row whose column count differs from the
** header's.  Returns the number of rows. */
static inline size_t st_read(const char *path, st_row *rows, size_t cap, st_header *h) {
  FILE *f = fopen(path, "r");
  if (!f) fail_msg("cannot open %s", path);
  char line[4096];
  size_t n = 0;
  h->ncol = 0;
  int c_km = -1, c_rail = -1, c_role = -1;
  while (fgets(line, sizeof line, f) && n < cap) {
    if (line[0] == '#') continue;
    if (!h->ncol) { /* the header */
      for (char *t = strtok(line, ",\n"); t && h->ncol < ST_MAXCOL; t = strtok(NULL, ",\n"))
        snprintf(h->name[h->ncol++], sizeof h->name[0], "%s", t);
      c_km = st_col(h, "km");
      c_rail = st_col(h, "rail");
      c_role = st_col(h, "role");
      assert_true(c_km >= 0 && c_rail >= 0);
      continue;
    }
    st_row *r = &rows[n++];
    memset(r, 0, sizeof *r);
    int k = 0;
    for (char *t = strtok(line, ",\n"); t && k < ST_MAXCOL; t = strtok(NULL, ",\n"), k++) {
      if (k == c_rail) r->right = !strcmp(t, "right");
      else if (k == c_role) snprintf(r->role, sizeof r->role, "%s", t);
      else r->v[k] = !strcmp(t, "nan") ? NAN : atof(t);
    }
    assert_int_equal(k, h->ncol);
    r->km = r->v[c_km];
  }
  fclose(f);
  return n;
}

#endif
