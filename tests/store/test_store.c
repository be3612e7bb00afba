/* Tests of the SQLite store (include/railwear/store.h).  Expected values
** are computed by hand in the comments; the database is inspected through
** sqlite3 directly, not through the store's own API. */
#include <math.h>
#include <sqlite3.h>
#include <unistd.h>

#include "railwear/store.h"
#include "rwtest.h"

/* ---- helpers -------------------------------------------------------------- */

/* A fresh database path under RW_TMPDIR (old file and its WAL removed). */
static const char *fresh_db(const char *name) {
  static char path[1024];
  snprintf(path, sizeof path, "%s", rwt_tmp(name));
  char aux[1100];
  unlink(path);
  snprintf(aux, sizeof aux, "%s-wal", path);
  unlink(aux);
  snprintf(aux, sizeof aux, "%s-shm", path);
  unlink(aux);
  return path;
}

static rw_store *open_new(const char *name) {
  rw_store *st = NULL;
  rw_error e;
  rw_status s = rw_store_open(fresh_db(name), 0, &st, &e);
  if (s != RW_OK) fail_msg("open: %s", e.msg);
  return st;
}

/* One profile to import: km, rail and its figures (NAN = not measured). */
typedef struct spec {
  double km;
  rw_side side;
  double w1, w2, w3, area;
} spec;

/* A small 12-point profile, varied by k so that each one is distinct. */
static void make_points(rw_pt2 *p, size_t n, double k) {
  for (size_t i = 0; i < n; i++)
    p[i] = (rw_pt2){-30.0 + 60.0 * (double)i / (double)(n - 1) + k * 1e-3,
                    -0.01 * (double)i * (double)i + k};
}

static void fill_record(rw_record *r, const rw_pt2 *pts, size_t n, double km, rw_side side,
                        const char *src, long line) {
  memset(r, 0, sizeof *r);
  r->kind = RW_KIND_RAIL;
  r->type = RW_PTYPE_54E1;
  r->loc.km = km;
  r->loc.side = side;
  r->pts = pts;
  r->n = n;
  r->source = src;
  r->source_line = line;
}

static rw_import_source source(const char *file, const char *hash, const char *campaign,
                               const char *date) {
  return (rw_import_source){file, hash, campaign, date, "DEMO-1", "1",
                            "increasing", "SYNTH", "test"};
}

/* Import specs[0..n-1] as one file; asserts success. */
static void import_specs(rw_store *st, const char *file, const char *hash, const char *campaign,
                         const char *date, const spec *specs, size_t n) {
  rw_import_source src = source(file, hash, campaign, date);
  int already = -1;
  rw_error e;
  if (rw_store_begin_import(st, &src, &already, &e) != RW_OK) fail_msg("begin: %s", e.msg);
  assert_int_equal(already, 0);
  rw_pt2 pts[12];
  for (size_t i = 0; i < n; i++) {
    make_points(pts, 12, (double)i);
    rw_record r;
    fill_record(&r, pts, 12, specs[i].km, specs[i].side, file, 10 + 12 * (long)i);
    rw_stored_fit fit = {0.01, 1.5, -2.0, 0.1, 11, 12, 0, 1, 0};
    rw_stored_wear w = {specs[i].w1, specs[i].w2, specs[i].w3, NAN, NAN, specs[i].area,
                        0, 0, 0, 0};
    if (rw_store_add_profile(st, &r, &fit, &w, NULL, &e) != RW_OK)
      fail_msg("add %zu: %s", i, e.msg);
  }
  if (rw_store_commit_import(st, &e) != RW_OK) fail_msg("commit: %s", e.msg);
}

static sqlite3 *raw_open(const char *path) {
  sqlite3 *db = NULL;
  if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, NULL) != SQLITE_OK)
    fail_msg("sqlite3_open %s", path);
  return db;
}

static int64_t raw_int(sqlite3 *db, const char *sql) {
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK)
    fail_msg("%s: %s", sql, sqlite3_errmsg(db));
  int64_t v = -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  return v;
}

/* Everything in every table, as text (for "nothing changed" checks). */
typedef struct dump {
  char *s;
  size_t n, cap;
} dump;

static void dump_add(dump *d, const char *t, size_t len) {
  if (d->n + len + 1 > d->cap) {
    d->cap = (d->n + len + 1) * 2;
    d->s = realloc(d->s, d->cap);
  }
  memcpy(d->s + d->n, t, len);
  d->n += len;
  d->s[d->n] = '\0';
}

static char *dump_db(const char *path) {
  sqlite3 *db = raw_open(path);
  dump d = {NULL, 0, 0};
  dump_add(&d, "", 0);
  sqlite3_stmt *t;
  assert_int_equal(sqlite3_prepare_v2(db,
                                      "SELECT name FROM sqlite_master WHERE type = 'table' "
                                      "ORDER BY name",
                                      -1, &t, NULL),
                   SQLITE_OK);
  while (sqlite3_step(t) == SQLITE_ROW) {
    char sql[256];
    const char *name = (const char *)sqlite3_column_text(t, 0);
    snprintf(sql, sizeof sql, "SELECT * FROM \"%s\" ORDER BY rowid", name);
    dump_add(&d, name, strlen(name));
    dump_add(&d, ":\n", 2);
    sqlite3_stmt *s;
    assert_int_equal(sqlite3_prepare_v2(db, sql, -1, &s, NULL), SQLITE_OK);
    while (sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(s); c++) {
        char buf[64];
        switch (sqlite3_column_type(s, c)) {
        case SQLITE_INTEGER:
          snprintf(buf, sizeof buf, "i%lld|", (long long)sqlite3_column_int64(s, c));
          dump_add(&d, buf, strlen(buf));
          break;
        case SQLITE_FLOAT:
          snprintf(buf, sizeof buf, "f%.17g|", sqlite3_column_double(s, c));
          dump_add(&d, buf, strlen(buf));
          break;
        case SQLITE_TEXT:
          dump_add(&d, "t", 1);
          dump_add(&d, (const char *)sqlite3_column_text(s, c), (size_t)sqlite3_column_bytes(s, c));
          dump_add(&d, "|", 1);
          break;
        case SQLITE_BLOB: {
          const unsigned char *b = sqlite3_column_blob(s, c);
          int nb = sqlite3_column_bytes(s, c);
          dump_add(&d, "b", 1);
          for (int k = 0; k < nb; k++) {
            snprintf(buf, sizeof buf, "%02x", b[k]);
            dump_add(&d, buf, 2);
          }
          dump_add(&d, "|", 1);
          break;
        }
        default: dump_add(&d, "n|", 2);
        }
      }
      dump_add(&d, "\n", 1);
    }
    sqlite3_finalize(s);
  }
  sqlite3_finalize(t);
  sqlite3_close(db);
  return d.s;
}

/* ---- schema --------------------------------------------------------------- */

