#include "clamp/obb_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "common/error.h"

namespace clampsim::clamp {
namespace {

struct Extent {
  Eigen::Vector3d lo, hi;
};

Extent ExtentIn(const Eigen::Matrix3d& R_WB, const std::vector<Eigen::Vector3d>& points_W,
                std::size_t stride) {
  Extent e{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  const Eigen::Matrix3d R_BW = R_WB.transpose();
  for (std::size_t i = 0; i < points_W.size(); i += stride) {
    const Eigen::Vector3d p_B = R_BW * points_W[i];
    e.lo = e.lo.cwiseMin(p_B);
    e.hi = e.hi.cwiseMax(p_B);
  }
  return e;
}

// Volume with every side padded by `pad`, so flat point sets (one cluster on a plane) still
// prefer the rotation with the smallest area instead of tying at zero volume.
double PaddedVolume(const Extent& e, double pad) {
  const Eigen::Vector3d side = (e.hi - e.lo).array() + pad;
  return side.prod();
}

}  // namespace

double ObbVolume(const Obb& box) { return 8.0 * box.half.prod(); }

Obb FitObb(const std::vector<Eigen::Vector3d>& points_W) {
  if (points_W.empty()) throw Error("FitObb: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points_W) {
    if (!p.allFinite()) throw Error("FitObb: point is not finite");
    mean += p;
  }
  mean /= static_cast<double>(points_W.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points_W) covariance += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(0) = -R.col(0);
  R = Orthonormalized(R);

  // The search runs on at most ~2000 points; the final extents use all of them.
  const std::size_t stride = std::max<std::size_t>(1, points_W.size() / 2000);
  const Extent all = ExtentIn(Eigen::Matrix3d::Identity(), points_W, 1);
  const double pad = 1e-4 * std::max((all.hi - all.lo).norm(), 1e-9);
  double best = PaddedVolume(ExtentIn(R, points_W, stride), pad);
  // Also start from the world axes: PCA is poor on symmetric sets (a cube's covariance is
  // isotropic).
  const double world = PaddedVolume(ExtentIn(Eigen::Matrix3d::Identity(), points_W, stride), pad);
  if (world < best) {
    best = world;
    R.setIdentity();
  }
  for (double step = 0.4; step > 1e-3; step *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) {
          const Eigen::Matrix3d trial =
              R * Eigen::AngleAxisd(sign * step, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
          const double v = PaddedVolume(ExtentIn(trial, points_W, stride), pad);
          if (v < best * (1.0 - 1e-9)) {
            best = v;
            R = trial;
            improved = true;
          }
        }
    }
  }
  R = Orthonormalized(R);
  const Extent e = ExtentIn(R, points_W, 1);
  Obb box;
  box.R_WB = R;
  box.p_WBo = R * (0.5 * (e.lo + e.hi));
  box.half = 0.5 * (e.hi - e.lo);
  return box;
}

}  // namespace clampsim::clamp
