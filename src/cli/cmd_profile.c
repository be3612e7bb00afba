/* railwear profile: one stored profile's fit and wear, and an SVG of it. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "railwear/fit.h"
#include "railwear/measure.h"
#include "railwear/nominal.h"
#include "railwear/store.h"

static void usage(FILE *f) {
  fputs("usage: railwear profile --db FILE --at KM --rail left|right [OPTIONS]\n"
        "\n"
        "Show the stored profile nearest to KM (within 1 m): its fit (transform, RMS,\n"
        "inliers, quality) and wear figures (W1, W2, W3, worn and gained areas), and\n"
        "write an SVG of the measured profile against its nominal with the worn area\n"
        "shaded, the A and B points and the 5- and 70-degree lines drawn.\n"
        "\n"
        "options:\n"
        "  --db FILE        database\n"
        "  --at KM          chainage, km (2.501 = 2 km 501 m)\n"
        "  --rail SIDE      left or right\n"
        "  --line L         line id (when the database holds several lines)\n"
        "  --track T        track id (default: the only track of the database)\n"
        "  --campaign C     campaign (default: the latest with a profile there)\n"
        "  --svg FILE       SVG output (default: profile-KM-SIDE.svg; '-' for none)\n"
        "  --json           print the figures as JSON\n"
        "  -h, --help       this text\n",
        f);
}

/* ---- SVG drawing ---------------------------------------------------------- */

typedef struct view {
  double y0, z1, scale; /* top-left corner in mm, px per mm */
  double w, h;
} view;

static double px(const view *v, double y) { return (y - v->y0) * v->scale + 60; }
static double pz(const view *v, double z) { return (v->z1 - z) * v->scale + 40; }

static void poly_path(FILE *f, const view *v, const rw_pt2 *p, size_t n, int close) {
  for (size_t i = 0; i < n; i++)
    fprintf(f, "%c%.2f %.2f", i ? 'L' : 'M', px(v, p[i].y), pz(v, p[i].z));
  if (close) fputc('Z', f);
}

static void line_mm(FILE *f, const view *v, rw_pt2 a, rw_pt2 b, const char *style) {
  fprintf(f, "<line x1='%.2f' y1='%.2f' x2='%.2f' y2='%.2f' style='%s'/>\n", px(v, a.y),
          pz(v, a.z), px(v, b.y), pz(v, b.z), style);
}

static void label(FILE *f, const view *v, rw_pt2 a, double dx, double dy, const char *txt,
                  const char *anchor) {
  fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='%s'>%s</text>\n", px(v, a.y) + dx,
          pz(v, a.z) + dy, anchor, txt);
}

/* A normal line through nominal point s: from depth_in inside to out mm
** outside. */
static void normal_line(FILE *f, const view *v, const rw_nominal *nom, double s, double in,
                        double out, const char *style, rw_pt2 *inner, rw_pt2 *outer) {
  rw_pt2 p, n;
  rw_nominal_eval(nom, s, &p, NULL, &n, NULL);
  rw_pt2 a = {p.y - in * n.y, p.z - in * n.z}, b = {p.y + out * n.y, p.z + out * n.z};
  if (style) line_mm(f, v, a, b, style);
  if (inner) *inner = a;
  if (outer) *outer = b;
}

