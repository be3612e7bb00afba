/*
** End-to-end tests of the main job (import -> fit -> measure -> store) on
** run-CSV files with known truth written by the test itself: 54E1 profiles
** with a known crown wear, moved into a sensor frame by a known transform,
** with noise; and bad files that must leave the database untouched.
*/
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "railwear/io.h"
#include "railwear/nominal.h"
#include "railwear/pipeline.h"
#include "railwear/store.h"
#include "rwtest.h"

#define DEPTH_MM 1.2  /* crown wear at the centre line */
#define HALF_MM 14.0  /* half width (arc length) of the worn band */

/* Wear depth along the nominal's arc length, centred on the crown. */
static double depth(double s, double s_crown) {
  double u = (s - s_crown) / HALF_MM;
  return fabs(u) < 1 ? DEPTH_MM * cos(M_PI / 2 * u) * cos(M_PI / 2 * u) : 0;
}

static double gauss(unsigned *seed) {
  double u = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0), v = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

/* Write a campaign of nkm locations x 2 rails.  bad_at >= 0 puts a
** non-numeric field into profile bad_at; dup repeats the last location. */
static void write_campaign(const char *path, const char *campaign, int nkm, int bad_at, int dup) {
  rw_nominal *nom;
  assert_int_equal(rw_nominal_open(RW_PTYPE_54E1, 0, &nom, NULL), RW_OK);
  double sf, sg, sc;
  assert_int_equal(rw_nominal_head_range(nom, &sf, &sg, NULL), RW_OK);
  assert_int_equal(rw_nominal_point(nom, RW_NP_CROWN, NULL, &sc, NULL), RW_OK);
  sf -= 25, sg += 25; /* the under-head and a little web, as a laser sees them */
  rw_runcsv_header h = {.campaign = campaign, .date = "2025-05-01", .line = "T", .track = "1",
                        .frame = "sensor", .rail_type = "54E1", .units = "mm"};
  rw_runcsv_writer *w;
  rw_runcsv_wopts wo = {0, 4};
  assert_int_equal(rw_runcsv_writer_open(path, &h, &wo, &w, NULL), RW_OK);
  enum { NP = 400 };
  rw_pt2 pts[NP];
  unsigned seed = 5;
  int k = 0;
  for (int i = 0; i < nkm; i++)
    for (int side = 0; side < 2; side++, k++) {
      rw_xform2 x = {0.05 + 0.01 * gauss(&seed), 3 + 2 * gauss(&seed), -30 + 2 * gauss(&seed)};
      for (int j = 0; j < NP; j++) {
        double s = sf + (sg - sf) * j / (NP - 1);
        rw_pt2 p, n;
        rw_nominal_eval(nom, s, &p, NULL, &n, NULL);
        double d = -depth(s, sc) + 0.1 * gauss(&seed);
        pts[j] = rw_xform2_apply(x, (rw_pt2){p.y + d * n.y, p.z + d * n.z});
      }
      rw_record r = {.kind = RW_KIND_RAIL, .type = RW_PTYPE_54E1, .pts = pts, .n = NP};
      r.loc.km = 1.0 + 0.003 * i;
      r.loc.side = side ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
      assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
    }
  if (dup) {
    rw_record r = {.kind = RW_KIND_RAIL, .type = RW_PTYPE_54E1, .pts = pts, .n = NP};
    r.loc.km = 1.0 + 0.003 * (nkm - 1) + 0.0002;
    r.loc.side = RW_SIDE_RIGHT;
    assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
  }
  assert_int_equal(rw_runcsv_writer_close(w, NULL), RW_OK);
  rw_nominal_close(nom);
  if (bad_at >= 0) {
    /* replace the y of the 10th point of profile bad_at by "x1.5" */
    FILE *f = fopen(path, "r");
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *g = fopen(tmp, "w");
    char line[512];
    int data = -1, lineno = 0;
    while (fgets(line, sizeof line, f)) {
      lineno++;
      if (line[0] != '#' && strncmp(line, "km,", 3)) data++;
      if (data == bad_at * NP + 10) {
        char *c = strchr(line, ',');
        c = strchr(c + 1, ',');
        c = strchr(c + 1, ',');
        fprintf(g, "%.*s,x1.5,0\n", (int)(c - line), line);
        continue;
      }
      fputs(line, g);
    }
    fclose(f);
    fclose(g);
    rename(tmp, path);
  }
}

