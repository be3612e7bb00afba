/*
** railwear/io.h: importers for measured profiles, the run-CSV writer and the
** track layout reader.  User-facing description of every format and option:
** doc/formats.md (run CSV: doc/format-run-csv.md, layout:
** doc/format-layout.md).
**
** Importers stream.  rw_import_file reads the file in fixed-size chunks,
** parses one profile at a time and hands it to a callback as an rw_record
** (railwear/record.h) whose points are already in railwear's frame
** (doc/conventions.md): rails gauge side positive, z up, ordered field side
** -> gauge side; wheels y towards the flange, z up, ordered flange back ->
** field-side tread.  Memory stays bounded by the largest profile, whatever
** the file size; nothing is allocated per point.
**
** Supported inputs (detected from the content, see rw_import_format):
**   railwear run CSV (long and wide layouts), MiniProf Key=Value (.ban,
**   .whl), old-style MINIPROF, MiniProf multi-part .mpt, SIMPACK .prr/.prw.
**
** Errors: the importer stops at the first bad line and returns its status;
** the message names the file and line.  The caller (the store) rolls the
** whole file back.
*/
#ifndef RAILWEAR_IO_H
#define RAILWEAR_IO_H

#include <stdint.h>

#include "railwear/common.h"
#include "railwear/record.h"
#include "railwear/layout.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- formats and options ------------------------------------------------ */

typedef enum rw_import_format {
  RW_FMT_AUTO = 0,     /* detect from the content (and the extension) */
  RW_FMT_RUNCSV,       /* "# railwear-run-csv 1" */
  RW_FMT_MINIPROF,     /* MiniProf Key=Value header, empty line, data */
  RW_FMT_MINIPROF_OLD, /* old style: "MINIPROF" in the first 3 lines */
  RW_FMT_MINIPROF_MPT, /* multi-part: [FileInfo], [ProfileNInfo], [ProfileNPoints] */
  RW_FMT_SIMPACK       /* SIMPACK .prr / .prw (header.begin ... point.end) */
} rw_import_format;

/* Short name ("run-csv", "miniprof", "miniprof-old", "miniprof-mpt",
** "simpack", "auto"); never NULL. */
const char *rw_import_format_name(rw_import_format f);

/* Mirroring of the file's coordinates.  AUTO: what can be detected is
** detected (doc/formats.md, "Orientation"); YES/NO force it. */
typedef enum rw_mirror {
  RW_MIRROR_AUTO = 0,
  RW_MIRROR_NO,
  RW_MIRROR_YES
} rw_mirror;

/* Bytes read so far and the file size (0 when unknown). */
typedef void (*rw_progress_cb)(void *ud, uint64_t bytes_done,
                               uint64_t bytes_total);

/* Import options.  Start from rw_import_opts_init; every field has a
** "not given" value.  The defaults fill what a file lacks (the file's own
** metadata wins), except kind and the mirror fields, which override. */
typedef struct rw_import_opts {
  rw_import_format format;   /* RW_FMT_AUTO */
  rw_mirror mirror_y;        /* RW_MIRROR_AUTO */
  rw_mirror mirror_z;        /* RW_MIRROR_AUTO */
  int kind;                  /* -1 = from the file; else RW_KIND_RAIL/WHEEL */
  rw_profile_type type;      /* default nominal, RW_PTYPE_UNKNOWN = none */
  rw_side side;              /* default side, RW_SIDE_UNKNOWN = none */
  double km;                 /* default chainage, NAN = none */
  char line[RW_NAME_MAX];    /* default line id, "" = none */
  char track[RW_NAME_MAX];   /* default track id */
  char date[16];             /* default ISO date */
  char campaign[RW_NAME_MAX];/* default campaign id */
  rw_progress_cb progress;   /* NULL = no progress reports; called after
                             ** every chunk (1 MiB) and once at the end */
  void *progress_ud;
} rw_import_opts;

/* Fill o with the defaults above. */
void rw_import_opts_init(rw_import_opts *o);

