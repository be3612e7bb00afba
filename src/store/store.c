/* railwear: SQLite store (include/railwear/store.h, doc/store.md). */
#include "railwear/store.h"

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(sizeof(rw_pt2) == 2 * sizeof(double), "rw_pt2 must be two packed doubles");

/* ---- schema and migrations ------------------------------------------------ */

/* migrations[v] takes a database from user_version v to v + 1. */
static const char *const migrations[RW_STORE_SCHEMA_VERSION] = {
    /* 0 -> 1 */
    "CREATE TABLE line("
    "  id INTEGER PRIMARY KEY,"
    "  name TEXT NOT NULL UNIQUE"
    ") STRICT;"
    "CREATE TABLE track("
    "  id INTEGER PRIMARY KEY,"
    "  line_id INTEGER NOT NULL REFERENCES line(id),"
    "  name TEXT NOT NULL,"
    "  mgt_per_year REAL,"
    "  UNIQUE(line_id, name)"
    ") STRICT;"
    "CREATE TABLE campaign("
    "  id INTEGER PRIMARY KEY,"
    "  track_id INTEGER NOT NULL REFERENCES track(id),"
    "  name TEXT NOT NULL,"
    "  date TEXT NOT NULL,"
    "  vehicle TEXT,"
    "  direction TEXT,"
    "  mgt REAL,"
    "  UNIQUE(track_id, name)"
    ") STRICT;"
    "CREATE TABLE source_file("
    "  id INTEGER PRIMARY KEY,"
    "  campaign_id INTEGER NOT NULL REFERENCES campaign(id),"
    "  file_name TEXT NOT NULL,"
    "  hash TEXT NOT NULL UNIQUE,"
    "  kind TEXT,"
    "  imported_at TEXT NOT NULL,"
    "  n_profiles INTEGER NOT NULL DEFAULT 0"
    ") STRICT;"
    "CREATE TABLE profile("
    "  id INTEGER PRIMARY KEY,"
    "  campaign_id INTEGER NOT NULL REFERENCES campaign(id),"
    "  file_id INTEGER NOT NULL REFERENCES source_file(id),"
    "  rail INTEGER NOT NULL CHECK (rail IN (1, 2)),"
    "  km REAL NOT NULL,"
    "  kind INTEGER NOT NULL CHECK (kind IN (0, 1)),"
    "  type TEXT NOT NULL,"
    "  source_line INTEGER NOT NULL,"
    "  n INTEGER NOT NULL"
    ") STRICT;"
    "CREATE INDEX profile_loc ON profile(campaign_id, rail, km);"
    "CREATE INDEX profile_file ON profile(file_id);"
    "CREATE TABLE profile_points("
    "  profile_id INTEGER PRIMARY KEY REFERENCES profile(id) ON DELETE CASCADE,"
    "  points BLOB NOT NULL"
    ") STRICT;"
    "CREATE TABLE fit("
    "  profile_id INTEGER PRIMARY KEY REFERENCES profile(id) ON DELETE CASCADE,"
    "  theta_rad REAL, ty_mm REAL, tz_mm REAL,"
    "  rms_mm REAL, inliers INTEGER NOT NULL, n_used INTEGER NOT NULL,"
    "  quality INTEGER NOT NULL, mode INTEGER NOT NULL"
    ") STRICT;"
    "CREATE TABLE wear("
    "  profile_id INTEGER PRIMARY KEY REFERENCES profile(id) ON DELETE CASCADE,"
    "  w1_mm REAL, w2_mm REAL, w3_mm REAL,"
    "  area_gauge_mm2 REAL, area_field_mm2 REAL, area_total_mm2 REAL,"
    "  gain_gauge_mm2 REAL, gain_field_mm2 REAL, gain_total_mm2 REAL,"
    "  flags INTEGER NOT NULL"
    ") STRICT;"
    "CREATE TABLE layout("
    "  track_id INTEGER NOT NULL REFERENCES track(id),"
    "  km_start REAL NOT NULL, km_end REAL NOT NULL,"
    "  kind TEXT NOT NULL CHECK (kind IN ('straight', 'transition', 'curve')),"
    "  radius_m REAL, cant_mm REAL NOT NULL,"
    "  PRIMARY KEY(track_id, km_start)"
    ") STRICT;"
    "CREATE TABLE wear_rate("
    "  id INTEGER PRIMARY KEY,"
    "  track_id INTEGER NOT NULL REFERENCES track(id),"
    "  rail INTEGER NOT NULL CHECK (rail IN (1, 2)),"
    "  km_start REAL NOT NULL, km_end REAL NOT NULL,"
    "  figure TEXT NOT NULL, rate_per_mgt REAL NOT NULL,"
    "  source TEXT NOT NULL, version TEXT NOT NULL, created TEXT NOT NULL,"
    "  UNIQUE(track_id, rail, km_start, km_end, figure, source)"
    ") STRICT;"
    "CREATE TABLE forecast("
    "  id INTEGER PRIMARY KEY,"
    "  inputs_hash TEXT NOT NULL, figure TEXT NOT NULL,"
    "  line TEXT, track TEXT, rail INTEGER, km_start REAL, km_end REAL,"
    "  rate REAL, rul_years REAL, rul_mgt REAL, lo_years REAL, hi_years REAL,"
    "  status TEXT NOT NULL, created TEXT NOT NULL,"
    "  UNIQUE(inputs_hash, figure)"
    ") STRICT;",
    /* 1 -> 2: why a fit is POOR or FAILED (rw_fit_reason; 0 = none) */
    "ALTER TABLE fit ADD COLUMN reason INTEGER NOT NULL DEFAULT 0;",
};

/* ---- cached statements ---------------------------------------------------- */

enum {
  S_BEGIN,
  S_COMMIT,
  S_ROLLBACK,
  S_HASH_FIND,
  S_LINE_INS,
  S_LINE_GET,
  S_TRACK_INS,
  S_TRACK_GET,
  S_TRACK_BYNAME,
  S_CAMP_GET,
  S_CAMP_INS,
  S_FILE_INS,
  S_FILE_COUNT,
  S_DUP,
  S_PROF_INS,
  S_PTS_INS,
  S_FIT_INS,
  S_WEAR_INS,
  S_LAYOUT_DEL,
  S_LAYOUT_INS,
  S_LAYOUT_OVERLAP,
  S_CAMP_LIST,
  S_CAMP_MGT,
  S_TRACK_TON_SET,
  S_TRACK_TON_GET,
  S_GET_PROF_C,
  S_GET_PROF_L,
  S_GET_FIT,
  S_GET_WEAR,
  S_GET_PTS,
  S_SCAN,
  S_SERIES,
  S_RATE_PUT,
  S_RATE_GET,
  S_FC_PUT,
  S_FC_GET,
  S_TRACK_ALL,
  S_LAYOUT_GET,
  S_TRACK_NAME,
  S_COUNT
};