static int count_cb(const rw_campaign_info *c, void *u) {
  (void)c;
  ++*(int *)u;
  return 0;
}

static rw_store *fresh_store(const char *name) {
  const char *db = rwt_tmp(name);
  char side[1100];
  unlink(db);
  snprintf(side, sizeof side, "%s-wal", db);
  unlink(side);
  snprintf(side, sizeof side, "%s-shm", db);
  unlink(side);
  rw_store *st;
  rw_error e;
  assert_int_equal(rw_store_open(db, 0, &st, &e), RW_OK);
  return st;
}

/* True crown-wear area: integral of d (1 - kappa d / 2) ds over the band
** (offset-curve area, exact for a curve of curvature kappa). */
static double true_area(void) {
  rw_nominal *nom;
  rw_nominal_open(RW_PTYPE_54E1, 0, &nom, NULL);
  double sc;
  rw_nominal_point(nom, RW_NP_CROWN, NULL, &sc, NULL);
  double a = 0, ds = 0.001;
  for (double s = sc - HALF_MM; s < sc + HALF_MM; s += ds) {
    double k, d = depth(s + ds / 2, sc);
    rw_nominal_eval(nom, s + ds / 2, NULL, NULL, NULL, &k);
    a += d * (1 - k * d / 2) * ds;
  }
  rw_nominal_close(nom);
  return a;
}

static void test_import_fit_measure_store(void **st_) {
  (void)st_;
  rw_store *st = fresh_store("pipe_good.sqlite");
  char csv[1100]; /* rwt_tmp's buffer is reused */
  snprintf(csv, sizeof csv, "%s", rwt_tmp("pipe_good.csv"));
  write_campaign(csv, "GOOD", 15, -1, 0);
  rw_pipeline *p;
  rw_error e;
  assert_int_equal(rw_pipeline_open(st, NULL, &p, &e), RW_OK);
  rw_import_stats s;
  rw_status rc = rw_pipeline_import(p, csv, &s, &e);
  if (rc) fail_msg("%s", e.msg);
  assert_int_equal(s.already, 0);
  assert_int_equal(s.profiles, 30);
  assert_int_equal(s.rails, 30);
  assert_int_equal(s.wheels, 0);
  assert_int_equal(s.fit_failed, 0);
  assert_int_equal(s.fit_good + s.fit_poor, 30);
  assert_string_equal(s.campaign, "GOOD");
  assert_int_equal(strlen(s.hash_hex), 32);
  /* The figures of single noisy profiles scatter (doc/wear.md, accuracy):
  ** assert the systematic error (mean over the 30 profiles) tightly and the
  ** scatter (RMS) at what 0.1 mm noise allows. */
  double area = true_area();
  double e1 = 0, e2 = 0, ea = 0, q1 = 0, q2 = 0, qa = 0;
  int n = 0;
  for (int i = 0; i < 15; i++)
    for (int side = 0; side < 2; side++) {
      rw_stored_profile sp;
      rc = rw_store_get_profile(st, "T", "1", side ? RW_SIDE_RIGHT : RW_SIDE_LEFT,
                                1.0 + 0.003 * i, "GOOD", &sp, &e);
      if (rc) fail_msg("%s", e.msg);
      assert_true(sp.has_fit && sp.has_wear);
      double d1 = sp.wear.w1_mm - DEPTH_MM, d2 = sp.wear.w2_mm, da = sp.wear.area_total_mm2 - area;
      e1 += d1, e2 += d2, ea += da;
      q1 += d1 * d1, q2 += d2 * d2, qa += da * da;
      n++;
    }
  print_message("W1 bias %.4f rms %.4f, W2 bias %.4f rms %.4f, area bias %.3f rms %.3f (truth %.2f)\n",
                e1 / n, sqrt(q1 / n), e2 / n, sqrt(q2 / n), ea / n, sqrt(qa / n), area);
  assert_near(e1 / n, 0.0, 0.05); /* the bar */
  assert_near(e2 / n, 0.0, 0.05); /* the gauge face is unworn */
  assert_true(sqrt(q1 / n) < 0.05);
  assert_true(sqrt(q2 / n) < 0.05);
  assert_near(ea / n, 0.0, fmax(1.0, 0.02 * area));
  assert_true(sqrt(qa / n) < fmax(1.0, 0.02 * area));
  /* the same file again is a no-op */
  rc = rw_pipeline_import(p, csv, &s, &e);
  assert_int_equal(rc, RW_OK);
  assert_int_equal(s.already, 1);
  n = 0;
  assert_int_equal(rw_store_campaigns(st, "T", "1", count_cb, &n, &e), RW_OK);
  assert_int_equal(n, 1);
  rw_pipeline_close(p);
  rw_store_close(st);
}

