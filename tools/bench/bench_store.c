/* bench_store: throughput of the SQLite store.
**
**   bench_store [DB [N_PROFILES [N_POINTS]]]
**
** Imports two campaigns of N_PROFILES profiles (default 50,000; both rails,
** one profile every 3 m) with N_POINTS points each (default 500) plus a fit
** and a wear row per profile, one transaction per campaign, and prints
** profiles/s; then times the per-km query over all profiles of a rail and
** the location match between the two campaigns.  DB defaults to
** bench_store.sqlite in the current directory (overwritten). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "railwear/store.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int die(const char *what, const rw_error *e) {
  fprintf(stderr, "bench_store: %s: %s\n", what, e->msg);
  return 1;
}

static int import_campaign(rw_store *st, const char *name, const char *date, long nprof,
                           size_t npts, double growth, double *secs) {
  rw_import_source src = {name, name, name, date, "BENCH", "1", "increasing", "SYNTH", "bench"};
  rw_error e;
  int already;
  rw_pt2 *pts = malloc(npts * sizeof *pts);
  if (!pts) return 1;
  double t0 = now_s();
  if (rw_store_begin_import(st, &src, &already, &e)) return die("begin", &e);
  for (long i = 0; i < nprof; i++) {
    long pos = i / 2;
    double km = 0.003 * (double)pos + (growth > 0 ? 0.0004 : 0.0);
    for (size_t k = 0; k < npts; k++) {
      double y = -36.0 + 72.0 * (double)k / (double)(npts - 1);
      pts[k] = (rw_pt2){y, -y * y / 600.0 - 0.001 * (double)(i % 97)};
    }
    rw_record r;
    memset(&r, 0, sizeof r);
    r.kind = RW_KIND_RAIL;
    r.type = RW_PTYPE_54E1;
    r.loc.km = km;
    r.loc.side = (i % 2) ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
    r.pts = pts;
    r.n = npts;
    r.source = name;
    r.source_line = 2 + (long)npts * i;
    rw_stored_fit fit = {0.001, 0.2, -0.3, 0.05, (int64_t)npts - 3, (int64_t)npts, 0, 1, 0};
    double w = 0.5 + 0.001 * (double)(i % 1000) + growth;
    rw_stored_wear wear = {w, 0.5 * w, 0.7 * w, 10 * w, 5 * w, 15 * w, 0, 0, 0, 0};
    if (rw_store_add_profile(st, &r, &fit, &wear, NULL, &e)) {
      rw_store_rollback_import(st);
      free(pts);
      return die("add", &e);
    }
  }
  if (rw_store_commit_import(st, &e)) return die("commit", &e);
  *secs = now_s() - t0;
  free(pts);
  return 0;
}

static int count_row(const rw_km_row *r, void *user) {
  (void)r;
  (*(long *)user)++;
  return 0;
}

static int count_pair(const rw_match_pair *p, void *user) {
  (void)p;
  (*(long *)user)++;
  return 0;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "bench_store.sqlite";
  long nprof = argc > 2 ? atol(argv[2]) : 50000;
  size_t npts = argc > 3 ? (size_t)atol(argv[3]) : 500;
  if (nprof < 2 || npts < 2) {
    fprintf(stderr, "usage: bench_store [DB [N_PROFILES [N_POINTS]]]\n");
    return 2;
  }
  char aux[4096];
  unlink(path);
  snprintf(aux, sizeof aux, "%s-wal", path);
  unlink(aux);
  snprintf(aux, sizeof aux, "%s-shm", path);
  unlink(aux);
  rw_store *st;
  rw_error e;
  if (rw_store_open(path, 0, &st, &e)) return die("open", &e);
  double t1, t2;
  if (import_campaign(st, "BENCH-2024", "2024-03-01", nprof, npts, 0.0, &t1)) return 1;
  if (import_campaign(st, "BENCH-2025", "2025-03-01", nprof, npts, 0.2, &t2)) return 1;
  printf("store import: %ld profiles x %zu points + fit + wear\n", nprof, npts);
  printf("  campaign 1: %.3f s  %.0f profiles/s  (%.1f us/profile)\n", t1, nprof / t1,
         1e6 * t1 / nprof);
  printf("  campaign 2: %.3f s  %.0f profiles/s  (%.1f us/profile)\n", t2, nprof / t2,
         1e6 * t2 / nprof);

  /* re-import of the same hash: a no-op */
  rw_import_source src = {"BENCH-2024", "BENCH-2024", "BENCH-2024", "2024-03-01", "BENCH", "1",
                          NULL, NULL, NULL};
  int already = 0;
  double t0 = now_s();
  if (rw_store_begin_import(st, &src, &already, &e)) return die("re-import", &e);
  printf("  re-import of a stored hash: %s in %.3f ms\n", already ? "no-op" : "NOT A NO-OP",
         1e3 * (now_s() - t0));

  long rows = 0;
  rw_km_query q = {"BENCH", "1", RW_SIDE_UNKNOWN, 1.0, NULL, NAN, NAN};
  t0 = now_s();
  if (rw_store_km_query(st, &q, count_row, &rows, &e)) return die("km query", &e);
  double tk = now_s() - t0;
  printf("km query, both rails, 2 campaigns (%ld profiles), 1 km bins: %ld rows in %.1f ms\n",
         2 * nprof, rows, 1e3 * tk);
  rows = 0;
  q.bin_km = 0.1;
  t0 = now_s();
  if (rw_store_km_query(st, &q, count_row, &rows, &e)) return die("km query", &e);
  printf("km query, 0.1 km bins: %ld rows in %.1f ms\n", rows, 1e3 * (now_s() - t0));

  long pairs = 0;
  t0 = now_s();
  if (rw_store_match(st, "BENCH", "1", RW_SIDE_UNKNOWN, "BENCH-2024", "BENCH-2025", count_pair,
                     &pairs, NULL, &e))
    return die("match", &e);
  printf("match 2024 -> 2025 (0.4 m apart): %ld pairs in %.1f ms\n", pairs,
         1e3 * (now_s() - t0));
  rw_stored_profile sp;
  t0 = now_s();
  int ngets = 1000;
  for (int i = 0; i < ngets; i++) {
    double km = 0.003 * (double)((i * 7919) % (nprof / 2));
    if (rw_store_get_profile(st, "BENCH", "1", RW_SIDE_LEFT, km, NULL, &sp, &e))
      return die("get profile", &e);
  }
  printf("get_profile (latest campaign, nearest km): %.1f us each\n",
         1e6 * (now_s() - t0) / ngets);
  rw_store_close(st);
  return 0;
}
