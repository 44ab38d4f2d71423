// The exact minimum distance through FCL (kept in its own file: FCL's headers are heavy).
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "clamp/obb_distance.h"

namespace clampsim::clamp {
namespace {

fcl::Transform3d ToFcl(const Obb& box) {
  fcl::Transform3d X_WB = fcl::Transform3d::Identity();
  X_WB.linear() = box.R_WB;
  X_WB.translation() = box.p_WBo;
  return X_WB;
}

}  // namespace

double CalcObbMinDistanceFcl(const Obb& a, const Obb& b) {
  const fcl::Boxd box_a(2 * a.half), box_b(2 * b.half);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;  // GST_INDEP overestimates box distances
  fcl::DistanceResultd result;
  fcl::distance(&box_a, ToFcl(a), &box_b, ToFcl(b), request, result);
  return result.min_distance;
}

ObbDistance CalcObbDistanceExact(const Obb& a, const Obb& b) {
  const fcl::Boxd box_a(2 * a.half), box_b(2 * b.half);
  const fcl::Transform3d X_WA = ToFcl(a), X_WB = ToFcl(b);
  ObbDistance result;
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  fcl::collide(&box_a, X_WA, &box_b, X_WB, collision_request, collision_result);
  result.overlap = collision_result.isCollision();
  if (!result.overlap) {
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd distance_result;
    fcl::distance(&box_a, X_WA, &box_b, X_WB, request, distance_result);
    result.d_min = std::max(0.0, distance_result.min_distance);
  }
  result.d_max = CalcObbMaxDistanceExact(a, b);
  return result;
}

}  // namespace clampsim::clamp
