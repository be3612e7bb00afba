/* Tests of the io module: real MiniProf/SIMPACK files, run CSV round trip,
** bad input, content hash, streaming memory bound, layout files. */
#include <ctype.h>
#include <math.h>
#include <sys/resource.h>
#include <time.h>
#include <xxhash.h>

#include "railwear/io.h"
#include "rwtest.h"

/* ---- helpers ------------------------------------------------------------ */

static void write_bytes(const char *path, const char *s, size_t n);

#define rw__scopy_t(dst, src) snprintf(dst, sizeof dst, "%s", src)

/* Copy of every record the importer delivers (test-side storage). */
typedef struct got {
  int n;
  rw_record rec[8];
  rw_pt2 *pts[8];
} got;

static int keep(void *ud, const rw_record *r) {
  got *g = ud;
  if (g->n >= 8) return 1;
  g->rec[g->n] = *r;
  g->pts[g->n] = malloc(r->n * sizeof(rw_pt2));
  memcpy(g->pts[g->n], r->pts, r->n * sizeof(rw_pt2));
  g->rec[g->n].pts = g->pts[g->n];
  g->n++;
  return 0;
}

static void got_free(got *g) {
  for (int i = 0; i < g->n; i++) free(g->pts[i]);
  g->n = 0;
}

/* Independent count of data rows of a MiniProf file: lines after the first
** empty line whose first non-blank character starts a number. */
static long count_miniprof_rows(const char *path) {
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char line[512];
  int data = 0;
  long n = 0;
  while (fgets(line, sizeof line, f)) {
    char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (!data) {
      if (*p == '\n' || *p == '\r' || !*p) data = 1;
      continue;
    }
    if (isdigit((unsigned char)*p) || *p == '-' || *p == '+' || *p == '.') n++;
  }
  fclose(f);
  return n;
}

/* Independent count of SIMPACK points: numeric lines between point.begin
** and point.end. */
static long count_simpack_rows(const char *path) {
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char line[512];
  int in = 0;
  long n = 0;
  while (fgets(line, sizeof line, f)) {
    char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (!strncmp(p, "point.begin", 11)) in = 1;
    else if (!strncmp(p, "point.end", 9)) in = 0;
    else if (in && (isdigit((unsigned char)*p) || *p == '-' || *p == '+')) n++;
  }
  fclose(f);
  return n;
}

static size_t argmax_z(const rw_record *r) {
  size_t k = 0;
  for (size_t i = 1; i < r->n; i++)
    if (r->pts[i].z > r->pts[k].z) k = i;
  return k;
}
static size_t argmin_z(const rw_record *r) {
  size_t k = 0;
  for (size_t i = 1; i < r->n; i++)
    if (r->pts[i].z < r->pts[k].z) k = i;
  return k;
}

/* A rail: the highest point lies inside, both ends lower (one of them at
** least 10 mm lower: a partial profile may stop near the crown on one
** side), ordered field -> gauge (y increasing from end to end). */
static void assert_rail_shape(const rw_record *r) {
  size_t k = argmax_z(r);
  assert_true(k > 0 && k + 1 < r->n);
  assert_true(r->pts[0].z < r->pts[k].z - 0.5);
  assert_true(r->pts[r->n - 1].z < r->pts[k].z - 0.5);
  assert_true(fmin(r->pts[0].z, r->pts[r->n - 1].z) < r->pts[k].z - 10.0);
  assert_true(r->pts[0].y < r->pts[r->n - 1].y);
}

/* A wheel: the flange tip (lowest point) at least 20 mm below the tread
** (the middle point), on the +y side; ordered flange back -> tread. */
static void assert_wheel_shape(const rw_record *r) {
  size_t k = argmin_z(r);
  double ymin = INFINITY, ymax = -INFINITY;
  for (size_t i = 0; i < r->n; i++) {
    ymin = fmin(ymin, r->pts[i].y);
    ymax = fmax(ymax, r->pts[i].y);
  }
  assert_true(r->pts[k].y > 0.5 * (ymin + ymax));
  /* tread: the point 60 mm from the flange tip towards the field side */
  size_t t = k;
  while (t + 1 < r->n && r->pts[t].y > r->pts[k].y - 60.0) t++;
  assert_true(r->pts[k].z < r->pts[t].z - 20.0);
  assert_true(r->pts[0].y > r->pts[r->n - 1].y);
}

static rw_status import1(const char *path, const rw_import_opts *o, got *g,
                         rw_file_info *fi, rw_error *e) {
  memset(g, 0, sizeof *g);
  return rw_import_file_ex(path, o, keep, g, fi, e);
}

/* ---- real files ----------------------------------------------------------- */