static void test_schema_strict_wal(void **state) {
  (void)state;
  rw_store *st = open_new("store_schema.sqlite");
  assert_int_equal(rw_store_opened_version(st), 0);
  rw_store_close(st);
  rw_store_close(NULL);
  sqlite3 *db = raw_open(rwt_tmp("store_schema.sqlite"));
  sqlite3_stmt *s;
  assert_int_equal(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &s, NULL), SQLITE_OK);
  assert_int_equal(sqlite3_step(s), SQLITE_ROW);
  assert_string_equal((const char *)sqlite3_column_text(s, 0), "wal");
  sqlite3_finalize(s);
  assert_int_equal(raw_int(db, "PRAGMA user_version"), RW_STORE_SCHEMA_VERSION);
  assert_int_equal(raw_int(db, "PRAGMA page_size"), 16384);
  /* every table is STRICT: sqlite stores the CREATE text; a non-strict table
  ** also accepts a text in an INTEGER column, which STRICT refuses */
  assert_int_equal(sqlite3_prepare_v2(db,
                                      "SELECT name, sql FROM sqlite_master WHERE type = "
                                      "'table' AND name NOT LIKE 'sqlite_%'",
                                      -1, &s, NULL),
                   SQLITE_OK);
  int ntables = 0;
  while (sqlite3_step(s) == SQLITE_ROW) {
    const char *sql = (const char *)sqlite3_column_text(s, 1);
    const char *end = sql + strlen(sql);
    while (end > sql && (end[-1] == ' ' || end[-1] == ';' || end[-1] == '\n')) end--;
    if (end - sql < 6 || strncmp(end - 6, "STRICT", 6))
      fail_msg("table %s is not STRICT: %s", sqlite3_column_text(s, 0), sql);
    ntables++;
  }
  sqlite3_finalize(s);
  assert_int_equal(ntables, 11);
  char *msg = NULL;
  assert_int_not_equal(sqlite3_exec(db, "INSERT INTO line(id, name) VALUES ('abc', 'X')", NULL,
                                    NULL, &msg),
                       SQLITE_OK);
  sqlite3_free(msg);
  /* the tables the issue names exist */
  assert_int_equal(raw_int(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND "
                               "name IN ('line', 'track', 'campaign', 'profile', "
                               "'profile_points', 'fit', 'wear', 'layout', 'wear_rate', "
                               "'forecast', 'source_file')"),
                   11);
  sqlite3_close(db);
}

static void test_migration_and_versions(void **state) {
  (void)state;
  /* a database at user_version 0 with a foreign table is migrated, keeping it */
  const char *path = fresh_db("store_migrate.sqlite");
  sqlite3 *db = raw_open(path);
  assert_int_equal(sqlite3_exec(db, "CREATE TABLE notes(x TEXT); INSERT INTO notes VALUES('k');",
                                NULL, NULL, NULL),
                   SQLITE_OK);
  sqlite3_close(db);
  rw_store *st = NULL;
  rw_error e;
  assert_int_equal(rw_store_open(path, 0, &st, &e), RW_OK);
  assert_int_equal(rw_store_opened_version(st), 0);
  rw_store_close(st);
  db = raw_open(path);
  assert_int_equal(raw_int(db, "PRAGMA user_version"), RW_STORE_SCHEMA_VERSION);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM notes"), 1);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM sqlite_master WHERE name = 'profile'"), 1);
  /* reopening at the current version migrates nothing */
  sqlite3_close(db);
  assert_int_equal(rw_store_open(path, RW_STORE_READONLY, &st, &e), RW_OK);
  assert_int_equal(rw_store_opened_version(st), RW_STORE_SCHEMA_VERSION);
  rw_store_close(st);
  /* a newer schema is refused, and the file is left alone */
  db = raw_open(path);
  assert_int_equal(sqlite3_exec(db, "PRAGMA user_version = 7", NULL, NULL, NULL), SQLITE_OK);
  sqlite3_close(db);
  st = (rw_store *)1;
  assert_int_equal(rw_store_open(path, 0, &st, &e), RW_EUNSUP);
  assert_null(st);
  assert_non_null(strstr(e.msg, "7"));
  db = raw_open(path);
  assert_int_equal(raw_int(db, "PRAGMA user_version"), 7);
  sqlite3_close(db);
  /* a version-1 database (before fit.reason) with a stored fit: migrated
  ** to 2, the row kept, its reason 0 */
  path = fresh_db("store_v1.sqlite");
  assert_int_equal(rw_store_open(path, 0, &st, &e), RW_OK);
  int already = 0;
  assert_int_equal(rw_store_begin_import(st, &(rw_import_source){"v1.csv", "hash-v1", "C1",
                                                                  "2024-03-15", "DEMO-1", "1",
                                                                  NULL, NULL, NULL},
                                         &already, &e),
                   RW_OK);
  rw_pt2 two[2] = {{0, 0}, {1, 0}};
  rw_record r;
  fill_record(&r, two, 2, 1.0, RW_SIDE_LEFT, "v1.csv", 2);
  rw_stored_fit fit = {0.01, 0.5, -0.5, 0.1, 2, 2, 1, 1, 6};
  assert_int_equal(rw_store_add_profile(st, &r, &fit, NULL, NULL, &e), RW_OK);
  assert_int_equal(rw_store_commit_import(st, &e), RW_OK);
  rw_store_close(st);
  db = raw_open(path);
  assert_int_equal(sqlite3_exec(db, "ALTER TABLE fit DROP COLUMN reason; "
                                    "PRAGMA user_version = 1;", NULL, NULL, NULL),
                   SQLITE_OK);
  sqlite3_close(db);
  assert_int_equal(rw_store_open(path, 0, &st, &e), RW_OK);
  assert_int_equal(rw_store_opened_version(st), 1);
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_LEFT, 1.0, "C1", &sp, &e), RW_OK);
  assert_true(sp.has_fit && sp.fit.quality == 1 && sp.fit.reason == 0);
  assert_near(sp.fit.ty_mm, 0.5, 1e-12);
  rw_store_close(st);
  db = raw_open(path);
  assert_int_equal(raw_int(db, "PRAGMA user_version"), RW_STORE_SCHEMA_VERSION);
  sqlite3_close(db);
  /* read-only on a missing or old file is an error, never a creation */
  const char *missing = fresh_db("store_missing.sqlite");
  assert_int_equal(rw_store_open(missing, RW_STORE_READONLY, &st, &e), RW_EDB);
  assert_int_equal(access(missing, F_OK), -1);
  assert_int_equal(rw_store_open(missing, RW_STORE_NOCREATE, &st, &e), RW_EDB);
  /* not a database */
  FILE *f = fopen(missing, "w");
  fputs("this is not an SQLite file, just text long enough to be read as a header....\n", f);
  fclose(f);
  assert_int_equal(rw_store_open(missing, 0, &st, &e), RW_EDB);
  assert_int_equal(e.code, RW_EDB);
  unlink(missing);
}

/* ---- import sessions ------------------------------------------------------ */

static const spec three[] = {
    {1.000, RW_SIDE_LEFT, 1, 2, 3, 10},
    {1.003, RW_SIDE_LEFT, 1, 2, 3, 10},
    {1.000, RW_SIDE_RIGHT, 1, 2, 3, 10},
};

