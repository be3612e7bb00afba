/*
** End-to-end accuracy of the main job against the construction truth
** (issue 2's bars; doc/wear.md, "Measured accuracy"): rw_synth_run writes a
** recording-car campaign (noise sigma 0.2 mm, 2 % outliers, sensor frame,
** straights, transitions, the R 1500 curve, both rails) and its truth file;
** rw_pipeline_import reads, fits (`unworn`), measures and stores it (about
** 300 profiles); the
** stored figures are read back from SQLite and compared with truth-1.csv,
** profile by profile.  Two densities, and `ab` mode on the demo set:
**   4,000 points per profile (0.048 mm): the bars themselves, W1 and W2
**         P90 |error| <= 0.05 mm, |bias| <= 0.05 mm, total area within
**         max(1 mm^2, 2 %) for >= 90 % of the profiles;
**   500 points (0.38 mm): the bias part (|mean| <= 0.03 mm, area bias
**         <= 0.5 mm^2) and the measured scatter plus about 10 %, so that a
**         regression fails (values in the comments).
*/
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railwear/pipeline.h"
#include "railwear/store.h"
#include "railwear/synth.h"
#include "rwtest.h"
#include "synth_truth.h"

enum { NFIG = 4 }; /* W1, W2, area_total, gain_total */

static int cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

typedef struct acc_result {
  size_t rows;
  size_t n[NFIG];
  double mean[NFIG], p90[NFIG];
  double area_ok;  /* fraction with area_total within max(1, 2 %) */
  double loss_le1; /* fraction with area_total - truth <= 1 mm^2 */
  double net_le1;  /* fraction with (loss - gain) - truth's <= 1 mm^2 */
} acc_result;