static void test_real_mbench_uic60(void **st) {
  (void)st;
  const char *path = rwt_fixture("real-profiles/MBench_UIC60_v3.ban");
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_int_equal(fi.format, RW_FMT_MINIPROF);
  assert_int_equal(g.n, 1);
  const rw_record *r = &g.rec[0];
  assert_int_equal(r->kind, RW_KIND_RAIL);
  /* 495 rows (XYPoints) of which 19 are commented out with " */
  assert_int_equal((long)r->n, count_miniprof_rows(path));
  assert_int_equal((long)r->n, 495 - 19);
  assert_rail_shape(r);
  /* the file's Y points down: mirrored in z; Rail= is empty: y kept */
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Z);
  assert_true(fi.orient & RW_ORIENT_Y_UNKNOWN);
  assert_false(fi.orient & RW_ORIENT_MIRRORED_Y);
  /* first point of the file (43.704898, 38.510726) is now the last one,
  ** mirrored in z; the crown (file Y ~ 0) is the top */
  assert_near(r->pts[r->n - 1].y, 43.704898, 1e-9);
  assert_near(r->pts[r->n - 1].z, -38.510726, 1e-9);
  assert_near(r->pts[argmax_z(r)].z, 0.0, 0.01);
  assert_int_equal(r->source_line, 32); /* the first data row (after line 31, empty) */
  got_free(&g);

  /* the right rail: metadata given on the command line mirrors y */
  rw_import_opts o;
  rw_import_opts_init(&o);
  o.side = RW_SIDE_RIGHT;
  assert_int_equal(import1(path, &o, &g, &fi, &e), RW_OK);
  r = &g.rec[0];
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Y);
  assert_int_equal(r->loc.side, RW_SIDE_RIGHT);
  assert_rail_shape(r);
  assert_near(r->pts[0].y, -43.704898, 1e-9);
  got_free(&g);

  /* metadata the file lacks comes from the options; the file's own wins */
  rw_import_opts_init(&o);
  rw__scopy_t(o.line, "CLI-LINE");
  rw__scopy_t(o.track, "7");
  rw__scopy_t(o.date, "2023-11-30");
  rw__scopy_t(o.campaign, "C-77");
  o.km = 4.321;
  o.type = RW_PTYPE_60E1;
  assert_int_equal(import1(path, &o, &g, &fi, &e), RW_OK);
  r = &g.rec[0];
  assert_string_equal(r->loc.line, "CLI-LINE");
  assert_string_equal(r->loc.track, "7");
  assert_string_equal(r->loc.date, "2023-11-30");
  assert_string_equal(r->loc.campaign, "C-77");
  assert_near(r->loc.km, 4.321, 0);
  assert_int_equal(r->type, RW_PTYPE_60E1);
  assert_string_equal(fi.line, "CLI-LINE");
  assert_string_equal(fi.campaign, "C-77");
  got_free(&g);

  /* forcing no z mirroring leaves the head upside down */
  rw_import_opts_init(&o);
  o.mirror_z = RW_MIRROR_NO;
  assert_int_equal(import1(path, &o, &g, &fi, &e), RW_OK);
  assert_near(g.rec[0].pts[argmin_z(&g.rec[0])].z, 0.0, 0.01);
  got_free(&g);
}

static void test_real_avg_hr(void **st) {
  (void)st;
  const char *path = rwt_fixture("real-profiles/avg_HR.BAN");
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_int_equal(g.n, 1);
  const rw_record *r = &g.rec[0];
  assert_int_equal(r->kind, RW_KIND_RAIL);
  assert_int_equal((long)r->n, count_miniprof_rows(path));
  assert_int_equal((long)r->n, 147); /* XYPoints=147 */
  assert_rail_shape(r);
  assert_false(fi.orient & (RW_ORIENT_MIRRORED_Z | RW_ORIENT_MIRRORED_Y |
                            RW_ORIENT_REVERSED));
  /* ColumnDef=X,Y,A,C: X and Y are the first two of four columns */
  assert_near(r->pts[0].y, -11.73, 1e-12);
  assert_near(r->pts[0].z, -1.52, 1e-12);
  assert_near(r->pts[146].y, 46.59, 1e-12);
  assert_near(r->pts[146].z, -25.42, 1e-12);
  got_free(&g);
}

static void check_wheel_file(const char *name, double first_x, double first_y) {
  const char *path = rwt_fixture(name);
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_int_equal(fi.format, RW_FMT_MINIPROF_OLD);
  assert_int_equal(g.n, 1);
  const rw_record *r = &g.rec[0];
  assert_int_equal(r->kind, RW_KIND_WHEEL);
  assert_int_equal((long)r->n, count_miniprof_rows(path));
  assert_wheel_shape(r);
  /* MiniProf wheels: x from the flange back, y towards the flange tip:
  ** both mirrored, file order kept, and the origin moved to the tread datum
  ** 70 mm from the flange back (wheel frame, doc/conventions.md): y = 70 - x */
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Y);
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Z);
  assert_false(fi.orient & RW_ORIENT_REVERSED);
  assert_near(r->pts[0].y, 70.0 - first_x, 1e-12);
  assert_near(r->pts[0].z, -first_y, 1e-12);
  got_free(&g);
}

