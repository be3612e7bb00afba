/* railwear nominal: print a nominal rail or wheel profile and its named
** points (src/nominal, doc/nominal.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "railwear/nominal.h"

static const char *const np_names[RW_NP_COUNT] = {
    "crown", "gauge", "slope5", "slope45", "slope70",
    "field5", "field70", "centre", "tape", "flange_tip"};

static const char *const seg_kinds[3] = {"line", "arc", "poly"};

static void usage(FILE *f) {
  fprintf(f,
          "usage: railwear nominal TYPE [--ds MM] [--json|--csv] [--points] [--segments]\n"
          "\n"
          "Print a nominal profile generated from its geometric definition\n"
          "(EN 13674-1 rails, EN 13715 S1002 wheel) and its named points.\n"
          "TYPE is 60E1 (UIC60), 54E1 (UIC54), 60E2, 49E1 or S1002.\n"
          "Frames: rails gauge side +y, z up, origin on the crown, uncanted;\n"
          "wheels y towards the flange, z up, origin on the rolling circle.\n"
          "\n"
          "options:\n"
          "  --ds MM      sampling step along the arc length (default 0.05)\n"
          "  --points     print the sampled polyline (CSV y_mm,z_mm, or in --json)\n"
          "  --segments   print the exact line/arc/polynomial chain\n"
          "  --json       JSON output\n"
          "  --csv        CSV output\n"
          "  -h, --help   this help\n");
}

static void print_points_text(const rw_nominal *n) {
  printf("%s nominal profile, %.4f mm of arc length, %zu sampled points\n",
         rw_profile_type_name(rw_nominal_type(n)), rw_nominal_length_mm(n),
         rw_profile_count(rw_nominal_profile(n)));
  printf("%-11s %10s %10s %10s\n", "point", "y_mm", "z_mm", "s_mm");
  for (int w = 0; w < RW_NP_COUNT; w++) {
    rw_pt2 p;
    double s;
    if (rw_nominal_point(n, (rw_named_point)w, &p, &s, NULL) != RW_OK) continue;
    if (isnan(s))
      printf("%-11s %10.4f %10.4f %10s\n", np_names[w], p.y, p.z, "-");
    else
      printf("%-11s %10.4f %10.4f %10.4f\n", np_names[w], p.y, p.z, s);
  }
  if (!rw_profile_type_is_wheel(rw_nominal_type(n)))
    printf("head width 14 mm below the crown: %.4f mm\n",
           rw_nominal_head_width_mm(n, -14.0));
}

static void print_segments(const rw_nominal *n, int json, int csv) {
  size_t m = rw_nominal_segment_count(n);
  if (csv)
    printf("i,kind,side,label,s0_mm,len_mm,y0_mm,z0_mm,y1_mm,z1_mm,cy_mm,cz_mm,r_mm\n");
  else if (!json)
    printf("%3s %-4s %4s %-26s %9s %9s %20s %20s %20s %7s\n", "i", "kind", "side",
           "label", "s0_mm", "len_mm", "start (y, z)", "end (y, z)",
           "centre (y, z)", "R_mm");
  for (size_t i = 0; i < m; i++) {
    rw_nominal_segment s;
    rw_nominal_segment_get(n, i, &s, NULL);
    if (json) {
      printf("%s\n    {\"kind\": \"%s\", \"side\": %d, \"label\": ", i ? "," : "",
             seg_kinds[s.kind], s.side);
      rw_cli_json_str(stdout, s.label);
      printf(", \"s0_mm\": %.6f, \"len_mm\": %.6f, \"p0\": [%.6f, %.6f], "
             "\"p1\": [%.6f, %.6f]",
             s.s0_mm, s.len_mm, s.p0.y, s.p0.z, s.p1.y, s.p1.z);
      if (s.kind == RW_NSEG_ARC)
        printf(", \"centre\": [%.6f, %.6f], \"radius_mm\": %.6f", s.centre.y,
               s.centre.z, s.radius_mm);
      printf("}");
    } else if (csv) {
      printf("%zu,%s,%d,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", i,
             seg_kinds[s.kind], s.side, s.label, s.s0_mm, s.len_mm, s.p0.y, s.p0.z,
             s.p1.y, s.p1.z, s.centre.y, s.centre.z, s.radius_mm);
    } else {
      char a[32], b[32], c[32];
      snprintf(a, sizeof a, "(%.4f, %.4f)", s.p0.y, s.p0.z);
      snprintf(b, sizeof b, "(%.4f, %.4f)", s.p1.y, s.p1.z);
      if (s.kind == RW_NSEG_ARC)
        snprintf(c, sizeof c, "(%.4f, %.4f)", s.centre.y, s.centre.z);
      else
        snprintf(c, sizeof c, "-");
      printf("%3zu %-4s %4d %-26s %9.4f %9.4f %20s %20s %20s %7g\n", i,
             seg_kinds[s.kind], s.side, s.label, s.s0_mm, s.len_mm, a, b, c,
             s.radius_mm);
    }
  }
}

int rw_cmd_nominal(int argc, char **argv) {
  const char *cmd = "nominal";
  const char *tname = NULL;
  double ds = 0;
  int json = 0, csv = 0, points = 0, segments = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return RW_EXIT_OK;
    } else if (!strcmp(a, "--json")) {
      json = 1;
    } else if (!strcmp(a, "--csv")) {
      csv = 1;
    } else if (!strcmp(a, "--points")) {
      points = 1;
    } else if (!strcmp(a, "--segments")) {
      segments = 1;
    } else if (!strcmp(a, "--ds")) {
      if (i + 1 >= argc) {
        rw_cli_errorf(cmd, "--ds needs a value in mm");
        return RW_EXIT_USAGE;
      }
      if (rw_cli_parse_double(cmd, "--ds", argv[++i], &ds) != 0) return RW_EXIT_USAGE;
      if (!(ds >= 0.001 && ds <= 100)) {
        rw_cli_errorf(cmd, "--ds must lie in [0.001, 100] mm, got '%s'", argv[i]);
        return RW_EXIT_USAGE;
      }
    } else if (a[0] == '-' && a[1]) {
      rw_cli_errorf(cmd, "unknown option '%s' (try 'railwear nominal --help')", a);
      return RW_EXIT_USAGE;
    } else if (!tname) {
      tname = a;
    } else {
      rw_cli_errorf(cmd, "unexpected argument '%s'", a);
      return RW_EXIT_USAGE;
    }
  }
  if (!tname) {
    usage(stderr);
    return RW_EXIT_USAGE;
  }
  if (json && csv) {
    rw_cli_errorf(cmd, "--json and --csv exclude each other");
    return RW_EXIT_USAGE;
  }
  rw_profile_type t = rw_profile_type_parse(tname);
  if (t == RW_PTYPE_UNKNOWN) {
    rw_cli_errorf(cmd, "unknown profile type '%s' (60E1, 54E1, 60E2, 49E1, S1002)",
                  tname);
    return RW_EXIT_USAGE;
  }
  rw_nominal *n = NULL;
  rw_error err;
  if (rw_nominal_open(t, ds, &n, &err) != RW_OK) return rw_cli_fail(cmd, &err);

  const rw_profile *p = rw_nominal_profile(n);
  if (json) {
    printf("{\n  \"type\": ");
    rw_cli_json_str(stdout, rw_profile_type_name(t));
    printf(",\n  \"wheel\": %s,\n  \"length_mm\": %.6f,\n  \"points\": {",
           rw_profile_type_is_wheel(t) ? "true" : "false", rw_nominal_length_mm(n));
    int first = 1;
    for (int w = 0; w < RW_NP_COUNT; w++) {
      rw_pt2 q;
      double s;
      if (rw_nominal_point(n, (rw_named_point)w, &q, &s, NULL) != RW_OK) continue;
      printf("%s\n    \"%s\": {\"y_mm\": %.6f, \"z_mm\": %.6f", first ? "" : ",",
             np_names[w], q.y, q.z);
      if (!isnan(s)) printf(", \"s_mm\": %.6f", s);
      printf("}");
      first = 0;
    }
    printf("\n  }");
    if (!rw_profile_type_is_wheel(t))
      printf(",\n  \"head_width_14_mm\": %.6f", rw_nominal_head_width_mm(n, -14.0));
    if (segments) {
      printf(",\n  \"segments\": [");
      print_segments(n, 1, 0);
      printf("\n  ]");
    }
    if (points) {
      const rw_pt2 *q = rw_profile_points(p);
      size_t m = rw_profile_count(p);
      printf(",\n  \"polyline\": [");
      for (size_t i = 0; i < m; i++)
        printf("%s[%.6f, %.6f]", i ? (i % 4 ? ", " : ",\n    ") : "\n    ",
               q[i].y, q[i].z);
      printf("\n  ]");
    }
    printf("\n}\n");
  } else if (segments) {
    print_segments(n, 0, csv);
  } else if (points) {
    const rw_pt2 *q = rw_profile_points(p);
    size_t m = rw_profile_count(p);
    printf("y_mm,z_mm\n");
    for (size_t i = 0; i < m; i++) printf("%.6f,%.6f\n", q[i].y, q[i].z);
  } else if (csv) {
    printf("point,y_mm,z_mm,s_mm\n");
    for (int w = 0; w < RW_NP_COUNT; w++) {
      rw_pt2 q;
      double s;
      if (rw_nominal_point(n, (rw_named_point)w, &q, &s, NULL) != RW_OK) continue;
      if (isnan(s))
        printf("%s,%.6f,%.6f,\n", np_names[w], q.y, q.z);
      else
        printf("%s,%.6f,%.6f,%.6f\n", np_names[w], q.y, q.z, s);
    }
  } else {
    print_points_text(n);
  }
  rw_nominal_close(n);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    rw_cli_errorf(cmd, "error writing to standard output");
    return RW_EXIT_FAIL;
  }
  return RW_EXIT_OK;
}