static const char *const sql_text[S_COUNT] = {
    [S_BEGIN] = "BEGIN IMMEDIATE",
    [S_COMMIT] = "COMMIT",
    [S_ROLLBACK] = "ROLLBACK",
    [S_HASH_FIND] = "SELECT id FROM source_file WHERE hash = ?1",
    [S_LINE_INS] = "INSERT INTO line(name) VALUES (?1) ON CONFLICT(name) DO NOTHING",
    [S_LINE_GET] = "SELECT id FROM line WHERE name = ?1",
    [S_TRACK_INS] = "INSERT INTO track(line_id, name) VALUES (?1, ?2) "
                    "ON CONFLICT(line_id, name) DO NOTHING",
    [S_TRACK_ALL] = "SELECT t.id, l.name, t.name FROM track t JOIN line l ON l.id = t.line_id "
                    "ORDER BY l.name, t.name",
    [S_TRACK_NAME] = "SELECT name FROM track WHERE id = ?1",
    [S_LAYOUT_GET] = "SELECT km_start, km_end, kind, radius_m, cant_mm FROM layout "
                     "WHERE track_id = ?1 ORDER BY km_start",
    [S_TRACK_GET] = "SELECT t.id FROM track t JOIN line l ON l.id = t.line_id "
                    "WHERE l.name = ?1 AND t.name = ?2",
    [S_TRACK_BYNAME] = "SELECT t.id, l.name FROM track t JOIN line l ON l.id = t.line_id "
                       "WHERE t.name = ?1 ORDER BY l.name",
    [S_CAMP_GET] = "SELECT id, date FROM campaign WHERE track_id = ?1 AND name = ?2",
    [S_CAMP_INS] = "INSERT INTO campaign(track_id, name, date, vehicle, direction) "
                   "VALUES (?1, ?2, ?3, ?4, ?5)",
    [S_FILE_INS] = "INSERT INTO source_file(campaign_id, file_name, hash, kind, imported_at) "
                   "VALUES (?1, ?2, ?3, ?4, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))",
    [S_FILE_COUNT] = "UPDATE source_file SET n_profiles = ?1 WHERE id = ?2",
    [S_DUP] = "SELECT p.km, p.source_line, f.file_name FROM profile p "
              "JOIN source_file f ON f.id = p.file_id "
              "WHERE p.campaign_id = ?1 AND p.rail = ?2 AND p.km BETWEEN ?3 AND ?4 "
              "ORDER BY abs(p.km - (?3 + ?4) / 2) LIMIT 1",
    [S_PROF_INS] = "INSERT INTO profile(campaign_id, file_id, rail, km, kind, type, "
                   "source_line, n) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    [S_PTS_INS] = "INSERT INTO profile_points(profile_id, points) VALUES (?1, ?2)",
    [S_FIT_INS] = "INSERT INTO fit(profile_id, theta_rad, ty_mm, tz_mm, rms_mm, inliers, "
                  "n_used, quality, mode, reason) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
                  "?10)",
    [S_WEAR_INS] = "INSERT INTO wear(profile_id, w1_mm, w2_mm, w3_mm, area_gauge_mm2, "
                   "area_field_mm2, area_total_mm2, gain_gauge_mm2, gain_field_mm2, "
                   "gain_total_mm2, flags) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
                   "?10, ?11)",
    [S_LAYOUT_DEL] = "DELETE FROM layout WHERE track_id = ?1",
    [S_LAYOUT_INS] = "INSERT INTO layout(track_id, km_start, km_end, kind, radius_m, "
                     "cant_mm) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
    [S_LAYOUT_OVERLAP] = "SELECT km_start, km_end, radius_m FROM layout "
                         "WHERE track_id = ?1 AND kind <> 'straight' "
                         "AND km_start < ?3 AND km_end > ?2 ORDER BY km_start",
    [S_CAMP_LIST] = "SELECT c.id, c.name, c.date, coalesce(c.vehicle, ''), c.mgt, "
                    "(SELECT count(*) FROM profile p WHERE p.campaign_id = c.id) "
                    "FROM campaign c WHERE c.track_id = ?1 ORDER BY c.date, c.name",
    [S_CAMP_MGT] = "UPDATE campaign SET mgt = ?1 WHERE track_id = ?2 AND name = ?3",
    [S_TRACK_TON_SET] = "UPDATE track SET mgt_per_year = ?1 WHERE id = ?2",
    [S_TRACK_TON_GET] = "SELECT mgt_per_year FROM track WHERE id = ?1",
    [S_GET_PROF_C] = "SELECT p.id, c.name, c.date, p.km, p.rail, p.kind, p.type, p.n, "
                     "p.source_line FROM campaign c JOIN profile p ON p.campaign_id = c.id "
                     "WHERE c.track_id = ?1 AND p.rail = ?3 AND p.km BETWEEN ?4 - ?5 "
                     "AND ?4 + ?5 AND c.name = ?2 ORDER BY abs(p.km - ?4), p.km LIMIT 1",
    [S_GET_PROF_L] = "SELECT p.id, c.name, c.date, p.km, p.rail, p.kind, p.type, p.n, "
                     "p.source_line FROM campaign c JOIN profile p ON p.campaign_id = c.id "
                     "WHERE c.track_id = ?1 AND p.rail = ?3 AND p.km BETWEEN ?4 - ?5 "
                     "AND ?4 + ?5 ORDER BY c.date DESC, c.name DESC, abs(p.km - ?4), p.km "
                     "LIMIT 1",
    [S_GET_FIT] = "SELECT theta_rad, ty_mm, tz_mm, rms_mm, inliers, n_used, quality, mode, "
                  "reason FROM fit WHERE profile_id = ?1",
    [S_GET_WEAR] = "SELECT w1_mm, w2_mm, w3_mm, area_gauge_mm2, area_field_mm2, "
                   "area_total_mm2, gain_gauge_mm2, gain_field_mm2, gain_total_mm2, flags "
                   "FROM wear WHERE profile_id = ?1",
    [S_GET_PTS] = "SELECT n, (SELECT points FROM profile_points WHERE profile_id = ?1) "
                  "FROM profile WHERE id = ?1",
    [S_SCAN] = "SELECT p.id, p.km, w.w1_mm, w.w2_mm, w.w3_mm, w.area_total_mm2 "
               "FROM profile p LEFT JOIN wear w ON w.profile_id = p.id "
               "WHERE p.campaign_id = ?1 AND p.rail = ?2 AND p.km >= ?3 AND p.km < ?4 "
               "ORDER BY p.km",
    [S_SERIES] = "SELECT c.id, p.id, p.km, w.w1_mm, w.w2_mm, w.w3_mm, "
                 "w.area_total_mm2 FROM campaign c JOIN profile p ON p.campaign_id = c.id "
                 "LEFT JOIN wear w ON w.profile_id = p.id "
                 "WHERE c.track_id = ?1 AND p.rail = ?2 AND p.km >= ?3 AND p.km < ?4 "
                 "ORDER BY c.date, c.name, p.km",
    [S_RATE_PUT] = "INSERT INTO wear_rate(track_id, rail, km_start, km_end, figure, "
                   "rate_per_mgt, source, version, created) VALUES (?1, ?2, ?3, ?4, ?5, "
                   "?6, ?7, ?8, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) "
                   "ON CONFLICT(track_id, rail, km_start, km_end, figure, source) DO UPDATE "
                   "SET rate_per_mgt = excluded.rate_per_mgt, version = excluded.version, "
                   "created = excluded.created",
    [S_RATE_GET] = "SELECT rail, km_start, km_end, figure, rate_per_mgt, source, version "
                   "FROM wear_rate WHERE track_id = ?1 AND (?2 = 0 OR rail = ?2) "
                   "AND km_start < ?4 AND km_end > ?3 AND (?5 IS NULL OR figure = ?5) "
                   "ORDER BY km_start, rail, figure, source",
    [S_FC_PUT] = "INSERT INTO forecast(inputs_hash, figure, line, track, rail, km_start, "
                 "km_end, rate, rul_years, rul_mgt, lo_years, hi_years, status, created) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
                 "strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) "
                 "ON CONFLICT(inputs_hash, figure) DO UPDATE SET line = excluded.line, "
                 "track = excluded.track, rail = excluded.rail, "
                 "km_start = excluded.km_start, km_end = excluded.km_end, "
                 "rate = excluded.rate, rul_years = excluded.rul_years, "
                 "rul_mgt = excluded.rul_mgt, lo_years = excluded.lo_years, "
                 "hi_years = excluded.hi_years, status = excluded.status, "
                 "created = excluded.created",
    [S_FC_GET] = "SELECT coalesce(line, ''), coalesce(track, ''), coalesce(rail, 0), "
                 "km_start, km_end, rate, rul_years, rul_mgt, lo_years, hi_years, status, "
                 "created FROM forecast WHERE inputs_hash = ?1 AND figure = ?2",
};

struct rw_store {
  sqlite3 *db;
  sqlite3_stmt *stmt[S_COUNT];
  int opened_version;
  int readonly;
  /* import session */
  int in_import;
  int broken; /* an add failed after writing: commit is refused */
  int64_t campaign_id, file_id, track_id, count;
  char line[RW_NAME_MAX], track[RW_NAME_MAX], campaign[RW_NAME_MAX];
  /* points BLOB scratch */
  unsigned char *blob;
  size_t blob_cap;
  /* rw_store_get_forecast strings */
  char fc_hash[128], fc_figure[32], fc_line[RW_NAME_MAX], fc_track[RW_NAME_MAX];
  char fc_status[64], fc_created[32];
};

static rw_status db_err(rw_store *st, rw_error *err, const char *what) {
  return rw_seterr(err, RW_EDB, "%s: %s", what, sqlite3_errmsg(st->db));
}

/* The cached statement id, reset and with bindings cleared; NULL (err set)
** when it cannot be prepared. */
static sqlite3_stmt *stmt(rw_store *st, int id, rw_error *err) {
  sqlite3_stmt *s = st->stmt[id];
  if (!s) {
    if (sqlite3_prepare_v3(st->db, sql_text[id], -1, SQLITE_PREPARE_PERSISTENT, &s,
                           NULL) != SQLITE_OK) {
      db_err(st, err, "prepare");
      return NULL;
    }
    st->stmt[id] = s;
  } else {
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }
  return s;
}

/* Bind a double; non-finite values become NULL. */
static int bind_real(sqlite3_stmt *s, int i, double v) {
  return isfinite(v) ? sqlite3_bind_double(s, i, v) : sqlite3_bind_null(s, i);
}

static int bind_text(sqlite3_stmt *s, int i, const char *t) {
  return t ? sqlite3_bind_text(s, i, t, -1, SQLITE_STATIC) : sqlite3_bind_null(s, i);
}

static int bind_opt_text(sqlite3_stmt *s, int i, const char *t) {
  return (t && *t) ? sqlite3_bind_text(s, i, t, -1, SQLITE_STATIC) : sqlite3_bind_null(s, i);
}

static double col_real(sqlite3_stmt *s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? NAN : sqlite3_column_double(s, i);
}

static const char *col_text(sqlite3_stmt *s, int i) {
  const unsigned char *t = sqlite3_column_text(s, i);
  return t ? (const char *)t : "";
}

static void copy_name(char *dst, size_t cap, const char *src) {
  snprintf(dst, cap, "%s", src ? src : "");
}

/* Run a statement that returns no rows. */
static rw_status step_done(rw_store *st, sqlite3_stmt *s, rw_error *err, const char *what) {
  int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) return db_err(st, err, what);
  return RW_OK;
}

static rw_status exec_simple(rw_store *st, int id, rw_error *err) {
  sqlite3_stmt *s = stmt(st, id, err);
  if (!s) return RW_EDB;
  return step_done(st, s, err, sql_text[id]);
}

/* ---- names ---------------------------------------------------------------- */

const char *rw_store_side_name(rw_side s) {
  return s == RW_SIDE_LEFT ? "left" : s == RW_SIDE_RIGHT ? "right" : "";
}

rw_side rw_store_side_parse(const char *s) {
  if (!s) return RW_SIDE_UNKNOWN;
  char b[8];
  size_t i = 0;
  for (; s[i] && i < sizeof b - 1; i++) b[i] = (char)(s[i] | 0x20);
  if (s[i]) return RW_SIDE_UNKNOWN;
  b[i] = '\0';
  if (!strcmp(b, "left") || !strcmp(b, "l")) return RW_SIDE_LEFT;
  if (!strcmp(b, "right") || !strcmp(b, "r")) return RW_SIDE_RIGHT;
  return RW_SIDE_UNKNOWN;
}

/* Nominal type names kept in the database (independent of the enum
** values, which may change between builds). */
static const char *type_name(rw_profile_type t) {
  switch (t) {
  case RW_PTYPE_60E1: return "60E1";
  case RW_PTYPE_54E1: return "54E1";
  case RW_PTYPE_60E2: return "60E2";
  case RW_PTYPE_49E1: return "49E1";
  case RW_PTYPE_S1002: return "S1002";
  default: return "";
  }
}

/* ---- open / close --------------------------------------------------------- */

static rw_status get_user_version(rw_store *st, int *v, rw_error *err) {
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(st->db, "PRAGMA user_version", -1, &s, NULL) != SQLITE_OK)
    return db_err(st, err, "PRAGMA user_version");
  int rc = sqlite3_step(s);
  *v = rc == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW) return db_err(st, err, "PRAGMA user_version");
  return RW_OK;
}