static void test_real_wheels(void **st) {
  (void)st;
  check_wheel_file("real-profiles/Car7216_0001r.whl", -0.0986, -22.0603);
  check_wheel_file("real-profiles/Car7358_0001r.whl", 0.0609, -23.0182);
  check_wheel_file("real-profiles/avg_wheel.whl", 1.55, 15.34);
  /* independent counts cross-checked by hand against the files */
  assert_int_equal(count_miniprof_rows(rwt_fixture("real-profiles/Car7216_0001r.whl")), 645);
  assert_int_equal(count_miniprof_rows(rwt_fixture("real-profiles/avg_wheel.whl")), 728);
}

static void test_real_simpack_s1002(void **st) {
  (void)st;
  const char *path = rwt_fixture("real-profiles/MBench_S1002_v3.prw");
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_int_equal(fi.format, RW_FMT_SIMPACK);
  assert_int_equal(g.n, 1);
  const rw_record *r = &g.rec[0];
  assert_int_equal(r->kind, RW_KIND_WHEEL);
  assert_int_equal((long)r->n, count_simpack_rows(path));
  assert_int_equal((long)r->n, 399);
  assert_wheel_shape(r);
  /* S1002: the flange tip 28 mm below the tape circle (EN 13715), which
  ** is at y = 0, z = 0 */
  size_t k = argmin_z(r);
  assert_near(r->pts[k].z, -28.0, 0.01);
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Z);
  assert_false(fi.orient & RW_ORIENT_MIRRORED_Y);
  for (size_t i = 0; i + 1 < r->n; i++)
    if (r->pts[i].y >= 0 && r->pts[i + 1].y < 0) {
      double t = r->pts[i].y / (r->pts[i].y - r->pts[i + 1].y);
      assert_near(r->pts[i].z + t * (r->pts[i + 1].z - r->pts[i].z), 0.0, 0.005);
    }
  got_free(&g);
}

/* ---- multi-part .mpt -------------------------------------------------- */

static void test_mpt_two_rails(void **st) {
  (void)st;
  const char *path = rwt_fixture("io/two_rails.mpt");
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_int_equal(fi.format, RW_FMT_MINIPROF_MPT);
  assert_int_equal(g.n, 2);
  assert_string_equal(fi.line, "DEMO-1");
  assert_string_equal(fi.track, "2");
  assert_string_equal(fi.date, "2024-03-15");
  for (int i = 0; i < 2; i++) {
    const rw_record *r = &g.rec[i];
    assert_int_equal(r->kind, RW_KIND_RAIL);
    assert_int_equal(r->type, RW_PTYPE_60E1); /* ReferenceProfile=UIC60 */
    assert_string_equal(r->loc.date, "2024-03-15");
    assert_int_equal((long)r->n, 71);
    assert_rail_shape(r);
    /* the synthetic head's gauge face drops 1.4 mm/mm, the field face 0.8:
    ** in railwear's frame the gauge side is +y for both rails */
    assert_near(r->pts[r->n - 1].y, 35.0, 1e-12);
    assert_near(r->pts[r->n - 1].z, -(625.0 / 600.0 + 14.0), 5e-5); /* 4 decimals */
    assert_near(r->pts[0].y, -35.0, 1e-12);
    assert_near(r->pts[0].z, -(625.0 / 600.0 + 8.0), 5e-5);
    assert_near(r->pts[35].z, 0.0, 1e-12);
  }
  assert_int_equal(g.rec[0].loc.side, RW_SIDE_LEFT);
  assert_near(g.rec[0].loc.km, 12.3455, 1e-12); /* Chainage=12+345.5 */
  assert_int_equal(g.rec[0].source_line, 15);
  assert_int_equal(g.rec[1].loc.side, RW_SIDE_RIGHT); /* Side=R */
  assert_near(g.rec[1].loc.km, 12.346, 1e-12);        /* KP=12.3460 */
  assert_int_equal(g.rec[1].source_line, 95);
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Y);
  assert_true(fi.orient & RW_ORIENT_MIRRORED_Z);
  assert_true(fi.orient & RW_ORIENT_Y_DETECTED);
  assert_false(fi.orient & RW_ORIENT_Y_UNKNOWN);
  got_free(&g);
}

/* Key=Value metadata, offsets, column positions and the right-rail mirror. */
static void test_miniprof_metadata(void **st) {
  (void)st;
  got g;
  rw_file_info fi;
  rw_error e;
  if (import1(rwt_fixture("io/meta_right.ban"), NULL, &g, &fi, &e)) fail_msg("%s", e.msg);
  assert_int_equal(g.n, 1);
  const rw_record *r = &g.rec[0];
  assert_int_equal(r->n, 15);
  assert_string_equal(r->loc.line, "L1");
  assert_string_equal(r->loc.track, "2");
  assert_string_equal(r->loc.date, "2024-03-01");
  assert_int_equal(r->loc.side, RW_SIDE_RIGHT);
  assert_near(r->loc.km, 1.5 * 1.609344, 1e-12); /* Mileage in miles */
  /* file: X_i = -28 + 4 i (+2 XOffset), Y_i = X_i^2 / 400 (-0.5 YOffset),
  ** Y down, right rail with its gauge side at -X: mirrored in y and z,
  ** then reversed so that point k comes from row 14 - k */
  for (int k = 0; k < 15; k++) {
    double x = -28.0 + 4.0 * (14 - k);
    assert_near(r->pts[k].y, -(x + 2.0), 1e-12);
    assert_near(r->pts[k].z, -(x * x / 400.0 - 0.5), 1e-12);
  }
  assert_int_equal(fi.orient, RW_ORIENT_MIRRORED_Y | RW_ORIENT_MIRRORED_Z |
                                  RW_ORIENT_REVERSED | RW_ORIENT_Y_DETECTED |
                                  RW_ORIENT_Z_DETECTED | RW_ORIENT_Y_ASSUMED);
  /* the record carries its own flags: the lateral sense came from the
  ** side (the MiniProf convention), an assumption */
  assert_int_equal(r->orient, fi.orient);
  got_free(&g);
}

