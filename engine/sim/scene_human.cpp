// The anthropometric human in Simbody (SceneAssembly's human part): one body per segment that
// moves on its own joint (a segment beyond a fixed joint joins its parent's body), the trunk
// on the compliant base's six coordinates (a Gimbal on a massless carrier's Translation: the
// coordinates of Simbody's Bushing mobilizer), and one force element for the
// base's springs and dampers and all joint springs, dampers and range stops. The person holds
// their own weight: gravity leaves the human's bodies out.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/format.h"
#include "robot/robot.h"
#include "robot/simbody_frames.h"
#include "sim/scene_assembly.h"

namespace clampsim::sim {
namespace {

SimTK::Vec3 ToVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

// The range of motion as a stop this many times stiffer than the joint, with Hunt-Crossley
// dissipation (s/rad). Assumption: tissue and ligaments stiffen steeply at the range's end.
constexpr double kStopStiffnessFactor = 20;
constexpr double kStopDissipation = 1.0;

}  // namespace

// Per moving coordinate: its body and mobilizer index, gains, range in Simbody's q, and the
// spring's default rest angle. The rest angles a run moves (sim:human set_joint_target) live in
// the State: one discrete variable of the force element, a Vector with one entry per joint,
// invalidating Stage::Dynamics when it changes.
struct SceneAssembly::HumanJoints {
  struct Joint {
    SimTK::MobilizedBodyIndex body;
    int k = 0;
    double K = 0, D = 0, lo = 0, hi = 0, q0 = 0;
    int segment = -1;  // the segment it moves (its body's owner)
    // The coordinate's entries in the State's q and u (and the mobility forces), set once the
    // model is realized: the force path reads them without a lookup per coordinate.
    int qi = -1, ui = -1;
  };
  // The compliant base: six coordinates (body-fixed x-y-z angles of the trunk frame in its
  // rest frame, then the trunk origin's offset in the rest frame, u = qdot), each with a linear
  // spring to 0 and a damper: the offset on a massless carrier's Translation mobilizer on
  // Ground, the angles on the trunk's Gimbal mobilizer on the carrier (see AddHuman).
  struct Base {
    SimTK::MobilizedBodyIndex carrier, body;  // body: the trunk
    bool fixed = false;  // fixed_joints "base": the trunk is part of Ground, no coordinates
    SimTK::Vec6 K, C;  // N m/rad and N m s/rad for the angles, N/m and N s/m for the offset
    int qi[6] = {-1, -1, -1, -1, -1, -1};  // the coordinates' entries in the State's q and u,
    int ui[6] = {-1, -1, -1, -1, -1, -1};  // set once realized
  };
  Base base;
  std::vector<Joint> joints;
  // The rest angles' discrete variable, allocated by the force element at realizeTopology.
  std::shared_ptr<SimTK::DiscreteVariableIndex> rest = std::make_shared<SimTK::DiscreteVariableIndex>();
  std::vector<int> index;  // per (segment, coordinate) flattened: entry in joints, -1 if fixed
  std::vector<int> first;  // per segment: its first flattened coordinate
};

namespace {

// The range stop's torque on a coordinate at (q, u), in Simbody's sign: k x (1 + c x_dot)
// while pressed past a bound by x (Hunt-Crossley), never pulling; 0 within the range.
double StopTorque(const SceneAssembly::HumanJoints::Joint& j, double q, double u) {
  const double k = kStopStiffnessFactor * j.K;
  if (q < j.lo) return std::max(0.0, k * (j.lo - q) * (1 - kStopDissipation * u));
  if (q > j.hi) return -std::max(0.0, k * (q - j.hi) * (1 + kStopDissipation * u));
  return 0;
}

// The rest angles in `s` (HumanJoints::rest).
const SimTK::Vector& RestAngles(const SimTK::GeneralForceSubsystem& forces,
                                const SceneAssembly::HumanJoints& data, const SimTK::State& s) {
  return SimTK::Value<SimTK::Vector>::downcast(forces.getDiscreteVariable(s, *data.rest)).get();
}

class HumanForceElement final : public SimTK::Force::Custom::Implementation {
 public:
  HumanForceElement(std::shared_ptr<const SceneAssembly::HumanJoints> data,
                    const SimTK::GeneralForceSubsystem& forces)
      : data_(std::move(data)), forces_(forces) {}

