/*
** railwear/pipeline.h: the main job, import -> fit -> measure -> store, for
** one export file at a time.
**
** For each file: the content hash is looked up first (a file already
** imported is a no-op); then every profile is streamed from the importer,
** fitted to its nominal (rail profiles), measured (W1, W2, W3, areas) and
** stored, all inside ONE transaction.  The first bad profile (parse error,
** duplicate location, unknown rail type ...) rolls the whole file back, so
** nothing is half written.
**
** Memory is bounded by one profile at a time plus one nominal, fitter and
** wear handle per rail type seen (created on first use and kept).
*/
#ifndef RAILWEAR_PIPELINE_H
#define RAILWEAR_PIPELINE_H

#include "railwear/common.h"
#include "railwear/fit.h"
#include "railwear/io.h"
#include "railwear/measure.h"
#include "railwear/store.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rw_pipeline_opts {
  rw_import_opts import; /* defaults for missing metadata, mirroring */
  rw_fit_opts fit;       /* fit mode (AB / UNWORN), loss, zones */
  rw_wear_opts wear;     /* W2 reference, area bounds */
  int ab_fallback;       /* with mode UNWORN: refit in AB mode when the
                         ** unworn fit fails (e.g. no under-head measured);
                         ** default 1 */
} rw_pipeline_opts;

/* Fill o with the defaults of the three modules; fit mode UNWORN with AB
** fallback. */
void rw_pipeline_opts_init(rw_pipeline_opts *o);

/* What one file's import did. */
typedef struct rw_import_stats {
  int already;           /* 1: the file's hash was stored already (no-op) */
  long profiles;         /* profiles stored */
  long rails, wheels;
  long fit_good, fit_poor, fit_failed; /* rail fit verdicts */
  long fit_fallback;     /* rails fitted in AB mode after an UNWORN failure */
  long mirrored_y;       /* rails that fitted only mirrored in y: their
                         ** lateral sense was assumed (MiniProf convention)
                         ** or unknown; stored mirrored (doc/pipeline.md) */
  double seconds;        /* wall time of the file */
  char hash_hex[33];
  char campaign[RW_NAME_MAX];
} rw_import_stats;

typedef struct rw_pipeline rw_pipeline;

/* Create a pipeline writing to st (borrowed; must outlive the pipeline).
** o NULL = defaults (copied).  Errors: RW_EINVAL, RW_ENOMEM. */
rw_status rw_pipeline_open(rw_store *st, const rw_pipeline_opts *o,
                           rw_pipeline **out, rw_error *err);

/* Free the pipeline and its cached nominal/fitter/wear handles.  NULL is a
** no-op. */
void rw_pipeline_close(rw_pipeline *p);

/* Import one file (see above).  stats may be NULL.  On any error the file's
** transaction is rolled back and the error of the importer, fitter, wear
** module or store is returned with its message (naming file and line).
** Errors: those of rw_import_file, rw_fitter_open, rw_store_*;
** RW_EINVAL when the file lacks a campaign, date, line or track and the
** options do not give one (the message names the option to use). */
rw_status rw_pipeline_import(rw_pipeline *p, const char *path,
                             rw_import_stats *stats, rw_error *err);

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_PIPELINE_H */
