/*
** bench_measure: CPU time of the rail wear figures (rw_wear_rail) for a
** 500-point 54E1 profile with crown and gauge-corner wear, noiseless (the
** exact point reading) and with 0.2 mm noise (the robust reading).
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "railwear/measure.h"
#include "railwear/nominal.h"

static double gauss(unsigned *seed) {
  double u = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0), v = (rand_r(seed) + 1.0) / (RAND_MAX + 2.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

static double run(rw_wear *w, const rw_pt2 *p, size_t n, int reps) {
  rw_rail_wear r;
  double best = 1e9;
  for (int k = 0; k < 5; k++) {
    clock_t t0 = clock();
    for (int i = 0; i < reps; i++) rw_wear_rail(w, p, n, &r, NULL);
    double per = (double)(clock() - t0) / CLOCKS_PER_SEC / reps;
    if (per < best) best = per;
  }
  return best;
}

int main(void) {
  rw_nominal *nom;
  rw_wear *w;
  if (rw_nominal_open(RW_PTYPE_54E1, 0, &nom, NULL) || rw_wear_open(nom, NULL, &w, NULL)) return 1;
  double sc, s45;
  rw_nominal_point(nom, RW_NP_CROWN, NULL, &sc, NULL);
  rw_wear_point(w, RW_NP_SLOPE45, NULL, &s45);
  enum { N = 500 };
  rw_pt2 clean[N], noisy[N];
  unsigned seed = 1;
  for (int i = 0; i < N; i++) {
    double s = sc - 50 + 0.2 * i, d = 0;
    double u = (s - s45) / 8.0, v = (s - sc) / 15.0;
    if (fabs(u) < 1) d += 3.0 * pow(cos(M_PI / 2 * u), 2);
    if (fabs(v) < 1) d += 1.0 * pow(cos(M_PI / 2 * v), 2);
    rw_pt2 p, nr;
    rw_nominal_eval(nom, s, &p, NULL, &nr, NULL);
    clean[i] = (rw_pt2){p.y - d * nr.y, p.z - d * nr.z};
    double e = 0.2 * gauss(&seed);
    noisy[i] = (rw_pt2){clean[i].y + e * nr.y, clean[i].z + e * nr.z};
  }
  printf("bench_measure: rw_wear_rail, 500-point 54E1 profile, min of 5 runs, CPU time\n");
  printf("  noiseless (point reading): %.1f us/profile\n", 1e6 * run(w, clean, N, 2000));
  printf("  noise 0.2 mm (robust reading): %.1f us/profile\n", 1e6 * run(w, noisy, N, 500));
  rw_wear_close(w);
  rw_nominal_close(nom);
  return 0;
}