  // The rest angles become State: their defaults now, what the run sets later.
  void realizeTopology(SimTK::State& s) const override {
    SimTK::Vector q0(static_cast<int>(data_->joints.size()));
    for (size_t i = 0; i < data_->joints.size(); ++i) q0[static_cast<int>(i)] = data_->joints[i].q0;
    *data_->rest = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                    new SimTK::Value<SimTK::Vector>(q0));
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    const SimTK::Vector& qs = s.getQ();
    const SimTK::Vector& us = s.getU();
    const SimTK::Vector& q0 = RestAngles(forces_, *data_, s);
    // The base: f_i = -(K_i q_i + C_i qdot_i) on each bushing coordinate (see AddHuman).
    const SceneAssembly::HumanJoints::Base& b = data_->base;
    for (int i = 0; i < 6 && !b.fixed; ++i)
      mobility_forces[b.ui[i]] -= b.K[i] * qs[b.qi[i]] + b.C[i] * us[b.ui[i]];
    for (size_t i = 0; i < data_->joints.size(); ++i) {
      const auto& j = data_->joints[i];
      const double q = qs[j.qi], u = us[j.ui];
      mobility_forces[j.ui] +=
          -j.K * (q - q0[static_cast<int>(i)]) - j.D * u + StopTorque(j, q, u);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;
    const SimTK::Vector& q0 = RestAngles(forces_, *data_, s);
    const SceneAssembly::HumanJoints::Base& b = data_->base;
    for (int i = 0; i < 6 && !b.fixed; ++i) pe += 0.5 * b.K[i] * s.getQ()[b.qi[i]] * s.getQ()[b.qi[i]];
    for (size_t i = 0; i < data_->joints.size(); ++i) {
      const auto& j = data_->joints[i];
      const double q = s.getQ()[j.qi];
      const double rest = q0[static_cast<int>(i)];
      pe += 0.5 * j.K * (q - rest) * (q - rest);
      const double x = q < j.lo ? j.lo - q : (q > j.hi ? q - j.hi : 0.0);
      pe += 0.5 * kStopStiffnessFactor * j.K * x * x;
    }
    return pe;
  }

  bool dependsOnlyOnPositions() const override { return false; }

