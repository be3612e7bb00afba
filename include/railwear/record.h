/*
** railwear/record.h: one measured profile with its location, as the
** importers deliver it and the store keeps it.
**
** Importers stream: they call a callback once per profile, so a
** 50,000-profile campaign is never held in memory at once.  The record and
** its point array belong to the importer and are valid only during the
** callback; copy what you keep.
*/
#ifndef RAILWEAR_RECORD_H
#define RAILWEAR_RECORD_H

#include "railwear/common.h"
#include "railwear/nominal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rw_side {
  RW_SIDE_UNKNOWN = 0,
  RW_SIDE_LEFT,   /* left rail / wheel in the running direction of the km */
  RW_SIDE_RIGHT
} rw_side;

typedef enum rw_kind {
  RW_KIND_RAIL = 0,
  RW_KIND_WHEEL
} rw_kind;

/* "left"/"right"/"l"/"r" (any case) -> side; names for printing. */
rw_side rw_side_parse(const char *s);
const char *rw_side_name(rw_side s);

#define RW_NAME_MAX 64

/* Where and when a profile was measured. */
typedef struct rw_location {
  char line[RW_NAME_MAX];      /* line id, e.g. "DEMO-1" */
  char track[RW_NAME_MAX];     /* track id within the line, e.g. "1" */
  double km;                   /* chainage in km (2.501 = 2 km 501 m); NAN unknown */
  rw_side side;
  char date[16];               /* campaign date, ISO "YYYY-MM-DD"; "" unknown */
  char campaign[RW_NAME_MAX];  /* campaign id; "" when the file has none */
} rw_location;

/* One measured profile. */
typedef struct rw_record {
  rw_kind kind;
  rw_profile_type type;        /* nominal it should be fitted to; UNKNOWN if not given */
  rw_location loc;
  const rw_pt2 *pts;           /* n points, mm, in the gauge-side-positive frame
                               ** after the import options' mirroring */
  size_t n;
  const char *source;          /* file name */
  long source_line;            /* line where the profile starts in the file */
  unsigned orient;             /* RW_ORIENT_* (railwear/io.h) the importer
                               ** applied to this profile; 0 when built by
                               ** hand */
} rw_record;

#ifdef __cplusplus
}
#endif
#endif /* RAILWEAR_RECORD_H */