static rw_status migrate(rw_store *st, int from, rw_error *err) {
  for (int v = from; v < RW_STORE_SCHEMA_VERSION; v++) {
    /* The version number is a compile-time integer, not input: PRAGMA
    ** takes no bound parameters. */
    char pragma[64];
    snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", v + 1);
    if (sqlite3_exec(st->db, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
      return db_err(st, err, "migration begin");
    if (sqlite3_exec(st->db, migrations[v], NULL, NULL, NULL) != SQLITE_OK ||
        sqlite3_exec(st->db, pragma, NULL, NULL, NULL) != SQLITE_OK) {
      rw_status s = rw_seterr(err, RW_EDB, "migration %d -> %d: %s", v, v + 1,
                              sqlite3_errmsg(st->db));
      sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
      return s;
    }
    if (sqlite3_exec(st->db, "COMMIT", NULL, NULL, NULL) != SQLITE_OK) {
      rw_status s = db_err(st, err, "migration commit");
      sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
      return s;
    }
  }
  return RW_OK;
}

rw_status rw_store_open(const char *path, int flags, rw_store **out, rw_error *err) {
  if (!path || !out) return rw_seterr(err, RW_EINVAL, "rw_store_open: NULL argument");
  *out = NULL;
  rw_store *st = calloc(1, sizeof *st);
  if (!st) return rw_seterr(err, RW_ENOMEM, "rw_store_open: out of memory");
  st->readonly = (flags & RW_STORE_READONLY) != 0;
  int oflags = st->readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!st->readonly && !(flags & RW_STORE_NOCREATE)) oflags |= SQLITE_OPEN_CREATE;
  rw_status rc = RW_OK;
  if (sqlite3_open_v2(path, &st->db, oflags, NULL) != SQLITE_OK) {
    rc = rw_seterr(err, RW_EDB, "%s: %s", path,
                   st->db ? sqlite3_errmsg(st->db) : "cannot open");
    goto fail;
  }
  sqlite3_extended_result_codes(st->db, 0);
  sqlite3_busy_timeout(st->db, 5000);
  if (sqlite3_exec(st->db, "PRAGMA foreign_keys = ON", NULL, NULL, NULL) != SQLITE_OK) {
    rc = rw_seterr(err, RW_EDB, "%s: %s", path, sqlite3_errmsg(st->db));
    goto fail;
  }
  int v = 0;
  if ((rc = get_user_version(st, &v, err)) != RW_OK) {
    rw_seterr(err, RW_EDB, "%s: %s", path, sqlite3_errmsg(st->db));
    goto fail;
  }
  st->opened_version = v;
  if (v > RW_STORE_SCHEMA_VERSION) {
    rc = rw_seterr(err, RW_EUNSUP,
                   "%s: schema version %d is newer than this build's %d; upgrade railwear",
                   path, v, RW_STORE_SCHEMA_VERSION);
    goto fail;
  }
  if (st->readonly) {
    if (v < RW_STORE_SCHEMA_VERSION) {
      rc = rw_seterr(err, RW_EUNSUP,
                     "%s: schema version %d, need %d (open it read-write once to migrate)",
                     path, v, RW_STORE_SCHEMA_VERSION);
      goto fail;
    }
  } else {
    /* 16 kB pages for a new file: a 500-point BLOB (8 kB) then fits in
    ** one page, which about halves the write cost on disk (doc/store.md).
    ** Ignored by SQLite when the file already has content. */
    if (v == 0 && sqlite3_exec(st->db, "PRAGMA page_size = 16384", NULL, NULL, NULL) != SQLITE_OK) {
      rc = rw_seterr(err, RW_EDB, "%s: %s", path, sqlite3_errmsg(st->db));
      goto fail;
    }
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "PRAGMA journal_mode = WAL", -1, &s, NULL) != SQLITE_OK) {
      rc = rw_seterr(err, RW_EDB, "%s: %s", path, sqlite3_errmsg(st->db));
      goto fail;
    }
    int src = sqlite3_step(s);
    int wal = src == SQLITE_ROW && !sqlite3_stricmp(col_text(s, 0), "wal");
    sqlite3_finalize(s);
    if (!wal) {
      rc = rw_seterr(err, RW_EDB, "%s: cannot switch to WAL journal: %s", path,
                     sqlite3_errmsg(st->db));
      goto fail;
    }
    if (sqlite3_exec(st->db, "PRAGMA synchronous = NORMAL", NULL, NULL, NULL) != SQLITE_OK) {
      rc = rw_seterr(err, RW_EDB, "%s: %s", path, sqlite3_errmsg(st->db));
      goto fail;
    }
    if ((rc = migrate(st, v, err)) != RW_OK) goto fail;
  }
  *out = st;
  return RW_OK;
fail:
  sqlite3_close(st->db);
  free(st);
  return rc;
}

void rw_store_close(rw_store *st) {
  if (!st) return;
  if (st->in_import) rw_store_rollback_import(st);
  for (int i = 0; i < S_COUNT; i++) sqlite3_finalize(st->stmt[i]);
  sqlite3_close(st->db);
  free(st->blob);
  free(st);
}

int rw_store_opened_version(const rw_store *st) { return st ? st->opened_version : -1; }

/* ---- lookups -------------------------------------------------------------- */

/* Id of a named row via an INSERT ... DO NOTHING and a SELECT. */
static rw_status ensure_line(rw_store *st, const char *name, int64_t *id, rw_error *err) {
  sqlite3_stmt *s = stmt(st, S_LINE_INS, err);
  if (!s) return RW_EDB;
  bind_text(s, 1, name);
  rw_status rc = step_done(st, s, err, "insert line");
  if (rc) return rc;
  if (!(s = stmt(st, S_LINE_GET, err))) return RW_EDB;
  bind_text(s, 1, name);
  if (sqlite3_step(s) != SQLITE_ROW) return db_err(st, err, "line id");
  *id = sqlite3_column_int64(s, 0);
  sqlite3_reset(s);
  return RW_OK;
}

static rw_status ensure_track(rw_store *st, const char *line, const char *track, int64_t *id,
                              rw_error *err) {
  int64_t line_id = 0;
  rw_status rc = ensure_line(st, line, &line_id, err);
  if (rc) return rc;
  sqlite3_stmt *s = stmt(st, S_TRACK_INS, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, line_id);
  bind_text(s, 2, track);
  if ((rc = step_done(st, s, err, "insert track"))) return rc;
  if (!(s = stmt(st, S_TRACK_GET, err))) return RW_EDB;
  bind_text(s, 1, line);
  bind_text(s, 2, track);
  if (sqlite3_step(s) != SQLITE_ROW) return db_err(st, err, "track id");
  *id = sqlite3_column_int64(s, 0);
  sqlite3_reset(s);
  return RW_OK;
}

/* Find an existing track; line NULL or "" means the track name must be
** unique; track NULL or "" means the database (or the line) must hold one
** track only, which is taken.
** line_out (may be NULL, RW_NAME_MAX) gets the line name. */
static rw_status find_track(rw_store *st, const char *line, const char *track, int64_t *id,
                            char *line_out, rw_error *err) {
  sqlite3_stmt *s;
  if (!track || !*track) { /* the only track of the database (of line) */
    if (!(s = stmt(st, S_TRACK_ALL, err))) return RW_EDB;
    int n = 0, rc;
    char names[256] = "";
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      if (line && *line && strcmp(col_text(s, 1), line)) continue;
      if (n == 0) {
        *id = sqlite3_column_int64(s, 0);
        if (line_out) copy_name(line_out, RW_NAME_MAX, col_text(s, 1));
      }
      size_t k = strlen(names);
      if (n < 4 && k + 2 * RW_NAME_MAX + 4 < sizeof names)
        snprintf(names + k, sizeof names - k, "%s%s/%s", n ? ", " : "", col_text(s, 1),
                 col_text(s, 2));
      n++;
    }
    sqlite3_reset(s);
    if (rc != SQLITE_DONE) return db_err(st, err, "find track");
    if (n == 0) return rw_seterr(err, RW_ENOTFOUND, "no track in the database");
    if (n > 1)
      return rw_seterr(err, RW_EINVAL, "the database holds %d tracks (%s%s): give the track", n,
                       names, n > 4 ? ", ..." : "");
    return RW_OK;
  }
  if (line && *line) {
    if (!(s = stmt(st, S_TRACK_GET, err))) return RW_EDB;
    bind_text(s, 1, line);
    bind_text(s, 2, track);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
      *id = sqlite3_column_int64(s, 0);
      sqlite3_reset(s);
      if (line_out) copy_name(line_out, RW_NAME_MAX, line);
      return RW_OK;
    }
    sqlite3_reset(s);
    if (rc != SQLITE_DONE) return db_err(st, err, "find track");
    return rw_seterr(err, RW_ENOTFOUND, "no track '%s' on line '%s' in the database", track,
                     line);
  }
  if (!(s = stmt(st, S_TRACK_BYNAME, err))) return RW_EDB;
  bind_text(s, 1, track);
  int n = 0, rc;
  char first[RW_NAME_MAX] = "", second[RW_NAME_MAX] = "";
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (n == 0) {
      *id = sqlite3_column_int64(s, 0);
      copy_name(first, sizeof first, col_text(s, 1));
    } else if (n == 1) {
      copy_name(second, sizeof second, col_text(s, 1));
    }
    n++;
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) return db_err(st, err, "find track");
  if (n == 0) return rw_seterr(err, RW_ENOTFOUND, "no track '%s' in the database", track);
  if (n > 1)
    return rw_seterr(err, RW_EINVAL, "track '%s' exists on %d lines ('%s', '%s'...): give the line",
                     track, n, first, second);
  if (line_out) copy_name(line_out, RW_NAME_MAX, first);
  return RW_OK;
}

/* ---- import sessions ------------------------------------------------------ */

static int empty(const char *s) { return !s || !*s; }

