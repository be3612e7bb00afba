/*
** Internal C interface to the Point Cloud Library (src/adapters/
** pcl_adapter.cpp, the only file that includes PCL).  Plain C; every
** exception is caught in the .cpp and turned into an rw_status.
**
** 2-D profile points (y, z) are mapped to PCL points (x = y, y = z, z = 0).
*/
#ifndef RW_PCL_ADAPTER_H
#define RW_PCL_ADAPTER_H

#include <stddef.h>

#include "railwear/common.h"
#include "railwear/profile.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rw__pcl rw__pcl;

/* Create a workspace whose ICP target is target[0..n-1] (copied; the k-d
** tree of the target is built once here). */
rw_status rw__pcl_open(const rw_pt2 *target, size_t n, rw__pcl **out,
                       rw_error *err);
void rw__pcl_close(rw__pcl *w);

/* Radius outlier removal (pcl::RadiusOutlierRemoval): keep[i] = 1 when
** point i has at least min_nb other points within radius_mm, else 0.
** *n_removed gets the number of zeros. */
rw_status rw__pcl_radius_outliers(rw__pcl *w, const rw_pt2 *pts, size_t n,
                                  double radius_mm, int min_nb,
                                  unsigned char *keep, size_t *n_removed,
                                  rw_error *err);

/* Uniform sampling (pcl::UniformSampling): of the points in each cell of a
** grid of leaf_mm, the one nearest the cell centre is kept.  keep[i] = 1
** for the kept points (input order is untouched), else 0; *n_kept gets
** their number. */
rw_status rw__pcl_uniform_sample(rw__pcl *w, const rw_pt2 *pts, size_t n,
                                 double leaf_mm, unsigned char *keep,
                                 size_t *n_kept, rw_error *err);

/* Point-to-point ICP (pcl::IterativeClosestPoint with the 2-D SVD
** transformation estimate) of src[0..n-1] onto the target, starting from
** *xf (source -> target) and writing the result there.  Two stages: first
** with max_corr_mm as the correspondence cut-off and max_iter iterations,
** then with a quarter of the cut-off and half the iterations.
** *converged gets PCL's verdict, *fitness PCL's fitness score (mean squared
** correspondence distance, mm^2). */
rw_status rw__pcl_icp(rw__pcl *w, const rw_pt2 *src, size_t n,
                      double max_corr_mm, int max_iter, rw_xform2 *xf,
                      int *converged, double *fitness, rw_error *err);

#ifdef __cplusplus
}
#endif
#endif