/* al[0..n-1]: the kept points (aligned), ol[0..no-1] the outliers the
** fitter removed, drawn as marks and left out of the line and the shading. */
static int write_svg(const char *path, const rw_nominal *nom, const rw_wear *wh,
                     const rw_pt2 *al, size_t n, const rw_pt2 *ol, size_t no,
                     const rw_stored_profile *sp) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  const rw_profile *np = rw_nominal_profile(nom);
  view v = {-45, 8, 9.0, 0, 0};
  v.w = 90 * v.scale + 200;
  v.h = 40 * v.scale + 130;
  double zmin = -32;
  fprintf(f,
          "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' "
          "font-family='sans-serif' font-size='13'>\n"
          "<rect width='100%%' height='100%%' fill='white'/>\n",
          v.w, v.h);
  fprintf(f, "<text x='60' y='22' font-size='15'>%s %s km %.3f %s rail, campaign %s (%s), nominal %s</text>\n",
          sp->line, sp->track, sp->km, rw_store_side_name(sp->rail), sp->campaign, sp->date,
          sp->type);
  /* the region between the 70-degree normals, used as a clip */
  double sf70, sg70, sf5, sg5, s45, sc;
  rw_pt2 pf70, pg70, p45, pf5, pg5, pc;
  rw_wear_point(wh, RW_NP_FIELD70, &pf70, &sf70);
  rw_wear_point(wh, RW_NP_SLOPE70, &pg70, &sg70);
  rw_wear_point(wh, RW_NP_SLOPE45, &p45, &s45);
  rw_wear_point(wh, RW_NP_CROWN, &pc, &sc);
  rw_nominal_point(nom, RW_NP_SLOPE5, &pg5, &sg5, NULL);
  rw_nominal_point(nom, RW_NP_FIELD5, &pf5, &sf5, NULL);
  rw_pt2 fi, fo, gi, go;
  normal_line(f, &v, nom, sf70, 22, 8, NULL, &fi, &fo);
  normal_line(f, &v, nom, sg70, 22, 8, NULL, &gi, &go);
  fprintf(f, "<defs><clipPath id='band'><path d='M%.2f %.2f L%.2f %.2f L%.2f %.2f L%.2f %.2f "
             "L%.2f %.2f Z'/></clipPath>\n",
          px(&v, fo.y), pz(&v, fo.z), px(&v, fi.y), pz(&v, fi.z), px(&v, gi.y), pz(&v, gi.z),
          px(&v, go.y), pz(&v, go.z), px(&v, 0), pz(&v, 10));
  /* nominal and measured closed along their ends */
  fprintf(f, "<clipPath id='nom'><path d='");
  poly_path(f, &v, rw_profile_points(np), rw_profile_count(np), 1);
  fprintf(f, "'/></clipPath><clipPath id='meas'><path d='");
  poly_path(f, &v, al, n, 1);
  fprintf(f, "'/></clipPath><clipPath id='plot'><rect x='%.2f' y='%.2f' width='%.2f' "
             "height='%.2f'/></clipPath></defs>\n",
          px(&v, -45), pz(&v, 8), px(&v, 45) - px(&v, -45), pz(&v, zmin) - pz(&v, 8));
  /* symmetric difference (evenodd) clipped to the band, then to each side */
  for (int k = 0; k < 2; k++) {
    fprintf(f, "<g clip-path='url(#band)'><g clip-path='url(#%s)'><path fill-rule='evenodd' "
               "fill='%s' d='",
            k ? "meas" : "nom", k ? "#4a90d9" : "#e8553e");
    poly_path(f, &v, rw_profile_points(np), rw_profile_count(np), 1);
    poly_path(f, &v, al, n, 1);
    fprintf(f, "'/></g></g>\n");
  }
  /* axes: mm grid */
  for (int y = -40; y <= 40; y += 10) {
    rw_pt2 a = {y, zmin}, b = {y, 8};
    line_mm(f, &v, a, b, "stroke:#ddd;stroke-width:1");
    char t[16];
    snprintf(t, sizeof t, "%d", y);
    label(f, &v, a, 0, 16, t, "middle");
  }
  for (int z = -30; z <= 5; z += 5) {
    rw_pt2 a = {-45, z}, b = {45, z};
    line_mm(f, &v, a, b, "stroke:#ddd;stroke-width:1");
    char t[16];
    snprintf(t, sizeof t, "%d", z);
    label(f, &v, a, -6, 4, t, "end");
  }
  label(f, &v, (rw_pt2){0, zmin}, 0, 34, "y, mm (gauge side &#8594;)", "middle");
  fprintf(f, "<text x='18' y='%.1f' transform='rotate(-90 18 %.1f)' text-anchor='middle'>z, mm</text>\n",
          pz(&v, -12), pz(&v, -12));
  /* centre line and bounding normals */
  line_mm(f, &v, (rw_pt2){0, 6}, (rw_pt2){0, -25}, "stroke:#666;stroke-dasharray:2 3");
  normal_line(f, &v, nom, sf70, 22, 8, "stroke:#7a3;stroke-width:1.5;stroke-dasharray:6 3", NULL, NULL);
  normal_line(f, &v, nom, sg70, 22, 8, "stroke:#7a3;stroke-width:1.5;stroke-dasharray:6 3", NULL, NULL);
  normal_line(f, &v, nom, sf5, 10, 6, "stroke:#a63;stroke-width:1.5;stroke-dasharray:6 3", NULL, NULL);
  normal_line(f, &v, nom, sg5, 10, 6, "stroke:#a63;stroke-width:1.5;stroke-dasharray:6 3", NULL, NULL);
  label(f, &v, go, 4, 0, "70&#176;", "start");
  label(f, &v, fo, -4, 0, "70&#176;", "end");
  label(f, &v, (rw_pt2){pg5.y, pg5.z + 6}, 4, 0, "5&#176;", "start");
  label(f, &v, (rw_pt2){pf5.y, pf5.z + 6}, -4, 0, "5&#176;", "end");
  /* curves */
  fprintf(f, "<g clip-path='url(#plot)'><path fill='none' stroke='black' stroke-width='1.6' d='");
  poly_path(f, &v, rw_profile_points(np), rw_profile_count(np), 0);
  fprintf(f, "'/>\n<path fill='none' stroke='#1f5fbf' stroke-width='1.2' d='");
  poly_path(f, &v, al, n, 0);
  fprintf(f, "'/></g>\n");
  /* A: highest measured point; B: measured gauge face 14 mm below A */
  size_t ia = 0;
  for (size_t i = 1; i < n; i++)
    if (al[i].z > al[ia].z) ia = i;
  rw_pt2 A = al[ia], B = {NAN, NAN};
  for (size_t i = ia; i + 1 < n; i++) {
    double zb = A.z - 14.0;
    if ((al[i].z - zb) * (al[i + 1].z - zb) <= 0 && al[i].z != al[i + 1].z) {
      double u = (zb - al[i].z) / (al[i + 1].z - al[i].z);
      B = (rw_pt2){al[i].y + u * (al[i + 1].y - al[i].y), zb};
      break;
    }
  }
  for (size_t i = 0; i < no; i++) /* outliers, where they fall in the view */
    if (ol[i].y > -45 && ol[i].y < 45 && ol[i].z > zmin && ol[i].z < 8)
      fprintf(f, "<circle cx='%.2f' cy='%.2f' r='2.5' fill='none' stroke='#c0392b'/>\n",
              px(&v, ol[i].y), pz(&v, ol[i].z));
  fprintf(f, "<circle cx='%.2f' cy='%.2f' r='4' fill='#222'/>\n", px(&v, A.y), pz(&v, A.z));
  label(f, &v, A, 6, -8, "A", "start");
  if (isfinite(B.y)) {
    fprintf(f, "<circle cx='%.2f' cy='%.2f' r='4' fill='#222'/>\n", px(&v, B.y), pz(&v, B.z));
    label(f, &v, B, 8, 4, "B", "start");
  }
  /* legend */
  double lx = 60, ly = v.h - 16;
  fprintf(f,
          "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='black' stroke-width='1.6'/>"
          "<text x='%.0f' y='%.0f'>nominal</text>\n"
          "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='#1f5fbf' stroke-width='1.2'/>"
          "<text x='%.0f' y='%.0f'>measured (aligned)</text>\n"
          "<rect x='%.0f' y='%.0f' width='14' height='10' fill='#e8553e'/><text x='%.0f' y='%.0f'>worn area %.1f mm&#178;</text>\n"
          "<rect x='%.0f' y='%.0f' width='14' height='10' fill='#4a90d9'/><text x='%.0f' y='%.0f'>material gain %.1f mm&#178;</text>\n",
          lx, ly, lx + 24, ly, lx + 30, ly + 4, lx + 110, ly, lx + 134, ly, lx + 140, ly + 4,
          lx + 290, ly - 6, lx + 310, ly + 4, sp->has_wear ? sp->wear.area_total_mm2 : NAN,
          lx + 470, ly - 6, lx + 490, ly + 4, sp->has_wear ? sp->wear.gain_total_mm2 : NAN);
  fprintf(f,
          "<circle cx='%.0f' cy='%.0f' r='2.5' fill='none' stroke='#c0392b'/>"
          "<text x='%.0f' y='%.0f'>outliers, not used (%zu)</text>\n",
          lx + 657, ly - 1, lx + 666, ly + 4, no);
  fprintf(f, "</svg>\n");
  return fclose(f) == 0 ? 0 : -1;
}

