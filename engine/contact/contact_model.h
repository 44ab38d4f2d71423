#pragma once
// Compliant contact between the robot, body parts and static environment parts, as one
// Simbody force evaluated at every integrator stage: ODE finds the patches
// (collision_world.h), the contact law (contact_law.h) turns depth, depth rate and sliding
// velocity into a force at the contact point, applied to both bodies. Pairs checked: robot
// link - environment part, robot link - body part, body part - environment part.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "contact/collision_world.h"
#include "contact/contact_law.h"

namespace SimTK {
class State;
class SimbodyMatterSubsystem;
class GeneralForceSubsystem;
}  // namespace SimTK

namespace clampsim::robot {
class Robot;
}

namespace clampsim::contact {

struct EnvironmentPart {
  std::string name;
  Shape shape;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  // pose of the part in the world
  Material material;
};

// The shape a body part's geometry collides as: a box with its edges rounded (tissue has no
// sharp edge), any other shape as it is.
Shape TissueShape(const Shape& shape);

// A body part in the contact model: its shape on a Simbody body (a moving mount), or fixed
// in the world when `body` is Ground (index 0).
struct BodyPartGeometry {
  std::string name;
  Shape shape;
  int body = 0;  // Simbody MobilizedBodyIndex carrying the part (0: Ground, a fixed part)
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();  // shape pose on that body
  Material material;
  // ISO/TS 15066 Table A.2 body areas on this part's surface (ids as in bodyparts/database.lua
  // `areas`, e.g. "palm_d"), each with the tissue material contact there uses. Empty: the part
  // has one area, its own, and `material`.
  std::vector<std::string> areas;
  std::vector<Material> area_materials;  // parallel to areas
  // Which entry of `areas` a surface point p_G (in the geometry frame G of X_BG) belongs to.
  // Null: entry 0. Called in the force path: it must not allocate.
  std::function<int(const Eigen::Vector3d& p_G)> area_at;
};

// What one touching pair does at a state. `link` names the first body (a robot link, or a
// body part touching the environment), `part` the second (an environment or body part).
struct PairReport {
  std::string link, part;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  // contact point (patch centroid), W
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // unit normal from the part into the link
  double depth = 0;                                // m
  Eigen::Vector3d f_C_W = Eigen::Vector3d::Zero(); // force on the link at C, W (normal + friction)
  double normal_force = 0;                         // N
  // The contact patch (contact_patch.h: Hertz's patch of the overlap the rays measure): its
  // area, > 0 for every touching pair, its mean pressure normal_force / area, and its peak.
  double area = 0;           // m^2
  double pressure = 0;       // N/m^2, mean
  double peak_pressure = 0;  // N/m^2
  std::string body_area;  // the body part's area at p_WC (BodyPartGeometry::areas); "" if none
};

// How friction holds a contact below its Coulomb limit (contact_law.h).
enum class FrictionModel {
  kRegularized,  // f_t = -mu f_n v_t / sqrt(|v_t|^2 + v_slip^2): creeps at about v_slip
  kStiction,     // an elastic anchor per touching pair: sticks, slips at mu f_n
};

struct ContactOptions {
  // The robot's link covers. Assumption: hard plastic, 1e6 N/m, so that the softer partner
  // (a body part, foam, a padded wall) sets the stiffness of a pair.
  Material robot_material = [] {
    Material m;
    m.stiffness = 1e6;
    m.dissipation = 0.5;
    return m;
  }();
  // Friction regularization of FrictionModel::kRegularized (contact_law.h), m/s. Below the
  // friction limit a contact creeps at about this speed instead of sticking; smaller values
  // stick better but make the friction force stiff (mu f_n / v_slip), so the integrator takes
  // smaller steps.
  double v_slip = 1e-2;
  FrictionModel friction_model = FrictionModel::kStiction;
  // Stiction's tangential stiffness over the normal law's (contact_law.h CalcStictionGains) for
  // a pair of two hard bodies (a robot link, an environment part): a penalty, so that a stuck
  // contact barely creeps before it slips.
  double stiction_ratio = 10;
  // The same for a pair with a body part or a human segment (tissue): the elastic ratio of an
  // incompressible solid, 2 (1 - nu) / (2 - nu) at nu = 0.5 (Mindlin; contact_law.h).
  double tissue_stiction_ratio = 2.0 / 3.0;
  // The shortest stretch before a stuck contact slips, m (CalcStictionGains; 0: none).
  // Assumption: no contact slips before 10 um of presliding displacement, a fiftieth of the
  // skin's ridge spacing (about 0.5 mm) and far below the millimetre depths of a clamp.
  double stiction_min_stretch = 1e-5;
  // CollisionWorld's broad phase, m: pairs farther apart than this skip ODE's narrow phase
  // until something has moved by half of it (0: every pair tested at every evaluation). The
  // forces are the same either way; only the work differs.
  double broad_phase_margin = kDefaultBroadPhaseMargin;
  // The robot's pairs with a body part get their patch measured (contact_patch.h); false
  // gives them Hertz's disc for their radii, as every other pair has (the baseline of
  // `clampsim bench patch`).
  bool measure_patches = true;
  // Pairs never checked, by name (a robot link, a body part or an environment part each).
  std::vector<std::pair<std::string, std::string>> excluded_pairs;
};

class ContactModel {
 public:
  // Adds the force element for the robot's collision shapes (URDF <collision>).
  ContactModel(const robot::Robot& robot, const std::vector<EnvironmentPart>& parts,
               const std::vector<BodyPartGeometry>& body_parts, const ContactOptions& options,
               const SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem* forces);
  ~ContactModel();
  ContactModel(const ContactModel&) = delete;
  ContactModel& operator=(const ContactModel&) = delete;

  // Every touching pair at a state realized to Velocity, in a deterministic order. A pair of two
  // geoms that never move (a fixed body part on the wall, a held person's trunk) exerts no force
  // and is left out, unless `fixed_pairs` (the start's overlap check).
  std::vector<PairReport> CalcContacts(const SimTK::State& state, bool fixed_pairs = false) const;
  const std::vector<EnvironmentPart>& parts() const;

  // With FrictionModel::kStiction, after each control step, on its end state (realized to
  // Velocity): every touching pair sticks where it is now, with its stretch kept (slipped
  // pairs keep only the stretch the Coulomb limit holds), and pairs no longer touching forget
  // theirs. Within a control step the anchors stay fixed, so the force is a function of the
  // state for the integrator. Does nothing with the regularized model.
  void UpdateStiction(const SimTK::State& state);
  // Forgets every anchor (a state set from outside: its contacts start without stretch).
  void ResetStiction();

  struct Impl;  // internal; shared with the Simbody force element

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace clampsim::contact