/* ---- run CSV ---------------------------------------------------------- */

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xFFFFFF) / (double)0x1000000;
}

static void roundtrip(int wide) {
  enum { NPROF = 6, NPT = 37 };
  rw_pt2 pts[NPROF][NPT];
  unsigned seed = 42;
  const char *path = rwt_tmp(wide ? "io_rt_wide.csv" : "io_rt_long.csv");
  rw_runcsv_header h = {.campaign = "RT-1", .date = "2024-05-02", .line = "L9",
                        .track = "2", .direction = "decreasing",
                        .vehicle = "TESTCAR", .frame = "rail", .rail_type = "60E1"};
  rw_runcsv_wopts wo = {.wide = wide, .decimals = 0};
  rw_runcsv_writer *w;
  rw_error e;
  assert_int_equal(rw_runcsv_writer_open(path, &h, &wo, &w, &e), RW_OK);
  for (int p = 0; p < NPROF; p++) {
    for (int i = 0; i < NPT; i++) /* field -> gauge, arbitrary bits */
      pts[p][i] = (rw_pt2){-36.0 + 2.0 * i + urand(&seed) * 1e-3,
                           -10.0 * urand(&seed) - 1e-7 * urand(&seed)};
    rw_record r = {.kind = RW_KIND_RAIL, .pts = pts[p], .n = NPT};
    r.loc.km = 3.0 + 0.001 * (p / 2) + 1e-5 / 3.0;
    r.loc.side = p % 2 ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
    assert_int_equal(rw_runcsv_write(w, &r, &e), RW_OK);
  }
  assert_int_equal(rw_runcsv_writer_close(w, &e), RW_OK);

  got g;
  rw_file_info fi;
  if (import1(path, NULL, &g, &fi, &e) != RW_OK) fail_msg("%s", e.msg);
  assert_int_equal(g.n, NPROF);
  assert_int_equal(fi.format, RW_FMT_RUNCSV);
  assert_string_equal(fi.campaign, "RT-1");
  assert_string_equal(fi.date, "2024-05-02");
  assert_string_equal(fi.line, "L9");
  assert_string_equal(fi.track, "2");
  assert_string_equal(fi.direction, "decreasing");
  assert_string_equal(fi.vehicle, "TESTCAR");
  assert_string_equal(fi.frame, "rail");
  assert_int_equal(fi.type, RW_PTYPE_60E1);
  assert_int_equal(fi.n_profiles, NPROF);
  assert_int_equal(fi.n_points, NPROF * NPT);
  for (int p = 0; p < NPROF; p++) {
    const rw_record *r = &g.rec[p];
    assert_int_equal(r->n, NPT);
    assert_true(r->loc.km == 3.0 + 0.001 * (p / 2) + 1e-5 / 3.0);
    assert_int_equal(r->loc.side, p % 2 ? RW_SIDE_RIGHT : RW_SIDE_LEFT);
    assert_string_equal(r->loc.campaign, "RT-1");
    assert_int_equal(r->type, RW_PTYPE_60E1);
    for (int i = 0; i < NPT; i++) {
      assert_true(r->pts[i].y == pts[p][i].y); /* bit for bit */
      assert_true(r->pts[i].z == pts[p][i].z);
    }
  }
  got_free(&g);
}

static void test_runcsv_roundtrip_long(void **st) {
  (void)st;
  roundtrip(0);
}
static void test_runcsv_roundtrip_wide(void **st) {
  (void)st;
  roundtrip(1);
}

