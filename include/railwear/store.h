/*
** railwear/store.h: the SQLite store of lines, tracks, campaigns, measured
** profiles, fits, wear figures, track layouts, wear rates and forecasts.
** Schema, migrations and queries: doc/store.md.
**
** One rw_store handle wraps one SQLite connection (WAL journal,
** synchronous=NORMAL, foreign keys on, STRICT tables, schema version in
** PRAGMA user_version).  Every statement is prepared once and cached in the
** handle.  A handle must not be used by two threads at once.
**
** Importing a file is one session and one transaction:
**
**     rw_store_begin_import(st, &src, &already, &err);   // BEGIN
**     if (!already) {
**       for each record: rw_store_add_profile(st, &rec, &fit, &wear, &id, &err);
**       ok ? rw_store_commit_import(st, &err)              // COMMIT
**          : rw_store_rollback_import(st);                 // nothing stored
**     }
**
** A file whose content hash is already stored is a no-op (*already = 1 and
** no transaction is left open).
**
** Units: km in decimal kilometres, wear in mm, areas in mm^2, points in mm
** in the gauge-side-positive rail frame (railwear/common.h).
** Strings passed in are copied; strings handed to callbacks are valid only
** during the callback.  Every fallible call returns an rw_status and fills
** the optional rw_error; SQLite failures are RW_EDB with sqlite3_errmsg.
*/
#ifndef RAILWEAR_STORE_H
#define RAILWEAR_STORE_H

#include "railwear/common.h"
#include "railwear/layout.h"
#include "railwear/record.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Schema version this build writes (PRAGMA user_version). */
#define RW_STORE_SCHEMA_VERSION 2

/* Two profiles are the same location when their km differ by at most this
** (1 m, doc/conventions.md). */
#define RW_STORE_MATCH_KM 0.001
/* Two profiles of one campaign, track and rail closer than or equal to this
** are a duplicate (0.5 m, doc/format-run-csv.md). */
#define RW_STORE_DUP_KM 0.0005

typedef struct rw_store rw_store;

/* rw_store_open flags (or-ed). */
enum {
  RW_STORE_READONLY = 1, /* open read-only; no migration (an old schema is an
                         ** error) */
  RW_STORE_NOCREATE = 2  /* the file must exist */
};

/* Open (and by default create) the database at path and migrate it to
** RW_STORE_SCHEMA_VERSION, one transaction per migration step.  *out gets a
** new handle the caller frees with rw_store_close.  Errors: RW_EINVAL,
** RW_EDB (cannot open, not a database, SQL error), RW_EUNSUP (the file has a
** newer user_version than this build knows, or READONLY on an old schema),
** RW_ENOMEM. */
rw_status rw_store_open(const char *path, int flags, rw_store **out,
                        rw_error *err);

/* Close the handle; an import still open is rolled back.  NULL is a no-op. */
void rw_store_close(rw_store *st);

/* The schema version found in the file when it was opened (0 for a new
** file). */
int rw_store_opened_version(const rw_store *st);

/* ---- import sessions ---------------------------------------------------- */

/* Where a file comes from.  Required: file_name, hash_hex (the caller's
** content hash, any hex string, e.g. xxh3-128), campaign, date (ISO
** YYYY-MM-DD), line, track.  Optional (NULL or ""): direction, vehicle,
** kind (the importer name, e.g. "run-csv"). */
typedef struct rw_import_source {
  const char *file_name;
  const char *hash_hex;
  const char *campaign;
  const char *date;
  const char *line;
  const char *track;
  const char *direction;
  const char *vehicle;
  const char *kind;
} rw_import_source;

/* Fit result stored with a profile (the pipeline maps the fit module's
** result onto it).  The transform maps measured points onto the nominal;
** NAN values (a failed fit) are stored as NULL and read back as NAN. */
typedef struct rw_stored_fit {
  double theta_rad, ty_mm, tz_mm; /* rigid transform */
  double rms_mm;                  /* rms residual of the points used */
  int64_t inliers;                /* points within the inlier threshold */
  int64_t n_used;                 /* points the fit used */
  int quality;                    /* fit module's quality code */
  int mode;                       /* fit module's mode code */
  int reason;                     /* fit module's rw_fit_reason (0 = none) */
} rw_stored_fit;

/* Wear figures stored with a profile (mm, mm^2; NAN = not measured, stored
** as NULL).  gain_* are areas of material above the nominal (flow). */
typedef struct rw_stored_wear {
  double w1_mm, w2_mm, w3_mm;
  double area_gauge_mm2, area_field_mm2, area_total_mm2;
  double gain_gauge_mm2, gain_field_mm2, gain_total_mm2;
  int64_t flags;                  /* measure module's flag bits */
} rw_stored_wear;

