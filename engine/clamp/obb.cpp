#include "clamp/obb.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "common/error.h"

namespace clampsim::clamp {
namespace {

std::string Format(const double* v, int n) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < n; ++i) out << (i ? ", " : "") << v[i];
  return out.str();
}

}  // namespace

void CheckObb(const Obb& box, const std::string& context, double tolerance) {
  if (!box.p_WBo.allFinite()) {
    throw Error(context + ": field 'center' must hold finite numbers (got " +
                Format(box.p_WBo.data(), 3) + ")");
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(box.half(i)) && box.half(i) >= 0)) {
      throw Error(context + ": field 'half' must hold finite numbers >= 0 m (got " +
                  Format(box.half.data(), 3) + ")");
    }
  }
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R = box.R_WB;
  if (!R.allFinite()) {
    throw Error(context + ": field 'rotation' must hold finite numbers (got " +
                Format(R.data(), 9) + ")");
  }
  const double error = (box.R_WB.transpose() * box.R_WB - Eigen::Matrix3d::Identity())
                           .cwiseAbs().maxCoeff();
  if (!(error <= tolerance) || box.R_WB.determinant() <= 0) {
    std::ostringstream out;
    out << context << ": field 'rotation' must be orthonormal with determinant +1 (max |R^T R - I| = "
        << error << ", tolerance " << tolerance << ", det = " << box.R_WB.determinant()
        << "; got " << Format(R.data(), 9) << ", row-major)";
    throw Error(out.str());
  }
}

Eigen::Matrix3d Orthonormalized(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

void CalcObbCorners(const Obb& box, Eigen::Vector3d corners_W[8]) {
  for (int k = 0; k < 8; ++k) {
    Eigen::Vector3d p_BoC_B;
    for (int i = 0; i < 3; ++i) p_BoC_B(i) = (k >> i & 1) ? box.half(i) : -box.half(i);
    corners_W[k] = box.p_WBo + box.R_WB * p_BoC_B;
  }
}

Obb TransformObb(const Eigen::Isometry3d& X_WM, const Obb& box_M) {
  Obb box_W;
  box_W.p_WBo = X_WM * box_M.p_WBo;
  box_W.R_WB = X_WM.linear() * box_M.R_WB;
  box_W.half = box_M.half;
  return box_W;
}

}  // namespace clampsim::clamp
