/* railwear: status codes and error messages (include/railwear/common.h). */
#include <ctype.h>
#include "railwear/common.h"
#include "rw_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#ifndef RW_VERSION
#define RW_VERSION "0.0.0"
#endif

const char *rw_strstatus(rw_status s) {
  switch (s) {
  case RW_OK: return "ok";
  case RW_EINVAL: return "invalid argument";
  case RW_ENOMEM: return "out of memory";
  case RW_EIO: return "input/output error";
  case RW_EPARSE: return "parse error";
  case RW_ERANGE: return "value out of range";
  case RW_ENOTFOUND: return "not found";
  case RW_EDUP: return "duplicate record";
  case RW_ENOCONV: return "no convergence";
  case RW_EDB: return "database error";
  case RW_EUNSUP: return "unsupported";
  case RW_EINTERNAL: return "internal error";
  }
  return "unknown status";
}

rw_status rw_seterr(rw_error *err, rw_status code, const char *fmt, ...) {
  if (err) {
    va_list ap;
    err->code = code;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return code;
}

void rw_clearerr(rw_error *err) {
  if (err) {
    err->code = RW_OK;
    err->msg[0] = '\0';
  }
}

const char *rw_version(void) { return RW_VERSION; }

/* ---- internal helpers (src/common/rw_util.h) ---------------------------- */

double rw__select_k(double *v, size_t n, size_t k) {
  size_t lo = 0, hi = n - 1;
  while (lo < hi) {
    double piv = v[lo + (hi - lo) / 2];
    size_t i = lo, j = hi;
    while (i <= j) {
      while (v[i] < piv) i++;
      while (v[j] > piv) j--;
      if (i <= j) {
        double t = v[i];
        v[i] = v[j];
        v[j] = t;
        i++;
        if (j == 0) break;
        j--;
      }
    }
    if (k <= j)
      hi = j;
    else if (k >= i)
      lo = i;
    else
      break;
  }
  return v[k];
}

char *rw__trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

int rw__split(char *s, char sep, char **fld, int max) {
  int nf = 0;
  char *p = s;
  while (nf < max) {
    fld[nf++] = p;
    char *c = strchr(p, sep);
    if (!c || nf == max) break;
    *c = '\0';
    p = c + 1;
  }
  for (int i = 0; i < nf; i++) fld[i] = rw__trim(fld[i]);
  return nf;
}