static void test_reopen_and_reimport(void **state) {
  (void)state;
  rw_store *st = open_new("store_reimport.sqlite");
  const char *path = rwt_tmp("store_reimport.sqlite");
  char p[1024];
  snprintf(p, sizeof p, "%s", path);
  import_specs(st, "a.csv", "hash-a", "C1", "2024-03-15", three, 3);
  rw_store_close(st);
  rw_error e;
  assert_int_equal(rw_store_open(p, 0, &st, &e), RW_OK);
  assert_int_equal(rw_store_opened_version(st), RW_STORE_SCHEMA_VERSION);
  char *before = dump_db(p);
  /* the same content hash again (even under another file name) is a no-op */
  rw_import_source src = source("copy-of-a.csv", "hash-a", "C1", "2024-03-15");
  int already = 0;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  assert_int_equal(already, 1);
  /* no session is left open: adding is refused, a new session can start */
  rw_pt2 pts[12];
  make_points(pts, 12, 0);
  rw_record r;
  fill_record(&r, pts, 12, 1.5, RW_SIDE_LEFT, "copy-of-a.csv", 3);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_EINVAL);
  char *after = dump_db(p);
  assert_string_equal(before, after);
  free(after);
  rw_store_close(st);
  sqlite3 *db = raw_open(p);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM profile"), 3);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM source_file"), 1);
  assert_int_equal(raw_int(db, "SELECT n_profiles FROM source_file"), 3);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM fit"), 3);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM wear"), 3);
  sqlite3_close(db);
  free(before);
}

static void test_rollback_leaves_nothing(void **state) {
  (void)state;
  rw_store *st = open_new("store_rollback.sqlite");
  char p[1024];
  snprintf(p, sizeof p, "%s", rwt_tmp("store_rollback.sqlite"));
  import_specs(st, "a.csv", "hash-a", "C1", "2024-03-15", three, 3);
  char *before = dump_db(p);
  /* a second campaign on a new line and track, failing after 3 profiles */
  rw_import_source src = {"bad.csv", "hash-bad", "C2", "2025-03-15", "OTHER", "9",
                          NULL, NULL, NULL};
  int already = -1;
  rw_error e;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  assert_int_equal(already, 0);
  rw_pt2 pts[12];
  for (int i = 0; i < 3; i++) {
    make_points(pts, 12, i);
    rw_record r;
    fill_record(&r, pts, 12, 2.0 + 0.003 * i, RW_SIDE_LEFT, "bad.csv", 5 + i);
    assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_OK);
  }
  assert_int_equal(rw_store_import_count(st), 3);
  /* the importer meets a bad line: a NaN point is refused ... */
  pts[4].z = NAN;
  rw_record r;
  fill_record(&r, pts, 12, 2.5, RW_SIDE_LEFT, "bad.csv", 99);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_ERANGE);
  assert_non_null(strstr(e.msg, "bad.csv:99"));
  assert_non_null(strstr(e.msg, "point 4"));
  /* ... and the caller rolls back */
  rw_store_rollback_import(st);
  rw_store_rollback_import(st); /* twice is harmless */
  assert_int_equal(rw_store_import_count(st), 0);
  char *after = dump_db(p);
  assert_string_equal(before, after);
  free(after);
  sqlite3 *db = raw_open(p);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM campaign WHERE name = 'C2'"), 0);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM line WHERE name = 'OTHER'"), 0);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM profile"), 3);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM source_file WHERE hash = 'hash-bad'"), 0);
  sqlite3_close(db);
  /* the failed file left no hash behind: it can start again; closing the
  ** store with the session open rolls it back too */
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  make_points(pts, 12, 0);
  fill_record(&r, pts, 12, 2.0, RW_SIDE_LEFT, "bad.csv", 5);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_OK);
  rw_store_close(st);
  after = dump_db(p);
  assert_string_equal(before, after);
  free(after);
  free(before);
}

/* A database error after part of a profile is written (a trigger refuses
** the wear row): the commit is refused and nothing of the file stays. */
static void test_half_written_profile(void **state) {
  (void)state;
  rw_store *st = open_new("store_half.sqlite");
  char p[1024];
  snprintf(p, sizeof p, "%s", rwt_tmp("store_half.sqlite"));
  import_specs(st, "a.csv", "hash-a", "C1", "2024-03-15", three, 3);
  sqlite3 *db = raw_open(p);
  assert_int_equal(sqlite3_exec(db,
                                "CREATE TRIGGER no666 BEFORE INSERT ON wear WHEN new.w1_mm = 666 "
                                "BEGIN SELECT RAISE(ABORT, 'w1 666 refused'); END",
                                NULL, NULL, NULL),
                   SQLITE_OK);
  sqlite3_close(db);
  char *before = dump_db(p);
  rw_import_source src = source("b.csv", "hash-b", "C2", "2025-03-15");
  int already;
  rw_error e;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  rw_pt2 pts[12];
  make_points(pts, 12, 0);
  rw_record r;
  rw_stored_fit fit = {0, 0, 0, 0.1, 12, 12, 0, 0, 0};
  rw_stored_wear w = {1, 1, 1, 1, 1, 1, 0, 0, 0, 0};
  fill_record(&r, pts, 12, 4.0, RW_SIDE_LEFT, "b.csv", 2);
  assert_int_equal(rw_store_add_profile(st, &r, &fit, &w, NULL, &e), RW_OK);
  w.w1_mm = 666;
  fill_record(&r, pts, 12, 4.003, RW_SIDE_LEFT, "b.csv", 14);
  assert_int_equal(rw_store_add_profile(st, &r, &fit, &w, NULL, &e), RW_EDB);
  assert_non_null(strstr(e.msg, "w1 666 refused"));
  /* a careless caller commits anyway: refused, rolled back */
  assert_int_equal(rw_store_commit_import(st, &e), RW_EINVAL);
  assert_int_equal(rw_store_commit_import(st, &e), RW_EINVAL); /* no session any more */
  char *after = dump_db(p);
  assert_string_equal(before, after);
  free(after);
  free(before);
  rw_store_close(st);
}

static void test_duplicate_location(void **state) {
  (void)state;
  rw_store *st = open_new("store_dup.sqlite");
  char p[1024];
  snprintf(p, sizeof p, "%s", rwt_tmp("store_dup.sqlite"));
  import_specs(st, "a.csv", "hash-a", "C1", "2024-03-15", three, 3);
  char *before = dump_db(p);
  /* a second file of the same campaign repeats km 1.003 left (0.4 m off) */
  rw_import_source src = source("b.csv", "hash-b", "C1", "2024-03-15");
  int already;
  rw_error e;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  rw_pt2 pts[12];
  make_points(pts, 12, 0);
  rw_record r;
  /* 0.6 m from 1.003 and 2.4 m from 1.000: not a duplicate */
  fill_record(&r, pts, 12, 1.0024, RW_SIDE_LEFT, "b.csv", 7);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_OK);
  /* the right rail at 1.003 is free */
  fill_record(&r, pts, 12, 1.003, RW_SIDE_RIGHT, "b.csv", 19);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_OK);
  /* 0.4 m from the stored 1.003 left (a.csv line 22) */
  fill_record(&r, pts, 12, 1.0034, RW_SIDE_LEFT, "b.csv", 31);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_EDUP);
  assert_int_equal(e.code, RW_EDUP);
  assert_non_null(strstr(e.msg, "b.csv:31"));
  assert_non_null(strstr(e.msg, "left"));
  assert_non_null(strstr(e.msg, "1.0034"));
  assert_non_null(strstr(e.msg, "a.csv:22"));
  /* exactly 0.5 m from a profile added earlier in this file: a duplicate */
  fill_record(&r, pts, 12, 1.0035, RW_SIDE_RIGHT, "b.csv", 55);
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_EDUP);
  assert_non_null(strstr(e.msg, "b.csv:19"));
  rw_store_rollback_import(st);
  char *after = dump_db(p);
  assert_string_equal(before, after);
  free(after);
  free(before);
  /* a profile of the same km in another campaign is no duplicate */
  static const spec again[] = {{1.003, RW_SIDE_LEFT, 2, 2, 2, 2}};
  import_specs(st, "c.csv", "hash-c", "C2", "2025-03-15", again, 1);
  /* a campaign re-declared with another date is refused */
  rw_import_source bad = source("d.csv", "hash-d", "C1", "2024-04-01");
  assert_int_equal(rw_store_begin_import(st, &bad, &already, &e), RW_EINVAL);
  assert_non_null(strstr(e.msg, "2024-03-15"));
  /* a record of another track in this import is refused */
  src = source("e.csv", "hash-e", "C3", "2026-01-01");
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  fill_record(&r, pts, 12, 5.0, RW_SIDE_LEFT, "e.csv", 2);
  snprintf(r.loc.track, sizeof r.loc.track, "2");
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_EINVAL);
  r.loc.track[0] = '\0';
  r.loc.side = RW_SIDE_UNKNOWN;
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_EINVAL);
  r.loc.side = RW_SIDE_LEFT;
  r.loc.km = NAN;
  assert_int_equal(rw_store_add_profile(st, &r, NULL, NULL, NULL, &e), RW_ERANGE);
  rw_store_rollback_import(st);
  rw_store_close(st);
}