/* ---- the command ---------------------------------------------------------- */

static void json_num(const char *k, double v, int comma) {
  if (isfinite(v))
    printf("\"%s\":%.6g%s", k, v, comma ? "," : "");
  else
    printf("\"%s\":null%s", k, comma ? "," : "");
}

int rw_cmd_profile(int argc, char **argv) {
  const char *cmd = "profile";
  const char *db = NULL, *line = NULL, *track = NULL, *campaign = NULL, *svg = NULL;
  double km = NAN;
  rw_side rail = RW_SIDE_UNKNOWN;
  int json = 0;
  enum { O_DB = 256, O_AT, O_RAIL, O_LINE, O_TRACK, O_CAMP, O_SVG, O_JSON };
  static const struct option lo[] = {
      {"db", required_argument, 0, O_DB},     {"at", required_argument, 0, O_AT},
      {"rail", required_argument, 0, O_RAIL}, {"line", required_argument, 0, O_LINE},
      {"track", required_argument, 0, O_TRACK}, {"campaign", required_argument, 0, O_CAMP},
      {"svg", required_argument, 0, O_SVG},   {"json", no_argument, 0, O_JSON},
      {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
  int c;
  optind = 1;
  opterr = 0; /* our own message, with the command's name, on stderr */
  while ((c = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
    switch (c) {
    case 'h': usage(stdout); return RW_EXIT_OK;
    case O_DB: db = optarg; break;
    case O_AT:
      if (rw_cli_parse_double(cmd, "--at", optarg, &km)) return RW_EXIT_USAGE;
      break;
    case O_RAIL:
      rail = rw_side_parse(optarg);
      if (rail == RW_SIDE_UNKNOWN) { rw_cli_errorf(cmd, "--rail: 'left' or 'right', not '%s'", optarg); return RW_EXIT_USAGE; }
      break;
    case O_LINE: line = optarg; break;
    case O_TRACK: track = optarg; break;
    case O_CAMP: campaign = optarg; break;
    case O_SVG: svg = optarg; break;
    case O_JSON: json = 1; break;
    default:
      rw_cli_errorf(cmd, "%s: unknown option or missing value (try 'railwear %s --help')",
                    argv[optind - 1], cmd);
      return RW_EXIT_USAGE;
    }
  }
  if (!db || isnan(km) || rail == RW_SIDE_UNKNOWN) {
    rw_cli_errorf(cmd, "--db, --at and --rail are required (try --help)");
    return RW_EXIT_USAGE;
  }
  rw_error err;
  rw_store *st = NULL;
  if (rw_store_open(db, RW_STORE_READONLY | RW_STORE_NOCREATE, &st, &err) != RW_OK)
    return rw_cli_fail(cmd, &err);
  int rc = RW_EXIT_FAIL;
  rw_stored_profile sp;
  rw_pt2 *pts = NULL, *al = NULL, *ol = NULL;
  rw_fitter *fit = NULL;
  rw_nominal *nom = NULL;
  rw_wear *wh = NULL;
  if (rw_store_get_profile(st, line, track, rail, km, campaign, &sp, &err) != RW_OK) {
    rw_cli_fail(cmd, &err);
    goto done;
  }
  size_t n = 0;
  pts = malloc((sp.n ? sp.n : 1) * sizeof *pts);
  al = malloc((sp.n ? sp.n : 1) * sizeof *al);
  if (!pts || !al) { /* err is not set by malloc */
    rw_cli_errorf(cmd, "out of memory for %zu points", sp.n);
    goto done;
  }
  if (rw_store_get_points(st, sp.id, pts, sp.n, &n, &err) != RW_OK) {
    rw_cli_fail(cmd, &err);
    goto done;
  }
  if (n > sp.n) n = sp.n; /* only sp.n were written */
  rw_profile_type t = rw_profile_type_parse(sp.type);
  if (sp.kind != RW_KIND_RAIL || t == RW_PTYPE_UNKNOWN || !sp.has_fit) {
    rw_cli_errorf(cmd, "profile at km %.4f is not a fitted rail profile", sp.km);
    goto done;
  }
  rw_xform2 xf = {sp.fit.theta_rad, sp.fit.ty_mm, sp.fit.tz_mm};
  if (rw_nominal_open(t, 0, &nom, &err) != RW_OK || rw_wear_open(nom, NULL, &wh, &err) != RW_OK) {
    rw_cli_fail(cmd, &err);
    goto done;
  }
  /* the fitter's outlier verdicts (deterministic, the import's defaults);
  ** the stored transform is kept: kept points to al[0..nk), outliers to
  ** ol[0..no) */
  rw_fit_opts fo;
  rw_fit_opts_init(&fo);
  fo.mode = sp.fit.mode == RW_FIT_AB ? RW_FIT_AB : RW_FIT_UNWORN;
  rw_fit_result fr;
  ol = malloc((n ? n : 1) * sizeof *ol);
  if (!ol) {
    rw_cli_errorf(cmd, "out of memory for %zu points", n);
    goto done;
  }
  if (rw_fitter_open(nom, &fo, &fit, &err) != RW_OK ||
      rw_fit_profile(fit, pts, n, &fr, NULL, 0, &err) != RW_OK) {
    rw_cli_fail(cmd, &err);
    goto done;
  }
  size_t nk = 0, no = 0;
  for (size_t i = 0; i < n; i++) {
    rw_pt2 q = rw_xform2_apply(xf, pts[i]);
    if (fr.flags && (fr.flags[i] & RW_FITPT_OUTLIER))
      ol[no++] = q;
    else
      al[nk++] = q;
  }
  char defsvg[128];
  snprintf(defsvg, sizeof defsvg, "profile-%.3f-%s.svg", sp.km, rw_store_side_name(rail));
  if (!svg) svg = defsvg;
  int wrote = 0;
  if (strcmp(svg, "-")) {
    if (write_svg(svg, nom, wh, al, nk, ol, no, &sp)) {
      rw_cli_errorf(cmd, "%s: cannot write the SVG", svg);
      goto done;
    }
    wrote = 1;
  }
  const rw_stored_wear *w = &sp.wear;
  if (json) {
    printf("{\"line\":");
    rw_cli_json_str(stdout, sp.line);
    printf(",\"track\":");
    rw_cli_json_str(stdout, sp.track);
    printf(",\"campaign\":");
    rw_cli_json_str(stdout, sp.campaign);
    printf(",\"date\":\"%s\",\"km\":%.4f,\"rail\":\"%s\",\"type\":\"%s\",\"points\":%zu,",
           sp.date, sp.km, rw_store_side_name(rail), sp.type, n);
    printf("\"fit\":{\"mode\":\"%s\",\"quality\":\"%s\",\"reason\":", sp.fit.mode == RW_FIT_AB ? "ab" : "unworn",
           rw_fit_quality_name((rw_fit_quality)sp.fit.quality));
    if (sp.fit.reason)
      rw_cli_json_str(stdout, rw_fit_reason_name((rw_fit_reason)sp.fit.reason));
    else
      fputs("null", stdout);
    putchar(',');
    json_num("theta_rad", sp.fit.theta_rad, 1);
    json_num("ty_mm", sp.fit.ty_mm, 1);
    json_num("tz_mm", sp.fit.tz_mm, 1);
    json_num("rms_mm", sp.fit.rms_mm, 1);
    printf("\"inliers\":%lld,\"used\":%lld,\"outliers\":%zu}", (long long)sp.fit.inliers,
           (long long)sp.fit.n_used, no);
    if (sp.has_wear) {
      printf(",\"wear\":{");
      json_num("w1_mm", w->w1_mm, 1);
      json_num("w2_mm", w->w2_mm, 1);
      json_num("w3_mm", w->w3_mm, 1);
      json_num("area_gauge_mm2", w->area_gauge_mm2, 1);
      json_num("area_field_mm2", w->area_field_mm2, 1);
      json_num("area_total_mm2", w->area_total_mm2, 1);
      json_num("gain_gauge_mm2", w->gain_gauge_mm2, 1);
      json_num("gain_field_mm2", w->gain_field_mm2, 1);
      json_num("gain_total_mm2", w->gain_total_mm2, 1);
      printf("\"flags\":%lld}", (long long)w->flags);
    }
    if (wrote) {
      printf(",\"svg\":");
      rw_cli_json_str(stdout, svg);
    }
    printf("}\n");
  } else {
    printf("%s track %s, %s rail, km %.4f, campaign %s (%s), nominal %s, %zu points\n", sp.line,
           sp.track, rw_store_side_name(rail), sp.km, sp.campaign, sp.date, sp.type, n);
    char why[96] = "";
    if (sp.fit.reason)
      snprintf(why, sizeof why, " (%s)", rw_fit_reason_name((rw_fit_reason)sp.fit.reason));
    printf("fit      mode %s, quality %s%s, rotation %.3f mrad, shift %.3f / %.3f mm, "
           "RMS %.3f mm, %lld inliers of %lld, %zu outliers\n",
           sp.fit.mode == RW_FIT_AB ? "ab" : "unworn",
           rw_fit_quality_name((rw_fit_quality)sp.fit.quality), why, 1e3 * sp.fit.theta_rad,
           sp.fit.ty_mm, sp.fit.tz_mm, sp.fit.rms_mm, (long long)sp.fit.inliers,
           (long long)sp.fit.n_used, no);
    if (sp.has_wear) {
      printf("wear     W1 %.2f mm   W2 %.2f mm   W3 %.2f mm\n", w->w1_mm, w->w2_mm, w->w3_mm);
      printf("area     worn gauge %.1f + field %.1f = %.1f mm2;  gain %.1f mm2\n",
             w->area_gauge_mm2, w->area_field_mm2, w->area_total_mm2, w->gain_total_mm2);
    } else {
      printf("wear     not computed (fit failed)\n");
    }
    if (wrote) printf("svg      %s\n", svg);
  }
  rc = RW_EXIT_OK;
done:
  rw_fitter_close(fit);
  free(ol);
  free(pts);
  free(al);
  rw_wear_close(wh);
  rw_nominal_close(nom);
  rw_store_close(st);
  return rc;
}