/* units: m writes metres; reading converts back to mm (to rounding). */
static void test_runcsv_metres(void **st) {
  (void)st;
  enum { N = 15 };
  rw_pt2 pts[N];
  for (int i = 0; i < N; i++) pts[i] = (rw_pt2){-35.0 + 5.0 * i, -0.1 * i * (N - 1 - i)};
  const char *path = rwt_tmp("io_metres.csv");
  rw_runcsv_header h = {.campaign = "M", .date = "2024-02-29", .line = "L",
                        .track = "1", .units = "m"};
  rw_runcsv_writer *w;
  assert_int_equal(rw_runcsv_writer_open(path, &h, NULL, &w, NULL), RW_OK);
  rw_record r = {.pts = pts, .n = N};
  r.loc.km = 0.25;
  r.loc.side = RW_SIDE_LEFT;
  assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
  assert_int_equal(rw_runcsv_writer_close(w, NULL), RW_OK);
  /* the file holds metres: -35 mm is -0.035 */
  FILE *f = fopen(path, "r");
  char buf[4096];
  size_t nb = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[nb] = '\0';
  assert_non_null(strstr(buf, "km,rail,point_index,y_m,z_m\n0.25,left,0,-0.035"));
  got g;
  rw_file_info fi;
  rw_error e;
  assert_int_equal(import1(path, NULL, &g, &fi, &e), RW_OK);
  assert_string_equal(fi.units, "m");
  for (int i = 0; i < N; i++) {
    assert_near(g.rec[0].pts[i].y, pts[i].y, 1e-12);
    assert_near(g.rec[0].pts[i].z, pts[i].z, 1e-12);
  }
  got_free(&g);
}

static void test_runcsv_fixture_files(void **st) {
  (void)st;
  got g;
  rw_file_info fi;
  rw_error e;
  const char *names[] = {"io/good_small.csv", "io/good_wide.csv"};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(import1(rwt_fixture(names[k]), NULL, &g, &fi, &e), RW_OK);
    assert_int_equal(g.n, 4);
    for (int i = 0; i < 4; i++) {
      const rw_record *r = &g.rec[i];
      assert_int_equal(r->n, 12);
      assert_int_equal(r->type, RW_PTYPE_54E1);
      /* hand-written: y = -30 + 60 i / 11, z = -y^2 / 600 (4 decimals) */
      for (int j = 0; j < 12; j++) {
        double y = -30.0 + 60.0 * j / 11.0;
        assert_near(r->pts[j].y, y, 5e-5);
        assert_near(r->pts[j].z, -y * y / 600.0, 5e-5);
      }
    }
    assert_int_equal(g.rec[1].loc.side, RW_SIDE_RIGHT);
    assert_near(g.rec[2].loc.km, 2.501, 1e-12);
    assert_int_equal(g.rec[0].source_line, 12);
    assert_int_equal(g.rec[1].source_line, k ? 13 : 24);
    got_free(&g);
  }
}

/* Mirroring of the vehicle frame and reversal of gauge->field profiles. */
static void test_runcsv_frames(void **st) {
  (void)st;
  enum { N = 20 };
  rw_pt2 pts[N];
  for (int i = 0; i < N; i++) /* given gauge -> field in the file */
    pts[i] = (rw_pt2){30.0 - 3.0 * i, -0.01 * (i - 10) * (i - 10)};
  const char *frames[] = {"rail", "vehicle"};
  for (int f = 0; f < 2; f++) {
    const char *path = rwt_tmp("io_frames.csv");
    rw_runcsv_header h = {.campaign = "F", .date = "2024-01-01", .line = "L",
                          .track = "1", .frame = frames[f]};
    rw_runcsv_writer *w;
    assert_int_equal(rw_runcsv_writer_open(path, &h, NULL, &w, NULL), RW_OK);
    rw_record r = {.pts = pts, .n = N};
    r.loc.km = 1.0;
    r.loc.side = RW_SIDE_LEFT;
    assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
    r.loc.side = RW_SIDE_RIGHT;
    assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
    assert_int_equal(rw_runcsv_writer_close(w, NULL), RW_OK);
    got g;
    rw_error e;
    assert_int_equal(import1(path, NULL, &g, NULL, &e), RW_OK);
    assert_int_equal(g.n, 2);
    /* left: reversed only -> field (y = -27) first */
    assert_near(g.rec[0].pts[0].y, 30.0 - 3.0 * (N - 1), 1e-12);
    assert_near(g.rec[0].pts[N - 1].y, 30.0, 1e-12);
    /* right: in the vehicle frame y is mirrored first (then already field
    ** -> gauge: y from -30 to 27); in the rail frame only reversed */
    if (f == 1) {
      assert_near(g.rec[1].pts[0].y, -30.0, 1e-12);
      assert_near(g.rec[1].pts[N - 1].y, -(30.0 - 3.0 * (N - 1)), 1e-12);
    } else {
      assert_near(g.rec[1].pts[0].y, 30.0 - 3.0 * (N - 1), 1e-12);
    }
    got_free(&g);
  }
}

static void expect_error(const char *fixture, rw_status code, long line) {
  const char *path = rwt_fixture(fixture);
  got g;
  rw_error e;
  rw_clearerr(&e);
  rw_status s = import1(path, NULL, &g, NULL, &e);
  got_free(&g);
  if (s != code)
    fail_msg("%s: status %s, expected %s (%s)", fixture, rw_strstatus(s),
             rw_strstatus(code), e.msg);
  char want[4200];
  snprintf(want, sizeof want, "%s:%ld:", path, line);
  if (!strstr(e.msg, want)) fail_msg("%s: message '%s' lacks '%s'", fixture, e.msg, want);
  assert_int_equal(e.code, code);
}