/* ---- points, fit and wear round trip -------------------------------------- */

static void test_points_roundtrip(void **state) {
  (void)state;
  rw_store *st = open_new("store_points.sqlite");
  enum { N = 500 };
  rw_pt2 *pts = malloc(N * sizeof *pts);
  srand(11);
  for (int i = 0; i < N; i++) {
    /* full-precision doubles: random mantissas, signs, magnitudes */
    double a = (double)rand() / RAND_MAX - 0.5, b = (double)rand() / RAND_MAX - 0.5;
    pts[i] = (rw_pt2){ldexp(a, rand() % 40 - 20), ldexp(b, rand() % 40 - 20) + 1.0 / 3.0};
  }
  pts[0] = (rw_pt2){-0.0, 5e-324}; /* negative zero and a denormal */
  pts[1] = (rw_pt2){1.7976931348623157e308, -2.2250738585072014e-308};
  rw_import_source src = source("p.csv", "hash-p", "C1", "2024-03-15");
  int already;
  rw_error e;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  rw_record r;
  fill_record(&r, pts, N, 2.501, RW_SIDE_RIGHT, "p.csv", 42);
  rw_stored_fit fit = {0.0123456789, -3.25, 7.5, 0.042, 480, 495, 2, 3, 7};
  rw_stored_wear w = {1.25, NAN, 0.75, 12.5, 3.5, 16.0, 0.25, 0.5, 0.75, 5};
  int64_t id = 0;
  assert_int_equal(rw_store_add_profile(st, &r, &fit, &w, &id, &e), RW_OK);
  assert_true(id > 0);
  assert_int_equal(rw_store_commit_import(st, &e), RW_OK);

  rw_pt2 *back = calloc(N + 5, sizeof *back);
  size_t n = 0;
  assert_int_equal(rw_store_get_points(st, id, NULL, 0, &n, &e), RW_OK);
  assert_int_equal(n, N);
  assert_int_equal(rw_store_get_points(st, id, back, N + 5, &n, &e), RW_OK);
  assert_memory_equal(back, pts, N * sizeof *pts);
  assert_true(signbit(back[0].y));
  /* a short buffer gets only what fits */
  memset(back, 0, (N + 5) * sizeof *back);
  assert_int_equal(rw_store_get_points(st, id, back, 3, &n, &e), RW_OK);
  assert_int_equal(n, N);
  assert_memory_equal(back, pts, 3 * sizeof *pts);
  assert_true(back[3].y == 0 && back[3].z == 0);
  assert_int_equal(rw_store_get_points(st, id + 1000, back, 3, &n, &e), RW_ENOTFOUND);
  /* a failed fit (NAN transform) and wear without figures are stored too */
  assert_int_equal(rw_store_begin_import(st, &(rw_import_source){"q.csv", "hash-q", "C1",
                                                                  "2024-03-15", "DEMO-1", "1",
                                                                  NULL, NULL, NULL},
                                         &already, &e),
                   RW_OK);
  rw_stored_fit failed = {NAN, NAN, NAN, NAN, 0, 0, 9, 1, 4};
  rw_stored_wear none = {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0};
  fill_record(&r, pts, 20, 7.0, RW_SIDE_LEFT, "q.csv", 2);
  assert_int_equal(rw_store_add_profile(st, &r, &failed, &none, NULL, &e), RW_OK);
  assert_int_equal(rw_store_commit_import(st, &e), RW_OK);
  rw_stored_profile fp;
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_LEFT, 7.0, "C1", &fp, &e), RW_OK);
  assert_true(fp.has_fit && isnan(fp.fit.theta_rad) && isnan(fp.fit.rms_mm) &&
              fp.fit.quality == 9 && fp.fit.reason == 4);
  assert_true(fp.has_wear && isnan(fp.wear.w1_mm) && isnan(fp.wear.area_total_mm2));

  /* the BLOB is little-endian y0 z0 y1 z1 ..., 16 bytes a point */
  sqlite3 *db = raw_open(rwt_tmp("store_points.sqlite"));
  sqlite3_stmt *s;
  assert_int_equal(sqlite3_prepare_v2(db, "SELECT points FROM profile_points", -1, &s, NULL),
                   SQLITE_OK);
  assert_int_equal(sqlite3_step(s), SQLITE_ROW);
  assert_int_equal(sqlite3_column_bytes(s, 0), N * 16);
  const unsigned char *b = sqlite3_column_blob(s, 0);
  /* point 2's z as little-endian bytes, assembled by hand */
  uint64_t bits;
  memcpy(&bits, &pts[2].z, 8);
  for (int k = 0; k < 8; k++) assert_int_equal(b[2 * 16 + 8 + k], (bits >> (8 * k)) & 0xff);
  sqlite3_finalize(s);
  sqlite3_close(db);

  /* read back the metadata, fit and wear */
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_RIGHT, 2.5015, NULL, &sp, &e),
                   RW_OK);
  assert_int_equal(sp.id, id);
  assert_string_equal(sp.line, "DEMO-1");
  assert_string_equal(sp.campaign, "C1");
  assert_string_equal(sp.date, "2024-03-15");
  assert_string_equal(sp.type, "54E1");
  assert_int_equal(sp.n, N);
  assert_int_equal(sp.source_line, 42);
  assert_int_equal(sp.rail, RW_SIDE_RIGHT);
  assert_true(sp.has_fit && sp.has_wear);
  assert_true(sp.fit.theta_rad == fit.theta_rad && sp.fit.ty_mm == -3.25 &&
              sp.fit.inliers == 480 && sp.fit.n_used == 495 && sp.fit.quality == 2 &&
              sp.fit.mode == 3);
  assert_true(sp.wear.w1_mm == 1.25 && isnan(sp.wear.w2_mm) && sp.wear.area_total_mm2 == 16.0 &&
              sp.wear.gain_total_mm2 == 0.75 && sp.wear.flags == 5);
  /* 1.2 m away: nothing; the left rail: nothing */
  assert_int_equal(rw_store_get_profile(st, "DEMO-1", "1", RW_SIDE_RIGHT, 2.5022, NULL, &sp, &e),
                   RW_ENOTFOUND);
  assert_int_equal(rw_store_get_profile(st, "DEMO-1", "1", RW_SIDE_LEFT, 2.501, NULL, &sp, &e),
                   RW_ENOTFOUND);
  assert_int_equal(rw_store_get_profile(st, "DEMO-1", "7", RW_SIDE_LEFT, 2.501, NULL, &sp, &e),
                   RW_ENOTFOUND);
  free(back);
  free(pts);
  rw_store_close(st);
}

