/* railwear km: per-kilometre wear statistics of one track from the store. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "railwear/store.h"

static const char *const CMD = "km";

static void km_usage(FILE *f) {
  fprintf(f,
          "usage: railwear km --db FILE --track T [--rail left|right|both] [--line L]\n"
          "                   [--bin KM] [--campaign C] [--from KM] [--to KM] [--json]\n\n"
          "Per-kilometre wear of one track: for every rail, km bin and campaign the\n"
          "number of profiles and the median and p95 (R type 7 quantiles) of W1, W2,\n"
          "W3 (mm) and the total worn area (mm^2).  'pos' says whether the rail is\n"
          "the high or the low rail in the curves of the bin (from the stored track\n"
          "layout), 'mixed' with both lengths when the bin holds curves of both hands\n"
          "(use a smaller --bin to separate them).\n\n"
          "  --db FILE       railwear database (opened read-only)\n"
          "  --track T       track id\n"
          "  --line L        line id (needed when the track id exists on several lines)\n"
          "  --rail R        left, right or both (default both)\n"
          "  --bin KM        bin size in km (default 1.0)\n"
          "  --campaign C    only this campaign (default all, in date order)\n"
          "  --from/--to KM  only profiles with from <= km < to\n"
          "  --json          one JSON array of objects instead of the table\n"
          "  --help          this text\n");
}

typedef struct km_out {
  int json;
  long rows;
} km_out;

/* The table header or the opening bracket, printed before the first row
** (or after an empty but successful query) so that a failed query leaves
** stdout empty. */
static void put_head(const km_out *o) {
  if (o->json)
    fputc('[', stdout);
  else
    printf("%-5s %9s %9s  %-16s %-10s %6s %7s%7s%7s%7s%7s%7s%9s%9s  %s\n", "rail", "km_from",
           "km_to", "campaign", "date", "count", "W1_med", "W1_p95", "W2_med", "W2_p95",
           "W3_med", "W3_p95", "area_med", "area_p95", "pos");
}

static void put_num(FILE *f, double v, int json, int width, int prec) {
  if (isfinite(v) && json)
    fprintf(f, "%.*f", prec, v);
  else if (isfinite(v))
    fprintf(f, "%*.*f", width, prec, v);
  else if (json)
    fputs("null", f);
  else
    fprintf(f, "%*s", width, "-");
}

/* Curve length (km) of the bin where this row's rail is the high / the
** low rail. */
static double high_km(const rw_km_row *r) {
  return r->rail == RW_SIDE_RIGHT ? r->right_high_km : r->left_high_km;
}
static double low_km(const rw_km_row *r) {
  return r->rail == RW_SIDE_RIGHT ? r->left_high_km : r->right_high_km;
}

static const char *position(const rw_km_row *r) {
  if (high_km(r) > 0 && low_km(r) > 0) return "mixed";
  if (high_km(r) > 0) return "high";
  if (low_km(r) > 0) return "low";
  return "";
}

static int print_row(const rw_km_row *r, void *user) {
  km_out *o = user;
  FILE *f = stdout;
  if (o->rows == 0) put_head(o);
  if (o->json) {
    fputs(o->rows ? ",\n  {" : "\n  {", f);
    fputs("\"rail\": ", f);
    rw_cli_json_str(f, rw_store_side_name(r->rail));
    fprintf(f, ", \"km_start\": %.4f, \"km_end\": %.4f, \"campaign\": ", r->km_start, r->km_end);
    rw_cli_json_str(f, r->campaign);
    fputs(", \"date\": ", f);
    rw_cli_json_str(f, r->date);
    fprintf(f, ", \"count\": %lld", (long long)r->count);
    const struct {
      const char *name;
      const rw_km_stat *s;
    } figs[] = {{"w1", &r->w1}, {"w2", &r->w2}, {"w3", &r->w3}, {"area", &r->area}};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
      fprintf(f, ", \"%s_n\": %lld, \"%s_median\": ", figs[i].name, (long long)figs[i].s->n,
              figs[i].name);
      put_num(f, figs[i].s->median, 1, 0, 4);
      fprintf(f, ", \"%s_p95\": ", figs[i].name);
      put_num(f, figs[i].s->p95, 1, 0, 4);
    }
    fputs(", \"position\": ", f);
    if (*position(r))
      rw_cli_json_str(f, position(r));
    else
      fputs("null", f);
    fprintf(f, ", \"high_km\": %.4f, \"low_km\": %.4f", high_km(r), low_km(r));
    fputc('}', f);
  } else {
    fprintf(f, "%-5s %9.3f %9.3f  %-16s %-10s %6lld ", rw_store_side_name(r->rail), r->km_start,
            r->km_end, r->campaign, r->date, (long long)r->count);
    put_num(f, r->w1.median, 0, 7, 2);
    put_num(f, r->w1.p95, 0, 7, 2);
    put_num(f, r->w2.median, 0, 7, 2);
    put_num(f, r->w2.p95, 0, 7, 2);
    put_num(f, r->w3.median, 0, 7, 2);
    put_num(f, r->w3.p95, 0, 7, 2);
    put_num(f, r->area.median, 0, 9, 1);
    put_num(f, r->area.p95, 0, 9, 1);
    if (!strcmp(position(r), "mixed"))
      fprintf(f, "  mixed (high %.2f km, low %.2f km)\n", high_km(r), low_km(r));
    else
      fprintf(f, "  %s\n", position(r));
  }
  o->rows++;
  return 0;
}

