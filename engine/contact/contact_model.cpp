#include "contact/contact_model.h"

#include <Simbody.h>

#include "common/error.h"
#include "robot/robot_internal.h"

namespace clampsim::contact {
namespace {

constexpr int kRobotGroup = 0;
constexpr int kEnvironmentGroup = 1;

Shape ToShape(const robot::CollisionShapeDescription& d) {
  using Kind = robot::CollisionShapeDescription::Kind;
  switch (d.kind) {
    case Kind::kBox: return Shape::Box(d.size.x(), d.size.y(), d.size.z());
    case Kind::kSphere: return Shape::Sphere(d.size.x());
    case Kind::kCylinder: return Shape::Cylinder(d.size.x(), d.size.y());
    case Kind::kMesh: break;
  }
  return Shape::Mesh(d.mesh_path);
}

Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }
SimTK::Vec3 ToVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

}  // namespace

struct ContactModel::Impl {
  const SimTK::SimbodyMatterSubsystem* matter = nullptr;
  std::vector<EnvironmentPart> parts;
  ContactOptions options;
  // ODE geoms hold poses: updating them is a cache write, invisible to Simbody's State.
  mutable CollisionWorld world;
  struct RobotGeom {
    int geom;
    std::string link;
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BG;
  };
  std::vector<RobotGeom> robot_geoms;  // indexed by geom id (robot geoms are added first)
  std::vector<int> part_of_geom;       // geom id -> part index (-1 for robot geoms)
  std::vector<Material> pair_material; // per part: Combine(robot, part)

  struct Evaluated {
    PairReport report;
    int part;
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 p_B;  // contact point in the link's body frame
  };

  // (q, u) => patches => forces on robot bodies.
  std::vector<Evaluated> Evaluate(const SimTK::State& s) const {
    for (const RobotGeom& g : robot_geoms) {
      const SimTK::Transform X_WG = matter->getMobilizedBody(g.body).getBodyTransform(s) * g.X_BG;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) X.linear()(r, c) = X_WG.R()[r][c];
        X.translation()(r) = X_WG.p()[r];
      }
      world.SetPose(g.geom, X);
    }
    std::vector<Evaluated> out;
    for (const ContactPatch& patch : world.Collide(kRobotGroup, kEnvironmentGroup)) {
      const RobotGeom& g = robot_geoms[patch.geom_a];
      const int part = part_of_geom[patch.geom_b];
      const Material& m = pair_material[part];
      const SimTK::MobilizedBody& body = matter->getMobilizedBody(g.body);
      const SimTK::Vec3 p_B = body.findStationAtGroundPoint(s, ToVec3(patch.p_WC));
      // The part is static: the sliding and approach velocities are the link point's.
      const Eigen::Vector3d v_WC = ToEigen(body.findStationVelocityInGround(s, p_B));
      const double depth_rate = -v_WC.dot(patch.n_W);
      const double f_n = CalcNormalForce(m, patch.depth, depth_rate);
      const Eigen::Vector3d v_t = v_WC - v_WC.dot(patch.n_W) * patch.n_W;
      const Eigen::Vector3d f_t = CalcFrictionForce(m.friction, f_n, v_t, options.v_slip);
      Evaluated e;
      e.part = part;
      e.body = g.body;
      e.p_B = p_B;
      PairReport& r = e.report;
      r.link = g.link;
      r.part = parts[part].name;
      r.p_WC = patch.p_WC;
      r.n_W = patch.n_W;
      r.depth = patch.depth;
      r.normal_force = f_n;
      r.f_C_W = f_n * patch.n_W + f_t;
      r.area = patch.area;
      r.pressure = patch.area > 0 ? f_n / patch.area : 0.0;
      out.push_back(e);
    }
    return out;
  }
};

namespace {

class ContactForceElement final : public SimTK::Force::Custom::Implementation {
 public:
  explicit ContactForceElement(std::shared_ptr<const ContactModel::Impl> model)
      : model_(std::move(model)) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    for (const auto& e : model_->Evaluate(s)) {
      model_->matter->getMobilizedBody(e.body).applyForceToBodyPoint(
          s, e.p_B, ToVec3(e.report.f_C_W), body_forces);
    }
  }

  // Elastic energy stored in the contacts, k d^(n+1) / (n+1), so that total energy is
  // meaningful while touching (the dissipative and friction parts store none).
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;
    for (const auto& e : model_->Evaluate(s)) {
      const Material& m = model_->pair_material[e.part];
      pe += m.stiffness * std::pow(e.report.depth, m.exponent + 1) / (m.exponent + 1);
    }
    return pe;
  }

  bool dependsOnlyOnPositions() const override { return false; }

 private:
  std::shared_ptr<const ContactModel::Impl> model_;
};

}  // namespace

ContactModel::ContactModel(const robot::Robot& robot, const std::vector<EnvironmentPart>& parts,
                           const ContactOptions& options,
                           const SimTK::SimbodyMatterSubsystem& matter,
                           SimTK::GeneralForceSubsystem* forces)
    : impl_(std::make_shared<Impl>()) {
  Impl& im = *impl_;
  im.matter = &matter;
  im.parts = parts;
  im.options = options;
  options.robot_material.Validate("robot contact material");
  if (!(options.v_slip > 0)) throw Error("contact: v_slip must be > 0 m/s");
  const robot::RobotDescription& d = robot.description();
  for (size_t l = 0; l < d.links.size(); ++l) {
    const robot::internal::LinkFrame& frame = robot::internal::GetLinkFrame(robot, static_cast<int>(l));
    for (const auto& c : d.links[l].collisions) {
      Eigen::Isometry3d X_LG = c.X_LG;
      const SimTK::Transform X_BG = frame.X_BL * robot::internal::ToTransform(X_LG);
      const int geom = im.world.Add(ToShape(c), kRobotGroup, Eigen::Isometry3d::Identity());
      im.robot_geoms.push_back({geom, d.links[l].name, frame.body, X_BG});
      im.part_of_geom.push_back(-1);
    }
  }
  std::vector<std::string> names;
  for (const EnvironmentPart& p : parts) {
    for (const auto& n : names)
      if (n == p.name) throw Error("environment: two parts are named '" + p.name + "'");
    names.push_back(p.name);
    p.material.Validate("environment part '" + p.name + "'");
    im.world.Add(p.shape, kEnvironmentGroup, p.X_WP);
    im.part_of_geom.push_back(static_cast<int>(&p - parts.data()));
    im.pair_material.push_back(Combine(options.robot_material, p.material));
  }
  SimTK::Force::Custom(*forces, new ContactForceElement(impl_));
}

ContactModel::~ContactModel() = default;

std::vector<PairReport> ContactModel::CalcContacts(const SimTK::State& state) const {
  std::vector<PairReport> out;
  for (const auto& e : impl_->Evaluate(state)) out.push_back(e.report);
  return out;
}

const std::vector<EnvironmentPart>& ContactModel::parts() const { return impl_->parts; }

}  // namespace clampsim::contact
