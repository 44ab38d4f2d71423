#pragma once
// What a snapshot draws, taken from a Simulation at one instant: every solid (robot,
// environment, body parts, the human's segment geometries) as a triangle mesh with its world
// pose and colour, and the overlays asked for (zones, contacts with their
// forces, the controller's joint target as a ghost robot). Building a view only reads the
// simulation, so snapshots never change a run's results. A SceneFrame holds the varying part
// of one instant (q, body-part positions, contacts, ...): frames are captured during a run
// at little cost and drawn after it, so rendering stays out of the run's real-time factor.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "clamp/obb.h"
#include "contact/contact_model.h"
#include "geometry/mesh.h"

namespace clampsim::sim {
class Simulation;
}

namespace clampsim::render {

// Overlays that can be switched on; names as in Lua: "zones", "contacts", "target", "label".
struct Overlays {
  bool zones = false;
  bool contacts = false;
  bool target = false;
  bool label = false;  // "t = 1.234 s  <run name>" in the top-left corner
  bool clamp = false;  // the clamp monitor's dangerous leaf pairs, one box on each side
  // m of arrow per N of contact force; 0: automatic, the largest arrow about half the size of
  // what the "auto" camera frames (at most 2e-3 m/N), so arrows stay in the frame.
  double arrow_scale = 0;
  static Overlays FromNames(const std::vector<std::string>& names);  // throws on unknown names
  static std::vector<std::string> Names();
};

struct DrawItem {
  std::shared_ptr<const geometry::TriangleMesh> mesh;  // in the item's own frame
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  Eigen::Vector4d rgba = Eigen::Vector4d(0.8, 0.8, 0.8, 1);  // alpha < 1: drawn translucent
  bool unbounded = false;  // planes: left out of the automatic camera framing
  bool on_top = false;     // overlays that stay visible through solids (contact points)
  bool focus = false;      // framed by the "auto" camera: end-effector, body parts, contacts
  bool ghost_hidden = false;  // depth-tested, and its hidden parts drawn faint (force arrows)
  // What the item draws: a robot link's, an environment part's, a body part's or a human
  // segment geometry's name (as contacts name them); empty for overlays, which hide nothing.
  std::string owner = {};
};

// A contact of the instant, as the cameras that look at contacts need it.
struct ViewContact {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::string link, part;   // PairReport's names
  double normal_force = 0;  // N
  double area = 0;          // m^2, the patch's
};

struct SceneView {
  std::vector<DrawItem> items;
  std::string label;  // drawn in the top-left corner when not empty
  std::vector<ViewContact> contacts;
};

// The first solid a ray meets: the opaque items with an owner (the robot, the environment,
// the body parts, the human; not overlays, not a translucent ghost), triangle by triangle
// (Moller and Trumbore 1997), from `origin` along the unit `dir` within `length` m. item -1
// when it meets none; t its distance.
struct ViewHit {
  int item = -1;
  double t = 0;
};
ViewHit CastViewRay(const SceneView& view, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& dir, double length);
// The contact the contact cameras look at: the largest normal force (nullptr without one).
const ViewContact* MainContact(const SceneView& view);

// The varying state of one instant, as much as a view needs.
struct SceneFrame {
  double t = 0;
  Eigen::VectorXd q;                              // robot (empty: no robot)
  std::vector<Eigen::Vector3d> p_WP;              // parallel to sim.body_parts()
  std::vector<Eigen::Isometry3d> X_WS;            // parallel to the human's segments
  std::vector<contact::PairReport> contacts;
  std::vector<std::pair<clamp::Obb, clamp::Obb>> danger_boxes;  // clamp monitor's pairs
  Eigen::VectorXd q_d;                            // controller's target (empty: none)
};

// The state now; `contacts` when the caller has them already (the same step's).
SceneFrame CaptureFrame(sim::Simulation& sim, const Overlays& overlays,
                        const std::vector<contact::PairReport>* contacts = nullptr);

// The names contacts give the body parts (PairReport::part of a robot link's contact): the
// body parts', then the human's segment geometries' (pelvis, ..., forearm_r, fingers_r, ...).
std::vector<std::string> BodyPartNames(const sim::Simulation& sim);

// |sum of f_C_W| over the contacts on part `name` (the robot's force on it, as the logged
// contact.<name>.force); an empty name sums every contact's |f_C_W|.
double ContactForceOn(const std::vector<contact::PairReport>& contacts, const std::string& name);

// The robot at q (links' meshes, or their collision shapes when a link has no mesh); the last
// two links (the end-effector) are marked as focus when `focus_end_effector`.
void AddRobot(const sim::Simulation& sim, const Eigen::VectorXd& q, const Eigen::Vector4d& rgba,
              SceneView* view, bool focus_end_effector = false);
// Robot, environment, body parts and the human's segment geometries (skin-coloured, like the
// body parts, and focus) of a frame, plus the overlays. The label, when asked for, reads
// "t = 1.234 s  F = 52.1 N  <run>" (F: the largest force on a body part or human segment
// geometry, or the summed contact force without either).
SceneView BuildSceneView(const sim::Simulation& sim, const SceneFrame& frame,
                         const Overlays& overlays);
// The same for the state now.
SceneView BuildSceneView(sim::Simulation& sim, const Overlays& overlays);

// The box around every focus item (false when there is none), and the radius of its
// bounding sphere (at least kMinFocusRadius; 0.5 m without focus items).
constexpr double kMinFocusRadius = 0.12;  // m: a hand-sized scene still shows its neighbourhood
bool FocusBounds(const SceneView& view, Eigen::Vector3d* lo, Eigen::Vector3d* hi);
double FocusRadius(const SceneView& view);

// Shared meshes: files are loaded once per process.
std::shared_ptr<const geometry::TriangleMesh> CachedMesh(const std::string& path);
// Unit primitives used for shapes and overlays.
std::shared_ptr<const geometry::TriangleMesh> BoxMesh(const Eigen::Vector3d& size);
// An arrow from the origin along +z, of the given length, shaft radius r.
geometry::TriangleMesh ArrowMesh(double length, double r);

}  // namespace clampsim::render
