/* railwear import: load measurement exports, fit, measure and store them. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "railwear/io.h"
#include "railwear/pipeline.h"
#include "railwear/store.h"

static void usage(FILE *f) {
  fputs("usage: railwear import --db FILE [OPTIONS] FILE...\n"
        "\n"
        "Import measurement-car exports (run CSV, MiniProf .ban/.whl/.mpt, SIMPACK\n"
        ".prr/.prw): every rail profile is fitted to its nominal profile, its wear\n"
        "figures are computed, and all is stored in the SQLite database, one\n"
        "transaction per file.  A bad file is rolled back whole; a file imported\n"
        "before (same content hash) is skipped.\n"
        "\n"
        "options:\n"
        "  --db FILE          database (created when missing)\n"
        "  --layout FILE      also store this track layout (doc/format-layout.md)\n"
        "  --mgt-per-year X   tonnage of the track, million gross tonnes per year\n"
        "  --mode MODE        fit mode: unworn (default; absolute wear, falls back\n"
        "                     to ab when the unworn zones are not measured) or ab\n"
        "                     (paper 001's A/B alignment, a lower bound)\n"
        "  --resample MM      fit on one point per MM cell (PCL uniform sampling):\n"
        "                     for sensors whose point density varies along the\n"
        "                     profile (default: all points; doc/fit.md)\n"
        "  --rail-type T      nominal for files that do not say (60E1 54E1 60E2 49E1)\n"
        "  --side S           rail side for files that do not say (left, right)\n"
        "  --line L --track T --km KM --date YYYY-MM-DD --campaign C\n"
        "                     location for files that do not give it\n"
        "  --mirror-y auto|yes|no, --mirror-z auto|yes|no\n"
        "                     force or suppress mirroring (default: detect)\n"
        "  --json             print the per-file summary as JSON lines\n"
        "  -h, --help         this text\n",
        f);
}

typedef struct progress_ud {
  rw_progress bar;
} progress_ud;

static void on_progress(void *ud, uint64_t done, uint64_t total) {
  progress_ud *p = ud;
  rw_progress_update(&p->bar, (double)done, (double)total);
}

static int parse_mirror(const char *s, rw_mirror *m) {
  if (!strcmp(s, "auto")) *m = RW_MIRROR_AUTO;
  else if (!strcmp(s, "yes")) *m = RW_MIRROR_YES;
  else if (!strcmp(s, "no")) *m = RW_MIRROR_NO;
  else return -1;
  return 0;
}

static void copy_name(char *dst, size_t cap, const char *src) {
  snprintf(dst, cap, "%s", src);
}

int rw_cmd_import(int argc, char **argv) {
  const char *cmd = "import";
  const char *db = NULL, *layout = NULL;
  double mgt_per_year = NAN;
  int json = 0;
  rw_pipeline_opts po;
  rw_pipeline_opts_init(&po);
  enum { O_DB = 256, O_LAYOUT, O_MGT, O_MODE, O_TYPE, O_SIDE, O_LINE, O_TRACK,
         O_KM, O_DATE, O_CAMP, O_MY, O_MZ, O_JSON, O_RESAMPLE };
  static const struct option lo[] = {
      {"db", required_argument, 0, O_DB},        {"layout", required_argument, 0, O_LAYOUT},
      {"mgt-per-year", required_argument, 0, O_MGT}, {"mode", required_argument, 0, O_MODE},
      {"rail-type", required_argument, 0, O_TYPE}, {"side", required_argument, 0, O_SIDE},
      {"line", required_argument, 0, O_LINE},    {"track", required_argument, 0, O_TRACK},
      {"km", required_argument, 0, O_KM},        {"date", required_argument, 0, O_DATE},
      {"campaign", required_argument, 0, O_CAMP}, {"mirror-y", required_argument, 0, O_MY},
      {"mirror-z", required_argument, 0, O_MZ},  {"json", no_argument, 0, O_JSON},
      {"resample", required_argument, 0, O_RESAMPLE},
      {"help", no_argument, 0, 'h'},             {0, 0, 0, 0}};
  int c;
  optind = 1;
  opterr = 0; /* our own message, with the command's name, on stderr */
  while ((c = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
    switch (c) {
    case 'h': usage(stdout); return RW_EXIT_OK;
    case O_DB: db = optarg; break;
    case O_LAYOUT: layout = optarg; break;
    case O_MGT:
      if (rw_cli_parse_double(cmd, "--mgt-per-year", optarg, &mgt_per_year)) return RW_EXIT_USAGE;
      break;
    case O_MODE:
      if (!strcmp(optarg, "unworn")) po.fit.mode = RW_FIT_UNWORN;
      else if (!strcmp(optarg, "ab")) po.fit.mode = RW_FIT_AB;
      else { rw_cli_errorf(cmd, "--mode: 'unworn' or 'ab', not '%s'", optarg); return RW_EXIT_USAGE; }
      break;
    case O_RESAMPLE:
      if (rw_cli_parse_double(cmd, "--resample", optarg, &po.fit.resample_mm)) return RW_EXIT_USAGE;
      if (!(po.fit.resample_mm > 0 && po.fit.resample_mm <= 10)) {
        rw_cli_errorf(cmd, "--resample: a cell size in (0, 10] mm, not '%s'", optarg);
        return RW_EXIT_USAGE;
      }
      break;
    case O_TYPE:
      po.import.type = rw_profile_type_parse(optarg);
      if (po.import.type == RW_PTYPE_UNKNOWN || rw_profile_type_is_wheel(po.import.type)) {
        rw_cli_errorf(cmd, "--rail-type: unknown rail type '%s' (60E1, 54E1, 60E2, 49E1)", optarg);
        return RW_EXIT_USAGE;
      }
      break;
    case O_SIDE:
      po.import.side = rw_side_parse(optarg);
      if (po.import.side == RW_SIDE_UNKNOWN) { rw_cli_errorf(cmd, "--side: 'left' or 'right', not '%s'", optarg); return RW_EXIT_USAGE; }
      break;
    case O_LINE: copy_name(po.import.line, sizeof po.import.line, optarg); break;
    case O_TRACK: copy_name(po.import.track, sizeof po.import.track, optarg); break;
    case O_KM:
      if (rw_cli_parse_double(cmd, "--km", optarg, &po.import.km)) return RW_EXIT_USAGE;
      break;
    case O_DATE: copy_name(po.import.date, sizeof po.import.date, optarg); break;
    case O_CAMP: copy_name(po.import.campaign, sizeof po.import.campaign, optarg); break;
    case O_MY:
    case O_MZ:
      if (parse_mirror(optarg, c == O_MY ? &po.import.mirror_y : &po.import.mirror_z)) {
        rw_cli_errorf(cmd, "%s: auto, yes or no, not '%s'", c == O_MY ? "--mirror-y" : "--mirror-z", optarg);
        return RW_EXIT_USAGE;
      }
      break;
    case O_JSON: json = 1; break;
    default:
      rw_cli_errorf(cmd, "%s: unknown option or missing value (try 'railwear %s --help')",
                    argv[optind - 1], cmd);
      return RW_EXIT_USAGE;
    }
  }
  if (!db) { rw_cli_errorf(cmd, "--db FILE is required (try --help)"); return RW_EXIT_USAGE; }
  if (optind >= argc && !layout) { rw_cli_errorf(cmd, "no input files (try --help)"); return RW_EXIT_USAGE; }

  rw_error err;
  rw_store *st = NULL;
  if (rw_store_open(db, 0, &st, &err) != RW_OK) return rw_cli_fail(cmd, &err);
  int rc = RW_EXIT_OK;
  if (layout) {
    rw_layout *l = NULL;
    size_t n = 0;
    const rw_layout_elem *el = NULL;
    rw_status ls = rw_layout_open(layout, &l, &err);
    if (ls == RW_OK) {
      el = rw_layout_elems(l, &n); /* sets n before it is passed on */
      ls = rw_store_put_layout(st, rw_layout_line(l)[0] ? rw_layout_line(l) : po.import.line,
                               rw_layout_track(l)[0] ? rw_layout_track(l) : po.import.track,
                               el, n, &err);
    }
    if (ls != RW_OK) {
      rw_layout_close(l);
      rw_store_close(st);
      return rw_cli_fail(cmd, &err);
    }
    if (!json) printf("%s: layout of %zu elements stored\n", layout, n);
    rw_layout_close(l);
  }
  progress_ud pu;
  rw_progress_init(&pu.bar, "importing");
  po.import.progress = on_progress;
  po.import.progress_ud = &pu;
  rw_pipeline *pl = NULL;
  if (rw_pipeline_open(st, &po, &pl, &err) != RW_OK) {
    rw_store_close(st);
    return rw_cli_fail(cmd, &err);
  }
  for (int i = optind; i < argc; i++) {
    rw_import_stats s;
    rw_status r = rw_pipeline_import(pl, argv[i], &s, &err);
    rw_progress_done(&pu.bar);
    if (r != RW_OK) {
      rw_cli_fail(cmd, &err);
      rw_cli_errorf(cmd, "%s: nothing of this file was stored", argv[i]);
      rc = RW_EXIT_FAIL;
      continue;
    }
    if (json) {
      printf("{\"file\":");
      rw_cli_json_str(stdout, argv[i]);
      printf(",\"campaign\":");
      rw_cli_json_str(stdout, s.campaign);
      printf(",\"already\":%s,\"profiles\":%ld,\"rails\":%ld,\"wheels\":%ld,"
             "\"fit_good\":%ld,\"fit_poor\":%ld,\"fit_failed\":%ld,\"fit_ab_fallback\":%ld,"
             "\"mirrored_y\":%ld,\"seconds\":%.3f,\"hash\":\"%s\"}\n",
             s.already ? "true" : "false", s.profiles, s.rails, s.wheels, s.fit_good,
             s.fit_poor, s.fit_failed, s.fit_fallback, s.mirrored_y, s.seconds, s.hash_hex);
    } else if (s.already) {
      printf("%s: already imported (same content), skipped\n", argv[i]);
    } else {
      printf("%s: campaign %s, %ld profiles (%ld rail, %ld wheel); fit good %ld, poor %ld, "
             "failed %ld%s; %.0f profiles/s\n",
             argv[i], s.campaign, s.profiles, s.rails, s.wheels, s.fit_good, s.fit_poor,
             s.fit_failed, s.fit_fallback ? " (some fitted in ab mode)" : "",
             s.seconds > 0 ? s.profiles / s.seconds : 0.0);
      if (s.mirrored_y)
        fprintf(stderr,
                "railwear import: %s: %ld rail profile(s) fitted only mirrored in y (gauge "
                "side on the other hand than the side and the MiniProf convention say); "
                "stored mirrored; --mirror-y yes|no fixes it for the file\n",
                argv[i], s.mirrored_y);
    }
    if (!isnan(mgt_per_year)) {
      /* the tonnage belongs to the file's track */
      rw_file_info fi;
      if (rw_import_file_info(argv[i], &po.import, &fi, &err) == RW_OK) {
        const char *ln = fi.line[0] ? fi.line : po.import.line;
        const char *tr = fi.track[0] ? fi.track : po.import.track;
        if (rw_store_set_track_tonnage(st, ln, tr, mgt_per_year, &err) != RW_OK) {
          rw_cli_fail(cmd, &err);
          rc = RW_EXIT_FAIL;
        }
      } else { /* the file was imported above, so this is rare: say so */
        rw_cli_fail(cmd, &err);
        rw_cli_errorf(cmd, "%s: --mgt-per-year not stored", argv[i]);
        rc = RW_EXIT_FAIL;
      }
    }
  }
  rw_pipeline_close(pl);
  rw_store_close(st);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    rw_cli_errorf(cmd, "cannot write to standard output");
    rc = RW_EXIT_FAIL;
  }
  return rc;
}
