/*
** Tests of the railwear executable as a user runs it (RW_RAILWEAR): Unix
** conventions of every command, and the main job import -> km -> profile on
** the bundled demo line, including a bad file that must leave the database
** as it was.
*/
#include <math.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rwtest.h"

static char out[1 << 20];

/* Run a shell command line, capture stdout (and stderr when err2out), and
** return the exit status. */
static int sh(int err2out, const char *fmt, ...) {
  char cmd[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(cmd, sizeof cmd, fmt, ap);
  va_end(ap);
  if (err2out) strncat(cmd, " 2>&1", sizeof cmd - strlen(cmd) - 1);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  size_t n = fread(out, 1, sizeof out - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The number after "key": in a JSON text; NAN when absent. */
static double json_num(const char *text, const char *key) {
  char k[64];
  snprintf(k, sizeof k, "\"%s\":", key);
  const char *p = strstr(text, k);
  return p ? strtod(p + strlen(k), NULL) : NAN;
}

static const char *rw(void) {
  const char *p = getenv("RW_RAILWEAR");
  return p ? p : "railwear";
}

static void test_every_command_has_help(void **st) {
  (void)st;
  assert_int_equal(sh(0, "%s --help", rw()), 0);
  assert_non_null(strstr(out, "commands:"));
  /* the command names are the first word of the lines after "commands:" */
  char list[8192];
  snprintf(list, sizeof list, "%.8000s", strstr(out, "commands:") + 9);
  int n = 0;
  for (char *line = strtok(list, "\n"); line; line = strtok(NULL, "\n")) {
    char name[64];
    if (sscanf(line, " %63s", name) != 1) continue;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "%s", name);
    int rc = sh(0, "%s %s --help", rw(), cmd);
    if (rc != 0 || !strstr(out, "usage:")) fail_msg("'%s --help' exit %d", cmd, rc);
    rc = sh(1, "%s %s --no-such-option", rw(), cmd);
    if (rc != 2) fail_msg("'%s --no-such-option' exit %d, expected 2", cmd, rc);
    n++;
  }
  assert_true(n >= 5);
  assert_int_equal(sh(1, "%s no-such-command", rw()), 2);
  assert_int_equal(sh(1, "%s", rw()), 2);
}

static void test_import_km_profile(void **st) {
  (void)st;
  char db[1024], svg[1024];
  snprintf(db, sizeof db, "%s", rwt_tmp("cli_demo.sqlite"));
  snprintf(svg, sizeof svg, "%s", rwt_tmp("cli_profile.svg"));
  sh(1, "rm -f '%s' '%s-wal' '%s-shm' '%s'", db, db, db, svg);
  const char *layout = rwt_fixture_slot(1, "demo/layout.csv");
  const char *c1 = rwt_fixture_slot(2, "demo/campaign-1.csv");
  int rc = sh(1, "%s import --db '%s' --layout '%s' '%s'", rw(), db, layout, c1);
  if (rc) fail_msg("import failed (%d): %s", rc, out);
  assert_non_null(strstr(out, "334 profiles")); /* 167 locations x 2 rails */
  /* the same file again changes nothing */
  assert_int_equal(sh(1, "%s import --db '%s' '%s'", rw(), db, c1), 0);
  assert_non_null(strstr(out, "already imported"));
  /* per-km table as JSON: one object per rail, bin and campaign */
  assert_int_equal(sh(0, "%s km --db '%s' --track 1 --rail both --json", rw(), db), 0);
  assert_true(out[0] == '[');
  int objs = 0;
  for (const char *p = out; (p = strstr(p, "\"km_start\"")); p++) objs++;
  assert_int_equal(objs, 4); /* 1.5 km -> bins [0,1) and [1,2), 2 rails */
  char before[1 << 16];
  snprintf(before, sizeof before, "%.65000s", out);
  /* a bad file: error names file and line, exit 1, nothing stored */
  const char *bad = rwt_fixture_slot(3, "io/bad_nonnumeric.csv");
  rc = sh(1, "%s import --db '%s' '%s'", rw(), db, bad);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, "bad_nonnumeric.csv:28"));
  assert_int_equal(sh(0, "%s km --db '%s' --track 1 --rail both --json", rw(), db), 0);
  assert_string_equal(out, before);
  /* one profile, with its drawing */
  rc = sh(0, "%s profile --db '%s' --track 1 --at 0.801 --rail left --svg '%s' --json", rw(), db,
          svg);
  if (rc) fail_msg("profile failed (%d): %s", rc, out);
  /* the generator's truth for this profile (fixtures/demo/truth-1.csv,
  ** km 0.8008 left: W1 0.182, W2 3.291, W3 2.245 mm, worn area 21.55 mm2),
  ** within what one profile with 0.2 mm noise allows (doc/wear.md) */
  assert_non_null(strstr(out, "\"km\":0.8008,\"rail\":\"left\""));
  assert_near(json_num(out, "w1_mm"), 0.182, 0.3);
  assert_near(json_num(out, "w2_mm"), 3.291, 0.5);
  assert_near(json_num(out, "w3_mm"), 2.245, 0.5);
  assert_near(json_num(out, "area_total_mm2"), 21.55, 3.0);
  /* 2 % outliers of 250 points: the fitter's filter finds a few, none of
  ** them drawn into the measured line */
  double nout = json_num(out, "outliers");
  assert_true(nout >= 1 && nout <= 15);
  FILE *f = fopen(svg, "r");
  assert_non_null(f);
  size_t n = fread(out, 1, sizeof out - 1, f);
  out[n] = '\0';
  fclose(f);
  assert_non_null(strstr(out, "<svg"));
  assert_non_null(strstr(out, "worn area"));
  assert_non_null(strstr(out, "70&#176;"));
  assert_non_null(strstr(out, "outliers, not used"));
  /* no profile within 1 m */
  assert_int_equal(sh(1, "%s profile --db '%s' --track 1 --at 9.5 --rail left --svg -", rw(), db), 1);
  /* --resample: a cell size or a usage error (exit 2, nothing imported) */
  const char *c2 = rwt_fixture("demo/campaign-2.csv");
  assert_int_equal(sh(1, "%s import --db '%s' --resample 0 '%s'", rw(), db, c2), 2);
  assert_non_null(strstr(out, "--resample"));
  assert_int_equal(sh(1, "%s import --db '%s' --resample 1 '%s'", rw(), db, c2), 0);
  assert_non_null(strstr(out, "334 profiles"));
  assert_non_null(strstr(out, "failed 0"));
}