/* ---- per-kilometre statistics --------------------------------------------- */

static void test_quantiles_by_hand(void **state) {
  (void)state;
  /* R type 7: h = (n-1) p */
  const double x[] = {1, 2, 3, 4, 10};
  assert_near(rw_store_quantile_sorted(x, 5, 0.5), 3.0, 1e-12);
  assert_near(rw_store_quantile_sorted(x, 5, 0.95), 8.8, 1e-12); /* 4 + 0.8 * 6 */
  assert_near(rw_store_quantile_sorted(x, 5, 1.0), 10.0, 1e-12);
  assert_near(rw_store_quantile_sorted(x, 5, 0.0), 1.0, 1e-12);
  assert_near(rw_store_quantile_sorted(x, 1, 0.95), 1.0, 1e-12);
  assert_near(rw_store_quantile_sorted(x, 2, 0.95), 1.95, 1e-12); /* 1 + 0.95 * 1 */
  assert_true(isnan(rw_store_quantile_sorted(x, 0, 0.5)));
}

typedef struct km_rows {
  rw_km_row r[64];
  char camp[64][RW_NAME_MAX];
  int n;
} km_rows;

static int collect_km(const rw_km_row *row, void *user) {
  km_rows *k = user;
  if (k->n >= 64) return 1;
  k->r[k->n] = *row;
  snprintf(k->camp[k->n], RW_NAME_MAX, "%s", row->campaign);
  k->r[k->n].campaign = k->camp[k->n];
  k->r[k->n].date = NULL;
  k->n++;
  return 0;
}

static void test_km_query(void **state) {
  (void)state;
  rw_store *st = open_new("store_km.sqlite");
  /* campaign A, left rail: bin [2, 3) has five profiles, [3, 4) two (one at
  ** exactly 3.000); the right rail one profile in [2, 3). */
  static const spec a[] = {
      {2.100, RW_SIDE_LEFT, 4.0, 0.5, 1.0, 40},  {2.103, RW_SIDE_LEFT, 2.0, NAN, 1.0, 20},
      {2.106, RW_SIDE_LEFT, 10.0, 1.5, 1.0, 50}, {2.997, RW_SIDE_LEFT, 1.0, 2.5, 1.0, 10},
      {2.500, RW_SIDE_LEFT, 3.0, 3.5, 1.0, 30},  {3.000, RW_SIDE_LEFT, 2.0, 1.0, 1.0, 5},
      {3.900, RW_SIDE_LEFT, 1.0, 1.0, 1.0, 5},   {2.100, RW_SIDE_RIGHT, 7.0, 7.0, 7.0, 70},
  };
  import_specs(st, "a.csv", "hash-a", "A", "2024-03-15", a, sizeof a / sizeof a[0]);
  /* campaign B (later) on the left rail in [2, 3) only */
  static const spec b[] = {{2.200, RW_SIDE_LEFT, 5.0, 5.0, 5.0, 60},
                           {2.203, RW_SIDE_LEFT, 6.0, 6.0, 6.0, 80}};
  import_specs(st, "b.csv", "hash-b", "B", "2025-03-15", b, 2);
  /* layout: straight to 2, left-hand curve (radius > 0) 2..3 -> right rail
  ** high; right-hand curve 3..3.7 then straight -> left rail high in [3, 4) */
  const rw_layout_elem lay[] = {{0.0, 2.0, RW_LAYOUT_STRAIGHT, NAN, 0},
                                {2.0, 2.1, RW_LAYOUT_TRANSITION, 800, 100},
                                {2.1, 3.0, RW_LAYOUT_CURVE, 800, 100},
                                {3.0, 3.7, RW_LAYOUT_CURVE, -600, 120},
                                {3.7, 5.0, RW_LAYOUT_STRAIGHT, NAN, 0}};
  rw_error e;
  assert_int_equal(rw_store_put_layout(st, "DEMO-1", "1", lay, 5, &e), RW_OK);

  km_rows k = {.n = 0};
  rw_km_query q = {NULL, "1", RW_SIDE_LEFT, 1.0, NULL, NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_OK);
  assert_int_equal(k.n, 3); /* [2,3) A, [2,3) B, [3,4) A */
  rw_km_row *r = &k.r[0];
  assert_string_equal(r->campaign, "A");
  assert_near(r->km_start, 2.0, 1e-12);
  assert_near(r->km_end, 3.0, 1e-12);
  assert_int_equal(r->count, 5);
  /* W1 {4, 2, 10, 1, 3} sorted {1, 2, 3, 4, 10}: median 3, p95 h = 3.8 ->
  ** 4 + 0.8 * (10 - 4) = 8.8 */
  assert_int_equal(r->w1.n, 5);
  assert_near(r->w1.median, 3.0, 1e-12);
  assert_near(r->w1.p95, 8.8, 1e-12);
  /* W2 {0.5, -, 1.5, 2.5, 3.5}: n 4, median h = 1.5 -> 2.0, p95 h = 2.85 ->
  ** 2.5 + 0.85 * 1 = 3.35 */
  assert_int_equal(r->w2.n, 4);
  assert_near(r->w2.median, 2.0, 1e-12);
  assert_near(r->w2.p95, 3.35, 1e-12);
  assert_near(r->w3.median, 1.0, 1e-12);
  /* area {40, 20, 50, 10, 30}: median 30, p95 40 + 0.8 * 10 = 48 */
  assert_near(r->area.median, 30.0, 1e-12);
  assert_near(r->area.p95, 48.0, 1e-12);
  assert_int_equal(r->rail, RW_SIDE_LEFT);
  assert_int_equal(r->high_rail, RW_SIDE_RIGHT);
  r = &k.r[1];
  assert_string_equal(r->campaign, "B");
  assert_int_equal(r->count, 2);
  assert_near(r->w1.median, 5.5, 1e-12);
  assert_near(r->w1.p95, 5.95, 1e-12); /* 5 + 0.95 * 1 */
  assert_near(r->area.p95, 79.0, 1e-12); /* 60 + 0.95 * 20 */
  r = &k.r[2];
  assert_string_equal(r->campaign, "A");
  assert_near(r->km_start, 3.0, 1e-12);
  assert_int_equal(r->count, 2); /* 3.000 belongs to [3, 4) */
  assert_near(r->w1.median, 1.5, 1e-12);
  assert_near(r->w1.p95, 1.95, 1e-12);
  assert_int_equal(r->high_rail, RW_SIDE_LEFT); /* 0.7 km of right-hand curve */
  assert_near(r->left_high_km, 0.7, 1e-9);
  assert_near(r->right_high_km, 0.0, 1e-12);
  assert_near(k.r[0].right_high_km, 1.0, 1e-9); /* [2, 3): transition + curve */
  assert_near(k.r[0].left_high_km, 0.0, 1e-12);

  /* a 2 km bin [2, 4) holds curves of both hands: both lengths, the longer
  ** hand (1.0 km turning left) names the high rail */
  k.n = 0;
  q = (rw_km_query){NULL, "1", RW_SIDE_LEFT, 2.0, "A", NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_OK);
  assert_int_equal(k.n, 1);
  assert_near(k.r[0].right_high_km, 1.0, 1e-9);
  assert_near(k.r[0].left_high_km, 0.7, 1e-9);
  assert_int_equal(k.r[0].high_rail, RW_SIDE_RIGHT);

  /* both rails, one campaign, 0.1 km bins */
  k.n = 0;
  q = (rw_km_query){"DEMO-1", "1", RW_SIDE_UNKNOWN, 0.1, "A", NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_OK);
  /* left: [2.1,2.2) x3, [2.5,2.6), [2.9,3.0), [3.0,3.1), [3.9,4.0); right: [2.1,2.2) */
  assert_int_equal(k.n, 6);
  assert_near(k.r[0].km_start, 2.1, 1e-9);
  assert_int_equal(k.r[0].count, 3);
  assert_near(k.r[0].w1.median, 4.0, 1e-12); /* {2, 4, 10} */
  assert_near(k.r[0].w1.p95, 9.4, 1e-12);    /* 4 + 0.9 * 6 */
  assert_near(k.r[2].km_start, 2.9, 1e-9);
  assert_near(k.r[3].km_start, 3.0, 1e-9);
  assert_int_equal(k.r[4].high_rail, RW_SIDE_UNKNOWN); /* [3.9, 4.0) straight */
  assert_int_equal(k.r[5].rail, RW_SIDE_RIGHT);
  assert_near(k.r[5].w1.median, 7.0, 1e-12);
  assert_near(k.r[5].w1.p95, 7.0, 1e-12);

  /* a km range */
  k.n = 0;
  q = (rw_km_query){NULL, "1", RW_SIDE_LEFT, 1.0, NULL, 2.9, 3.5};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_OK);
  assert_int_equal(k.n, 2);
  assert_int_equal(k.r[0].count, 1); /* only 2.997 of [2, 3) */

  /* errors */
  q = (rw_km_query){NULL, "1", RW_SIDE_LEFT, 1.0, "nope", NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_ENOTFOUND);
  q = (rw_km_query){NULL, "42", RW_SIDE_LEFT, 1.0, NULL, NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_ENOTFOUND);
  /* high rail directly, and a bad layout */
  rw_side hi;
  assert_int_equal(rw_store_high_rail(st, "DEMO-1", "1", 0.5, 1.5, &hi, &e), RW_OK);
  assert_int_equal(hi, RW_SIDE_UNKNOWN);
  assert_int_equal(rw_store_high_rail(st, "DEMO-1", "1", 2.05, 2.06, &hi, &e), RW_OK);
  assert_int_equal(hi, RW_SIDE_RIGHT);
  const rw_layout_elem overlap[] = {{0.0, 2.0, RW_LAYOUT_STRAIGHT, NAN, 0},
                                    {1.5, 3.0, RW_LAYOUT_CURVE, 500, 0}};
  assert_int_equal(rw_store_put_layout(st, "DEMO-1", "1", overlap, 2, &e), RW_ERANGE);
  assert_int_equal(rw_store_high_rail(st, "DEMO-1", "1", 2.05, 2.06, &hi, &e), RW_OK);
  assert_int_equal(hi, RW_SIDE_RIGHT); /* old layout kept */
  /* the same track name on a second line makes line-less lookups ambiguous */
  static const spec c[] = {{1.0, RW_SIDE_LEFT, 1, 1, 1, 1}};
  rw_import_source src = {"c.csv", "hash-c", "X", "2024-01-01", "LINE-2", "1", NULL, NULL, NULL};
  int already;
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  rw_pt2 pts[12];
  make_points(pts, 12, 0);
  rw_record rec;
  fill_record(&rec, pts, 12, c[0].km, c[0].side, "c.csv", 1);
  assert_int_equal(rw_store_add_profile(st, &rec, NULL, NULL, NULL, &e), RW_OK);
  assert_int_equal(rw_store_commit_import(st, &e), RW_OK);
  q = (rw_km_query){NULL, "1", RW_SIDE_LEFT, 1.0, NULL, NAN, NAN};
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_EINVAL);
  assert_non_null(strstr(e.msg, "LINE-2"));
  k.n = 0;
  q.line = "LINE-2";
  assert_int_equal(rw_store_km_query(st, &q, collect_km, &k, &e), RW_OK);
  assert_int_equal(k.n, 1);
  assert_int_equal(k.r[0].w1.n, 0); /* no wear row: figures unknown */
  assert_true(isnan(k.r[0].w1.median));
  rw_store_close(st);
}

