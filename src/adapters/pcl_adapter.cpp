/*
** Point Cloud Library behind a C interface (pcl_adapter.h).  This is the only
** file of railwear that includes PCL headers.
**
** Used:
**  - pcl::RadiusOutlierRemoval (PCL filters module): a point is an outlier
**    when fewer than m other points lie within radius r (Rusu and Cousins,
**    "3D is here: Point Cloud Library (PCL)", ICRA 2011; PCL documentation
**    "Removing outliers using a Conditional or RadiusOutlier removal").
**  - pcl::UniformSampling (PCL filters module): one point per voxel of a
**    given leaf, the one nearest the voxel centre (PCL documentation,
**    "Downsampling a PointCloud using a VoxelGrid filter" for the grid).
**  - pcl::IterativeClosestPoint (Besl and McKay, "A method for registration
**    of 3-D shapes", IEEE PAMI 14(2), 1992) with
**    pcl::registration::TransformationEstimation2D, which restricts the
**    per-iteration SVD estimate to a rotation about z plus an x-y shift, i.e.
**    a rigid motion of the profile plane.
** The profile plane (y, z) maps to PCL (x, y) with PCL z = 0.
*/
#include "adapters/pcl_adapter.h"

/* GCC 12 reports a false -Warray-bounds inside Eigen::umeyama (SSE loads of
** a 3-vector), instantiated by PCL's registration headers: not our code. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Icp = pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
using Te2d = pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>;

void fill(Cloud &c, const rw_pt2 *p, size_t n) {
  c.resize(n);
  for (size_t i = 0; i < n; i++) {
    c[i].x = static_cast<float>(p[i].y);
    c[i].y = static_cast<float>(p[i].z);
    c[i].z = 0.0f;
  }
  c.width = static_cast<std::uint32_t>(n);
  c.height = 1;
  c.is_dense = true;
}
}  // namespace

struct rw__pcl {
  Cloud::Ptr target{new Cloud};
  Cloud::Ptr src{new Cloud};
  Cloud::Ptr pts{new Cloud};
  Cloud out;
  Icp icp;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::RadiusOutlierRemoval<pcl::PointXYZ> ror{false};
  pcl::Indices kept;
};

#define RW_PCL_CATCH(where)                                                   \
  catch (const std::bad_alloc &) {                                           \
    return rw_seterr(err, RW_ENOMEM, "pcl adapter (%s): out of memory", where); \
  }                                                                          \
  catch (const std::exception &e) {                                          \
    return rw_seterr(err, RW_EINTERNAL, "pcl adapter (%s): %s", where, e.what()); \
  }                                                                          \
  catch (...) {                                                              \
    return rw_seterr(err, RW_EINTERNAL, "pcl adapter (%s): unknown exception", where); \
  }

extern "C" rw_status rw__pcl_open(const rw_pt2 *target, size_t n,
                                  rw__pcl **out, rw_error *err) {
  if (!out) return rw_seterr(err, RW_EINVAL, "rw__pcl_open: out is NULL");
  *out = nullptr;
  if (!target || n < 3)
    return rw_seterr(err, RW_EINVAL, "rw__pcl_open: target needs 3 points, got %zu", n);
  try {
    std::unique_ptr<rw__pcl> w(new rw__pcl);
    fill(*w->target, target, n);
    w->icp.setInputTarget(w->target);
    /* the target never changes: build its k-d tree once, not per align() */
    w->tree->setInputCloud(w->target);
    w->icp.setSearchMethodTarget(w->tree, true);
    w->icp.setTransformationEstimation(Te2d::Ptr(new Te2d));
    *out = w.release();
    return RW_OK;
  }
  RW_PCL_CATCH("open")
}

extern "C" void rw__pcl_close(rw__pcl *w) { delete w; }