static void test_bad_files_roll_back(void **st_) {
  (void)st_;
  rw_store *st = fresh_store("pipe_bad.sqlite");
  rw_pipeline *p;
  rw_error e;
  assert_int_equal(rw_pipeline_open(st, NULL, &p, &e), RW_OK);
  rw_import_stats s;
  /* a good campaign first, so that the track exists */
  const char *good = rwt_tmp("pipe_ok.csv");
  write_campaign(good, "OK", 3, -1, 0);
  assert_int_equal(rw_pipeline_import(p, good, &s, &e), RW_OK);
  /* non-numeric field in the 5th profile: its line is 9 header lines ... */
  const char *bad = rwt_tmp("pipe_bad.csv");
  write_campaign(bad, "BAD", 6, 4, 0);
  rw_status rc = rw_pipeline_import(p, bad, &s, &e);
  assert_int_equal(rc, RW_EPARSE);
  assert_non_null(strstr(e.msg, "pipe_bad.csv"));
  /* the line number of the bad row: header lines + column line + data */
  FILE *f = fopen(bad, "r");
  char line[512];
  int lineno = 0, at = 0;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    if (strstr(line, "x1.5")) at = lineno;
  }
  fclose(f);
  char want[32];
  snprintf(want, sizeof want, ":%d", at);
  if (!strstr(e.msg, want)) fail_msg("message '%s' does not name line %d", e.msg, at);
  /* duplicated location */
  const char *dup = rwt_tmp("pipe_dup.csv");
  write_campaign(dup, "DUP", 4, -1, 1);
  rc = rw_pipeline_import(p, dup, &s, &e);
  assert_int_equal(rc, RW_EDUP);
  assert_int_equal(s.profiles, 0); /* rolled back: nothing of the file stays */
  assert_non_null(strstr(e.msg, "pipe_dup.csv"));
  /* only the good campaign is stored */
  int n = 0;
  assert_int_equal(rw_store_campaigns(st, "T", "1", count_cb, &n, &e), RW_OK);
  assert_int_equal(n, 1);
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(st, "T", "1", RW_SIDE_LEFT, 1.0, "BAD", &sp, &e),
                   RW_ENOTFOUND);
  assert_int_equal(rw_store_get_profile(st, "T", "1", RW_SIDE_LEFT, 1.0, "DUP", &sp, &e),
                   RW_ENOTFOUND);
  assert_int_equal(rw_store_get_profile(st, "T", "1", RW_SIDE_LEFT, 1.0, "OK", &sp, &e), RW_OK);
  rw_pipeline_close(p);
  rw_store_close(st);
}

/* What a MiniProf file lacks, as `railwear import` options give it: line
** `line`, track 1, campaign `line`-1 on 2025-01-01, at km. */
static void given_metadata(rw_import_opts *io, rw_profile_type t, rw_side side,
                           const char *line, double km) {
  io->type = t;
  io->side = side;
  snprintf(io->line, sizeof io->line, "%s", line);
  snprintf(io->track, sizeof io->track, "1");
  snprintf(io->campaign, sizeof io->campaign, "%s-1", line);
  snprintf(io->date, sizeof io->date, "2025-01-01");
  io->km = km;
}