/* ---- location matching ---------------------------------------------------- */

typedef struct pairs {
  rw_match_pair p[16];
  int n;
} pairs;

static int collect_pair(const rw_match_pair *p, void *user) {
  pairs *v = user;
  if (v->n < 16) v->p[v->n++] = *p;
  return 0;
}

static void test_match(void **state) {
  (void)state;
  rw_store *st = open_new("store_match.sqlite");
  static const spec a[] = {
      {1.000, RW_SIDE_LEFT, 1.0, 2.0, 3.0, 10}, {1.003, RW_SIDE_LEFT, 1.0, 2.0, 3.0, 10},
      {1.006, RW_SIDE_LEFT, 1.0, 2.0, 3.0, 10}, {1.009, RW_SIDE_LEFT, 1.5, 2.0, 3.0, 10},
      {1.012, RW_SIDE_LEFT, 1.0, 2.0, 3.0, 10}, {1.009, RW_SIDE_RIGHT, 1.0, 1.0, 1.0, 1},
  };
  static const spec b[] = {
      {1.0008, RW_SIDE_LEFT, 1.25, 2.5, 3.5, 14}, /* 0.8 m from 1.000 */
      {1.0045, RW_SIDE_LEFT, 9.0, 9.0, 9.0, 99},  /* 1.5 m from 1.003 and 1.006 */
      {1.0086, RW_SIDE_LEFT, 8.0, 8.0, 8.0, 88},  /* 0.4 m from 1.009 */
      {1.0093, RW_SIDE_LEFT, 2.0, 2.75, 3.0, 12}, /* 0.3 m from 1.009: nearer */
      {1.013, RW_SIDE_LEFT, 1.1, 2.0, 3.0, 10},   /* exactly 1.0 m from 1.012 */
      {1.0098, RW_SIDE_RIGHT, 1.5, 1.0, 1.0, 2},  /* 0.8 m, right rail */
  };
  import_specs(st, "a.csv", "hash-a", "A", "2024-03-15", a, 6);
  import_specs(st, "b.csv", "hash-b", "B", "2025-03-15", b, 6);
  pairs v = {.n = 0};
  int64_t np = -1;
  rw_error e;
  assert_int_equal(rw_store_match(st, NULL, "1", RW_SIDE_LEFT, "A", "B", collect_pair, &v, &np,
                                  &e),
                   RW_OK);
  assert_int_equal(np, 3);
  assert_int_equal(v.n, 3);
  assert_near(v.p[0].km_a, 1.000, 1e-12);
  assert_near(v.p[0].km_b, 1.0008, 1e-12);
  assert_near(v.p[0].dw1, 0.25, 1e-12);
  assert_near(v.p[0].dw2, 0.5, 1e-12);
  assert_near(v.p[0].dw3, 0.5, 1e-12);
  assert_near(v.p[0].darea, 4.0, 1e-12);
  assert_near(v.p[1].km_a, 1.009, 1e-12);
  assert_near(v.p[1].km_b, 1.0093, 1e-12);
  assert_near(v.p[1].w1_a, 1.5, 1e-12);
  assert_near(v.p[1].dw1, 0.5, 1e-12);
  assert_near(v.p[1].dw2, 0.75, 1e-12);
  assert_near(v.p[2].km_a, 1.012, 1e-12);
  assert_near(v.p[2].km_b, 1.013, 1e-12);
  assert_near(v.p[2].dw1, 0.1, 1e-12);
  /* both rails */
  v.n = 0;
  assert_int_equal(rw_store_match(st, "DEMO-1", "1", RW_SIDE_UNKNOWN, "A", "B", collect_pair, &v,
                                  &np, &e),
                   RW_OK);
  assert_int_equal(np, 4);
  assert_int_equal(v.p[3].rail, RW_SIDE_RIGHT);
  assert_near(v.p[3].dw1, 0.5, 1e-12);
  assert_near(v.p[3].darea, 1.0, 1e-12);
  assert_int_equal(rw_store_match(st, NULL, "1", RW_SIDE_LEFT, "A", "Z", collect_pair, &v, &np,
                                  &e),
                   RW_ENOTFOUND);
  rw_store_close(st);
}

