#pragma once
// Where the plant's links live in its Simbody system, and the conversions between Eigen's and
// Simbody's rigid transforms: for modules that place their own bodies beside the robot's or
// apply forces to its links (the scene, contact). Controllers see the RigidModel only.
#include <Simbody.h>

#include <Eigen/Geometry>

namespace clampsim::robot {

class Robot;

SimTK::Transform ToTransform(const Eigen::Isometry3d& X);
Eigen::Isometry3d ToIsometry(const SimTK::Transform& X);

// A link's body in the plant's system (Ground for links welded to the root) and the link frame
// L on it. Links attached by fixed joints share their parent's body.
struct LinkBody {
  SimTK::MobilizedBodyIndex body;
  SimTK::Transform X_BL;
};
// Throws std::out_of_range for a link index outside the description's links.
LinkBody GetLinkBody(const Robot& robot, int link);

}  // namespace clampsim::robot