static void test_missing_metadata(void **st_) {
  (void)st_;
  /* a MiniProf file has no campaign: the pipeline names the option */
  rw_store *st = fresh_store("pipe_meta.sqlite");
  rw_pipeline_opts o;
  rw_pipeline_opts_init(&o);
  rw_pipeline *p;
  rw_error e;
  assert_int_equal(rw_pipeline_open(st, &o, &p, &e), RW_OK);
  rw_status rc = rw_pipeline_import(p, rwt_fixture("real-profiles/MBench_UIC60_v3.ban"), NULL, &e);
  assert_int_equal(rc, RW_EINVAL);
  assert_non_null(strstr(e.msg, "--campaign"));
  rw_pipeline_close(p);
  /* given on the command line, it imports.  The benchmark rail (a new UIC60
  ** head measured down to 38.5 mm below the top) has no under-head slope:
  ** its unworn zone is the two vertical side faces, which leave the height
  ** free (fit POOR, ill posed); the pipeline falls back to AB, which reads
  ** a new rail as unworn */
  given_metadata(&o.import, RW_PTYPE_60E1, RW_SIDE_LEFT, "MB", 1.0);
  assert_int_equal(rw_pipeline_open(st, &o, &p, &e), RW_OK);
  rw_import_stats s;
  rc = rw_pipeline_import(p, rwt_fixture("real-profiles/MBench_UIC60_v3.ban"), &s, &e);
  if (rc) fail_msg("%s", e.msg);
  assert_int_equal(s.profiles, 1);
  assert_int_equal(s.fit_fallback, 1);
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(st, "MB", "1", RW_SIDE_LEFT, 1.0, NULL, &sp, &e), RW_OK);
  assert_int_equal(sp.fit.mode, RW_FIT_AB);
  assert_true(sp.has_wear);
  assert_near(sp.wear.w1_mm, 0, 0.1);
  assert_near(sp.wear.w2_mm, 0, 0.1);
  assert_true(sp.wear.area_total_mm2 < 1.0 && sp.wear.gain_total_mm2 < 1.0);
  rw_pipeline_close(p);
  rw_store_close(st);
}

/* The lateral sense of a MiniProf rail follows from its side and an assumed
** instrument convention (doc/formats.md).  The real averaged high-rail
** profile avg_HR.BAN (crown and gauge side only, gauge face at +X) does
** not fit when declared a right rail (mirrored by the convention, its
** gauge face lands on the field side); the pipeline then tries the
** profile mirrored back, which fits, stores that and counts it.  Declared
** left, it fits at once, to the same figures. */
static void import_hr(rw_side side, const char *db, rw_import_stats *s, rw_stored_profile *sp) {
  rw_store *st = fresh_store(db);
  rw_pipeline_opts o;
  rw_pipeline_opts_init(&o);
  given_metadata(&o.import, RW_PTYPE_54E1, side, "HR", 2.0);
  rw_pipeline *p;
  rw_error e;
  assert_int_equal(rw_pipeline_open(st, &o, &p, &e), RW_OK);
  if (rw_pipeline_import(p, rwt_fixture("real-profiles/avg_HR.BAN"), s, &e)) fail_msg("%s", e.msg);
  assert_int_equal(rw_store_get_profile(st, "HR", "1", side, 2.0, NULL, sp, &e), RW_OK);
  rw_pipeline_close(p);
  rw_store_close(st);
}

static void test_lateral_sense_retry(void **st_) {
  (void)st_;
  rw_import_stats sr, sl;
  rw_stored_profile pr, pl;
  import_hr(RW_SIDE_RIGHT, "pipe_hr_right.sqlite", &sr, &pr);
  import_hr(RW_SIDE_LEFT, "pipe_hr_left.sqlite", &sl, &pl);
  assert_int_equal(sr.mirrored_y, 1);
  assert_int_equal(sl.mirrored_y, 0);
  assert_int_equal(sr.fit_failed, 0);
  assert_int_equal(sl.fit_failed, 0);
  assert_true(pr.has_wear && pl.has_wear);
  assert_near(pr.wear.w1_mm, pl.wear.w1_mm, 1e-9);
  assert_near(pr.wear.w2_mm, pl.wear.w2_mm, 1e-9);
  assert_near(pr.wear.area_total_mm2, pl.wear.area_total_mm2, 1e-9);
  /* a worn high rail: more loss on the gauge side than on the field side */
  assert_true(pl.wear.area_gauge_mm2 > pl.wear.area_field_mm2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_import_fit_measure_store),
      cmocka_unit_test(test_bad_files_roll_back),
      cmocka_unit_test(test_missing_metadata),
      cmocka_unit_test(test_lateral_sense_retry),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
