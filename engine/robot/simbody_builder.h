#pragma once
// Internal: builds the link tree of a RobotDescription into a Simbody matter subsystem. Shared
// by the plant (Robot) and the controllers' model (RigidModel). Links attached by fixed joints
// are merged into their parent body and kept as frames.
#include <vector>

#include <Simbody.h>

#include "robot/robot_description.h"
#include "robot/simbody_frames.h"

namespace clampsim::robot::internal {

struct LinkFrame {
  SimTK::MobilizedBodyIndex body;  // Ground for links welded to the root
  SimTK::Transform X_BL;           // link frame L in the body frame B
};

struct LinkTree {
  std::vector<SimTK::MobilizedBody> joint_bodies;  // one per movable joint, q order
  std::vector<LinkFrame> link_frames;              // one per link
};

LinkTree BuildLinkTree(const RobotDescription& robot, const Eigen::Isometry3d& X_WB,
                       SimTK::SimbodyMatterSubsystem* matter);

using robot::ToIsometry;
using robot::ToTransform;

}  // namespace clampsim::robot::internal