/* Import campaign (a run CSV) into a fresh database with fit mode `mode`
** (AB fallback on), read the stored figures back and compare them with the
** truth file, profile by profile. */
static void compare(const char *campaign, const char *truth, rw_fit_mode mode,
                    acc_result *R) {
  char db[1100], side[1200];
  snprintf(db, sizeof db, "%s", rwt_tmp("acc.sqlite"));
  unlink(db);
  snprintf(side, sizeof side, "%s-wal", db), unlink(side);
  snprintf(side, sizeof side, "%s-shm", db), unlink(side);
  rw_error e;
  rw_store *st;
  assert_int_equal(rw_store_open(db, 0, &st, &e), RW_OK);
  rw_pipeline_opts po;
  rw_pipeline_opts_init(&po);
  po.fit.mode = mode;
  rw_pipeline *p;
  if (rw_pipeline_open(st, &po, &p, &e) != RW_OK) fail_msg("rw_pipeline_open: %s", e.msg);
  rw_import_stats sum;
  if (rw_pipeline_import(p, campaign, &sum, &e) != RW_OK) fail_msg("import: %s", e.msg);
  assert_int_equal(sum.fit_failed, 0);
  rw_pipeline_close(p);
  rw_store_close(st);

  static st_row tr[400];
  st_header th;
  size_t nt = st_read(truth, tr, 400, &th);
  static const char *names[NFIG] = {"w1_mm", "w2_mm", "area_total_mm2", "gain_total_mm2"};
  int col[NFIG];
  for (int j = 0; j < NFIG; j++) assert_true((col[j] = st_col(&th, names[j])) >= 0);

  sqlite3 *q;
  assert_int_equal(sqlite3_open_v2(db, &q, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
  sqlite3_stmt *s;
  assert_int_equal(sqlite3_prepare_v2(q,
                                      "SELECT p.km, p.rail, w.w1_mm, w.w2_mm, w.area_total_mm2, "
                                      "w.gain_total_mm2 "
                                      "FROM profile p JOIN wear w ON w.profile_id = p.id",
                                      -1, &s, NULL),
                   SQLITE_OK);
  static double err[NFIG][400];
  size_t ok = 0, le1 = 0, net1 = 0;
  memset(R, 0, sizeof *R);
  while (sqlite3_step(s) == SQLITE_ROW) {
    double km = sqlite3_column_double(s, 0);
    int rail = sqlite3_column_int(s, 1);
    const st_row *row = NULL;
    for (size_t i = 0; i < nt && !row; i++)
      if (tr[i].right == (rail == 2) && fabs(tr[i].km - km) < 5e-5) row = &tr[i];
    assert_non_null(row);
    double fig[NFIG];
    for (int j = 0; j < NFIG; j++) fig[j] = row->v[col[j]];
    R->rows++;
    for (int j = 0; j < NFIG; j++) {
      if (sqlite3_column_type(s, 2 + j) == SQLITE_NULL || isnan(fig[j])) continue;
      err[j][R->n[j]++] = sqlite3_column_double(s, 2 + j) - fig[j];
    }
    double loss = sqlite3_column_double(s, 4), gain = sqlite3_column_double(s, 5);
    ok += fabs(loss - fig[2]) <= fmax(1.0, 0.02 * fig[2]);
    le1 += loss - fig[2] <= 1.0;
    net1 += (loss - gain) - (fig[2] - fig[3]) <= 1.0;
  }
  sqlite3_finalize(s);
  sqlite3_close(q);
  assert_int_equal(R->rows, nt);
  R->area_ok = (double)ok / (double)R->rows;
  R->loss_le1 = (double)le1 / (double)R->rows;
  R->net_le1 = (double)net1 / (double)R->rows;
  for (int j = 0; j < NFIG; j++) {
    assert_int_equal(R->n[j], R->rows); /* every figure read */
    double m = 0;
    for (size_t i = 0; i < R->n[j]; i++) m += err[j][i];
    R->mean[j] = m / (double)R->n[j];
    for (size_t i = 0; i < R->n[j]; i++) err[j][i] = fabs(err[j][i]);
    qsort(err[j], R->n[j], sizeof(double), cmp_dbl);
    R->p90[j] = err[j][(size_t)ceil(0.9 * (double)R->n[j]) - 1];
  }
  print_message("%s, %s mode, %zu profiles: W1 mean %+.3f P90 %.3f, W2 mean %+.3f P90 "
                "%.3f mm, area mean %+.2f mm2, within max(1, 2%%) %.0f %%, loss - truth <= 1 "
                "%.0f %%, net - truth's net <= 1 %.0f %%\n",
                campaign, mode == RW_FIT_AB ? "ab" : "unworn", R->rows, R->mean[0], R->p90[0],
                R->mean[1], R->p90[1], R->mean[2], 100 * R->area_ok, 100 * R->loss_le1,
                100 * R->net_le1);
}

/* Generate length_km of track with npts-point profiles and compare. */
static void run_len(int npts, double length_km, acc_result *R) {
  char dir[1100], csv[1200], truth[1200];
  snprintf(dir, sizeof dir, "%s", rwt_tmp("acc-synth"));
  rw_synth_opts so;
  rw_synth_opts_default(&so);
  so.out_dir = dir;
  so.length_km = length_km;
  so.campaigns = 1;
  so.points = npts;
  so.seed = 7;
  rw_error e;
  if (rw_synth_run(&so, NULL, NULL, &e) != RW_OK) fail_msg("rw_synth_run: %s", e.msg);
  snprintf(csv, sizeof csv, "%s/campaign-1.csv", dir);
  snprintf(truth, sizeof truth, "%s/truth-1.csv", dir);
  compare(csv, truth, RW_FIT_UNWORN, R);
}

/* 0.45 km: straight, transition and R 1500 of the scaled layout. */
static void run(int npts, acc_result *R) {
  run_len(npts, 0.45, R);
  assert_true(R->rows >= 290 && R->rows <= 310); /* 0.45 km at 3 m, both rails */
}

static void test_dense_bars(void **st) {
  (void)st;
  acc_result R;
  run(4000, &R);
  /* measured (302 profiles): W1 mean -0.000 P90 0.037, W2 -0.006 / 0.040 mm,
  ** area within max(1, 2 %) 97 % */
  assert_true(fabs(R.mean[0]) <= 0.05 && fabs(R.mean[1]) <= 0.05);
  assert_true(R.p90[0] <= 0.05);
  assert_true(R.p90[1] <= 0.05);
  assert_true(R.area_ok >= 0.90);
}

static void test_recording_car_density(void **st) {
  (void)st;
  acc_result R;
  run(500, &R);
  /* measured: W1 mean -0.002 P90 0.080, W2 -0.013 / 0.108 mm, area mean
  ** -0.13 mm2, within max(1, 2 %) 67 % */
  assert_true(fabs(R.mean[0]) <= 0.03 && fabs(R.mean[1]) <= 0.03);
  assert_true(fabs(R.mean[2]) <= 0.5);
  assert_true(R.p90[0] <= 0.09);
  assert_true(R.p90[1] <= 0.12);
  assert_true(R.area_ok >= 0.60);
}

/* Profiles denser than the wear module's default workspace (4,096 points):
** the pipeline gives the wear handle room for them, every profile is
** measured (6,000 points, 0.032 mm). */
static void test_denser_than_workspace(void **st) {
  (void)st;
  acc_result R;
  run_len(6000, 0.06, &R);
  assert_true(R.rows >= 38 && R.rows <= 44);
  /* measured (42 profiles): P90 W1 0.024, W2 0.032 mm */
  assert_true(R.p90[0] <= 0.05 && R.p90[1] <= 0.05);
}

/* `ab` mode on the heavily worn demo campaign 3 (fixtures/demo: 250 points,
** W2 up to 8 mm): paper 001's worn area, the difference of areas (loss -
** gain), is a lower bound on every profile; the loss alone exceeds the
** truth where deep gauge wear moves the A/B alignment sideways
** (doc/wear.md: every such profile has a true W2 above 4.7 mm). */
static void test_ab_lower_bound_demo(void **st) {
  (void)st;
  char csv[4200], truth[4200];
  snprintf(csv, sizeof csv, "%s", rwt_fixture("demo/campaign-3.csv"));
  snprintf(truth, sizeof truth, "%s", rwt_fixture("demo/truth-3.csv"));
  acc_result R;
  compare(csv, truth, RW_FIT_AB, &R);
  assert_int_equal(R.rows, 334);
  /* measured: net 100 %, loss 88 % (295 of 334) */
  assert_true(R.net_le1 == 1.0);
  assert_true(R.loss_le1 >= 0.85);
  /* W1 and W2 under A/B alignment are lower bounds too */
  assert_true(R.mean[0] < 0 && R.mean[1] < 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dense_bars),
      cmocka_unit_test(test_recording_car_density),
      cmocka_unit_test(test_ab_lower_bound_demo),
      cmocka_unit_test(test_denser_than_workspace),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