/* ---- campaigns, series, rates, forecasts ---------------------------------- */

typedef struct camps {
  char name[8][RW_NAME_MAX];
  double mgt[8];
  int64_t n_profiles[8];
  int n;
} camps;

static int collect_camp(const rw_campaign_info *c, void *user) {
  camps *v = user;
  snprintf(v->name[v->n], RW_NAME_MAX, "%s", c->name);
  v->mgt[v->n] = c->mgt;
  v->n_profiles[v->n] = c->n_profiles;
  v->n++;
  return 0;
}

typedef struct series {
  char camp[16][RW_NAME_MAX];
  double km[16], w1[16], mgt[16];
  int n;
} series;

static int collect_series(const rw_series_row *r, void *user) {
  series *v = user;
  if (v->n >= 16) return 1;
  snprintf(v->camp[v->n], RW_NAME_MAX, "%s", r->campaign);
  v->km[v->n] = r->km;
  v->w1[v->n] = r->w1_mm;
  v->mgt[v->n] = r->mgt;
  v->n++;
  return 0;
}

/* A callback that queries the same store again (re-entrant use). */
typedef struct nested {
  rw_store *st;
  int outer, inner;
} nested;

static int count_inner(const rw_campaign_info *c, void *user) {
  (void)c;
  ((nested *)user)->inner++;
  return 0;
}

static int nested_camp(const rw_campaign_info *c, void *user) {
  nested *n = user;
  n->outer++;
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(n->st, NULL, "1", RW_SIDE_LEFT, 1.0, c->name, &sp, NULL),
                   RW_OK);
  assert_int_equal(rw_store_campaigns(n->st, NULL, "1", count_inner, n, NULL), RW_OK);
  assert_string_equal(sp.campaign, c->name);
  return 0;
}

static int count_rate(const rw_wear_rate *r, void *user) {
  double *sum = user;
  sum[0] += 1;
  sum[1] += r->rate_per_mgt;
  return 0;
}

static void test_campaigns_series_rates_forecasts(void **state) {
  (void)state;
  rw_store *st = open_new("store_series.sqlite");
  static const spec a[] = {{1.000, RW_SIDE_LEFT, 1.0, 0, 0, 0}, {1.003, RW_SIDE_LEFT, 1.1, 0, 0, 0},
                           {1.200, RW_SIDE_LEFT, 9.0, 0, 0, 0}};
  static const spec b[] = {{1.001, RW_SIDE_LEFT, 2.0, 0, 0, 0}, {1.004, RW_SIDE_RIGHT, 2.1, 0, 0, 0}};
  /* imported out of date order */
  import_specs(st, "b.csv", "hash-b", "B", "2025-06-01", b, 2);
  import_specs(st, "a.csv", "hash-a", "A", "2024-06-01", a, 3);
  rw_error e;
  assert_int_equal(rw_store_set_campaign_mgt(st, "DEMO-1", "1", "B", 25.5, &e), RW_OK);
  assert_int_equal(rw_store_set_campaign_mgt(st, "DEMO-1", "1", "Q", 1, &e), RW_ENOTFOUND);
  assert_int_equal(rw_store_set_track_tonnage(st, NULL, "1", 24.0, &e), RW_OK);
  double t = 0;
  assert_int_equal(rw_store_track_tonnage(st, NULL, "1", &t, &e), RW_OK);
  assert_near(t, 24.0, 0);
  camps c = {.n = 0};
  assert_int_equal(rw_store_campaigns(st, NULL, "1", collect_camp, &c, &e), RW_OK);
  assert_int_equal(c.n, 2);
  assert_string_equal(c.name[0], "A");
  assert_string_equal(c.name[1], "B");
  assert_true(isnan(c.mgt[0]));
  assert_near(c.mgt[1], 25.5, 0);
  assert_int_equal(c.n_profiles[0], 3);
  assert_int_equal(c.n_profiles[1], 2);

  nested nest = {st, 0, 0};
  assert_int_equal(rw_store_campaigns(st, NULL, "1", nested_camp, &nest, &e), RW_OK);
  assert_int_equal(nest.outer, 2);
  assert_int_equal(nest.inner, 4);

  series s = {.n = 0};
  assert_int_equal(rw_store_series(st, NULL, "1", RW_SIDE_LEFT, 0.9, 1.1, collect_series, &s, &e),
                   RW_OK);
  assert_int_equal(s.n, 3); /* A 1.000, A 1.003, B 1.001 (left only, 1.2 outside) */
  assert_string_equal(s.camp[0], "A");
  assert_near(s.km[1], 1.003, 1e-12);
  assert_string_equal(s.camp[2], "B");
  assert_near(s.w1[2], 2.0, 0);
  assert_near(s.mgt[2], 25.5, 0);
  assert_true(isnan(s.mgt[0]));

  /* latest profile at a place, or of a named campaign */
  rw_stored_profile sp;
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_LEFT, 1.0004, NULL, &sp, &e), RW_OK);
  assert_string_equal(sp.campaign, "B");
  assert_near(sp.km, 1.001, 1e-12);
  assert_near(sp.wear.w1_mm, 2.0, 0);
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_LEFT, 1.0004, "A", &sp, &e), RW_OK);
  assert_string_equal(sp.campaign, "A");
  assert_near(sp.km, 1.000, 1e-12);
  /* only A has a profile at 1.200 */
  assert_int_equal(rw_store_get_profile(st, NULL, "1", RW_SIDE_LEFT, 1.2, NULL, &sp, &e), RW_OK);
  assert_string_equal(sp.campaign, "A");

  /* rates: put twice (replace), another figure, another segment */
  rw_wear_rate r = {"DEMO-1", "1", RW_SIDE_LEFT, 1.0, 1.1, "W1", 0.03, "regression", "0.1"};
  assert_int_equal(rw_store_put_rate(st, &r, &e), RW_OK);
  r.rate_per_mgt = 0.05;
  assert_int_equal(rw_store_put_rate(st, &r, &e), RW_OK);
  r.figure = "W2";
  r.rate_per_mgt = 0.5;
  assert_int_equal(rw_store_put_rate(st, &r, &e), RW_OK);
  r.figure = "W1";
  r.km_start = 2.0;
  r.km_end = 2.1;
  r.rate_per_mgt = 7;
  assert_int_equal(rw_store_put_rate(st, &r, &e), RW_OK);
  double sum[2] = {0, 0};
  assert_int_equal(rw_store_get_rates(st, NULL, "1", RW_SIDE_LEFT, 0.0, 1.5, "W1", count_rate,
                                      sum, &e),
                   RW_OK);
  assert_near(sum[0], 1, 0);
  assert_near(sum[1], 0.05, 1e-15);
  sum[0] = sum[1] = 0;
  assert_int_equal(rw_store_get_rates(st, NULL, "1", RW_SIDE_UNKNOWN, NAN, NAN, NULL, count_rate,
                                      sum, &e),
                   RW_OK);
  assert_near(sum[0], 3, 0);
  assert_near(sum[1], 7.55, 1e-12);

  /* forecasts keyed by inputs hash and figure */
  rw_stored_forecast f = {"abc123", "W1", "DEMO-1", "1", RW_SIDE_LEFT, 1.0, 1.1, 0.05, 12.5,
                          300, 10, 15, "ok", NULL};
  assert_int_equal(rw_store_put_forecast(st, &f, &e), RW_OK);
  f.rul_years = 11.0;
  assert_int_equal(rw_store_put_forecast(st, &f, &e), RW_OK);
  rw_stored_forecast g;
  assert_int_equal(rw_store_get_forecast(st, "abc123", "W1", &g, &e), RW_OK);
  assert_near(g.rul_years, 11.0, 0);
  assert_near(g.rul_mgt, 300, 0);
  assert_near(g.hi_years, 15, 0);
  assert_string_equal(g.status, "ok");
  assert_string_equal(g.line, "DEMO-1");
  assert_int_equal(g.rail, RW_SIDE_LEFT);
  assert_int_equal(strlen(g.created), 20); /* 2026-01-01T00:00:00Z */
  assert_int_equal(rw_store_get_forecast(st, "abc123", "W2", &g, &e), RW_ENOTFOUND);
  rw_store_close(st);
  sqlite3 *db = raw_open(rwt_tmp("store_series.sqlite"));
  assert_int_equal(raw_int(db, "SELECT count(*) FROM forecast"), 1);
  assert_int_equal(raw_int(db, "SELECT count(*) FROM wear_rate"), 3);
  sqlite3_close(db);
}

