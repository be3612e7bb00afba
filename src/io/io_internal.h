/* railwear io module: internal helpers shared by the importers. */
#ifndef RW_IO_INTERNAL_H
#define RW_IO_INTERNAL_H

#include <stdio.h>
#include <stdlib.h>
#include <xxhash.h>

#include "common/rw_util.h"
#include "railwear/io.h"

/* Chunked line reader: bounded memory, hashes every byte it reads. */
typedef struct rw__lr {
  FILE *f;
  const char *path;
  char *buf;
  size_t cap, len, pos;
  int eof;
  int last_eol;          /* the line just returned ended with '\n' */
  long lineno;           /* number of the line just returned (1-based) */
  uint64_t done, total;
  XXH3_state_t *xx;      /* NULL: no hashing */
  rw_progress_cb progress;
  void *pud;
} rw__lr;

#define RW__CHUNK (1u << 20)

/* Open path for reading; hash != 0 hashes the bytes.  Errors: RW_EIO,
** RW_ENOMEM. */
rw_status rw__lr_open(rw__lr *r, const char *path, int hash,
                      const rw_import_opts *o, rw_error *err);
/* Next line (without "\n" and a trailing "\r"), NUL-terminated, writable,
** valid until the next call.  Returns 1 with a line, 0 at the end, -1 on a
** read error (err filled). */
int rw__lr_next(rw__lr *r, char **line, size_t *len, rw_error *err);
/* Read (and hash) the rest of the file without splitting it. */
rw_status rw__lr_drain(rw__lr *r, rw_error *err);
/* Hex digest of everything read so far into hex[33]. */
void rw__lr_hash(rw__lr *r, char hex[33]);
void rw__lr_close(rw__lr *r);

/* Fast locale-free decimal parser: skips blanks, parses one number and sets
** *end past it (*end == s when there is none).  Exact (correctly rounded):
** the Clinger fast path, strtod otherwise.  "nan"/"inf" parse (to NaN/inf)
** so that the caller can report RW_ERANGE. */
double rw__parse_double(const char *s, const char **end);

/* rw__trim (blanks, tabs, CR, LF) is in common/rw_util.h. */
/* Case-insensitive equality. */
int rw__ieq(const char *a, const char *b);
/* Copy at most cap-1 bytes and terminate. */
void rw__scopy(char *dst, size_t cap, const char *src);
/* Base name of a path (pointer into it). */
const char *rw__basename(const char *path);
/* Normalise a date to ISO YYYY-MM-DD into out[16]: accepts YYYY-MM-DD,
** YYYY/MM/DD, DD.MM.YYYY, DD/MM/YYYY, DD-MM-YYYY (time after a blank or 'T'
** ignored).  Returns 0 on success, -1 when not a date. */
int rw__iso_date(const char *s, char out[16]);

/* Per-profile state given to the orientation step. */
typedef struct rw__orient_in {
  rw_kind kind;
  rw_side side;          /* rails: side from metadata/options */
  rw_mirror mirror_y, mirror_z;
  int side_mirrors_y;    /* MiniProf rails: Right rail -> mirror y */
  int detect_z;          /* AUTO mirror_z may look at the shape */
} rw__orient_in;

/* Mirror and reorder pts[0..n-1] in place to railwear's frame; returns the
** RW_ORIENT_* flags applied. */
unsigned rw__orient(rw_pt2 *pts, size_t n, const rw__orient_in *in);

/* Growable point buffer (doubling; never shrinks). */
typedef struct rw__pts {
  rw_pt2 *p;
  size_t n, cap;
} rw__pts;
static inline int rw__pts_push(rw__pts *b, double y, double z) {
  if (b->n == b->cap) {
    size_t nc = b->cap ? 2 * b->cap : 1024;
    void *np = realloc(b->p, nc * sizeof *b->p);
    if (!np) return -1;
    b->p = np;
    b->cap = nc;
  }
  b->p[b->n].y = y;
  b->p[b->n].z = z;
  b->n++;
  return 0;
}

/* Importers (one per format family). */
typedef struct rw__ctx {
  const char *path;
  const char *name;       /* base name for messages */
  const rw_import_opts *o;
  rw_record_cb cb;        /* NULL: header only (rw_import_file_info) */
  void *ud;
  rw_file_info *info;
} rw__ctx;

rw_status rw__runcsv_read(rw__ctx *c, rw__lr *lr, rw_error *err);
rw_status rw__miniprof_read(rw__ctx *c, rw__lr *lr, rw_import_format fmt,
                            rw_error *err);
rw_status rw__simpack_read(rw__ctx *c, rw__lr *lr, rw_error *err);

/* Deliver one record: fills defaults from the options, checks it, calls the
** callback.  Returns RW_EINTERNAL when the callback asks to stop. */
rw_status rw__emit(rw__ctx *c, rw_record *r, rw_error *err);

#endif