extern "C" rw_status rw__pcl_radius_outliers(rw__pcl *w, const rw_pt2 *pts,
                                             size_t n, double radius_mm,
                                             int min_nb, unsigned char *keep,
                                             size_t *n_removed, rw_error *err) {
  if (!w || (!pts && n) || !keep)
    return rw_seterr(err, RW_EINVAL, "rw__pcl_radius_outliers: NULL argument");
  try {
    fill(*w->pts, pts, n);
    w->ror.setInputCloud(w->pts);
    w->ror.setRadiusSearch(radius_mm);
    w->ror.setMinNeighborsInRadius(min_nb);
    w->kept.clear();
    w->ror.filter(w->kept);
    for (size_t i = 0; i < n; i++) keep[i] = 0;
    for (auto idx : w->kept)
      if (idx >= 0 && static_cast<size_t>(idx) < n) keep[idx] = 1;
    if (n_removed) *n_removed = n - w->kept.size();
    return RW_OK;
  }
  RW_PCL_CATCH("radius outlier removal")
}

extern "C" rw_status rw__pcl_uniform_sample(rw__pcl *w, const rw_pt2 *pts,
                                            size_t n, double leaf_mm,
                                            unsigned char *keep, size_t *n_kept,
                                            rw_error *err) {
  if (!w || (!pts && n) || !keep)
    return rw_seterr(err, RW_EINVAL, "rw__pcl_uniform_sample: NULL argument");
  if (!(leaf_mm > 0))
    return rw_seterr(err, RW_EINVAL, "rw__pcl_uniform_sample: leaf %g mm", leaf_mm);
  try {
    fill(*w->pts, pts, n);
    pcl::UniformSampling<pcl::PointXYZ> us(true); /* true: report the removed */
    us.setInputCloud(w->pts);
    us.setRadiusSearch(leaf_mm);
    us.filter(w->out);
    for (size_t i = 0; i < n; i++) keep[i] = 1;
    size_t removed = 0;
    for (auto idx : *us.getRemovedIndices())
      if (idx >= 0 && static_cast<size_t>(idx) < n && keep[idx]) {
        keep[idx] = 0;
        removed++;
      }
    if (n_kept) *n_kept = n - removed;
    return RW_OK;
  }
  RW_PCL_CATCH("uniform sampling")
}

extern "C" rw_status rw__pcl_icp(rw__pcl *w, const rw_pt2 *src, size_t n,
                                 double max_corr_mm, int max_iter,
                                 rw_xform2 *xf, int *converged,
                                 double *fitness, rw_error *err) {
  if (!w || !src || !xf)
    return rw_seterr(err, RW_EINVAL, "rw__pcl_icp: NULL argument");
  if (n < 3) return rw_seterr(err, RW_EINVAL, "rw__pcl_icp: %zu points", n);
  try {
    fill(*w->src, src, n);
    Eigen::Matrix4f g = Eigen::Matrix4f::Identity();
    double c = std::cos(xf->theta_rad), s = std::sin(xf->theta_rad);
    g(0, 0) = static_cast<float>(c);
    g(0, 1) = static_cast<float>(-s);
    g(1, 0) = static_cast<float>(s);
    g(1, 1) = static_cast<float>(c);
    g(0, 3) = static_cast<float>(xf->ty_mm);
    g(1, 3) = static_cast<float>(xf->tz_mm);
    w->icp.setInputSource(w->src);
    /* a coarse start for the robust least squares: 1e-6 mm^2 changes end it */
    w->icp.setTransformationEpsilon(1e-6);
    w->icp.setEuclideanFitnessEpsilon(1e-6);
    bool ok = true;
    for (int stage = 0; stage < 2; stage++) {
      int it = max_iter > 0 ? max_iter : 30;
      w->icp.setMaximumIterations(stage == 0 ? it : (it + 1) / 2);
      w->icp.setMaxCorrespondenceDistance(stage == 0 ? max_corr_mm : 0.25 * max_corr_mm);
      w->icp.align(w->out, g);
      ok = w->icp.hasConverged();
      if (!ok) break;
      g = w->icp.getFinalTransformation();
    }
    if (converged) *converged = ok ? 1 : 0;
    if (fitness) *fitness = ok ? w->icp.getFitnessScore() : HUGE_VAL;
    if (ok) {
      xf->theta_rad = std::atan2(static_cast<double>(g(1, 0)), static_cast<double>(g(0, 0)));
      xf->ty_mm = g(0, 3);
      xf->tz_mm = g(1, 3);
    }
    return RW_OK;
  }
  RW_PCL_CATCH("icp")
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