/* Orientation flags (rw_file_info.orient): what the importer did to the
** file's coordinates, or-ed over all profiles of the file. */
enum {
  RW_ORIENT_MIRRORED_Y = 1,  /* y was negated */
  RW_ORIENT_MIRRORED_Z = 2,  /* z was negated */
  RW_ORIENT_REVERSED = 4,    /* point order was reversed */
  RW_ORIENT_Y_DETECTED = 8,  /* lateral sense fixed by metadata, option or
                             ** shape (wheel flange) */
  RW_ORIENT_Y_UNKNOWN = 16,  /* nothing told the gauge side: the file's
                             ** lateral sense was kept as it is */
  RW_ORIENT_Z_DETECTED = 32, /* vertical sense fixed by the shape (rail head
                             ** convex upwards, wheel flange downwards) */
  RW_ORIENT_Y_ASSUMED = 64   /* with Y_DETECTED: the lateral sense follows
                             ** from the rail's side and the MiniProf
                             ** convention (doc/formats.md), an assumption
                             ** about how the instrument was set up */
};

/* Per-file metadata.  Strings are "" when the file does not give them. */
typedef struct rw_file_info {
  rw_import_format format;
  rw_kind kind;                 /* of the first profile */
  char hash_hex[33];            /* XXH3-128 of the file bytes, 32 hex digits */
  uint64_t size_bytes;
  char campaign[RW_NAME_MAX];
  char date[16];
  char line[RW_NAME_MAX];
  char track[RW_NAME_MAX];
  char direction[RW_NAME_MAX];  /* "increasing" / "decreasing" / as given */
  char vehicle[RW_NAME_MAX];
  char frame[16];               /* run CSV: "sensor" | "rail" | "vehicle" */
  char units[8];                /* "mm" or "m" as given */
  rw_profile_type type;         /* file-wide nominal, UNKNOWN if none */
  /* Filled by rw_import_file_ex after the import: */
  long n_profiles;
  long n_points;
  unsigned orient;              /* RW_ORIENT_* or-ed over the profiles */
} rw_file_info;

/* Record callback: r and its points are valid only during the call.
** Return 0 to go on, non-zero to stop the import. */
typedef int (*rw_record_cb)(void *ud, const rw_record *r);

/* Import path: detect the format (unless o->format says it), stream every
** profile to cb in file order.  o may be NULL (defaults).  Records carry
** source = path and source_line = the line where the profile starts.
** Errors: RW_EINVAL (path or cb NULL), RW_EIO (cannot open/read),
** RW_EPARSE (malformed: missing header key, non-numeric field, truncated
** file, too few points, unknown format), RW_ERANGE (NaN/inf value, wrong
** units, unknown rail type), RW_EDUP (a location repeated within the file),
** RW_EUNSUP (unrecognised format), RW_EINTERNAL (cb returned non-zero; the
** message says so), RW_ENOMEM.  Every message names the file and line. */
rw_status rw_import_file(const char *path, const rw_import_opts *o,
                         rw_record_cb cb, void *ud, rw_error *err);

/* As rw_import_file, and fills *info (may be NULL) with the file's
** metadata, hash, counts and orientation flags; info is valid also on
** error (as far as the import got). */
rw_status rw_import_file_ex(const char *path, const rw_import_opts *o,
                            rw_record_cb cb, void *ud, rw_file_info *info,
                            rw_error *err);

/* Metadata and content hash of path without parsing the data: reads the
** header and hashes the whole file in chunks (bounded memory).  Lets the
** store skip a file whose hash it knows before any parsing (the small
** MiniProf and SIMPACK files are parsed whole, their metadata may follow
** the data).  o may be NULL.  n_profiles, n_points and orient are 0.
** Errors: RW_EINVAL, RW_EIO, RW_EPARSE and
** RW_ERANGE for a bad header, RW_EUNSUP. */
rw_status rw_import_file_info(const char *path, const rw_import_opts *o,
                              rw_file_info *info, rw_error *err);