rw_status rw_store_begin_import(rw_store *st, const rw_import_source *src, int *already,
                                rw_error *err) {
  if (already) *already = 0;
  if (!st || !src) return rw_seterr(err, RW_EINVAL, "rw_store_begin_import: NULL argument");
  if (st->readonly) return rw_seterr(err, RW_EINVAL, "store opened read-only");
  if (st->in_import) return rw_seterr(err, RW_EINVAL, "an import is already open");
  const char *missing = empty(src->file_name) ? "file name"
                        : empty(src->hash_hex) ? "content hash"
                        : empty(src->campaign) ? "campaign"
                        : empty(src->date)     ? "date"
                        : empty(src->line)     ? "line"
                        : empty(src->track)    ? "track"
                                               : NULL;
  if (missing)
    return rw_seterr(err, RW_EINVAL, "%s: import without %s",
                     src->file_name ? src->file_name : "(file)", missing);
  if (strlen(src->line) >= RW_NAME_MAX || strlen(src->track) >= RW_NAME_MAX ||
      strlen(src->campaign) >= RW_NAME_MAX)
    return rw_seterr(err, RW_EINVAL, "%s: line, track or campaign name longer than %d bytes",
                     src->file_name, RW_NAME_MAX - 1);
  rw_status rc = exec_simple(st, S_BEGIN, err);
  if (rc) return rc;
  st->in_import = 1;
  st->broken = 0;
  st->count = 0;
  sqlite3_stmt *s = stmt(st, S_HASH_FIND, err);
  if (!s) goto fail_db;
  bind_text(s, 1, src->hash_hex);
  int r = sqlite3_step(s);
  sqlite3_reset(s);
  if (r == SQLITE_ROW) {
    if (already) *already = 1;
    rw_store_rollback_import(st);
    return RW_OK;
  }
  if (r != SQLITE_DONE) {
    db_err(st, err, "hash lookup");
    goto fail_db;
  }
  if ((rc = ensure_track(st, src->line, src->track, &st->track_id, err))) goto fail;
  if (!(s = stmt(st, S_CAMP_GET, err))) goto fail_db;
  sqlite3_bind_int64(s, 1, st->track_id);
  bind_text(s, 2, src->campaign);
  r = sqlite3_step(s);
  if (r == SQLITE_ROW) {
    st->campaign_id = sqlite3_column_int64(s, 0);
    if (strcmp(col_text(s, 1), src->date)) {
      rc = rw_seterr(err, RW_EINVAL, "%s: campaign '%s' is stored with date %s, not %s",
                     src->file_name, src->campaign, col_text(s, 1), src->date);
      sqlite3_reset(s);
      goto fail;
    }
    sqlite3_reset(s);
  } else {
    sqlite3_reset(s);
    if (r != SQLITE_DONE) {
      db_err(st, err, "campaign lookup");
      goto fail_db;
    }
    if (!(s = stmt(st, S_CAMP_INS, err))) goto fail_db;
    sqlite3_bind_int64(s, 1, st->track_id);
    bind_text(s, 2, src->campaign);
    bind_text(s, 3, src->date);
    bind_opt_text(s, 4, src->vehicle);
    bind_opt_text(s, 5, src->direction);
    if ((rc = step_done(st, s, err, "insert campaign"))) goto fail;
    st->campaign_id = sqlite3_last_insert_rowid(st->db);
  }
  if (!(s = stmt(st, S_FILE_INS, err))) goto fail_db;
  sqlite3_bind_int64(s, 1, st->campaign_id);
  bind_text(s, 2, src->file_name);
  bind_text(s, 3, src->hash_hex);
  bind_opt_text(s, 4, src->kind);
  if ((rc = step_done(st, s, err, "insert source file"))) goto fail;
  st->file_id = sqlite3_last_insert_rowid(st->db);
  copy_name(st->line, sizeof st->line, src->line);
  copy_name(st->track, sizeof st->track, src->track);
  copy_name(st->campaign, sizeof st->campaign, src->campaign);
  return RW_OK;
fail_db:
  rc = RW_EDB;
fail:
  rw_store_rollback_import(st);
  return rc;
}

/* Encode n points as little-endian doubles y0 z0 y1 z1 ... into st->blob. */
static rw_status encode_points(rw_store *st, const rw_pt2 *p, size_t n, rw_error *err) {
  size_t bytes = n * sizeof(rw_pt2);
  if (bytes > st->blob_cap) {
    size_t cap = st->blob_cap ? st->blob_cap : 4096;
    while (cap < bytes) cap *= 2;
    unsigned char *b = realloc(st->blob, cap);
    if (!b) return rw_seterr(err, RW_ENOMEM, "points buffer: out of memory");
    st->blob = b;
    st->blob_cap = cap;
  }
  const uint16_t one = 1;
  unsigned char lo;
  memcpy(&lo, &one, 1);
  if (lo == 1) {
    memcpy(st->blob, p, bytes);
  } else {
    const unsigned char *src = (const unsigned char *)p;
    for (size_t i = 0; i < 2 * n; i++)
      for (int k = 0; k < 8; k++) st->blob[8 * i + k] = src[8 * i + 7 - k];
  }
  return RW_OK;
}

static void decode_points(const unsigned char *b, size_t n, rw_pt2 *out) {
  const uint16_t one = 1;
  unsigned char lo;
  memcpy(&lo, &one, 1);
  if (lo == 1) {
    memcpy(out, b, n * sizeof(rw_pt2));
  } else {
    unsigned char *dst = (unsigned char *)out;
    for (size_t i = 0; i < 2 * n; i++)
      for (int k = 0; k < 8; k++) dst[8 * i + k] = b[8 * i + 7 - k];
  }
}

rw_status rw_store_add_profile(rw_store *st, const rw_record *r, const rw_stored_fit *fit,
                               const rw_stored_wear *wear, int64_t *profile_id, rw_error *err) {
  if (!st || !r) return rw_seterr(err, RW_EINVAL, "rw_store_add_profile: NULL argument");
  const char *srcname = r->source ? r->source : "(input)";
  if (!st->in_import) return rw_seterr(err, RW_EINVAL, "%s: no import open", srcname);
  if (r->loc.side != RW_SIDE_LEFT && r->loc.side != RW_SIDE_RIGHT)
    return rw_seterr(err, RW_EINVAL, "%s:%ld: profile without rail side", srcname,
                     r->source_line);
  if (!isfinite(r->loc.km))
    return rw_seterr(err, RW_ERANGE, "%s:%ld: km is not a number", srcname, r->source_line);
  if (!r->pts || r->n < 1)
    return rw_seterr(err, RW_EINVAL, "%s:%ld: profile without points", srcname,
                     r->source_line);
  if ((r->loc.line[0] && strcmp(r->loc.line, st->line)) ||
      (r->loc.track[0] && strcmp(r->loc.track, st->track)) ||
      (r->loc.campaign[0] && strcmp(r->loc.campaign, st->campaign)))
    return rw_seterr(err, RW_EINVAL,
                     "%s:%ld: profile of line '%s' track '%s' campaign '%s' in an import "
                     "of line '%s' track '%s' campaign '%s'",
                     srcname, r->source_line, r->loc.line, r->loc.track, r->loc.campaign,
                     st->line, st->track, st->campaign);
  for (size_t i = 0; i < r->n; i++)
    if (!isfinite(r->pts[i].y) || !isfinite(r->pts[i].z))
      return rw_seterr(err, RW_ERANGE, "%s:%ld: point %zu is not finite", srcname,
                       r->source_line, i);
  if (r->n > (size_t)INT32_MAX / sizeof(rw_pt2))
    return rw_seterr(err, RW_ERANGE, "%s:%ld: %zu points is too many", srcname,
                     r->source_line, r->n);
  int rail = (int)r->loc.side;

  /* duplicate location within the campaign */
  sqlite3_stmt *s = stmt(st, S_DUP, err);
  if (!s) return RW_EDB;
  const double tol = RW_STORE_DUP_KM + 1e-9;
  sqlite3_bind_int64(s, 1, st->campaign_id);
  sqlite3_bind_int(s, 2, rail);
  sqlite3_bind_double(s, 3, r->loc.km - tol);
  sqlite3_bind_double(s, 4, r->loc.km + tol);
  int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) {
    rw_status e = rw_seterr(err, RW_EDUP,
                            "%s:%ld: duplicate %s-rail profile at km %.4f in campaign '%s': "
                            "km %.4f already stored from %s:%lld (within %.1f m)",
                            srcname, r->source_line, rw_store_side_name(r->loc.side),
                            r->loc.km, st->campaign, sqlite3_column_double(s, 0),
                            col_text(s, 2), (long long)sqlite3_column_int64(s, 1),
                            RW_STORE_DUP_KM * 1000.0);
    sqlite3_reset(s);
    return e;
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) return db_err(st, err, "duplicate check");

  rw_status e;
  if (!(s = stmt(st, S_PROF_INS, err))) return RW_EDB;
  sqlite3_bind_int64(s, 1, st->campaign_id);
  sqlite3_bind_int64(s, 2, st->file_id);
  sqlite3_bind_int(s, 3, rail);
  sqlite3_bind_double(s, 4, r->loc.km);
  sqlite3_bind_int(s, 5, r->kind == RW_KIND_WHEEL ? 1 : 0);
  bind_text(s, 6, type_name(r->type));
  sqlite3_bind_int64(s, 7, r->source_line);
  sqlite3_bind_int64(s, 8, (sqlite3_int64)r->n);
  if ((e = step_done(st, s, err, "insert profile"))) goto broken;
  int64_t id = sqlite3_last_insert_rowid(st->db);

  if ((e = encode_points(st, r->pts, r->n, err))) goto broken;
  if (!(s = stmt(st, S_PTS_INS, err))) {
    e = RW_EDB;
    goto broken;
  }
  sqlite3_bind_int64(s, 1, id);
  sqlite3_bind_blob(s, 2, st->blob, (int)(r->n * sizeof(rw_pt2)), SQLITE_STATIC);
  if ((e = step_done(st, s, err, "insert points"))) goto broken;

  if (fit) {
    if (!(s = stmt(st, S_FIT_INS, err))) {
    e = RW_EDB;
    goto broken;
  }
    sqlite3_bind_int64(s, 1, id);
    /* a failed fit may carry a NAN transform: stored as NULL */
    bind_real(s, 2, fit->theta_rad);
    bind_real(s, 3, fit->ty_mm);
    bind_real(s, 4, fit->tz_mm);
    bind_real(s, 5, fit->rms_mm);
    sqlite3_bind_int64(s, 6, fit->inliers);
    sqlite3_bind_int64(s, 7, fit->n_used);
    sqlite3_bind_int(s, 8, fit->quality);
    sqlite3_bind_int(s, 9, fit->mode);
    sqlite3_bind_int(s, 10, fit->reason);
    if ((e = step_done(st, s, err, "insert fit"))) goto broken;
  }
  if (wear) {
    if (!(s = stmt(st, S_WEAR_INS, err))) {
    e = RW_EDB;
    goto broken;
  }
    sqlite3_bind_int64(s, 1, id);
    bind_real(s, 2, wear->w1_mm);
    bind_real(s, 3, wear->w2_mm);
    bind_real(s, 4, wear->w3_mm);
    bind_real(s, 5, wear->area_gauge_mm2);
    bind_real(s, 6, wear->area_field_mm2);
    bind_real(s, 7, wear->area_total_mm2);
    bind_real(s, 8, wear->gain_gauge_mm2);
    bind_real(s, 9, wear->gain_field_mm2);
    bind_real(s, 10, wear->gain_total_mm2);
    sqlite3_bind_int64(s, 11, wear->flags);
    if ((e = step_done(st, s, err, "insert wear"))) goto broken;
  }
  st->count++;
  if (profile_id) *profile_id = id;
  return RW_OK;