/* Start importing one file: BEGIN IMMEDIATE, then look up the hash.  If the
** hash is stored already, *already = 1, the transaction is ended and
** nothing else happens (a no-op, RW_OK).  Otherwise *already = 0, the line,
** track and campaign rows are created when missing and the session stays
** open until commit or rollback.  A campaign already stored with another
** date is RW_EINVAL.  Errors: RW_EINVAL (missing field, a session already
** open), RW_EDB. */
rw_status rw_store_begin_import(rw_store *st, const rw_import_source *src,
                                int *already, rw_error *err);

/* Add one profile to the open session.  r->loc.side must be left or right
** and r->loc.km finite; r->loc.line/track/campaign, when not empty, must
** equal the session's.  Points are copied into a BLOB (doc/store.md).  fit
** and wear may be NULL.  *profile_id (may be NULL) gets the new row id.
** Errors: RW_EINVAL, RW_ERANGE (km or a point not finite), RW_EDUP (a
** profile of the same campaign, track and rail within RW_STORE_DUP_KM; the
** message names both km, the rail and both source lines; the caller should
** roll back), RW_EDB, RW_ENOMEM.  The session stays open on error.  After
** RW_EINVAL, RW_ERANGE or RW_EDUP nothing of this profile was written; after
** RW_EDB or RW_ENOMEM part of it may be, and rw_store_commit_import then
** refuses (RW_EINVAL) and rolls back. */
rw_status rw_store_add_profile(rw_store *st, const rw_record *r,
                               const rw_stored_fit *fit,
                               const rw_stored_wear *wear, int64_t *profile_id,
                               rw_error *err);

/* Number of profiles added in the open session (0 when none is open). */
int64_t rw_store_import_count(const rw_store *st);

/* Commit the session (COMMIT).  Errors: RW_EINVAL (no session), RW_EDB (the
** session is rolled back). */
rw_status rw_store_commit_import(rw_store *st, rw_error *err);

/* Roll the session back: nothing of the file stays in the database.  No
** session open is a no-op. */
void rw_store_rollback_import(rw_store *st);

/* ---- track layout --------------------------------------------------------- */

/* rw_layout_kind and rw_layout_elem: railwear/layout.h */

/* Replace the layout of line/track (created when missing) by elems[0..n-1],
** in one transaction.  Elements must be increasing without overlaps
** (km_start < km_end <= next km_start).  Errors: RW_EINVAL, RW_ERANGE, RW_EDB. */
rw_status rw_store_put_layout(rw_store *st, const char *line,
                              const char *track, const rw_layout_elem *elems,
                              size_t n, rw_error *err);

/* Which rail is the high (outer) rail over [km_a, km_b): the curve and
** transition length overlapping the interval is summed per hand, and the
** longer hand decides: turning left (radius > 0) -> RW_SIDE_RIGHT, turning
** right (radius < 0) -> RW_SIDE_LEFT.  *high = RW_SIDE_UNKNOWN on straights
** or with no layout (rw_km_row also gives both lengths).
** Errors: RW_EINVAL, RW_EDB. */
rw_status rw_store_high_rail(rw_store *st, const char *line, const char *track,
                             double km_a, double km_b, rw_side *high,
                             rw_error *err);

/* ---- reading back --------------------------------------------------------- */

/* A stored campaign. */
typedef struct rw_campaign_info {
  int64_t id;
  const char *name;
  const char *date;     /* ISO */
  const char *vehicle;  /* "" when unknown */
  double mgt;           /* cumulative MGT at the campaign; NAN unknown */
  int64_t n_profiles;
} rw_campaign_info;

/* Callbacks return 0 to go on, non-zero to stop (the call then returns
** RW_OK).  Every query has finished reading before its first callback, so a
** callback may call any rw_store function on the same handle (not
** rw_store_close). */
typedef int (*rw_campaign_cb)(const rw_campaign_info *c, void *user);

/* The campaigns of line/track in date order.  line NULL: the track name
** must be unique over all lines.  Errors: RW_ENOTFOUND (no such track),
** RW_EINVAL (track name ambiguous without line), RW_EDB. */
rw_status rw_store_campaigns(rw_store *st, const char *line, const char *track,
                             rw_campaign_cb cb, void *user, rw_error *err);