int rw_cmd_km(int argc, char **argv) {
  const char *db = NULL, *track = NULL, *line = NULL, *campaign = NULL, *rail = "both";
  double bin = 1.0, from = NAN, to = NAN;
  int json = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      km_usage(stdout);
      return RW_EXIT_OK;
    }
    if (!strcmp(a, "--json")) {
      json = 1;
      continue;
    }
    const char *opts[] = {"--db", "--track", "--line", "--campaign", "--rail",
                          "--bin", "--from", "--to"};
    size_t k = 0;
    while (k < sizeof opts / sizeof opts[0] && strcmp(a, opts[k])) k++;
    if (k == sizeof opts / sizeof opts[0]) {
      rw_cli_errorf(CMD, "unknown option '%s' (try 'railwear km --help')", a);
      return RW_EXIT_USAGE;
    }
    if (i + 1 >= argc) {
      rw_cli_errorf(CMD, "%s needs a value", a);
      return RW_EXIT_USAGE;
    }
    const char *v = argv[++i];
    switch (k) {
    case 0: db = v; break;
    case 1: track = v; break;
    case 2: line = v; break;
    case 3: campaign = v; break;
    case 4: rail = v; break;
    case 5:
      if (rw_cli_parse_double(CMD, a, v, &bin)) return RW_EXIT_USAGE;
      if (!(bin >= 0.001 && bin <= 1000)) {
        rw_cli_errorf(CMD, "--bin %s: the bin size must be 0.001 .. 1000 km", v);
        return RW_EXIT_USAGE;
      }
      break;
    case 6:
      if (rw_cli_parse_double(CMD, a, v, &from)) return RW_EXIT_USAGE;
      break;
    default:
      if (rw_cli_parse_double(CMD, a, v, &to)) return RW_EXIT_USAGE;
      break;
    }
  }
  if (!db || !track) {
    rw_cli_errorf(CMD, "--db and --track are required (try 'railwear km --help')");
    return RW_EXIT_USAGE;
  }
  rw_side side = RW_SIDE_UNKNOWN;
  if (strcmp(rail, "both")) {
    side = rw_store_side_parse(rail);
    if (side == RW_SIDE_UNKNOWN) {
      rw_cli_errorf(CMD, "--rail '%s': expected left, right or both", rail);
      return RW_EXIT_USAGE;
    }
  }
  rw_error err;
  rw_store *st = NULL;
  if (rw_store_open(db, RW_STORE_READONLY | RW_STORE_NOCREATE, &st, &err) != RW_OK)
    return rw_cli_fail(CMD, &err);
  rw_km_query q = {line, track, side, bin, campaign, from, to};
  km_out o = {json, 0};
  rw_status s = rw_store_km_query(st, &q, print_row, &o, &err);
  rw_store_close(st);
  if (s != RW_OK) {
    if (json && o.rows) fputs("\n]\n", stdout);
    return rw_cli_fail(CMD, &err);
  }
  if (o.rows == 0) put_head(&o);
  if (json) fputs(o.rows ? "\n]\n" : "]\n", stdout);
  if (o.rows == 0) rw_cli_errorf(CMD, "no profiles on track %s for this selection", track);
  return fflush(stdout) == 0 ? RW_EXIT_OK : RW_EXIT_FAIL;
}