/* Read "amplitude tan" rows of `railwear conicity` into t[0..7] (1..7 mm). */
static int read_conicity(const char *text, double *t) {
  int n = 0;
  for (const char *p = text; (p = strchr(p, '\n')); p++) {
    double a, v;
    if (sscanf(p + 1, " %lf %lf", &a, &v) == 2 && a >= 1 && a <= 7 && fabs(a - round(a)) < 1e-9) {
      t[(int)a] = v;
      n++;
    }
  }
  return n;
}

/* The Manchester benchmark's S1002 wheel file (SIMPACK .prw, its back face
** cut 0.39 mm short) and the S1002 railwear generates from EN 13715 give the
** same equivalent conicity on 60E1 1:40 at every amplitude. */
static void test_conicity_from_a_wheel_file(void **st) {
  (void)st;
  double a[8] = {0}, b[8] = {0};
  assert_int_equal(sh(0, "%s conicity --wheel S1002 --rail 60E1 --incl 1:40 --gauge 1435", rw()), 0);
  assert_int_equal(read_conicity(out, a), 7);
  assert_int_equal(sh(0, "%s conicity --wheel '%s' --rail 60E1 --incl 1:40 --gauge 1435", rw(),
                      rwt_fixture("real-profiles/MBench_S1002_v3.prw")), 0);
  assert_int_equal(read_conicity(out, b), 7);
  for (int k = 1; k <= 7; k++) assert_near(b[k], a[k], 0.005);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_command_has_help),
      cmocka_unit_test(test_import_km_profile),
      cmocka_unit_test(test_conicity_from_a_wheel_file),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