static void test_bad_inputs(void **st) {
  (void)st;
  expect_error("io/bad_truncated.csv", RW_EPARSE, 35);
  expect_error("io/bad_nonnumeric.csv", RW_EPARSE, 28);
  expect_error("io/bad_nan.csv", RW_ERANGE, 19);
  expect_error("io/bad_empty_profile.csv", RW_EPARSE, 14);
  expect_error("io/bad_short_profile.csv", RW_EPARSE, 24);
  expect_error("io/bad_duplicate.csv", RW_EDUP, 36);
  expect_error("io/bad_rail_type.csv", RW_ERANGE, 10);
  expect_error("io/bad_units.csv", RW_ERANGE, 8);
  expect_error("io/bad_missing_date.csv", RW_EPARSE, 10);
  expect_error("io/bad_truncated.ban", RW_EPARSE, 20);
  expect_error("io/bad_nonnumeric.ban", RW_EPARSE, 12);
  /* messages say what is wrong */
  rw_error e;
  got g;
  import1(rwt_fixture("io/bad_units.csv"), NULL, &g, NULL, &e);
  got_free(&g);
  assert_non_null(strstr(e.msg, "inch"));
  import1(rwt_fixture("io/bad_duplicate.csv"), NULL, &g, NULL, &e);
  got_free(&g);
  assert_non_null(strstr(e.msg, "line 12"));
  import1(rwt_fixture("io/bad_rail_type.csv"), NULL, &g, NULL, &e);
  got_free(&g);
  assert_non_null(strstr(e.msg, "XYZ99"));
  /* a finite but absurd chainage (written here, line 8) */
  const char *huge = rwt_tmp("io_huge_km.csv");
  const char big[] = "# railwear-run-csv 1\n# campaign: C\n# date: 2024-01-01\n# line: L\n"
                     "# track: 1\n# frame: rail\nkm,rail,point_index,y_mm,z_mm\n"
                     "1e300,left,0,1,2\n1e300,left,1,2,2\n";
  write_bytes(huge, big, sizeof big - 1);
  assert_int_equal(import1(huge, NULL, &g, NULL, &e), RW_ERANGE);
  got_free(&g);
  assert_non_null(strstr(e.msg, "io_huge_km.csv:8:"));
  /* a missing file */
  assert_int_equal(rw_import_file(rwt_tmp("no-such-file.csv"), NULL, keep, &g, &e), RW_EIO);
  assert_non_null(strstr(e.msg, "no-such-file.csv"));
}

/* Every prefix of a valid file either imports or fails cleanly with a
** message naming the file and a line; a prefix cut inside a row never
** imports (run CSV: the last line lacks its line end). */
static void cut_file(const char *fixture, size_t stride, int strict_eol) {
  FILE *f = fopen(rwt_fixture(fixture), "rb");
  assert_non_null(f);
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  const char *tmp = rwt_tmp("io_cut.tmp");
  char want[4200];
  snprintf(want, sizeof want, "%s:", tmp);
  int ok = 0, bad = 0;
  for (size_t cut = 0; cut < n; cut += stride) {
    write_bytes(tmp, buf, cut);
    rw_import_opts o;
    rw_import_opts_init(&o);
    o.format = strstr(fixture, ".csv") ? RW_FMT_RUNCSV : RW_FMT_AUTO;
    got g;
    rw_error e;
    rw_clearerr(&e);
    rw_status s = import1(tmp, &o, &g, NULL, &e);
    got_free(&g);
    if (s == RW_OK) {
      ok++;
      if (strict_eol && cut > 0) assert_true(buf[cut - 1] == '\n');
    } else {
      bad++;
      if (!strstr(e.msg, want)) fail_msg("cut %zu: message '%s'", cut, e.msg);
    }
  }
  assert_true(bad > 0);
  (void)ok;
}

static void test_truncated_everywhere(void **st) {
  (void)st;
  cut_file("io/good_small.csv", 3, 1);
  cut_file("io/good_wide.csv", 7, 1);
  cut_file("real-profiles/MBench_UIC60_v3.ban", 97, 0);
  cut_file("real-profiles/Car7216_0001r.whl", 101, 0);
  cut_file("real-profiles/MBench_S1002_v3.prw", 89, 0);
  cut_file("io/two_rails.mpt", 31, 0);
}

static int stop_at_second(void *ud, const rw_record *r) {
  (void)r;
  return ++*(int *)ud >= 2;
}

static void test_callback_abort_and_progress(void **st) {
  (void)st;
  int calls = 0;
  rw_error e;
  assert_int_equal(rw_import_file(rwt_fixture("io/good_small.csv"), NULL,
                                  stop_at_second, &calls, &e), RW_EINTERNAL);
  assert_int_equal(calls, 2);
  assert_non_null(strstr(e.msg, "good_small.csv:24:"));
}

/* ---- hashes ---------------------------------------------------------------- */

static void write_bytes(const char *path, const char *s, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(s, 1, n, f), n);
  fclose(f);
}

