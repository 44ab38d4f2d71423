#include "sim/scene_assembly.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "robot/robot.h"
#include "robot/simbody_frames.h"

namespace clampsim::sim {
namespace {

using ExternalForces = SimTK::Value<std::vector<ExternalPointForce>>;

// The scripted point forces, read from the State's discrete variable (its default: the forces
// added before the scene was built).
class ExternalPointForces : public SimTK::Force::Custom::Implementation {
 public:
  ExternalPointForces(const SimTK::SimbodyMatterSubsystem& matter,
                      const SimTK::GeneralForceSubsystem& forces,
                      const std::vector<ExternalPointForce>* defaults,
                      std::shared_ptr<SimTK::DiscreteVariableIndex> index)
      : matter_(matter), forces_(forces), defaults_(defaults), index_(std::move(index)) {}
  void realizeTopology(SimTK::State& s) const override {
    *index_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                               new ExternalForces(*defaults_));
  }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    for (const ExternalPointForce& f : ExternalForces::downcast(forces_.getDiscreteVariable(s, *index_)).get())
      matter_.getMobilizedBody(f.body).applyForceToBodyPoint(s, f.p_B, f.f_G, body_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::GeneralForceSubsystem& forces_;
  const std::vector<ExternalPointForce>* defaults_;
  std::shared_ptr<SimTK::DiscreteVariableIndex> index_;
};

}  // namespace

SceneAssembly::SceneAssembly(const Eigen::Vector3d& gravity_W) : gravity_W_(gravity_W) {
  SimTK::Force::Custom(forces_, new ExternalPointForces(matter_, forces_, &external_, external_index_));
  gravity_ = SimTK::Force::Gravity(forces_, matter_,
                                   SimTK::Vec3(gravity_W.x(), gravity_W.y(), gravity_W.z()));
}

void SceneAssembly::AddRobot(const robot::RobotDescription& description,
                             const robot::DriveParams& drive, const robot::RobotOptions& options) {
  if (robot_) throw Error("sim:robot: this simulation already has a robot (one per simulation)");
  if (built_) throw Error("sim:robot: add the robot before setting state or running");
  robot_ = std::make_unique<robot::Robot>(description, drive, options, &system_, &matter_, &forces_);
  model_ = std::make_unique<robot::RigidModel>(description, drive, options.X_WB, gravity_W_);
}

const robot::Robot& SceneAssembly::robot() const {
  if (!robot_) throw Error("the simulation has no robot yet: call sim:robot(urdf) first");
  return *robot_;
}

const robot::RigidModel& SceneAssembly::model() const {
  robot();
  return *model_;
}

void SceneAssembly::AddEnvironmentPart(const contact::EnvironmentPart& part) {
  if (built_) throw Error("sim:environment: add the environment before setting state or running");
  part.material.Validate("environment part '" + part.name + "'");
  for (const auto& p : parts_)
    if (p.name == part.name) throw Error("sim:environment: two parts are named '" + part.name + "'");
  parts_.push_back(part);
}

void SceneAssembly::SetContactOptions(const contact::ContactOptions& options) {
  if (built_) throw Error("contact options must be set before setting state or running");
  options.robot_material.Validate("robot contact material");
  contact_options_ = options;
}

void SceneAssembly::AddBodyPart(const BodyPartSpec& spec) {
  if (built_) throw Error("sim:bodypart: add body parts before setting state or running");
  for (const auto& p : parts_)
    if (p.name == spec.name) throw Error("sim:bodypart: '" + spec.name + "' is already a part");
  for (const auto& b : body_parts_)
    if (b.name == spec.name) throw Error("sim:bodypart: two body parts are named '" + spec.name + "'");
  if (!(spec.mount_stiffness > 0))
    throw Error("sim:bodypart '" + spec.name + "': mount stiffness must be > 0 N/m");
  if (!spec.areas.empty()) {
    const std::vector<std::string> ids = scene::AreaMap(spec.item).areas;
    bool same = ids.size() == spec.areas.size();
    for (size_t k = 0; same && k < ids.size(); ++k) same = ids[k] == spec.areas[k].id;
    if (!same)
      throw Error("sim:bodypart '" + spec.name + "': areas must be the item's areas, " +
                  std::to_string(ids.size()) + " from its 'area' and 'face_areas'");
  }
  SprungPart sprung;
  if (!spec.fixed) {
    const double m = spec.region.m_eff;
    // Inertia of a solid sphere of 5 cm radius: the part does not rotate on its mount anyway.
    SimTK::Body::Rigid body(SimTK::MassProperties(m, SimTK::Vec3(0),
                                                  SimTK::UnitInertia::sphere(0.05) * m));
    sprung.body = SimTK::MobilizedBody::Translation(
        matter_.updGround(), robot::ToTransform(spec.X_WP), body, SimTK::Transform());
    const double damping =
        spec.mount_damping >= 0 ? spec.mount_damping : 2 * std::sqrt(spec.mount_stiffness * m);
    for (int i = 0; i < 3; ++i) {
      sprung.springs.emplace_back(forces_, sprung.body, SimTK::MobilizerQIndex(i),
                                  spec.mount_stiffness, 0.0);
      SimTK::Force::MobilityLinearDamper(forces_, sprung.body, SimTK::MobilizerUIndex(i), damping);
    }
    // The person carries the part's weight: the mount holds it at its rest pose.
    const Eigen::Vector3d lift = -m * gravity_W_;
    SimTK::Force::ConstantForce(forces_, sprung.body, SimTK::Vec3(0),
                                SimTK::Vec3(lift.x(), lift.y(), lift.z()));
  }
  sprung_.push_back(sprung);
  body_parts_.push_back(spec);
}

void SceneAssembly::AddZone(const scene::Zone& zone, const scene::BodyPartDatabase& db) {
  for (const auto& z : zones_)
    if (z.name == zone.name) throw Error("sim:zone: two zones are named '" + zone.name + "'");
  if (!(zone.size.minCoeff() > 0)) throw Error("sim:zone '" + zone.name + "': size must be positive");
  scene::ResolveZone(zone, db);  // checks the items
  zones_.push_back(zone);
  zone_db_ = db;
}

void SceneAssembly::PushExternalForce(SimTK::State* s, const ExternalPointForce& f) {
  if (!built_ || s == nullptr) {
    if (built_) throw InternalError("external force after Build without a State");
    external_.push_back(f);
    return;
  }
  ExternalForces::updDowncast(forces_.updDiscreteVariable(*s, *external_index_)).upd().push_back(f);
}

void SceneAssembly::ClearExternalForces(SimTK::State* s) {
  if (!built_ || s == nullptr) {
    external_.clear();
    return;
  }
  ExternalForces::updDowncast(forces_.updDiscreteVariable(*s, *external_index_)).upd().clear();
}

void SceneAssembly::AddExternalForce(SimTK::State* s, int link, const Eigen::Vector3d& p_L,
                                     const Eigen::Vector3d& f_W) {
  const robot::Robot& r = robot();
  if (link < 0 || link >= static_cast<int>(r.description().links.size()))
    throw Error("external force: link index " + std::to_string(link) + " out of range");
  if (!p_L.allFinite() || !f_W.allFinite())
    throw Error("external force: the point and the force must be finite");
  const robot::LinkBody frame = robot::GetLinkBody(r, link);
  const SimTK::Vec3 p_B = frame.X_BL * SimTK::Vec3(p_L.x(), p_L.y(), p_L.z());
  PushExternalForce(s, {frame.body, p_B, SimTK::Vec3(f_W.x(), f_W.y(), f_W.z())});
}

void SceneAssembly::Build() {
  if (built_) return;
  if (robot_ && (!parts_.empty() || !body_parts_.empty() || human_)) {
    std::vector<contact::BodyPartGeometry> geometry;
    for (size_t i = 0; i < body_parts_.size(); ++i) {
      const BodyPartSpec& b = body_parts_[i];
      contact::BodyPartGeometry g;
      g.name = b.name;
      g.shape = b.item.shape;
      g.body = b.fixed ? 0 : static_cast<int>(sprung_[i].body.getMobilizedBodyIndex());
      g.X_BG = b.fixed ? b.X_WP : Eigen::Isometry3d::Identity();
      // Clamped between two rigid surfaces, a part with faces of 2 k_eff deforms as
      // ISO/TS 15066's effective spring k_eff.
      g.material.stiffness = 2 * b.region.k_eff;
      g.material.dissipation = b.dissipation;
      g.material.friction = b.friction;
      if (!b.areas.empty()) {
        const scene::ItemAreaMap map = scene::AreaMap(b.item);
        for (size_t k = 0; k < b.areas.size(); ++k) {
          g.areas.push_back(b.areas[k].id);
          // The area's tissue: its region's k_eff (Table A.2 gives no per-area stiffness).
          contact::Material m = g.material;
          m.stiffness = 2 * b.areas[k].k_eff;
          g.area_materials.push_back(m);
        }
        if (map.by_face) g.area_at = [map](const Eigen::Vector3d& p_G) { return map.At(p_G); };
      }
      geometry.push_back(g);
    }
    if (human_) AddHumanGeometry(&geometry);
    contact_ = std::make_unique<contact::ContactModel>(*robot_, parts_, geometry, contact_options_,
                                                       matter_, &forces_);
  }
  default_state_ = system_.realizeTopology();
  built_ = true;
  system_.realizeModel(default_state_);
  if (human_) SetHumanRestState(&default_state_);
  if (robot_) {
    // Start at rest at q = 0 with gravity preloaded springs until the script says otherwise.
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(robot_->num_dofs());
    robot_->SetConfiguration(&default_state_, q0, q0, model_->CalcGravityTorques(q0));
  }
}

int SceneAssembly::FindBodyPart(const std::string& name) const {
  std::string known;
  for (size_t i = 0; i < body_parts_.size(); ++i) {
    if (body_parts_[i].name == name) return static_cast<int>(i);
    known += (known.empty() ? "" : ", ") + body_parts_[i].name;
  }
  throw Error("no body part named '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
}

Eigen::Vector3d SceneAssembly::BodyPartPosition(const SimTK::State& s, int i) const {
  if (body_parts_[i].fixed || !built_) return body_parts_[i].X_WP.translation();
  system_.realize(s, SimTK::Stage::Position);
  const SimTK::Vec3 p = sprung_[i].body.getBodyOriginLocation(s);
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

void SceneAssembly::SetBodyPartRest(SimTK::State* s, int i, const Eigen::Vector3d& p_W) const {
  if (body_parts_[i].fixed)
    throw Error("body part '" + body_parts_[i].name + "' is fixed: it has no rest pose");
  // The mount springs pull toward q0, the rest position in the initial rest frame.
  const Eigen::Vector3d q0 = body_parts_[i].X_WP.inverse() * p_W;
  for (int k = 0; k < 3; ++k) sprung_[i].springs[k].setQZero(*s, q0(k));
}

void SceneAssembly::CheckInitialOverlaps(const std::vector<contact::PairReport>& contacts) const {
  // Every overlapping pair is listed, deepest first: a placement is fixed in one edit, not in
  // one probe run per pair.
  struct Overlap {
    double depth, tolerance;
    std::string what, remedy;  // remedy: of this pair alone (the human's), else the list's
  };
  std::vector<Overlap> found;
  std::string remedy;
  for (const std::string& name : HumanGeometryNames()) {
    for (const contact::PairReport& r : contacts) {
      if ((r.link != name && r.part != name) || r.depth <= human_->overlap_tolerance) continue;
      found.push_back({r.depth, human_->overlap_tolerance,
                       "sim:human '" + human_->name + "': segment '" + name + "' overlaps '" +
                           (r.link == name ? r.part : r.link) + "'",
                       OverlapRemedy(human_->model, name) + (r.link == name ? "" : ", or move the robot")});
    }
  }
  for (const contact::PairReport& r : contacts) {
    for (const BodyPartSpec& b : body_parts_) {
      // Inside a robot link from the start (a part left without a pose at the origin, in the
      // base): the contact force would be a start-up transient, not an experiment.
      if (r.part == b.name && r.depth > b.overlap_tolerance) {
        found.push_back({r.depth, b.overlap_tolerance,
                         "body part '" + b.name + "' overlaps the robot's '" + r.link + "'", ""});
        if (remedy.empty()) remedy = "give it a pose clear of the robot";
      }
      if (b.fixed || r.link != b.name || r.depth <= b.overlap_tolerance) continue;
      found.push_back({r.depth, b.overlap_tolerance,
                       "body part '" + b.name + "' overlaps '" + r.part + "'", ""});
      if (remedy.empty()) remedy = "move it out";
    }
  }
  if (found.empty()) return;
  std::stable_sort(found.begin(), found.end(),
                   [](const Overlap& a, const Overlap& b) { return a.depth > b.depth; });
  std::ostringstream msg;
  if (found.size() > 1) msg << found.size() << " overlaps at the start, deepest first: ";
  for (size_t i = 0; i < found.size(); ++i) {
    msg << (i ? "; " : "") << found[i].what << " by " << found[i].depth * 1e3 << " mm"
        << (found.size() == 1 ? " at the start" : "") << " (tolerance "
        << found[i].tolerance * 1e3 << " mm)";
    if (!found[i].remedy.empty()) msg << ": " << found[i].remedy;
  }
  if (!remedy.empty()) msg << ": " << remedy;
  throw Error(msg.str());
}

std::string SceneAssembly::BodyName(int mobilized_body) const {
  const SimTK::MobilizedBodyIndex b(mobilized_body);
  if (robot_) {
    const robot::RobotDescription& d = robot_->description();
    for (size_t l = 0; l < d.links.size(); ++l)
      if (robot::GetLinkBody(*robot_, static_cast<int>(l)).body == b) return d.links[l].name;
  }
  for (size_t i = 0; i < sprung_.size() && i < body_parts_.size(); ++i)
    if (sprung_[i].body.isInSubsystem() && sprung_[i].body.getMobilizedBodyIndex() == b)
      return body_parts_[i].name;
  if (human_) {
    for (size_t k = 0; k < human_->model.segments.size() && k < human_bodies_.body_of.size(); ++k) {
      const int entry = human_bodies_.body_of[k];
      if (entry >= 0 && entry < static_cast<int>(human_bodies_.bodies.size()) &&
          human_bodies_.bodies[entry].getMobilizedBodyIndex() == b)
        return human_->name + " " + human_->model.segments[k].name;
    }
  }
  return "";
}

}  // namespace clampsim::sim
