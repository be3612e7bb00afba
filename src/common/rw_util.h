/*
** railwear: small internal helpers shared by several modules (not part of
** the public API; names rw__).
*/
#ifndef RW_UTIL_H
#define RW_UTIL_H

#include <stddef.h>

/* k-th smallest (0-based) of v[0..n-1], n > 0, k < n; v is permuted.
** Hoare's FIND / quickselect ("Algorithm 65", CACM 4, 1961): expected O(n),
** no allocation. */
double rw__select_k(double *v, size_t n, size_t k);

/* s without leading and trailing white space: the trailing part is cut in
** place (NUL), the return value points into s. */
char *rw__trim(char *s);

/* Split s in place at every `sep` into at most max fields (the last one
** keeps any further separators), each trimmed; fld[] receives pointers into
** s.  Returns the number of fields (>= 1). */
int rw__split(char *s, char sep, char **fld, int max);

#endif