/* Set the cumulative tonnage (MGT) carried by the track up to a campaign, or
** the track's tonnage per year (MGT/year); NAN clears.  Errors:
** RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_set_campaign_mgt(rw_store *st, const char *line,
                                    const char *track, const char *campaign,
                                    double mgt, rw_error *err);
rw_status rw_store_set_track_tonnage(rw_store *st, const char *line,
                                     const char *track, double mgt_per_year,
                                     rw_error *err);
/* *mgt_per_year = NAN when unknown.  Errors: RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_track_tonnage(rw_store *st, const char *line,
                                 const char *track, double *mgt_per_year,
                                 rw_error *err);

/* One stored profile (without its points). */
typedef struct rw_stored_profile {
  int64_t id;
  char line[RW_NAME_MAX], track[RW_NAME_MAX], campaign[RW_NAME_MAX];
  char date[16];
  double km;
  rw_side rail;
  rw_kind kind;
  char type[16];          /* nominal type name ("54E1"), "" unknown */
  size_t n;               /* number of points */
  long source_line;
  int has_fit, has_wear;
  rw_stored_fit fit;
  rw_stored_wear wear;
} rw_stored_profile;

/* The profile of line/track/rail nearest to km within RW_STORE_MATCH_KM, of
** the named campaign, or (campaign NULL or "") of the latest campaign (by
** date) that has one there.  line NULL as in rw_store_campaigns.  Errors:
** RW_ENOTFOUND, RW_EINVAL, RW_EDB. */
rw_status rw_store_get_profile(rw_store *st, const char *line,
                               const char *track, rw_side rail, double km,
                               const char *campaign, rw_stored_profile *out,
                               rw_error *err);

/* Copy the points of profile id into buf (caller-owned, cap points); *n
** gets the number of points the profile has, so a call with cap 0 sizes the
** buffer; only min(cap, *n) are written.  Errors: RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_get_points(rw_store *st, int64_t id, rw_pt2 *buf,
                              size_t cap, size_t *n, rw_error *err);

/* ---- per-kilometre aggregate ---------------------------------------------- */

/* Median and p95 of one figure over a bin.  Percentiles are R type 7
** (linear interpolation between order statistics): with the n finite values
** sorted, x[0..n-1], h = (n-1) p and q(p) = x[floor h] + (h - floor h)
** (x[floor h + 1] - x[floor h]).  n = 0 gives NAN. */
typedef struct rw_km_stat {
  int64_t n;      /* finite values */
  double median;  /* q(0.5) */
  double p95;     /* q(0.95) */
} rw_km_stat;

typedef struct rw_km_row {
  double km_start, km_end;  /* bin [km_start, km_end) */
  rw_side rail;
  const char *campaign;
  const char *date;
  int64_t count;            /* profiles in the bin */
  rw_km_stat w1, w2, w3, area; /* area = area_total_mm2 */
  rw_side high_rail;        /* rw_store_high_rail over the bin */
  double right_high_km;     /* curve + transition length in the bin where the
                            ** right rail is the high one (left-hand curves) */
  double left_high_km;      /* ... where the left rail is (right-hand curves);
                            ** both > 0: curves of both hands in the bin */
} rw_km_row;

typedef struct rw_km_query {
  const char *line;     /* NULL: the track name must be unique */
  const char *track;    /* NULL or "": the only track of the database */
  rw_side rail;         /* RW_SIDE_UNKNOWN: both rails */
  double bin_km;        /* bin size, km; <= 0 means 1.0 */
  const char *campaign; /* NULL or "": every campaign */
  double km_min, km_max;/* NAN: unbounded */
} rw_km_query;

typedef int (*rw_km_cb)(const rw_km_row *row, void *user);

/* Per-bin statistics of the wear of one track: one row per rail, bin and
** campaign that has profiles, ordered by rail (left first), km_start and
** campaign date.  Bin k holds floor(km / bin_km + 1e-9) == k.  Computed on
** query from the (campaign, rail, km) index.  Errors: RW_EINVAL,
** RW_ENOTFOUND (no such track or campaign), RW_ENOMEM, RW_EDB. */
rw_status rw_store_km_query(rw_store *st, const rw_km_query *q, rw_km_cb cb,
                            void *user, rw_error *err);

/* R type 7 quantile of x[0..n-1] (sorted ascending, finite), p in [0, 1].
** NAN for n = 0. */
double rw_store_quantile_sorted(const double *x, size_t n, double p);

/* ---- location matching ---------------------------------------------------- */

/* A profile of campaign a and its partner in campaign b; d* = b - a (NAN if
** either side lacks the figure). */
typedef struct rw_match_pair {
  rw_side rail;
  int64_t id_a, id_b;
  double km_a, km_b;
  double w1_a, w1_b, dw1, dw2, dw3, darea;
} rw_match_pair;

typedef int (*rw_match_cb)(const rw_match_pair *p, void *user);