static void test_hash(void **st) {
  (void)st;
  /* known value: XXH3-128 of no bytes */
  char hex[33], hex2[33];
  write_bytes(rwt_tmp("io_empty.bin"), "", 0);
  assert_int_equal(rw_file_hash_hex(rwt_tmp("io_empty.bin"), hex, NULL), RW_OK);
  assert_string_equal(hex, "99aa06d3014798d86001c324468d497f");
  /* a 3 MiB file (several read chunks) against the one-shot digest */
  size_t n = 3u << 20;
  char *buf = malloc(n);
  unsigned s = 7;
  for (size_t i = 0; i < n; i++) buf[i] = (char)(urand(&s) * 256);
  write_bytes(rwt_tmp("io_h1.bin"), buf, n);
  write_bytes(rwt_tmp("io_h2.bin"), buf, n);
  XXH128_hash_t h = XXH3_128bits(buf, n);
  char ref[33];
  snprintf(ref, sizeof ref, "%016llx%016llx", (unsigned long long)h.high64,
           (unsigned long long)h.low64);
  assert_int_equal(rw_file_hash_hex(rwt_tmp("io_h1.bin"), hex, NULL), RW_OK);
  assert_int_equal(rw_file_hash_hex(rwt_tmp("io_h2.bin"), hex2, NULL), RW_OK);
  assert_string_equal(hex, ref);
  assert_string_equal(hex, hex2);
  buf[n / 2] ^= 1; /* one byte changed */
  write_bytes(rwt_tmp("io_h2.bin"), buf, n);
  assert_int_equal(rw_file_hash_hex(rwt_tmp("io_h2.bin"), hex2, NULL), RW_OK);
  assert_string_not_equal(hex, hex2);
  free(buf);
  /* the importer and the info pass report the same hash as the file hash */
  rw_file_info a, b;
  got g;
  const char *path = rwt_fixture("io/good_small.csv");
  assert_int_equal(import1(path, NULL, &g, &a, NULL), RW_OK);
  got_free(&g);
  assert_int_equal(rw_import_file_info(path, NULL, &b, NULL), RW_OK);
  assert_int_equal(rw_file_hash_hex(path, hex, NULL), RW_OK);
  assert_string_equal(a.hash_hex, hex);
  assert_string_equal(b.hash_hex, hex);
  assert_string_equal(b.campaign, "T-2024-03");
  assert_string_equal(b.vehicle, "HANDMADE");
}

/* ---- streaming 50,000 profiles --------------------------------------------- */

typedef struct big {
  long n, pts;
  double sum_y;
  int bad;
} big;

static int count_big(void *ud, const rw_record *r) {
  big *b = ud;
  /* generator truth: y_i = -30 + 3 i; z_i = -(p mod 7) * 0.5 */
  if (r->n != 20 || r->pts[3].y != -21.0 || r->pts[0].z != -(double)(b->n % 7) * 0.5)
    b->bad++;
  b->n++;
  b->pts += (long)r->n;
  for (size_t i = 0; i < r->n; i++) b->sum_y += r->pts[i].y;
  return 0;
}

static uint64_t last_done, last_total;
static void progress(void *ud, uint64_t done, uint64_t total) {
  (void)ud;
  last_done = done;
  last_total = total;
}

static long maxrss_kb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

static void test_stream_50k(void **st) {
  (void)st;
  enum { NPROF = 50000, NPT = 20 };
  const char *path = rwt_tmp("io_50k.csv");
  rw_runcsv_header h = {.campaign = "BIG", .date = "2024-06-01", .line = "L",
                        .track = "1", .frame = "rail"};
  rw_runcsv_wopts wo = {.wide = 0, .decimals = 4};
  rw_runcsv_writer *w;
  assert_int_equal(rw_runcsv_writer_open(path, &h, &wo, &w, NULL), RW_OK);
  rw_pt2 pts[NPT];
  for (long p = 0; p < NPROF; p++) {
    for (int i = 0; i < NPT; i++) pts[i] = (rw_pt2){-30.0 + 3.0 * i, -(double)(p % 7) * 0.5};
    rw_record r = {.pts = pts, .n = NPT};
    r.loc.km = 0.001 * (double)(p / 2);
    r.loc.side = p % 2 ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
    assert_int_equal(rw_runcsv_write(w, &r, NULL), RW_OK);
  }
  assert_int_equal(rw_runcsv_writer_close(w, NULL), RW_OK);

  long rss0 = maxrss_kb();
  big b = {0};
  rw_import_opts o;
  rw_import_opts_init(&o);
  o.progress = progress;
  rw_error e;
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  rw_file_info fi;
  if (rw_import_file_ex(path, &o, count_big, &b, &fi, &e) != RW_OK) fail_msg("%s", e.msg);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  long rss1 = maxrss_kb();
  double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  printf("stream 50k: %ld profiles, %.1f MB in %.3f s: %.0f profiles/s, %.1f MB/s; "
         "peak RSS growth %ld kB\n", b.n, (double)fi.size_bytes / 1e6, dt, b.n / dt,
         (double)fi.size_bytes / 1e6 / dt, rss1 - rss0);
  assert_int_equal(b.n, NPROF);
  assert_int_equal(b.pts, (long)NPROF * NPT);
  assert_int_equal(b.bad, 0);
  assert_near(b.sum_y, (double)NPROF * (NPT * -30.0 + 3.0 * NPT * (NPT - 1) / 2), 1e-3);
  assert_true(rss1 - rss0 < 20 * 1024);
  assert_true(last_done == last_total && last_total == fi.size_bytes);
  assert_true(fi.size_bytes > 30u * 1000 * 1000);
  remove(path);
}

