#include "robot/simbody_builder.h"

#include "common/error.h"

namespace clampsim::robot {

SimTK::Transform ToTransform(const Eigen::Isometry3d& X) {
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = X.linear()(r, c);
  const Eigen::Vector3d p = X.translation();
  // The bool overload trusts R to be orthonormal: it is, and re-orthonormalising would perturb
  // the kinematics at the 1e-16 level we compare against other libraries.
  return SimTK::Transform(SimTK::Rotation(R, true), SimTK::Vec3(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d ToIsometry(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = X.R()[r][c];
    out.translation()(r) = X.p()[r];
  }
  return out;
}

}  // namespace clampsim::robot

namespace clampsim::robot::internal {

LinkTree BuildLinkTree(const RobotDescription& robot, const Eigen::Isometry3d& X_WB,
                       SimTK::SimbodyMatterSubsystem* matter) {
  const int num_links = static_cast<int>(robot.links.size());
  // body_link[l]: the link that owns the Simbody body carrying link l (-1: Ground).
  std::vector<int> body_link(num_links, -1);
  std::vector<Eigen::Isometry3d> X_BL(num_links, X_WB);
  for (const JointDescription& j : robot.joints) {
    if (j.type == JointType::kFixed) {
      body_link[j.child_link] = body_link[j.parent_link];
      X_BL[j.child_link] = X_BL[j.parent_link] * j.X_PJ;
    } else {
      body_link[j.child_link] = j.child_link;
      X_BL[j.child_link] = Eigen::Isometry3d::Identity();
    }
  }

  // Accumulate each body's mass, first moment and inertia about its origin, in its frame.
  std::vector<double> mass(num_links, 0);
  std::vector<Eigen::Vector3d> first_moment(num_links, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> I_Bo(num_links, Eigen::Matrix3d::Zero());
  for (int l = 0; l < num_links; ++l) {
    const LinkDescription& link = robot.links[l];
    const int b = body_link[l];
    if (b < 0 || link.mass <= 0) continue;
    const Eigen::Matrix3d R_BL = X_BL[l].linear();
    const Eigen::Vector3d p_BoCm = X_BL[l] * link.p_LoLcm_L;
    const Eigen::Matrix3d I_Cm_B = R_BL * link.I_Lcm_L * R_BL.transpose();
    mass[b] += link.mass;
    first_moment[b] += link.mass * p_BoCm;
    // Parallel-axis theorem: shift from the COM to the body origin.
    I_Bo[b] += I_Cm_B + link.mass * (p_BoCm.squaredNorm() * Eigen::Matrix3d::Identity() -
                                     p_BoCm * p_BoCm.transpose());
  }

  LinkTree tree;
  tree.link_frames.resize(num_links);
  std::vector<SimTK::MobilizedBodyIndex> body_index(num_links, SimTK::GroundIndex);
  for (const JointDescription& j : robot.joints) {
    if (j.type == JointType::kFixed) continue;
    const int c = j.child_link;
    if (!(mass[c] > 0)) {
      throw Error("URDF '" + robot.urdf_path + "': link '" + robot.links[c].name +
                  "' (moved by joint '" + j.name +
                  "') has no mass; give it an <inertial> with positive mass");
    }
    const Eigen::Vector3d com = first_moment[c] / mass[c];
    SimTK::Mat33 I;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) I(r, k) = I_Bo[c](r, k);
    const SimTK::MassProperties props(mass[c], SimTK::Vec3(com.x(), com.y(), com.z()),
                                      SimTK::Inertia(I));
    SimTK::Body::Rigid body(props);

    // Pin rotates about z of its frames, Slider translates along x: align that with the axis.
    const Eigen::Vector3d mobilizer_axis =
        j.type == JointType::kPrismatic ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d X_JF = Eigen::Isometry3d::Identity();
    X_JF.linear() =
        Eigen::Quaterniond::FromTwoVectors(mobilizer_axis, j.axis_J).toRotationMatrix();
    const int p = j.parent_link;
    const Eigen::Isometry3d X_PbF = X_BL[p] * j.X_PJ * X_JF;  // in the parent's body frame
    const SimTK::MobilizedBodyIndex parent_index =
        body_link[p] < 0 ? SimTK::GroundIndex : body_index[body_link[p]];
    SimTK::MobilizedBody& parent = matter->updMobilizedBody(parent_index);
    const SimTK::Transform X_PF = ToTransform(X_PbF), X_BM = ToTransform(X_JF);
    if (j.type == JointType::kPrismatic) {
      tree.joint_bodies.push_back(SimTK::MobilizedBody::Slider(
          parent, X_PF, body, X_BM));
    } else {
      tree.joint_bodies.push_back(SimTK::MobilizedBody::Pin(
          parent, X_PF, body, X_BM));
    }
    body_index[c] = tree.joint_bodies.back().getMobilizedBodyIndex();
  }
  for (int l = 0; l < num_links; ++l) {
    const int b = body_link[l];
    tree.link_frames[l].body = b < 0 ? SimTK::GroundIndex : body_index[b];
    tree.link_frames[l].X_BL = ToTransform(X_BL[l]);
  }
  return tree;
}

}  // namespace clampsim::robot::internal