static void test_bad_arguments(void **state) {
  (void)state;
  rw_store *st = NULL;
  rw_error e;
  assert_int_equal(rw_store_open(NULL, 0, &st, &e), RW_EINVAL);
  st = open_new("store_args.sqlite");
  int already;
  rw_import_source src = source("x.csv", "", "C", "2024-01-01");
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_EINVAL);
  assert_non_null(strstr(e.msg, "hash"));
  assert_int_equal(rw_store_commit_import(st, &e), RW_EINVAL);
  src = source("x.csv", "h", "C", "2024-01-01");
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_OK);
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_EINVAL);
  const rw_layout_elem l[] = {{0, 1, RW_LAYOUT_CURVE, 500, 0}};
  assert_int_equal(rw_store_put_layout(st, "DEMO-1", "1", l, 1, &e), RW_EINVAL);
  rw_store_rollback_import(st);
  assert_int_equal(rw_store_put_layout(st, "DEMO-1", "1", l, 1, &e), RW_OK);
  const rw_layout_elem bad[] = {{0, 1, RW_LAYOUT_CURVE, NAN, 0}};
  assert_int_equal(rw_store_put_layout(st, "DEMO-1", "1", bad, 1, &e), RW_ERANGE);
  assert_int_equal(rw_store_side_parse("Left"), RW_SIDE_LEFT);
  assert_int_equal(rw_store_side_parse("r"), RW_SIDE_RIGHT);
  assert_int_equal(rw_store_side_parse("both"), RW_SIDE_UNKNOWN);
  rw_store_close(st);
  /* a read-only handle refuses writes */
  assert_int_equal(rw_store_open(rwt_tmp("store_args.sqlite"), RW_STORE_READONLY, &st, &e),
                   RW_OK);
  assert_int_equal(rw_store_begin_import(st, &src, &already, &e), RW_EINVAL);
  rw_store_close(st);
}

static int collect_tracks(const char *line, const char *track, void *u) {
  char *acc = u;
  size_t k = strlen(acc);
  snprintf(acc + k, 256 - k, "%s/%s;", line, track);
  return 0;
}

/* Listing tracks, reading the layout back, and "the only track" lookups. */
static void test_tracks_and_layout(void **state) {
  (void)state;
  rw_store *st = open_new("store_tracks.sqlite");
  rw_error e;
  const rw_layout_elem lay[] = {{0.0, 2.0, RW_LAYOUT_STRAIGHT, NAN, 0},
                                {2.0, 2.1, RW_LAYOUT_TRANSITION, 800, 100},
                                {2.1, 3.0, RW_LAYOUT_CURVE, 800, 100}};
  assert_int_equal(rw_store_put_layout(st, "L1", "1", lay, 3, &e), RW_OK);
  rw_layout_elem back[4];
  size_t n = 99;
  /* one track in the database: no track name needed */
  assert_int_equal(rw_store_get_layout(st, NULL, NULL, back, 4, &n, &e), RW_OK);
  assert_int_equal(n, 3);
  assert_int_equal(back[1].kind, RW_LAYOUT_TRANSITION);
  assert_near(back[2].km_end, 3.0, 0);
  assert_near(back[2].radius_m, 800, 0);
  assert_true(isnan(back[0].radius_m));
  assert_near(back[1].cant_mm, 100, 0);
  /* cap 0 sizes */
  assert_int_equal(rw_store_get_layout(st, "L1", "1", NULL, 0, &n, &e), RW_OK);
  assert_int_equal(n, 3);
  /* a second track makes "the only track" ambiguous, and the list has both */
  assert_int_equal(rw_store_put_layout(st, "L0", "2", lay, 1, &e), RW_OK);
  assert_int_equal(rw_store_get_layout(st, NULL, NULL, back, 4, &n, &e), RW_EINVAL);
  assert_non_null(strstr(e.msg, "2 tracks"));
  char acc[256] = "";
  assert_int_equal(rw_store_tracks(st, collect_tracks, acc, &e), RW_OK);
  assert_string_equal(acc, "L0/2;L1/1;");
  assert_int_equal(rw_store_get_layout(st, "L0", NULL, back, 4, &n, &e), RW_OK);
  assert_int_equal(n, 1);
  rw_store_close(st);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_schema_strict_wal),
      cmocka_unit_test(test_migration_and_versions),
      cmocka_unit_test(test_reopen_and_reimport),
      cmocka_unit_test(test_rollback_leaves_nothing),
      cmocka_unit_test(test_half_written_profile),
      cmocka_unit_test(test_duplicate_location),
      cmocka_unit_test(test_points_roundtrip),
      cmocka_unit_test(test_quantiles_by_hand),
      cmocka_unit_test(test_km_query),
      cmocka_unit_test(test_match),
      cmocka_unit_test(test_campaigns_series_rates_forecasts),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_tracks_and_layout),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