/* ---- layout ---------------------------------------------------------------- */

static void test_layout(void **st) {
  (void)st;
  rw_layout *l;
  rw_error e;
  if (rw_layout_open(rwt_fixture("io/layout_demo.csv"), &l, &e)) fail_msg("%s", e.msg);
  size_t n;
  const rw_layout_elem *el = rw_layout_elems(l, &n);
  assert_int_equal(n, 7);
  assert_int_equal(el[2].kind, RW_LAYOUT_CURVE);
  assert_near(el[2].radius_m, 1500, 0);
  assert_true(isnan(el[0].radius_m));
  assert_string_equal(rw_layout_line(l), "DEMO-1");
  assert_string_equal(rw_layout_track(l), "1");
  /* hand-computed: clothoid 0 -> 1/1500 over 0.4..0.5 */
  assert_near(rw_layout_curvature_at(l, 0.2), 0.0, 0);
  assert_near(rw_layout_curvature_at(l, 0.45), 0.5 / 1500.0, 1e-15);
  assert_near(rw_layout_cant_at(l, 0.45), 50.0, 1e-9);
  assert_near(rw_layout_curvature_at(l, 0.8), 1.0 / 1500.0, 1e-15);
  assert_near(rw_layout_cant_at(l, 0.8), 100.0, 0);
  assert_near(rw_layout_curvature_at(l, 1.25), 0.5 / 1500.0, 1e-15);
  assert_near(rw_layout_curvature_at(l, 1.575), -0.75 / 800.0, 1e-15);
  assert_near(rw_layout_cant_at(l, 1.575), 90.0, 1e-9);
  assert_int_equal(rw_layout_high_rail_at(l, 0.8), RW_SIDE_RIGHT); /* left turn */
  assert_int_equal(rw_layout_high_rail_at(l, 1.8), RW_SIDE_LEFT);  /* right turn */
  assert_int_equal(rw_layout_high_rail_at(l, 0.2), RW_SIDE_UNKNOWN);
  assert_int_equal(rw_layout_high_rail_at(l, 5.0), RW_SIDE_UNKNOWN);
  rw_layout_close(l);
  rw_layout_close(NULL);

  assert_int_equal(rw_layout_open(rwt_fixture("io/bad_layout_gap.csv"), &l, &e), RW_EPARSE);
  assert_non_null(strstr(e.msg, "bad_layout_gap.csv:5:"));
  assert_non_null(strstr(e.msg, "gap"));
  assert_int_equal(rw_layout_open(rwt_fixture("io/bad_layout_kind.csv"), &l, &e), RW_EPARSE);
  assert_non_null(strstr(e.msg, "bad_layout_kind.csv:4:"));
  assert_null(l);
}

static void test_side_names(void **st) {
  (void)st;
  assert_int_equal(rw_side_parse("Left"), RW_SIDE_LEFT);
  assert_int_equal(rw_side_parse("l"), RW_SIDE_LEFT);
  assert_int_equal(rw_side_parse("RIGHT"), RW_SIDE_RIGHT);
  assert_int_equal(rw_side_parse("r"), RW_SIDE_RIGHT);
  assert_int_equal(rw_side_parse("middle"), RW_SIDE_UNKNOWN);
  assert_int_equal(rw_side_parse(NULL), RW_SIDE_UNKNOWN);
  assert_string_equal(rw_side_name(RW_SIDE_LEFT), "left");
  assert_string_equal(rw_side_name(RW_SIDE_RIGHT), "right");
  assert_string_equal(rw_side_name(RW_SIDE_UNKNOWN), "unknown");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_real_mbench_uic60),
      cmocka_unit_test(test_real_avg_hr),
      cmocka_unit_test(test_real_wheels),
      cmocka_unit_test(test_real_simpack_s1002),
      cmocka_unit_test(test_mpt_two_rails),
      cmocka_unit_test(test_miniprof_metadata),
      cmocka_unit_test(test_runcsv_roundtrip_long),
      cmocka_unit_test(test_runcsv_roundtrip_wide),
      cmocka_unit_test(test_runcsv_metres),
      cmocka_unit_test(test_runcsv_fixture_files),
      cmocka_unit_test(test_runcsv_frames),
      cmocka_unit_test(test_bad_inputs),
      cmocka_unit_test(test_truncated_everywhere),
      cmocka_unit_test(test_callback_abort_and_progress),
      cmocka_unit_test(test_hash),
      cmocka_unit_test(test_stream_50k),
      cmocka_unit_test(test_layout),
      cmocka_unit_test(test_side_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
