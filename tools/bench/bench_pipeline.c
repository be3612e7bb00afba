/*
** bench_pipeline: throughput and memory of the main job, import + fit +
** wear + store, on one core.
**
**   bench_pipeline [PROFILES [POINTS [MODE]]]     (defaults 5000 500 unworn)
**
** Writes a run-CSV campaign of PROFILES synthetic 54E1 profiles (POINTS
** points each over the head and upper web, sensor frame: 1:20 inclination + roll, shifts, noise sigma
** 0.2 mm, 2 % outliers) to a scratch directory, imports it into a fresh
** database through rw_pipeline_import and prints profiles/s, the time per
** profile and the peak resident memory.
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "railwear/io.h"
#include "railwear/nominal.h"
#include "railwear/pipeline.h"
#include "railwear/store.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double gauss(unsigned *seed) {
  double u = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0), v = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

static long peak_rss_kb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

int main(int argc, char **argv) {
  long np = argc > 1 ? atol(argv[1]) : 5000;
  size_t npts = argc > 2 ? (size_t)atol(argv[2]) : 500;
  int ab = argc > 3 && !strcmp(argv[3], "ab");
  char dir[] = "/tmp/rwbenchXXXXXX";
  if (!mkdtemp(dir)) return 1;
  char csv[256], db[256];
  snprintf(csv, sizeof csv, "%s/campaign.csv", dir);
  snprintf(db, sizeof db, "%s/bench.sqlite", dir);
  rw_error err;
  rw_nominal *nom;
  if (rw_nominal_open(RW_PTYPE_54E1, 0, &nom, &err)) { fprintf(stderr, "%s\n", err.msg); return 1; }
  /* what a recording car's laser sees: the head and the upper web */
  double sf, sg;
  rw_nominal_head_range(nom, &sf, &sg, NULL);
  sf -= 25, sg += 25;
  rw_runcsv_header h = {.campaign = "BENCH", .date = "2026-01-01", .line = "B", .track = "1",
                        .frame = "sensor", .rail_type = "54E1", .units = "mm"};
  rw_runcsv_wopts wo = {0, 3};
  rw_runcsv_writer *w;
  if (rw_runcsv_writer_open(csv, &h, &wo, &w, &err)) { fprintf(stderr, "%s\n", err.msg); return 1; }
  rw_pt2 *pts = malloc(npts * sizeof *pts);
  unsigned seed = 42;
  double t0 = now_s();
  for (long k = 0; k < np; k++) {
    double th = atan(1.0 / 20) + 0.01 * gauss(&seed);
    rw_xform2 x = {th, 5 + gauss(&seed), -40 + gauss(&seed)};
    for (size_t i = 0; i < npts; i++) {
      rw_pt2 q, nrm;
      rw_nominal_eval(nom, sf + (sg - sf) * i / (npts - 1), &q, NULL, &nrm, NULL);
      double d = 0.2 * gauss(&seed);
      if (rand_r(&seed) % 50 == 0) d += 3 + 7.0 * rand_r(&seed) / RAND_MAX;
      q.y += d * nrm.y;
      q.z += d * nrm.z;
      pts[i] = rw_xform2_apply(x, q);
    }
    rw_record r = {.kind = RW_KIND_RAIL, .type = RW_PTYPE_54E1, .pts = pts, .n = npts};
    r.loc.km = k / 2 * 0.003;
    r.loc.side = k % 2 ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
    if (rw_runcsv_write(w, &r, &err)) { fprintf(stderr, "%s\n", err.msg); return 1; }
  }
  rw_runcsv_writer_close(w, &err);
  double tgen = now_s() - t0;
  long rss0 = peak_rss_kb();
  rw_store *st;
  if (rw_store_open(db, 0, &st, &err)) { fprintf(stderr, "%s\n", err.msg); return 1; }
  rw_pipeline_opts po;
  rw_pipeline_opts_init(&po);
  if (ab) po.fit.mode = RW_FIT_AB;
  rw_pipeline *pl;
  rw_pipeline_open(st, &po, &pl, &err);
  rw_import_stats s;
  double c0 = (double)clock() / CLOCKS_PER_SEC;
  t0 = now_s();
  rw_status rc = rw_pipeline_import(pl, csv, &s, &err);
  double wall = now_s() - t0, cpu = (double)clock() / CLOCKS_PER_SEC - c0;
  if (rc) { fprintf(stderr, "%s\n", err.msg); return 1; }
  printf("bench_pipeline: %ld profiles of %zu points, mode %s (written in %.1f s)\n", np, npts,
         ab ? "ab" : "unworn", tgen);
  printf("  fit good %ld, poor %ld, failed %ld, ab fallback %ld\n", s.fit_good, s.fit_poor,
         s.fit_failed, s.fit_fallback);
  printf("  import+fit+wear+store: %.0f profiles/s wall, %.0f profiles/s CPU (one thread), %.3f ms/profile\n",
         s.profiles / wall, s.profiles / cpu, 1e3 * cpu / s.profiles);
  printf("  peak RSS %.1f MB (%.1f MB before the import)\n", peak_rss_kb() / 1024.0, rss0 / 1024.0);
  rw_pipeline_close(pl);
  rw_store_close(st);
  rw_nominal_close(nom);
  free(pts);
  unlink(csv);
  unlink(db);
  char side[300];
  snprintf(side, sizeof side, "%s-wal", db);
  unlink(side);
  snprintf(side, sizeof side, "%s-shm", db);
  unlink(side);
  rmdir(dir);
  return 0;
}