/* Pair every profile of campaign_a on line/track (rail, or both rails for
** RW_SIDE_UNKNOWN) with the nearest profile of campaign_b on the same rail
** whose km differs by at most RW_STORE_MATCH_KM (ties: the lower km);
** profiles without a partner are skipped.  Merge join over km order;
** callbacks come in rail then km_a order.  *npairs (may be NULL) gets the
** number of pairs.  Errors: RW_EINVAL, RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_match(rw_store *st, const char *line, const char *track,
                         rw_side rail, const char *campaign_a,
                         const char *campaign_b, rw_match_cb cb, void *user,
                         int64_t *npairs, rw_error *err);

/* ---- series for forecasts ------------------------------------------------- */

/* One profile's figures with its campaign's date and tonnage. */
typedef struct rw_series_row {
  const char *campaign;
  const char *date;
  double mgt;           /* campaign's cumulative MGT, NAN unknown */
  int64_t profile_id;
  double km;
  double w1_mm, w2_mm, w3_mm, area_total_mm2; /* NAN when not stored */
} rw_series_row;

typedef int (*rw_series_cb)(const rw_series_row *r, void *user);

/* Every profile of line/track/rail with km in [km_a, km_b), ordered by
** campaign date, then km.  Errors: RW_EINVAL, RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_series(rw_store *st, const char *line, const char *track,
                          rw_side rail, double km_a, double km_b,
                          rw_series_cb cb, void *user, rw_error *err);

/* ---- predicted wear rates and forecasts ------------------------------------ */

/* A wear rate over a km segment of one rail.  figure: "W1", "W2", "W3" or
** "area" (any short name the forecast module uses). */
typedef struct rw_wear_rate {
  const char *line, *track;
  rw_side rail;
  double km_start, km_end;
  const char *figure;
  double rate_per_mgt;   /* mm/MGT (mm^2/MGT for areas) */
  const char *source;    /* e.g. "regression", "archard" */
  const char *version;   /* producer version */
} rw_wear_rate;

/* Store a rate; a rate with the same line, track, rail, km_start, km_end,
** figure and source replaces the old one.  Errors: RW_EINVAL, RW_EDB. */
rw_status rw_store_put_rate(rw_store *st, const rw_wear_rate *r,
                            rw_error *err);

typedef int (*rw_rate_cb)(const rw_wear_rate *r, void *user);

/* Rates of line/track/rail (RW_SIDE_UNKNOWN: both) whose segment overlaps
** [km_a, km_b), ordered by km_start; figure NULL: all figures.  Errors:
** RW_EINVAL, RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_get_rates(rw_store *st, const char *line, const char *track,
                             rw_side rail, double km_a, double km_b,
                             const char *figure, rw_rate_cb cb, void *user,
                             rw_error *err);

/* A stored forecast, keyed by (inputs_hash, figure). */
typedef struct rw_stored_forecast {
  const char *inputs_hash;  /* the forecast module's hash of its inputs */
  const char *figure;
  const char *line, *track; /* informative, may be NULL */
  rw_side rail;
  double km_start, km_end;
  double rate;              /* per MGT */
  double rul_years, rul_mgt;
  double lo_years, hi_years;/* interval of rul_years; NAN unknown */
  const char *status;       /* e.g. "ok", "limit-reached", "no-data" */
  const char *created;      /* on get: UTC time stamp of the put */
} rw_stored_forecast;

/* Store (or replace) a forecast.  created is set by the store.  Errors:
** RW_EINVAL, RW_EDB. */
rw_status rw_store_put_forecast(rw_store *st, const rw_stored_forecast *f,
                                rw_error *err);

/* Look a forecast up; the strings in *out stay valid until the next call on
** st.  Errors: RW_ENOTFOUND, RW_EINVAL, RW_EDB. */
rw_status rw_store_get_forecast(rw_store *st, const char *inputs_hash,
                                const char *figure, rw_stored_forecast *out,
                                rw_error *err);

/* ---- listing ------------------------------------------------------------ */

typedef int (*rw_track_cb)(const char *line, const char *track, void *user);

/* Call cb for every line/track of the database, ordered by line and track
** name; cb returns non-zero to stop.  Errors: RW_EINVAL, RW_ENOMEM, RW_EDB. */
rw_status rw_store_tracks(rw_store *st, rw_track_cb cb, void *user, rw_error *err);

/* The stored layout of line/track in km order: up to cap elements into buf
** (caller-owned); *n gets the number stored, so cap 0 sizes the buffer.
** radius_m is NAN for straights.  Errors: RW_EINVAL, RW_ENOTFOUND, RW_EDB. */
rw_status rw_store_get_layout(rw_store *st, const char *line, const char *track,
                              rw_layout_elem *buf, size_t cap, size_t *n,
                              rw_error *err);

/* Names used in the database and the CLI. */
const char *rw_store_side_name(rw_side s); /* "left", "right", "" */
rw_side rw_store_side_parse(const char *s); /* "left"/"right"/"l"/"r" */

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_STORE_H */
