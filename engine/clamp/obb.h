#pragma once
// Oriented bounding boxes (thesis Sec. 2.1.3): a centre, an orientation and half extents.
#include <string>

#include <Eigen/Geometry>

namespace clampsim::clamp {

// A box with its own frame B: origin Bo at the centre, axes along the edges. All lengths in m.
struct Obb {
  Eigen::Vector3d p_WBo = Eigen::Vector3d::Zero();  // centre, in the world frame W
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // box frame -> world (orthonormal)
  Eigen::Vector3d half = Eigen::Vector3d::Zero();   // half extents along B's axes, >= 0
};

// Throws clampsim::Error naming `context` and the field ('center', 'rotation', 'half') when
// the box is invalid: non-finite numbers, negative half extents, or a rotation that is not
// orthonormal with determinant +1 (each entry of R^T R - I within `tolerance`).
void CheckObb(const Obb& box, const std::string& context, double tolerance = 1e-6);

// The nearest exactly orthonormal rotation to an (almost) orthonormal R, so that the identities
// the distance formulas rely on (2.90-2.107) hold to round-off.
Eigen::Matrix3d Orthonormalized(const Eigen::Matrix3d& R);

// A box given in a frame M placed in W by X_WM (a tree node's box at its link's pose).
Obb TransformObb(const Eigen::Isometry3d& X_WM, const Obb& box_M);

// The eight corners in W, corner k = centre + sum_i (bit i of k ? +1 : -1) half_i axis_i.
void CalcObbCorners(const Obb& box, Eigen::Vector3d corners_W[8]);

}  // namespace clampsim::clamp