broken:
  /* part of this profile may be written: the session can only be rolled back */
  st->broken = 1;
  return e;
}

int64_t rw_store_import_count(const rw_store *st) {
  return st && st->in_import ? st->count : 0;
}

rw_status rw_store_commit_import(rw_store *st, rw_error *err) {
  if (!st || !st->in_import) return rw_seterr(err, RW_EINVAL, "no import open");
  if (st->broken) {
    rw_store_rollback_import(st);
    return rw_seterr(err, RW_EINVAL, "commit after a failed write: the import is rolled back");
  }
  sqlite3_stmt *s = stmt(st, S_FILE_COUNT, err);
  rw_status rc = RW_EDB;
  if (s) {
    sqlite3_bind_int64(s, 1, st->count);
    sqlite3_bind_int64(s, 2, st->file_id);
    rc = step_done(st, s, err, "update file");
  }
  if (rc == RW_OK) rc = exec_simple(st, S_COMMIT, err);
  if (rc != RW_OK) {
    rw_store_rollback_import(st);
    return rc;
  }
  st->in_import = 0;
  return RW_OK;
}

void rw_store_rollback_import(rw_store *st) {
  if (!st || !st->in_import) return;
  for (int i = 0; i < S_COUNT; i++)
    if (st->stmt[i]) sqlite3_reset(st->stmt[i]);
  if (!sqlite3_get_autocommit(st->db)) exec_simple(st, S_ROLLBACK, NULL);
  st->in_import = 0;
  st->broken = 0;
  st->count = 0;
}

/* ---- layout --------------------------------------------------------------- */

static const char *layout_kind_name(rw_layout_kind k) {
  return k == RW_LAYOUT_CURVE ? "curve" : k == RW_LAYOUT_TRANSITION ? "transition" : "straight";
}

rw_status rw_store_put_layout(rw_store *st, const char *line, const char *track,
                              const rw_layout_elem *elems, size_t n, rw_error *err) {
  if (!st || empty(line) || empty(track) || (n && !elems))
    return rw_seterr(err, RW_EINVAL, "rw_store_put_layout: NULL argument");
  if (st->readonly) return rw_seterr(err, RW_EINVAL, "store opened read-only");
  if (st->in_import) return rw_seterr(err, RW_EINVAL, "put_layout during an import");
  for (size_t i = 0; i < n; i++) {
    const rw_layout_elem *e = &elems[i];
    if (!isfinite(e->km_start) || !isfinite(e->km_end) || !(e->km_start < e->km_end))
      return rw_seterr(err, RW_ERANGE, "layout element %zu: bad extent %g..%g km", i,
                       e->km_start, e->km_end);
    if (i > 0 && e->km_start < elems[i - 1].km_end - 1e-9)
      return rw_seterr(err, RW_ERANGE, "layout element %zu starts at %g km inside the previous "
                       "one (ends %g km)", i, e->km_start, elems[i - 1].km_end);
    if (e->kind != RW_LAYOUT_STRAIGHT && e->kind != RW_LAYOUT_TRANSITION &&
        e->kind != RW_LAYOUT_CURVE)
      return rw_seterr(err, RW_EINVAL, "layout element %zu: unknown kind %d", i, (int)e->kind);
    if (e->kind != RW_LAYOUT_STRAIGHT && !(isfinite(e->radius_m) && e->radius_m != 0))
      return rw_seterr(err, RW_ERANGE, "layout element %zu at %g km: %s without a radius", i,
                       e->km_start, layout_kind_name(e->kind));
  }
  rw_status rc = exec_simple(st, S_BEGIN, err);
  if (rc) return rc;
  int64_t tid;
  if ((rc = ensure_track(st, line, track, &tid, err))) goto fail;
  sqlite3_stmt *s = stmt(st, S_LAYOUT_DEL, err);
  if (!s) goto fail_db;
  sqlite3_bind_int64(s, 1, tid);
  if ((rc = step_done(st, s, err, "delete layout"))) goto fail;
  for (size_t i = 0; i < n; i++) {
    if (!(s = stmt(st, S_LAYOUT_INS, err))) goto fail_db;
    sqlite3_bind_int64(s, 1, tid);
    sqlite3_bind_double(s, 2, elems[i].km_start);
    sqlite3_bind_double(s, 3, elems[i].km_end);
    bind_text(s, 4, layout_kind_name(elems[i].kind));
    bind_real(s, 5, elems[i].kind == RW_LAYOUT_STRAIGHT ? NAN : elems[i].radius_m);
    sqlite3_bind_double(s, 6, isfinite(elems[i].cant_mm) ? elems[i].cant_mm : 0.0);
    if ((rc = step_done(st, s, err, "insert layout"))) goto fail;
  }
  if ((rc = exec_simple(st, S_COMMIT, err))) goto fail;
  return RW_OK;
fail_db:
  rc = RW_EDB;
fail:
  for (int i = 0; i < S_COUNT; i++)
    if (st->stmt[i]) sqlite3_reset(st->stmt[i]);
  if (!sqlite3_get_autocommit(st->db)) exec_simple(st, S_ROLLBACK, NULL);
  return rc;
}

/* Curve and transition length (km) within [a, b) turning left (radius > 0:
** the right rail is the high one) and turning right; *high is the rail that
** is high over the longer of the two (RW_SIDE_UNKNOWN when both are 0). */
static rw_status high_rail_id(rw_store *st, int64_t tid, double a, double b, rw_side *high,
                              double *right_high_km, double *left_high_km, rw_error *err) {
  *high = RW_SIDE_UNKNOWN;
  double rh = 0, lh = 0;
  sqlite3_stmt *s = stmt(st, S_LAYOUT_OVERLAP, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  sqlite3_bind_double(s, 2, a);
  sqlite3_bind_double(s, 3, b);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    double s0 = sqlite3_column_double(s, 0), s1 = sqlite3_column_double(s, 1);
    double r = col_real(s, 2);
    double ov = fmin(s1, b) - fmax(s0, a);
    if (ov > 0 && isfinite(r) && r != 0) {
      if (r > 0) rh += ov; else lh += ov;
    }
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) return db_err(st, err, "layout query");
  if (rh > 0 || lh > 0) *high = rh >= lh ? RW_SIDE_RIGHT : RW_SIDE_LEFT;
  if (right_high_km) *right_high_km = rh;
  if (left_high_km) *left_high_km = lh;
  return RW_OK;
}

rw_status rw_store_high_rail(rw_store *st, const char *line, const char *track, double km_a,
                             double km_b, rw_side *high, rw_error *err) {
  if (!st || !high) return rw_seterr(err, RW_EINVAL, "rw_store_high_rail: NULL argument");
  *high = RW_SIDE_UNKNOWN;
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  return high_rail_id(st, tid, km_a, km_b, high, NULL, NULL, err);
}

/* ---- campaigns and tonnage ------------------------------------------------ */

typedef struct camp_ent {
  int64_t id;
  char name[RW_NAME_MAX];
  char date[16];
  char vehicle[RW_NAME_MAX];
  double mgt;
  int64_t n_profiles;
} camp_ent;

static rw_status load_campaigns(rw_store *st, int64_t tid, const char *only, camp_ent **out,
                                size_t *nout, rw_error *err);