/* XXH3-128 of the bytes of path as 32 lower-case hex digits into
** hex[33] (caller-owned).  Errors: RW_EINVAL, RW_EIO. */
rw_status rw_file_hash_hex(const char *path, char hex[33], rw_error *err);

/* Format of the file at path from its first bytes and its extension.
** Errors: RW_EIO, RW_EUNSUP (none matches). */
rw_status rw_import_detect(const char *path, rw_import_format *fmt,
                           rw_error *err);

/* ---- run-CSV writer ------------------------------------------------------- */

/* Header of a run CSV (doc/format-run-csv.md).  Required: campaign, date,
** line, track.  Others may be NULL or "" (then not written).  units NULL or
** "mm" writes mm; "m" writes metres (the points are still given in mm and
** converted). */
typedef struct rw_runcsv_header {
  const char *campaign;
  const char *date;
  const char *line;
  const char *track;
  const char *direction;
  const char *vehicle;
  const char *units;
  const char *frame;      /* "sensor" | "rail" | "vehicle"; NULL: none */
  const char *rail_type;  /* e.g. "54E1"; NULL: none */
} rw_runcsv_header;

typedef struct rw_runcsv_writer rw_runcsv_writer;

/* Writer options: layout (0 long, 1 wide) and decimals (0: "%.17g", which
** reads back bit for bit; n > 0: fixed n decimals, e.g. 4 = 0.1 um). */
typedef struct rw_runcsv_wopts {
  int wide;
  int decimals;
} rw_runcsv_wopts;

/* Create path (truncating it) and write the header block and the column
** line.  wo may be NULL (long layout, exact).  Errors: RW_EINVAL (missing
** required header field), RW_EIO, RW_ENOMEM. */
rw_status rw_runcsv_writer_open(const char *path, const rw_runcsv_header *h,
                                const rw_runcsv_wopts *wo,
                                rw_runcsv_writer **out, rw_error *err);

/* Append one profile: r->loc.km, r->loc.side (left/right) and r->pts[0..n-1]
** in mm, written as given (no reordering).  Errors: RW_EINVAL (side
** unknown, n == 0, km not finite), RW_EIO. */
rw_status rw_runcsv_write(rw_runcsv_writer *w, const rw_record *r,
                          rw_error *err);

/* Flush and close; returns RW_EIO when a buffered write failed.  NULL is a
** no-op returning RW_OK. */
rw_status rw_runcsv_writer_close(rw_runcsv_writer *w, rw_error *err);

/* ---- track layout (doc/format-layout.md) ----------------------------------- */

typedef struct rw_layout rw_layout;

/* Read a layout file.  Errors: RW_EINVAL, RW_EIO, RW_EPARSE (bad marker,
** column line, kind, number; gap or overlap between elements; message with
** file:line), RW_ERANGE (NaN, zero radius of a curve), RW_ENOMEM. */
rw_status rw_layout_open(const char *path, rw_layout **out, rw_error *err);

/* Free; NULL is a no-op. */
void rw_layout_close(rw_layout *l);

/* The elements in km order (owned by l); radius_m is NAN for straights. */
const rw_layout_elem *rw_layout_elems(const rw_layout *l, size_t *n);

/* "line" / "track" header values ("" when absent; owned by l). */
const char *rw_layout_line(const rw_layout *l);
const char *rw_layout_track(const rw_layout *l);

/* Signed curvature at km, 1/m (> 0 turns left); linear along transitions
** between the neighbours' curvatures (a neighbour that is not a curve
** counts as 0).  0 outside the layout. */
double rw_layout_curvature_at(const rw_layout *l, double km);

/* Cant at km, mm; linear along transitions likewise.  0 outside. */
double rw_layout_cant_at(const rw_layout *l, double km);

/* The high (outer) rail at km: on a curve or transition RW_SIDE_RIGHT when
** its radius_m is > 0 (turns left), RW_SIDE_LEFT when < 0; RW_SIDE_UNKNOWN
** on straights and outside the layout. */
rw_side rw_layout_high_rail_at(const rw_layout *l, double km);

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_IO_H */