 private:
  std::shared_ptr<const SceneAssembly::HumanJoints> data_;
  const SimTK::GeneralForceSubsystem& forces_;
};

SimTK::Rotation ToRotation(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Rotation(m, true);
}

}  // namespace

void SceneAssembly::AddHuman(const HumanSpec& requested) {
  if (built_) throw Error("sim:human: add the human before setting state or running");
  if (human_) throw Error("sim:human: this simulation already has a human (one per simulation)");
  HumanSpec spec = requested;
  if (spec.rest) spec.placement = PlaceHuman(&spec, *spec.rest, parts_);
  const human::HumanModel& m = spec.model;
  for (const human::Segment& seg : m.segments)
    for (const human::SegmentGeometry& g : seg.geometries) {
      for (const auto& p : parts_)
        if (p.name == g.name) throw Error("sim:human: segment '" + g.name + "' is already a part's name");
      for (const auto& b : body_parts_)
        if (b.name == g.name) throw Error("sim:human: segment '" + g.name + "' is already a body part's name");
      if (!spec.regions.count(g.region))
        throw Error("sim:human: segment '" + g.name + "' has region '" + g.region +
                    "', which the body-part database does not hold");
      for (const std::string& id : g.areas)
        if (!spec.areas.count(id))
          throw Error("sim:human: segment '" + g.name + "' has body area '" + id +
                      "', which the body-part database does not hold (its 'areas')");
    }
  const std::pair<const char*, double> gains[] = {
      {"stiffness", m.base_stiffness}, {"damping", m.base_damping},
      {"rotational_stiffness", m.base_rot_stiffness}, {"rotational_damping", m.base_rot_damping}};
  for (const auto& [name, value] : gains)
    if (!(std::isfinite(value) && value >= 0))
      throw Error(std::string("sim:human: base.") + name + " must be finite and >= 0 (got " +
                  FormatExact(value) + ")");
  const size_t n = m.segments.size();
  // The base's rest frame, the trunk frame B at rest.
  Eigen::Isometry3d X_WB = spec.X_WH;
  X_WB.translation() += spec.X_WH.linear() * m.p_HB;
  // Bodies: a segment on a fixed joint joins its parent's body at its rest pose; with the base
  // held (fixed_joints "base") the trunk is Ground itself, at X_WB.
  HumanBodies hb;
  std::vector<int> owner;  // per Simbody body: the segment that moves it
  for (size_t i = 0; i < n; ++i) {
    const human::Segment& seg = m.segments[i];
    if (seg.parent >= 0 && seg.fixed) {
      hb.body_of.push_back(hb.body_of[seg.parent]);
      hb.X_BS.push_back(hb.X_BS[seg.parent] * human::RestJointPose(seg));
    } else {
      hb.body_of.push_back(static_cast<int>(owner.size()));
      // A moving segment's body frame B is its joint's M frame, the segment frame turned by
      // R_HF (X_BM = identity: Simbody's cheaper mobilizer code); the trunk's is the trunk's.
      Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
      if (seg.parent >= 0) X_BS.linear() = seg.R_HF.transpose();
      else if (m.base_fixed) X_BS = X_WB;
      hb.X_BS.push_back(X_BS);
      owner.push_back(static_cast<int>(i));
    }
  }
  // Each body's mass properties: its segments', shifted into its frame.
  std::vector<double> mass(owner.size(), 0);
  std::vector<Eigen::Vector3d> first_moment(owner.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> inertia_o(owner.size(), Eigen::Matrix3d::Zero());  // about the origin
  for (size_t i = 0; i < n; ++i) {
    const human::Segment& seg = m.segments[i];
    const int b = hb.body_of[i];
    const Eigen::Vector3d c = hb.X_BS[i] * seg.com_S;
    const Eigen::Matrix3d R = hb.X_BS[i].linear();
    mass[b] += seg.mass;
    first_moment[b] += seg.mass * c;
    inertia_o[b] += R * seg.inertia_S * R.transpose() +
                    seg.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  auto joints = std::make_shared<HumanJoints>();
  for (size_t i = 0; i < n; ++i) {
    joints->first.push_back(static_cast<int>(joints->index.size()));
    joints->index.resize(joints->index.size() + m.segments[i].coordinates.size(), -1);
  }
  for (size_t b = 0; b < owner.size(); ++b) {
    const human::Segment& seg = m.segments[owner[b]];
    const Eigen::Vector3d com = first_moment[b] / mass[b];
    SimTK::Mat33 I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = inertia_o[b](r, c);
    SimTK::Body::Rigid body(SimTK::MassProperties(mass[b], ToVec3(com), SimTK::Inertia(I)));
    SimTK::MobilizedBody mobod;
    if (seg.parent < 0) {
      // The compliant base: the trunk frame B in its rest frame X_GB on Ground with the six
      // coordinates of Simbody's Bushing mobilizer (x-y-z body-fixed angles, then p_FM in F;
      // u = qdot), each with a linear spring and damper, f_i = -(K_i q_i + C_i qdot_i), applied
      // as mobility forces by the force element. This is Force::LinearBushing between the same
      // frames on a free trunk: MobilizedBody_Bushing.h states that the mobilizer's q are
      // exactly the coordinates LinearBushing infers, and Force_LinearBushing.h gives its law
      // on them (rotations first), applied as the body force whose power is f . qdot, which is
      // what a mobility force on u = qdot does (its dissipated-energy z is not kept).
      // The coordinates sit on two mobilizers, a massless carrier's Translation and the
      // trunk's Gimbal on it: X_FM = (I, p) (R, 0) = (R, p), the Bushing's transform, with
      // u = qdot on both. A six-coordinate mobilizer costs Simbody a LAPACK 6x6 inverse in its
      // articulated-body pass at every evaluation, two three-coordinate ones closed-form 3x3
      // inverses (engine/sim/README.md "The human's compliant base"; human_base_test.cpp
      // checks the base against LinearBushing).
      const SimTK::Transform X_GB = robot::ToTransform(X_WB);
      joints->base.fixed = m.base_fixed;
      if (m.base_fixed) {  // fixed_joints "base": the trunk and what is fixed to it are Ground's
        joints->base.body = joints->base.carrier = SimTK::GroundIndex;
        hb.bodies.push_back(matter_.updGround());
        continue;
      }
      SimTK::MobilizedBody::Translation carrier(matter_.updGround(), X_GB, SimTK::Body::Massless(),
                                                SimTK::Transform());
      joints->base.carrier = carrier.getMobilizedBodyIndex();
      mobod = SimTK::MobilizedBody::Gimbal(carrier, SimTK::Transform(), body, SimTK::Transform());
      const double k = m.base_stiffness, c = m.base_damping;
      const double kr = m.base_rot_stiffness, cr = m.base_rot_damping;
      joints->base.body = mobod.getMobilizedBodyIndex();
      joints->base.K = SimTK::Vec6(kr, kr, kr, k, k, k);
      joints->base.C = SimTK::Vec6(cr, cr, cr, c, c, c);
    } else {
      SimTK::MobilizedBody& parent = hb.bodies[hb.body_of[seg.parent]];
      const SimTK::Rotation R = ToRotation(seg.R_HF);
      Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
      X_PJ.translation() = seg.p_PJ;
      const SimTK::Transform X_PF =
          robot::ToTransform(hb.X_BS[seg.parent] * X_PJ) * SimTK::Transform(R, SimTK::Vec3(0));
      const SimTK::Transform X_BM;  // B is M (see above)
      switch (seg.joint_type) {
        case human::JointType::kGimbal: mobod = SimTK::MobilizedBody::Gimbal(parent, X_PF, body, X_BM); break;
        case human::JointType::kUniversal: mobod = SimTK::MobilizedBody::Universal(parent, X_PF, body, X_BM); break;
        case human::JointType::kPin: mobod = SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM); break;
      }
      for (size_t k = 0; k < seg.coordinates.size(); ++k) {
        const human::Coordinate& c = seg.coordinates[k];
        HumanJoints::Joint j;
        j.body = mobod.getMobilizedBodyIndex();
        j.k = static_cast<int>(k);
        j.K = c.stiffness;
        j.D = c.damping;
        j.lo = std::min(c.lower / c.sign, c.upper / c.sign);
        j.hi = std::max(c.lower / c.sign, c.upper / c.sign);
        j.q0 = c.rest / c.sign;
        j.segment = owner[b];
        joints->index[joints->first[owner[b]] + k] = static_cast<int>(joints->joints.size());
        joints->joints.push_back(j);
      }
    }
    // The person holds the posture: each body's weight is carried where gravity would pull,
    // so gravity leaves it out (it applied m g at the centre of mass, and an equal lift there
    // took it back, at twice the cost).
    gravity_.setDefaultBodyIsExcluded(mobod, true);
    hb.bodies.push_back(mobod);
  }
  for (size_t i = 0; i < n; ++i)
    for (const human::SegmentGeometry& g : m.segments[i].geometries)
      hb.body_of_geometry[g.name] = hb.body_of[i];
  SimTK::Force::Custom(forces_, new HumanForceElement(joints, forces_));
  human_ = spec;
  human_bodies_ = std::move(hb);
  human_joints_ = joints;
}

void SceneAssembly::SetHumanRestState(SimTK::State* s) const {
  // The person starts at rest in the posture its joint springs hold, the base at its rest
  // frame (q = 0, the mobilizer's default); the model is realized, so each coordinate's place
  // in the State is known now.
  HumanJoints::Base& base = human_joints_->base;
  for (auto& j : human_joints_->joints) {
    const SimTK::MobilizedBody& b = matter_.getMobilizedBody(j.body);
    b.setOneQ(*s, j.k, j.q0);
    j.qi = b.getFirstQIndex(*s) + j.k;
    j.ui = b.getFirstUIndex(*s) + j.k;
  }
  if (base.fixed) return;
  const SimTK::MobilizedBody& trunk = matter_.getMobilizedBody(base.body);
  const SimTK::MobilizedBody& carrier = matter_.getMobilizedBody(base.carrier);
  trunk.setQToFitTransform(*s, SimTK::Transform());
  carrier.setQToFitTransform(*s, SimTK::Transform());
  for (int i = 0; i < 3; ++i) {
    base.qi[i] = trunk.getFirstQIndex(*s) + i;
    base.ui[i] = trunk.getFirstUIndex(*s) + i;
    base.qi[3 + i] = carrier.getFirstQIndex(*s) + i;
    base.ui[3 + i] = carrier.getFirstUIndex(*s) + i;
  }
}

int SceneAssembly::FindHumanSegment(const std::string& name) const {
  if (!human_) throw Error("the simulation has no human: call sim:human first");
  const int i = human_->model.FindSegment(name);
  if (i >= 0) return i;
  std::string known;
  for (const auto& s : human_->model.segments) known += (known.empty() ? "" : ", ") + s.name;
  throw Error("no human segment named '" + name + "' (valid: " + known + ")");
}

std::pair<int, int> SceneAssembly::FindHumanCoordinate(const std::string& name) const {
  if (!human_) throw Error("the simulation has no human: call sim:human first");
  const auto& segments = human_->model.segments;
  for (size_t i = 0; i < segments.size(); ++i)
    for (size_t k = 0; k < segments[i].coordinates.size(); ++k)
      if (segments[i].coordinates[k].name == name) return {static_cast<int>(i), static_cast<int>(k)};
  std::string known;
  for (const auto& n : human_->model.CoordinateNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("no human joint coordinate named '" + name + "' (valid: " + known + ")");
}

Eigen::Isometry3d SceneAssembly::HumanSegmentPose(const SimTK::State& s, int segment) const {
  system_.realize(s, SimTK::Stage::Position);
  const SimTK::MobilizedBody& b = human_bodies_.bodies[human_bodies_.body_of[segment]];
  return robot::ToIsometry(b.getBodyTransform(s)) * human_bodies_.X_BS[segment];
}

namespace {
const SceneAssembly::HumanJoints::Joint* JointOf(const SceneAssembly::HumanJoints& j, std::pair<int, int> c) {
  const int i = j.index[j.first[c.first] + c.second];
  return i < 0 ? nullptr : &j.joints[i];
}
}  // namespace

double SceneAssembly::HumanJointAngle(const SimTK::State& s, std::pair<int, int> c) const {
  const auto& coord = human_->model.segments[c.first].coordinates[c.second];
  const HumanJoints::Joint* j = JointOf(*human_joints_, c);
  if (!j) return coord.rest;  // a fixed joint
  return coord.sign * matter_.getMobilizedBody(j->body).getOneQ(s, j->k);
}

double SceneAssembly::HumanJointRate(const SimTK::State& s, std::pair<int, int> c) const {
  const auto& coord = human_->model.segments[c.first].coordinates[c.second];
  const HumanJoints::Joint* j = JointOf(*human_joints_, c);
  return j ? coord.sign * matter_.getMobilizedBody(j->body).getOneU(s, j->k) : 0.0;
}

double SceneAssembly::HumanJointRest(const SimTK::State& s, std::pair<int, int> c) const {
  const auto& coord = human_->model.segments[c.first].coordinates[c.second];
  const HumanJoints::Joint* j = JointOf(*human_joints_, c);
  if (!j) return coord.rest;
  return coord.sign * RestAngles(forces_, *human_joints_, s)[static_cast<int>(j - human_joints_->joints.data())];
}

void SceneAssembly::SetHumanJointRest(SimTK::State* s, std::pair<int, int> c, double angle) const {
  const auto& coord = human_->model.segments[c.first].coordinates[c.second];
  const HumanJoints::Joint* j = JointOf(*human_joints_, c);
  if (!j) throw Error("human joint '" + coord.name + "' is fixed (fixed_joints): it cannot move");
  SimTK::Vector& q0 = SimTK::Value<SimTK::Vector>::updDowncast(
                          forces_.updDiscreteVariable(*s, *human_joints_->rest)).upd();
  q0[static_cast<int>(j - human_joints_->joints.data())] = angle / coord.sign;
}

void SceneAssembly::AddHumanForce(SimTK::State* s, int segment, const Eigen::Vector3d& p_S,
                                  const Eigen::Vector3d& f_W) {
  if (!p_S.allFinite() || !f_W.allFinite())
    throw Error("human force: the point and the force must be finite");
  const SimTK::MobilizedBody& b = human_bodies_.bodies[human_bodies_.body_of[segment]];
  PushExternalForce(s, {b.getMobilizedBodyIndex(), ToVec3(human_bodies_.X_BS[segment] * p_S), ToVec3(f_W)});
}

void SceneAssembly::AddHumanGeometry(std::vector<contact::BodyPartGeometry>* geometry) const {
  for (size_t i = 0; i < human_->model.segments.size(); ++i) {
    for (const human::SegmentGeometry& sg : human_->model.segments[i].geometries) {
      contact::BodyPartGeometry g;
      g.name = sg.name;
      g.shape = SegmentGeometryShape(sg, human_->mesh_dir);
      const SimTK::MobilizedBody& b = human_bodies_.bodies[human_bodies_.body_of[i]];
      g.body = static_cast<int>(b.getMobilizedBodyIndex());
      g.X_BG = human_bodies_.X_BS[i] * sg.X_SG;
      // As a body part's: faces of 2 k_eff deform as ISO/TS 15066's k_eff when clamped.
      g.material.stiffness = 2 * human_->regions.at(sg.region).k_eff;
      g.material.dissipation = human_->dissipation;
      g.material.friction = human_->friction;
      // Each body area its own tissue: 2 k_eff of the area.
      for (const std::string& id : sg.areas) {
        contact::Material m = g.material;
        m.stiffness = 2 * human_->areas.at(id).k_eff;
        g.areas.push_back(id);
        g.area_materials.push_back(m);
      }
      if (sg.areas.size() > 1) g.area_at = sg.area_at;
      geometry->push_back(g);
    }
  }
}

std::vector<PartSupport> SceneAssembly::HumanJointLimitSupports(
    const SimTK::State& s, const std::vector<contact::PairReport>& pairs,
    const std::function<bool(const std::string&)>& is_robot_link) const {
  std::vector<PartSupport> supports;
  if (!human_) return supports;
  bool realized = false;
  for (const HumanJoints::Joint& j : human_joints_->joints) {
    const double tau = StopTorque(j, s.getQ()[j.qi], s.getU()[j.ui]);
    if (tau == 0) continue;
    // The strongest press of a robot link on the body this coordinate moves.
    const int body = human_bodies_.body_of[j.segment];
    const contact::PairReport* press = nullptr;
    for (const contact::PairReport& r : pairs) {
      const auto g = human_bodies_.body_of_geometry.find(r.part);
      if (g == human_bodies_.body_of_geometry.end() || g->second != body || !is_robot_link(r.link))
        continue;
      if (!press || r.normal_force > press->normal_force) press = &r;
    }
    if (!press) continue;
    if (!realized) system_.realize(s, SimTK::Stage::Position);
    realized = true;
    // The coordinate's partial velocity of the contact point C, v = dp_WC/du (m/rad): the
    // mobility's axis w (the H column's angular part) crossed with the lever from the joint
    // centre (M's origin), plus the column's linear part (zero for the rotary joints).
    const SimTK::MobilizedBody& mobod = matter_.getMobilizedBody(j.body);
    const SimTK::SpatialVec H_F = mobod.getH_FMCol(s, SimTK::MobilizerUIndex(j.k));
    const SimTK::Transform X_GF =
        mobod.getParentMobilizedBody().getBodyTransform(s) * mobod.getInboardFrame(s);
    const SimTK::Vec3 w_W = X_GF.R() * H_F[0];
    const SimTK::Vec3 p_WM = (mobod.getBodyTransform(s) * mobod.getOutboardFrame(s)).p();
    const SimTK::Vec3 v_W = X_GF.R() * H_F[1] + w_W % (ToVec3(press->p_WC) - p_WM);
    const double lever = v_W.norm();  // m: the lever arm about the axis
    if (!(lever > 1e-6)) continue;    // a press on the axis: the stop holds no force there
    // The force at C whose generalized force on the coordinate is the stop's torque:
    // F = tau v / |v|^2, so |F| = |tau| / lever, along sign(tau) v (against the press).
    const SimTK::Vec3 d_W = (tau > 0 ? 1.0 : -1.0) * v_W / lever;
    const human::Segment& seg = human_->model.segments[j.segment];
    supports.push_back({seg.name, "joint_limit:" + seg.joint, Eigen::Vector3d(d_W[0], d_W[1], d_W[2]),
                        std::abs(tau) / lever});
  }
  return supports;
}

std::vector<std::string> SceneAssembly::HumanGeometryNames() const {
  std::vector<std::string> names;
  if (!human_) return names;
  for (const human::Segment& seg : human_->model.segments)
    for (const human::SegmentGeometry& g : seg.geometries) names.push_back(g.name);
  return names;
}

}  // namespace clampsim::sim