rw_status rw_store_campaigns(rw_store *st, const char *line, const char *track,
                             rw_campaign_cb cb, void *user, rw_error *err) {
  if (!st || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_campaigns: NULL argument");
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  camp_ent *v;
  size_t n;
  if ((rc = load_campaigns(st, tid, NULL, &v, &n, err))) return rc;
  /* the statement is done before the first callback: callbacks may use st */
  for (size_t i = 0; i < n; i++) {
    rw_campaign_info c = {v[i].id, v[i].name, v[i].date, v[i].vehicle, v[i].mgt,
                          v[i].n_profiles};
    if (cb(&c, user)) break;
  }
  free(v);
  return RW_OK;
}

rw_status rw_store_set_campaign_mgt(rw_store *st, const char *line, const char *track,
                                    const char *campaign, double mgt, rw_error *err) {
  if (!st || empty(campaign)) return rw_seterr(err, RW_EINVAL, "set_campaign_mgt: NULL argument");
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  sqlite3_stmt *s = stmt(st, S_CAMP_MGT, err);
  if (!s) return RW_EDB;
  bind_real(s, 1, mgt);
  sqlite3_bind_int64(s, 2, tid);
  bind_text(s, 3, campaign);
  if ((rc = step_done(st, s, err, "set campaign MGT"))) return rc;
  if (sqlite3_changes(st->db) == 0)
    return rw_seterr(err, RW_ENOTFOUND, "no campaign '%s' on track '%s'", campaign, track);
  return RW_OK;
}

rw_status rw_store_set_track_tonnage(rw_store *st, const char *line, const char *track,
                                     double mgt_per_year, rw_error *err) {
  if (!st) return rw_seterr(err, RW_EINVAL, "set_track_tonnage: NULL argument");
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  sqlite3_stmt *s = stmt(st, S_TRACK_TON_SET, err);
  if (!s) return RW_EDB;
  bind_real(s, 1, mgt_per_year);
  sqlite3_bind_int64(s, 2, tid);
  return step_done(st, s, err, "set track tonnage");
}

rw_status rw_store_track_tonnage(rw_store *st, const char *line, const char *track,
                                 double *mgt_per_year, rw_error *err) {
  if (!st || !mgt_per_year) return rw_seterr(err, RW_EINVAL, "track_tonnage: NULL argument");
  *mgt_per_year = NAN;
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  sqlite3_stmt *s = stmt(st, S_TRACK_TON_GET, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  if (sqlite3_step(s) == SQLITE_ROW) *mgt_per_year = col_real(s, 0);
  sqlite3_reset(s);
  return RW_OK;
}

/* ---- reading profiles ----------------------------------------------------- */

rw_status rw_store_get_profile(rw_store *st, const char *line, const char *track, rw_side rail,
                               double km, const char *campaign, rw_stored_profile *out,
                               rw_error *err) {
  if (!st || !out) return rw_seterr(err, RW_EINVAL, "rw_store_get_profile: NULL argument");
  memset(out, 0, sizeof *out);
  if ((rail != RW_SIDE_LEFT && rail != RW_SIDE_RIGHT) || !isfinite(km))
    return rw_seterr(err, RW_EINVAL, "get_profile: need a rail and a finite km");
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, out->line, err);
  if (rc) return rc;
  int with_c = !empty(campaign);
  sqlite3_stmt *s = stmt(st, with_c ? S_GET_PROF_C : S_GET_PROF_L, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  if (with_c) bind_text(s, 2, campaign);
  sqlite3_bind_int(s, 3, (int)rail);
  sqlite3_bind_double(s, 4, km);
  sqlite3_bind_double(s, 5, RW_STORE_MATCH_KM + 1e-9);
  int r = sqlite3_step(s);
  if (r != SQLITE_ROW) {
    sqlite3_reset(s);
    if (r != SQLITE_DONE) return db_err(st, err, "get profile");
    return rw_seterr(err, RW_ENOTFOUND, "no %s-rail profile within 1 m of km %.4f on track '%s'%s%s",
                     rw_store_side_name(rail), km, empty(track) ? "(the only one)" : track, with_c ? " in campaign " : "",
                     with_c ? campaign : "");
  }
  out->id = sqlite3_column_int64(s, 0);
  if (!empty(track)) {
    copy_name(out->track, sizeof out->track, track);
  } else { /* the only track: look its name up */
    sqlite3_stmt *q = stmt(st, S_TRACK_NAME, err);
    if (q) {
      sqlite3_bind_int64(q, 1, tid);
      if (sqlite3_step(q) == SQLITE_ROW) copy_name(out->track, sizeof out->track, col_text(q, 0));
      sqlite3_reset(q);
    }
  }
  copy_name(out->campaign, sizeof out->campaign, col_text(s, 1));
  copy_name(out->date, sizeof out->date, col_text(s, 2));
  out->km = sqlite3_column_double(s, 3);
  out->rail = (rw_side)sqlite3_column_int(s, 4);
  out->kind = sqlite3_column_int(s, 5) ? RW_KIND_WHEEL : RW_KIND_RAIL;
  copy_name(out->type, sizeof out->type, col_text(s, 6));
  out->n = (size_t)sqlite3_column_int64(s, 7);
  out->source_line = (long)sqlite3_column_int64(s, 8);
  sqlite3_reset(s);

  if (!(s = stmt(st, S_GET_FIT, err))) return RW_EDB;
  sqlite3_bind_int64(s, 1, out->id);
  if ((r = sqlite3_step(s)) == SQLITE_ROW) {
    out->has_fit = 1;
    out->fit = (rw_stored_fit){col_real(s, 0), col_real(s, 1), col_real(s, 2), col_real(s, 3),
                               sqlite3_column_int64(s, 4), sqlite3_column_int64(s, 5),
                               sqlite3_column_int(s, 6), sqlite3_column_int(s, 7),
                               sqlite3_column_int(s, 8)};
  }
  sqlite3_reset(s);
  if (r != SQLITE_ROW && r != SQLITE_DONE) return db_err(st, err, "get fit");
  if (!(s = stmt(st, S_GET_WEAR, err))) return RW_EDB;
  sqlite3_bind_int64(s, 1, out->id);
  if ((r = sqlite3_step(s)) == SQLITE_ROW) {
    out->has_wear = 1;
    out->wear = (rw_stored_wear){col_real(s, 0), col_real(s, 1), col_real(s, 2),
                                 col_real(s, 3), col_real(s, 4), col_real(s, 5),
                                 col_real(s, 6), col_real(s, 7), col_real(s, 8),
                                 sqlite3_column_int64(s, 9)};
  }
  sqlite3_reset(s);
  if (r != SQLITE_ROW && r != SQLITE_DONE) return db_err(st, err, "get wear");
  return RW_OK;
}

rw_status rw_store_get_points(rw_store *st, int64_t id, rw_pt2 *buf, size_t cap, size_t *n,
                              rw_error *err) {
  if (!st || !n || (cap && !buf))
    return rw_seterr(err, RW_EINVAL, "rw_store_get_points: NULL argument");
  *n = 0;
  sqlite3_stmt *s = stmt(st, S_GET_PTS, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, id);
  int r = sqlite3_step(s);
  if (r != SQLITE_ROW) {
    sqlite3_reset(s);
    if (r != SQLITE_DONE) return db_err(st, err, "get points");
    return rw_seterr(err, RW_ENOTFOUND, "no profile with id %lld", (long long)id);
  }
  size_t np = (size_t)sqlite3_column_int64(s, 0);
  const unsigned char *b = sqlite3_column_blob(s, 1);
  size_t bytes = (size_t)sqlite3_column_bytes(s, 1);
  if (bytes != np * sizeof(rw_pt2)) {
    sqlite3_reset(s);
    return rw_seterr(err, RW_EDB, "profile %lld: points BLOB has %zu bytes for %zu points",
                     (long long)id, bytes, np);
  }
  *n = np;
  if (cap && np) decode_points(b, np < cap ? np : cap, buf);
  sqlite3_reset(s);
  return RW_OK;
}

/* ---- statistics ----------------------------------------------------------- */

double rw_store_quantile_sorted(const double *x, size_t n, double p) {
  if (!x || n == 0 || !(p >= 0 && p <= 1)) return NAN;
  double h = (double)(n - 1) * p;
  size_t lo = (size_t)floor(h);
  if (lo >= n - 1) return x[n - 1];
  return x[lo] + (h - (double)lo) * (x[lo + 1] - x[lo]);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static rw_km_stat stat_of(double *v, size_t n) {
  qsort(v, n, sizeof *v, cmp_double);
  return (rw_km_stat){(int64_t)n, rw_store_quantile_sorted(v, n, 0.5),
                      rw_store_quantile_sorted(v, n, 0.95)};
}

/* ---- campaign lists for queries ------------------------------------------- */


/* Campaigns of track tid in date order (only `only` when not empty). */
static rw_status load_campaigns(rw_store *st, int64_t tid, const char *only, camp_ent **out,
                                size_t *nout, rw_error *err) {
  *out = NULL;
  *nout = 0;
  sqlite3_stmt *s = stmt(st, S_CAMP_LIST, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  camp_ent *v = NULL;
  size_t n = 0, cap = 0;
  int r;
  while ((r = sqlite3_step(s)) == SQLITE_ROW) {
    if (!empty(only) && strcmp(only, col_text(s, 1))) continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 8;
      camp_ent *nv = realloc(v, cap * sizeof *nv);
      if (!nv) {
        free(v);
        sqlite3_reset(s);
        return rw_seterr(err, RW_ENOMEM, "campaign list: out of memory");
      }
      v = nv;
    }
    v[n].id = sqlite3_column_int64(s, 0);
    copy_name(v[n].name, sizeof v[n].name, col_text(s, 1));
    copy_name(v[n].date, sizeof v[n].date, col_text(s, 2));
    copy_name(v[n].vehicle, sizeof v[n].vehicle, col_text(s, 3));
    v[n].mgt = col_real(s, 4);
    v[n].n_profiles = sqlite3_column_int64(s, 5);
    n++;
  }
  sqlite3_reset(s);
  if (r != SQLITE_DONE) {
    free(v);
    return db_err(st, err, "list campaigns");
  }
  *out = v;
  *nout = n;
  return RW_OK;
}

/* One scanned profile. */
typedef struct scan_ent {
  int64_t id;
  double km, w1, w2, w3, area;
} scan_ent;

/* All profiles of campaign cid on rail in [a, b), km order. */
static rw_status scan_profiles(rw_store *st, int64_t cid, int rail, double a, double b,
                               scan_ent **out, size_t *nout, rw_error *err) {
  *out = NULL;
  *nout = 0;
  sqlite3_stmt *s = stmt(st, S_SCAN, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, cid);
  sqlite3_bind_int(s, 2, rail);
  sqlite3_bind_double(s, 3, a);
  sqlite3_bind_double(s, 4, b);
  scan_ent *v = NULL;
  size_t n = 0, cap = 0;
  int r;
  while ((r = sqlite3_step(s)) == SQLITE_ROW) {
    if (n == cap) {
      cap = cap ? 2 * cap : 256;
      scan_ent *nv = realloc(v, cap * sizeof *nv);
      if (!nv) {
        free(v);
        sqlite3_reset(s);
        return rw_seterr(err, RW_ENOMEM, "profile scan: out of memory");
      }
      v = nv;
    }
    v[n++] = (scan_ent){sqlite3_column_int64(s, 0), sqlite3_column_double(s, 1),
                        col_real(s, 2), col_real(s, 3), col_real(s, 4), col_real(s, 5)};
  }
  sqlite3_reset(s);
  if (r != SQLITE_DONE) {
    free(v);
    return db_err(st, err, "profile scan");
  }
  *out = v;
  *nout = n;
  return RW_OK;
}

/* ---- per-kilometre query -------------------------------------------------- */

typedef struct km_ent {
  rw_km_row row;
  int64_t bin;
  size_t camp;
} km_ent;

static int cmp_km_ent(const void *pa, const void *pb) {
  const km_ent *a = pa, *b = pb;
  if (a->row.rail != b->row.rail) return a->row.rail < b->row.rail ? -1 : 1;
  if (a->bin != b->bin) return a->bin < b->bin ? -1 : 1;
  return (a->camp > b->camp) - (a->camp < b->camp);
}

rw_status rw_store_km_query(rw_store *st, const rw_km_query *q, rw_km_cb cb, void *user,
                            rw_error *err) {
  if (!st || !q || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_km_query: NULL argument");
  double bin = q->bin_km > 0 ? q->bin_km : 1.0;
  if (!isfinite(bin) || bin < 1e-6)
    return rw_seterr(err, RW_ERANGE, "bin size %g km out of range", q->bin_km);
  int64_t tid;
  rw_status rc = find_track(st, q->line, q->track, &tid, NULL, err);
  if (rc) return rc;
  camp_ent *camps = NULL;
  size_t ncamp = 0;
  if ((rc = load_campaigns(st, tid, q->campaign, &camps, &ncamp, err))) return rc;
  if (ncamp == 0 && !empty(q->campaign)) {
    free(camps);
    return rw_seterr(err, RW_ENOTFOUND, "no campaign '%s' on track '%s'", q->campaign, q->track);
  }
  double a = isfinite(q->km_min) ? q->km_min : -1e300;
  double b = isfinite(q->km_max) ? q->km_max : 1e300;
  int rails[2], nrails = 0;
  if (q->rail == RW_SIDE_LEFT || q->rail == RW_SIDE_UNKNOWN) rails[nrails++] = RW_SIDE_LEFT;
  if (q->rail == RW_SIDE_RIGHT || q->rail == RW_SIDE_UNKNOWN) rails[nrails++] = RW_SIDE_RIGHT;

  km_ent *rows = NULL;
  size_t nrows = 0, caprows = 0;
  double *work = NULL;
  size_t capwork = 0;
  scan_ent *v = NULL;
  for (int ri = 0; ri < nrails && rc == RW_OK; ri++) {
    for (size_t c = 0; c < ncamp && rc == RW_OK; c++) {
      size_t n;
      free(v);
      v = NULL;
      if ((rc = scan_profiles(st, camps[c].id, rails[ri], a, b, &v, &n, err))) break;
      if (n > capwork) {
        double *nw = realloc(work, 4 * n * sizeof *nw);
        if (!nw) {
          rc = rw_seterr(err, RW_ENOMEM, "km query: out of memory");
          break;
        }
        work = nw;
        capwork = n;
      }
      for (size_t i = 0; i < n;) {
        int64_t k = (int64_t)floor(v[i].km / bin + 1e-9);
        size_t j = i;
        size_t n1 = 0, n2 = 0, n3 = 0, na = 0;
        double *x1 = work, *x2 = work + capwork, *x3 = work + 2 * capwork,
               *xa = work + 3 * capwork;
        while (j < n && (int64_t)floor(v[j].km / bin + 1e-9) == k) {
          if (isfinite(v[j].w1)) x1[n1++] = v[j].w1;
          if (isfinite(v[j].w2)) x2[n2++] = v[j].w2;
          if (isfinite(v[j].w3)) x3[n3++] = v[j].w3;
          if (isfinite(v[j].area)) xa[na++] = v[j].area;
          j++;
        }
        if (nrows == caprows) {
          caprows = caprows ? 2 * caprows : 64;
          km_ent *nr = realloc(rows, caprows * sizeof *nr);
          if (!nr) {
            rc = rw_seterr(err, RW_ENOMEM, "km query: out of memory");
            break;
          }
          rows = nr;
        }
        km_ent *e = &rows[nrows++];
        e->bin = k;
        e->camp = c;
        e->row.km_start = (double)k * bin;
        e->row.km_end = (double)(k + 1) * bin;
        e->row.rail = (rw_side)rails[ri];
        e->row.campaign = camps[c].name;
        e->row.date = camps[c].date;
        e->row.count = (int64_t)(j - i);
        e->row.w1 = stat_of(x1, n1);
        e->row.w2 = stat_of(x2, n2);
        e->row.w3 = stat_of(x3, n3);
        e->row.area = stat_of(xa, na);
        if ((rc = high_rail_id(st, tid, e->row.km_start, e->row.km_end, &e->row.high_rail,
                               &e->row.right_high_km, &e->row.left_high_km, err)))
          break;
        i = j;
      }
    }
  }
  free(v);
  free(work);
  if (rc == RW_OK) {
    if (nrows) qsort(rows, nrows, sizeof *rows, cmp_km_ent);
    for (size_t i = 0; i < nrows; i++)
      if (cb(&rows[i].row, user)) break;
  }
  free(rows);
  free(camps);
  return rc;
}

/* ---- location matching ---------------------------------------------------- */

static rw_status find_campaign(rw_store *st, int64_t tid, const char *name, const char *track,
                               int64_t *cid, rw_error *err) {
  if (empty(name)) return rw_seterr(err, RW_EINVAL, "no campaign given");
  sqlite3_stmt *s = stmt(st, S_CAMP_GET, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  bind_text(s, 2, name);
  int r = sqlite3_step(s);
  if (r == SQLITE_ROW) *cid = sqlite3_column_int64(s, 0);
  sqlite3_reset(s);
  if (r == SQLITE_ROW) return RW_OK;
  if (r != SQLITE_DONE) return db_err(st, err, "campaign lookup");
  return rw_seterr(err, RW_ENOTFOUND, "no campaign '%s' on track '%s'", name, track);
}

rw_status rw_store_match(rw_store *st, const char *line, const char *track, rw_side rail,
                         const char *campaign_a, const char *campaign_b, rw_match_cb cb,
                         void *user, int64_t *npairs, rw_error *err) {
  if (npairs) *npairs = 0;
  if (!st || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_match: NULL argument");
  int64_t tid, ca, cbid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  if ((rc = find_campaign(st, tid, campaign_a, track, &ca, err))) return rc;
  if ((rc = find_campaign(st, tid, campaign_b, track, &cbid, err))) return rc;
  int rails[2], nrails = 0;
  if (rail == RW_SIDE_LEFT || rail == RW_SIDE_UNKNOWN) rails[nrails++] = RW_SIDE_LEFT;
  if (rail == RW_SIDE_RIGHT || rail == RW_SIDE_UNKNOWN) rails[nrails++] = RW_SIDE_RIGHT;
  const double tol = RW_STORE_MATCH_KM + 1e-9;
  int64_t count = 0;
  int stop = 0;
  for (int ri = 0; ri < nrails && !stop; ri++) {
    scan_ent *va = NULL, *vb = NULL;
    size_t na, nb;
    if ((rc = scan_profiles(st, ca, rails[ri], -1e300, 1e300, &va, &na, err))) return rc;
    if ((rc = scan_profiles(st, cbid, rails[ri], -1e300, 1e300, &vb, &nb, err))) {
      free(va);
      return rc;
    }
    size_t j = 0; /* first b with km > a.km, minus one, kept monotone */
    for (size_t i = 0; i < na && !stop; i++) {
      while (j < nb && vb[j].km <= va[i].km) j++;
      /* candidates: vb[j-1] (<= a) and vb[j] (> a) */
      const scan_ent *best = NULL;
      double dbest = INFINITY;
      if (j > 0) {
        best = &vb[j - 1];
        dbest = va[i].km - vb[j - 1].km;
      }
      if (j < nb && vb[j].km - va[i].km < dbest) {
        best = &vb[j];
        dbest = vb[j].km - va[i].km;
      }
      if (!best || dbest > tol) continue;
      rw_match_pair p = {(rw_side)rails[ri], va[i].id,   best->id,
                         va[i].km,           best->km,   va[i].w1,
                         best->w1,           best->w1 - va[i].w1,
                         best->w2 - va[i].w2, best->w3 - va[i].w3,
                         best->area - va[i].area};
      count++;
      if (cb(&p, user)) stop = 1;
    }
    free(va);
    free(vb);
  }
  if (npairs) *npairs = count;
  return RW_OK;
}

/* ---- series --------------------------------------------------------------- */

typedef struct series_ent {
  size_t camp;
  int64_t id;
  double km, w1, w2, w3, area;
} series_ent;

rw_status rw_store_series(rw_store *st, const char *line, const char *track, rw_side rail,
                          double km_a, double km_b, rw_series_cb cb, void *user,
                          rw_error *err) {
  if (!st || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_series: NULL argument");
  if (rail != RW_SIDE_LEFT && rail != RW_SIDE_RIGHT)
    return rw_seterr(err, RW_EINVAL, "series: need the left or the right rail");
  int64_t tid;
  rw_status rc = find_track(st, line, track, &tid, NULL, err);
  if (rc) return rc;
  camp_ent *camps;
  size_t ncamp;
  if ((rc = load_campaigns(st, tid, NULL, &camps, &ncamp, err))) return rc;
  sqlite3_stmt *s = stmt(st, S_SERIES, err);
  if (!s) {
    free(camps);
    return RW_EDB;
  }
  sqlite3_bind_int64(s, 1, tid);
  sqlite3_bind_int(s, 2, (int)rail);
  sqlite3_bind_double(s, 3, isfinite(km_a) ? km_a : -1e300);
  sqlite3_bind_double(s, 4, isfinite(km_b) ? km_b : 1e300);
  series_ent *v = NULL;
  size_t n = 0, cap = 0, c = 0;
  int r;
  while ((r = sqlite3_step(s)) == SQLITE_ROW) {
    /* rows come grouped by campaign in the order of load_campaigns */
    int64_t cid = sqlite3_column_int64(s, 0);
    while (c < ncamp && camps[c].id != cid) c++;
    if (c == ncamp) {
      rc = rw_seterr(err, RW_EINTERNAL, "series: campaign order mismatch");
      break;
    }
    if (n == cap) {
      cap = cap ? 2 * cap : 1024;
      series_ent *nv = realloc(v, cap * sizeof *nv);
      if (!nv) {
        rc = rw_seterr(err, RW_ENOMEM, "series: out of memory");
        break;
      }
      v = nv;
    }
    v[n++] = (series_ent){c, sqlite3_column_int64(s, 1), sqlite3_column_double(s, 2),
                          col_real(s, 3), col_real(s, 4), col_real(s, 5), col_real(s, 6)};
  }
  if (rc == RW_OK && r != SQLITE_DONE) rc = db_err(st, err, "series");
  sqlite3_reset(s);
  /* the statement is done before the first callback: callbacks may use st */
  for (size_t i = 0; rc == RW_OK && i < n; i++) {
    const camp_ent *ce = &camps[v[i].camp];
    rw_series_row row = {ce->name, ce->date, ce->mgt, v[i].id, v[i].km,
                         v[i].w1, v[i].w2, v[i].w3, v[i].area};
    if (cb(&row, user)) break;
  }
  free(v);
  free(camps);
  return rc;
}

/* ---- wear rates ----------------------------------------------------------- */

rw_status rw_store_put_rate(rw_store *st, const rw_wear_rate *r, rw_error *err) {
  if (!st || !r || empty(r->line) || empty(r->track) || empty(r->figure))
    return rw_seterr(err, RW_EINVAL, "rw_store_put_rate: NULL argument");
  if (r->rail != RW_SIDE_LEFT && r->rail != RW_SIDE_RIGHT)
    return rw_seterr(err, RW_EINVAL, "put_rate: need the left or the right rail");
  if (!isfinite(r->km_start) || !isfinite(r->km_end) || !(r->km_start < r->km_end) ||
      !isfinite(r->rate_per_mgt))
    return rw_seterr(err, RW_ERANGE, "put_rate: bad segment %g..%g km or rate", r->km_start,
                     r->km_end);
  if (st->readonly) return rw_seterr(err, RW_EINVAL, "store opened read-only");
  int own = sqlite3_get_autocommit(st->db);
  rw_status rc = RW_OK;
  if (own && (rc = exec_simple(st, S_BEGIN, err))) return rc;
  int64_t tid;
  sqlite3_stmt *s;
  if ((rc = ensure_track(st, r->line, r->track, &tid, err))) goto done;
  if (!(s = stmt(st, S_RATE_PUT, err))) {
    rc = RW_EDB;
    goto done;
  }
  sqlite3_bind_int64(s, 1, tid);
  sqlite3_bind_int(s, 2, (int)r->rail);
  sqlite3_bind_double(s, 3, r->km_start);
  sqlite3_bind_double(s, 4, r->km_end);
  bind_text(s, 5, r->figure);
  sqlite3_bind_double(s, 6, r->rate_per_mgt);
  bind_text(s, 7, r->source ? r->source : "");
  bind_text(s, 8, r->version ? r->version : "");
  rc = step_done(st, s, err, "put rate");
done:
  if (own) {
    if (rc == RW_OK) rc = exec_simple(st, S_COMMIT, err);
    if (rc != RW_OK && !sqlite3_get_autocommit(st->db)) exec_simple(st, S_ROLLBACK, NULL);
  }
  return rc;
}

typedef struct rate_ent {
  rw_side rail;
  double km_start, km_end, rate;
  char figure[32], source[64], version[64];
} rate_ent;

rw_status rw_store_get_rates(rw_store *st, const char *line, const char *track, rw_side rail,
                             double km_a, double km_b, const char *figure, rw_rate_cb cb,
                             void *user, rw_error *err) {
  if (!st || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_get_rates: NULL argument");
  int64_t tid;
  char lname[RW_NAME_MAX], tname[RW_NAME_MAX];
  rw_status rc = find_track(st, line, track, &tid, lname, err);
  if (rc) return rc;
  copy_name(tname, sizeof tname, track);
  sqlite3_stmt *s = stmt(st, S_RATE_GET, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  sqlite3_bind_int(s, 2, rail == RW_SIDE_LEFT || rail == RW_SIDE_RIGHT ? (int)rail : 0);
  sqlite3_bind_double(s, 3, isfinite(km_a) ? km_a : -1e300);
  sqlite3_bind_double(s, 4, isfinite(km_b) ? km_b : 1e300);
  bind_opt_text(s, 5, figure);
  rate_ent *v = NULL;
  size_t n = 0, cap = 0;
  int r;
  while ((r = sqlite3_step(s)) == SQLITE_ROW) {
    if (n == cap) {
      cap = cap ? 2 * cap : 16;
      rate_ent *nv = realloc(v, cap * sizeof *nv);
      if (!nv) {
        rc = rw_seterr(err, RW_ENOMEM, "get rates: out of memory");
        break;
      }
      v = nv;
    }
    rate_ent *e = &v[n++];
    e->rail = (rw_side)sqlite3_column_int(s, 0);
    e->km_start = sqlite3_column_double(s, 1);
    e->km_end = sqlite3_column_double(s, 2);
    copy_name(e->figure, sizeof e->figure, col_text(s, 3));
    e->rate = sqlite3_column_double(s, 4);
    copy_name(e->source, sizeof e->source, col_text(s, 5));
    copy_name(e->version, sizeof e->version, col_text(s, 6));
  }
  if (rc == RW_OK && r != SQLITE_DONE) rc = db_err(st, err, "get rates");
  sqlite3_reset(s);
  /* the statement is done before the first callback: callbacks may use st */
  for (size_t i = 0; rc == RW_OK && i < n; i++) {
    rw_wear_rate w = {lname,         tname,         v[i].rail,   v[i].km_start, v[i].km_end,
                      v[i].figure,   v[i].rate,     v[i].source, v[i].version};
    if (cb(&w, user)) break;
  }
  free(v);
  return rc;
}

/* ---- forecasts ------------------------------------------------------------ */

rw_status rw_store_put_forecast(rw_store *st, const rw_stored_forecast *f, rw_error *err) {
  if (!st || !f || empty(f->inputs_hash) || empty(f->figure))
    return rw_seterr(err, RW_EINVAL, "rw_store_put_forecast: NULL argument");
  if (st->readonly) return rw_seterr(err, RW_EINVAL, "store opened read-only");
  sqlite3_stmt *s = stmt(st, S_FC_PUT, err);
  if (!s) return RW_EDB;
  bind_text(s, 1, f->inputs_hash);
  bind_text(s, 2, f->figure);
  bind_opt_text(s, 3, f->line);
  bind_opt_text(s, 4, f->track);
  if (f->rail == RW_SIDE_LEFT || f->rail == RW_SIDE_RIGHT)
    sqlite3_bind_int(s, 5, (int)f->rail);
  else
    sqlite3_bind_null(s, 5);
  bind_real(s, 6, f->km_start);
  bind_real(s, 7, f->km_end);
  bind_real(s, 8, f->rate);
  bind_real(s, 9, f->rul_years);
  bind_real(s, 10, f->rul_mgt);
  bind_real(s, 11, f->lo_years);
  bind_real(s, 12, f->hi_years);
  bind_text(s, 13, f->status ? f->status : "");
  return step_done(st, s, err, "put forecast");
}

rw_status rw_store_get_forecast(rw_store *st, const char *inputs_hash, const char *figure,
                                rw_stored_forecast *out, rw_error *err) {
  if (!st || !out || empty(inputs_hash) || empty(figure))
    return rw_seterr(err, RW_EINVAL, "rw_store_get_forecast: NULL argument");
  memset(out, 0, sizeof *out);
  sqlite3_stmt *s = stmt(st, S_FC_GET, err);
  if (!s) return RW_EDB;
  bind_text(s, 1, inputs_hash);
  bind_text(s, 2, figure);
  int r = sqlite3_step(s);
  if (r != SQLITE_ROW) {
    sqlite3_reset(s);
    if (r != SQLITE_DONE) return db_err(st, err, "get forecast");
    return rw_seterr(err, RW_ENOTFOUND, "no forecast of %s for inputs %s", figure, inputs_hash);
  }
  copy_name(st->fc_hash, sizeof st->fc_hash, inputs_hash);
  copy_name(st->fc_figure, sizeof st->fc_figure, figure);
  copy_name(st->fc_line, sizeof st->fc_line, col_text(s, 0));
  copy_name(st->fc_track, sizeof st->fc_track, col_text(s, 1));
  copy_name(st->fc_status, sizeof st->fc_status, col_text(s, 10));
  copy_name(st->fc_created, sizeof st->fc_created, col_text(s, 11));
  out->inputs_hash = st->fc_hash;
  out->figure = st->fc_figure;
  out->line = st->fc_line;
  out->track = st->fc_track;
  out->rail = (rw_side)sqlite3_column_int(s, 2);
  out->km_start = col_real(s, 3);
  out->km_end = col_real(s, 4);
  out->rate = col_real(s, 5);
  out->rul_years = col_real(s, 6);
  out->rul_mgt = col_real(s, 7);
  out->lo_years = col_real(s, 8);
  out->hi_years = col_real(s, 9);
  out->status = st->fc_status;
  out->created = st->fc_created;
  sqlite3_reset(s);
  return RW_OK;
}

/* ---- listing -------------------------------------------------------------- */

rw_status rw_store_tracks(rw_store *st, rw_track_cb cb, void *user, rw_error *err) {
  if (!st || !cb) return rw_seterr(err, RW_EINVAL, "rw_store_tracks: NULL argument");
  sqlite3_stmt *s = stmt(st, S_TRACK_ALL, err);
  if (!s) return RW_EDB;
  /* collect first so that callbacks may use the store */
  size_t n = 0, cap = 0;
  char (*names)[2][RW_NAME_MAX] = NULL;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (n == cap) {
      cap = cap ? 2 * cap : 16;
      void *q = realloc(names, cap * sizeof *names);
      if (!q) {
        free(names);
        sqlite3_reset(s);
        return rw_seterr(err, RW_ENOMEM, "out of memory");
      }
      names = q;
    }
    copy_name(names[n][0], RW_NAME_MAX, col_text(s, 1));
    copy_name(names[n][1], RW_NAME_MAX, col_text(s, 2));
    n++;
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) {
    free(names);
    return db_err(st, err, "list tracks");
  }
  for (size_t i = 0; i < n; i++)
    if (cb(names[i][0], names[i][1], user)) break;
  free(names);
  return RW_OK;
}

rw_status rw_store_get_layout(rw_store *st, const char *line, const char *track,
                              rw_layout_elem *buf, size_t cap, size_t *n, rw_error *err) {
  if (!st || !n) return rw_seterr(err, RW_EINVAL, "rw_store_get_layout: NULL argument");
  *n = 0;
  int64_t tid;
  rw_status e = find_track(st, line, track, &tid, NULL, err);
  if (e) return e;
  sqlite3_stmt *s = stmt(st, S_LAYOUT_GET, err);
  if (!s) return RW_EDB;
  sqlite3_bind_int64(s, 1, tid);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (*n < cap) {
      rw_layout_elem *el = &buf[*n];
      const char *k = col_text(s, 2);
      el->km_start = sqlite3_column_double(s, 0);
      el->km_end = sqlite3_column_double(s, 1);
      el->kind = !strcmp(k, "curve") ? RW_LAYOUT_CURVE
                 : !strcmp(k, "transition") ? RW_LAYOUT_TRANSITION
                                            : RW_LAYOUT_STRAIGHT;
      el->radius_m = col_real(s, 3);
      el->cant_mm = sqlite3_column_double(s, 4);
    }
    (*n)++;
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) return db_err(st, err, "read layout");
  return RW_OK;
}
