#include "contact/contact_model.h"

#include <algorithm>
#include <cmath>

#include <Simbody.h>

#include "common/error.h"
#include "contact/contact_patch.h"
#include "robot/robot.h"
#include "robot/simbody_frames.h"

namespace clampsim::contact {
namespace {

constexpr int kRobotGroup = 0;
constexpr int kEnvironmentGroup = 1;
constexpr int kBodyPartGroup = 2;
constexpr double kPi = 3.14159265358979323846;
const double kProbeRadius = std::sqrt(1e-4 / kPi);  // m, see TissueModulus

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

// A primitive of a collision mesh as an ODE shape and its pose in the mesh's frame G.
std::pair<Shape, Eigen::Isometry3d> ToShape(const robot::CollisionPrimitive& p) {
  Eigen::Isometry3d X_GP = Eigen::Isometry3d::Identity();
  X_GP.translation() = (p.p0_G + p.p1_G) / 2;
  const Eigen::Vector3d axis = p.p1_G - p.p0_G;
  const double length = axis.norm();
  if (length > 0)  // ODE's capsules and cylinders lie along their frame's z axis
    X_GP.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
                        .toRotationMatrix();
  if (p.kind == robot::CollisionPrimitive::Kind::kCylinder)
    return {Shape::Cylinder(p.radius, length, p.edge_radius), X_GP};
  return {length > 0 ? Shape::Capsule(p.radius, length) : Shape::Sphere(p.radius), X_GP};
}

}  // namespace

Shape TissueShape(const Shape& shape) {
  // Tissue has no sharp edge: a body part's box stands in for a hand, a foot or a trunk, and
  // collides with its edges rounded. Assumption: at half the box's smallest side, at most
  // 15 mm (half the thickness of the thesis' box hand, 3 cm; Table 3.3's m_hand).
  constexpr double kTissueEdgeRadius = 0.015;  // m
  Shape collided = shape;
  if (shape.type == ShapeType::kBox && shape.edge_radius == 0)
    collided.edge_radius = std::min(0.5 * shape.size.minCoeff(), kTissueEdgeRadius);
  return collided;
}

struct ContactModel::Impl {
  const SimTK::SimbodyMatterSubsystem* matter = nullptr;
  std::vector<EnvironmentPart> parts;
  ContactOptions options;
  // ODE geoms hold poses: updating them is a cache write, invisible to Simbody's State.
  mutable CollisionWorld world;
  // Every geom, indexed by its CollisionWorld id.
  struct Geom {
    std::string name;
    SimTK::MobilizedBodyIndex body;  // Ground for static geoms
    SimTK::Transform X_BG;
    bool moving;
    bool tissue;  // a body part's geom: its pairs stick at tissue_stiction_ratio
    // The geom's materials: one (robot, environment, a body part without areas) or one per
    // body area, at slots [first_slot, first_slot + areas.size()) of `materials`.
    int first_slot = 0;
    std::vector<std::string> areas;  // body-area ids, empty: one material, no area
    const std::function<int(const Eigen::Vector3d&)>* area_at = nullptr;  // null: area 0
    int unit = 0;  // the geom's contact unit: one per compound, else one per geom
  };
  int num_units = 0;
  std::vector<int> compound_unit;  // unit of each compound id
  std::vector<Geom> geoms;
  std::vector<BodyPartGeometry> body_parts;  // owns the area_at functions geoms point to
  std::vector<Material> materials;           // per slot
  std::vector<Material> combined;  // Combine(a, b) for slots a, b at [a * materials.size() + b]

  // One touching pair at a state; names stay in `geoms` so that no evaluation copies strings.
  struct Evaluated {
    int geom_a, geom_b;
    int pair;  // index of the pair's material in `combined`
    int area;  // the body-area index on whichever side has areas; -1: none
    ContactPatch patch;
    double normal_force;
    Eigen::Vector3d f_C_W;
    SimTK::MobilizedBodyIndex body_a, body_b;
    SimTK::Vec3 p_A, p_B;  // contact point in each body's frame
    int key;               // the pair of contact units, for its stiction anchor
    Eigen::Vector3d s_t;   // stiction stretch, W (zero without an anchor or with regularized)
    double k_t;            // stiction stiffness, N/m
  };
  // Stiction anchors (FrictionModel::kStiction): per touching pair of units, the material
  // points of both bodies whose offset is the pair's stretch, sorted by key.
  struct Anchor {
    int key;
    SimTK::Vec3 a_A, a_B;  // in the frames of body a and body b
  };
  std::vector<Anchor> anchors, next_anchors;

  const Anchor* FindAnchor(int key) const {
    const auto it = std::lower_bound(anchors.begin(), anchors.end(), key,
                                     [](const Anchor& a, int k) { return a.key < k; });
    return it != anchors.end() && it->key == key ? &*it : nullptr;
  }
  // Scratch of Evaluate, grown once to the scene's size: the force path does not allocate.
  mutable std::vector<ContactPatch> patches;
  mutable std::vector<Evaluated> evaluated;
  // The configuration `patches` were collided at (CollidePatches).
  mutable bool patches_valid = false;
  mutable double patches_t = 0;
  mutable SimTK::Vector patches_q;

  // Adds a geom with one material, or (`part` given, with areas) one material per body area.
  void Add(const Shape& shape, int group, const std::string& name,
           SimTK::MobilizedBodyIndex body, const SimTK::Transform& X_BG, const Material& m,
           int compound = -1, const BodyPartGeometry* part = nullptr) {
    const bool moving = body != SimTK::GroundIndex;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (!moving) X = robot::ToIsometry(X_BG);
    const Shape collided = group == kBodyPartGroup ? TissueShape(shape) : shape;
    const int id = world.Add(collided, group, X, compound);
    geoms.resize(id + 1);
    Geom& g = geoms[id];
    g.name = name;
    g.body = body;
    g.X_BG = X_BG;
    g.moving = moving;
    g.tissue = group == kBodyPartGroup;
    g.first_slot = static_cast<int>(materials.size());
    if (compound >= 0) {
      if (compound >= static_cast<int>(compound_unit.size())) compound_unit.resize(compound + 1, -1);
      if (compound_unit[compound] < 0) compound_unit[compound] = num_units++;
      g.unit = compound_unit[compound];
    } else {
      g.unit = num_units++;
    }
    if (part && !part->areas.empty()) {
      g.areas = part->areas;
      materials.insert(materials.end(), part->area_materials.begin(), part->area_materials.end());
      if (part->area_at) g.area_at = &part->area_at;
    } else {
      materials.push_back(m);
    }
  }

  void Finish() {
    const size_t n = materials.size();
    combined.resize(n * n);
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b) combined[a * n + b] = Combine(materials[a], materials[b]);
  }

  // The area of geom g at the point p_B (in g's body frame): 0 for a geom of one material.
  int AreaAt(const Geom& g, const SimTK::Vec3& p_B) const {
    if (!g.area_at) return 0;
    const Eigen::Vector3d p_G = ToEigen(~g.X_BG * p_B);
    const int area = (*g.area_at)(p_G);
    if (area < 0 || area >= static_cast<int>(g.areas.size()))
      throw Error("contact: body part '" + g.name + "': area_at returned " + std::to_string(area) +
                  " for " + std::to_string(g.areas.size()) + " areas");
    return area;
  }

  // The touching pairs' patches at s: collided afresh only when the configuration differs
  // from the last call's. The patches are a function of the bodies' poses, so of (t, q) (t for
  // prescribed motion). After each control step the step's final state is asked for three
  // times (to re-anchor stiction, for the contact report, and by the next step's first stage):
  // one collision serves them.
  void CollidePatches(const SimTK::State& s) const {
    const SimTK::Vector& q = s.getQ();
    if (patches_valid && s.getTime() == patches_t && q.size() == patches_q.size()) {
      bool same = true;
      for (int i = 0; i < q.size() && same; ++i) same = q[i] == patches_q[i];
      if (same) return;
    }
    // A body's geoms are added one after another: read its pose (a cache access) once.
    SimTK::MobilizedBodyIndex last;
    const SimTK::Transform* X_WB = nullptr;
    for (size_t id = 0; id < geoms.size(); ++id) {
      const Geom& g = geoms[id];
      if (!g.moving) continue;
      if (!X_WB || g.body != last) {
        X_WB = &matter->getMobilizedBody(g.body).getBodyTransform(s);
        last = g.body;
      }
      world.SetPose(static_cast<int>(id), robot::ToIsometry(*X_WB * g.X_BG));
    }
    patches.clear();
    for (const auto& [group_a, group_b] : {std::pair{kRobotGroup, kEnvironmentGroup},
                                           std::pair{kRobotGroup, kBodyPartGroup},
                                           std::pair{kBodyPartGroup, kEnvironmentGroup}}) {
      world.Collide(group_a, group_b, &patches);
    }
    patches_valid = true;
    patches_t = s.getTime();
    patches_q = q;
  }

  // (q, u) => patches => forces, for every checked pair of groups; the result lives in
  // `evaluated` until the next call. Pairs of two fixed geoms only with `fixed_pairs`.
  const std::vector<Evaluated>& Evaluate(const SimTK::State& s, bool fixed_pairs = false) const {
    CollidePatches(s);
    evaluated.clear();
    for (const ContactPatch& patch : patches) {
      const Geom& a = geoms[patch.geom_a];
      const Geom& b = geoms[patch.geom_b];
      if (!a.moving && !b.moving && !fixed_pairs) continue;  // e.g. a fixed body part on the wall
      const SimTK::MobilizedBody& body_a = matter->getMobilizedBody(a.body);
      const SimTK::MobilizedBody& body_b = matter->getMobilizedBody(b.body);
      const SimTK::Vec3 p_W = ToVec3(patch.p_WC);
      Evaluated e;
      e.geom_a = patch.geom_a;
      e.geom_b = patch.geom_b;
      e.patch = patch;
      e.body_a = a.body;
      e.body_b = b.body;
      // Each body's pose and velocity read once (a cache access each); the station formulas
      // are MobilizedBody's findStation* ones, term for term.
      const SimTK::Transform& X_WA = body_a.getBodyTransform(s);
      const SimTK::Transform& X_WB = body_b.getBodyTransform(s);
      e.p_A = ~X_WA * p_W;
      e.p_B = ~X_WB * p_W;
      // The tissue at the contact point: the material of the body area it falls in (body
      // parts never touch each other, so at most one side has areas).
      const int area_a = AreaAt(a, e.p_A), area_b = AreaAt(b, e.p_B);
      e.area = !a.areas.empty() ? area_a : !b.areas.empty() ? area_b : -1;
      e.pair = (a.first_slot + area_a) * static_cast<int>(materials.size()) + b.first_slot + area_b;
      const Material& m = combined[e.pair];
      // Relative velocity of a's material point against b's at the contact point.
      const SimTK::SpatialVec& V_WA = body_a.getBodyVelocity(s);
      const SimTK::SpatialVec& V_WB = body_b.getBodyVelocity(s);
      const Eigen::Vector3d v = ToEigen((V_WA[1] + V_WA[0] % (X_WA.R() * e.p_A)) -
                                        (V_WB[1] + V_WB[0] % (X_WB.R() * e.p_B)));
      const double depth_rate = -v.dot(patch.n_W);
      const double f_n = CalcNormalForce(m, patch.depth, depth_rate);
      const Eigen::Vector3d v_t = v - v.dot(patch.n_W) * patch.n_W;
      e.key = a.unit * num_units + b.unit;
      e.s_t.setZero();
      e.k_t = 0;
      Eigen::Vector3d f_t;
      if (options.friction_model == FrictionModel::kStiction) {
        double c_t = 0;
        const double ratio =
            a.tissue || b.tissue ? options.tissue_stiction_ratio : options.stiction_ratio;
        CalcStictionGains(m, patch.depth, ratio, options.stiction_min_stretch, &e.k_t, &c_t);
        if (const Anchor* anchor = FindAnchor(e.key)) {
          const Eigen::Vector3d s_W = ToEigen(X_WA * anchor->a_A - X_WB * anchor->a_B);
          e.s_t = s_W - s_W.dot(patch.n_W) * patch.n_W;
        }
        f_t = CalcStictionForce(m.friction, f_n, e.s_t, v_t, e.k_t, c_t);
      } else {
        f_t = CalcFrictionForce(m.friction, f_n, v_t, options.v_slip);
      }
      e.normal_force = f_n;
      e.f_C_W = f_n * patch.n_W + f_t;
      evaluated.push_back(e);
    }
    return evaluated;
  }

  // The radius a patch the rays miss is given (contact_patch.h): Hertz's equivalent radius
  // sqrt(R_a R_b) of two crossed round surfaces (Johnson 1985, section 4.2), each geom's own
  // (collision_world.h curvature_radius: a capsule's, a tissue box's rounded edge), a geom
  // without one taking half the pair's reach.
  double FallbackRadius(int geom_a, int geom_b) const {
    const double reach = 0.5 * world.PairReach(geom_a, geom_b);
    const double r_a = std::min(world.curvature_radius(geom_a), reach);
    const double r_b = std::min(world.curvature_radius(geom_b), reach);
    return std::sqrt(r_a * r_b);
  }

  // A pair with a mesh: at least Hertz's disc for the radii it stands for (`disc_radius`, the
  // FallbackRadius with the mesh's smallest curvature radius; HertzDisc for the force with the
  // tissue's modulus, else at the pair's depth), the patch of the smooth surface where the rays
  // see one facet's corner. Primitives are measured exactly: none.
  double MinPatchArea(const Evaluated& e, double disc_radius, double modulus) const {
    if (!world.is_mesh(e.geom_a) && !world.is_mesh(e.geom_b)) return 0;
    // A sharp box's edge may be what touches: no bound (a plane, flat, takes the reach).
    for (const int g : {e.geom_a, e.geom_b})
      if (world.is_sharp_box(g)) return 0;
    return HertzDisc(e.patch.depth, e.normal_force, disc_radius, modulus).area;
  }

  // The effective modulus E* of the tissue side of a pair (0: no tissue, or a contact law that
  // is not linear): from its contact stiffness k (a body area's 2 k_eff, scene_assembly.cpp:
  // the two sides of a clamp in series give k_eff) as a rigid flat punch's, k = 2 a E*
  // (Boussinesq; Johnson 1985, ch. 3). Assumption: the punch of 1 cm^2 (a = 5.64 mm), the
  // area over which Table A.2's pain thresholds are stated (N/cm^2) and the probe size of a
  // pressure algometer.
  double TissueModulus(const Evaluated& e) const {
    for (const int id : {e.geom_a, e.geom_b}) {
      const Geom& g = geoms[id];
      if (!g.tissue) continue;
      const Material& m = materials[g.first_slot + (g.areas.empty() || e.area < 0 ? 0 : e.area)];
      if (m.exponent != 1) return 0;
      return m.stiffness / (2 * kProbeRadius);
    }
    return 0;
  }

  PairReport Report(const Evaluated& e) const {
    PairReport r;
    r.link = geoms[e.geom_a].name;
    r.part = geoms[e.geom_b].name;
    r.p_WC = e.patch.p_WC;
    r.n_W = e.patch.n_W;
    r.depth = e.patch.depth;
    r.normal_force = e.normal_force;
    r.f_C_W = e.f_C_W;
    // The pressure that ISO/TS 15066 judges is the robot's on a body part: those pairs' patches
    // are measured. Any other pair (a body part on the wall, a link on the table) gets Hertz's
    // disc for its radii at its depth, an area but not a measured one.
    const bool judged = options.measure_patches &&
                        ((world.group(e.geom_a) == kRobotGroup && geoms[e.geom_b].tissue) ||
                         (world.group(e.geom_b) == kRobotGroup && geoms[e.geom_a].tissue));
    const double disc_radius = FallbackRadius(e.geom_a, e.geom_b);
    const double modulus = TissueModulus(e);
    const PatchPressure patch =
        judged ? EstimatePatch(
                     [&](const Eigen::Vector3d& p_W) {
                       return world.Overlap(e.geom_a, e.geom_b, e.patch.n_W, p_W);
                     },
                     e.patch.p_WC, e.patch.n_W, e.patch.depth, e.normal_force,
                     world.PairReach(e.geom_a, e.geom_b), disc_radius,
                     MinPatchArea(e, disc_radius, modulus), modulus)
               : HertzDisc(e.patch.depth, e.normal_force, disc_radius, modulus);
    r.area = patch.area;
    r.pressure = patch.mean_pressure;
    r.peak_pressure = patch.peak_pressure;
    if (e.area >= 0) {
      const Geom& g = geoms[geoms[e.geom_a].areas.empty() ? e.geom_b : e.geom_a];
      r.body_area = g.areas[e.area];
    }
    return r;
  }

  // k d^(n+1) / (n+1) of a pair, and its stiction spring's k_t |s_t|^2 / 2 up to what the
  // Coulomb limit holds.
  double ElasticEnergy(const Evaluated& e) const {
    const Material& m = combined[e.pair];
    double energy = m.stiffness * std::pow(e.patch.depth, m.exponent + 1) / (m.exponent + 1);
    if (e.k_t > 0) {
      const double f_spring = std::min(e.k_t * e.s_t.norm(), m.friction * e.normal_force);
      energy += f_spring * f_spring / (2 * e.k_t);
    }
    return energy;
  }

  // The anchors of the touching pairs at s (ContactModel::UpdateStiction).
  void UpdateAnchors(const SimTK::State& s) {
    next_anchors.clear();
    for (const Evaluated& e : Evaluate(s)) {
      if (!(e.normal_force > 0)) continue;
      const double limit = combined[e.pair].friction * e.normal_force;
      Eigen::Vector3d s_t = e.s_t;
      const double stretch = s_t.norm();
      if (e.k_t * stretch > limit) s_t *= limit / (e.k_t * stretch);  // slipped
      const SimTK::MobilizedBody& body_b = matter->getMobilizedBody(e.body_b);
      next_anchors.push_back(
          {e.key, e.p_A, body_b.findStationAtGroundPoint(s, ToVec3(e.patch.p_WC - s_t))});
    }
    std::sort(next_anchors.begin(), next_anchors.end(),
              [](const Anchor& x, const Anchor& y) { return x.key < y.key; });
    anchors.swap(next_anchors);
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
      const SimTK::Vec3 f_W = ToVec3(e.f_C_W);
      model_->matter->getMobilizedBody(e.body_a).applyForceToBodyPoint(s, e.p_A, f_W,
                                                                       body_forces);
      if (e.body_b != SimTK::GroundIndex) {
        model_->matter->getMobilizedBody(e.body_b).applyForceToBodyPoint(s, e.p_B, -f_W,
                                                                         body_forces);
      }
    }
  }

  // Elastic energy stored in the contacts, k d^(n+1) / (n+1), so that total energy is
  // meaningful while touching (the dissipative and friction parts store none).
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;
    for (const auto& e : model_->Evaluate(s)) pe += model_->ElasticEnergy(e);
    return pe;
  }

  bool dependsOnlyOnPositions() const override { return false; }

 private:
  std::shared_ptr<const ContactModel::Impl> model_;
};

}  // namespace

ContactModel::ContactModel(const robot::Robot& robot, const std::vector<EnvironmentPart>& parts,
                           const std::vector<BodyPartGeometry>& body_parts,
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
  if (!(options.stiction_ratio > 0) || !std::isfinite(options.stiction_ratio))
    throw Error("contact: stiction_ratio must be a finite number > 0");
  if (!(options.tissue_stiction_ratio > 0) || !std::isfinite(options.tissue_stiction_ratio))
    throw Error("contact: tissue_stiction_ratio must be a finite number > 0");
  if (!(options.stiction_min_stretch >= 0) || !std::isfinite(options.stiction_min_stretch))
    throw Error("contact: stiction_min_stretch must be a finite number >= 0 (m)");
  im.world.SetBroadPhaseMargin(options.broad_phase_margin);
  const robot::RobotDescription& d = robot.description();
  int next_compound = 0;
  for (size_t l = 0; l < d.links.size(); ++l) {
    const robot::LinkBody frame = robot::GetLinkBody(robot, static_cast<int>(l));
    for (const auto& c : d.links[l].collisions) {
      const SimTK::Transform X_BG = frame.X_BL * robot::ToTransform(c.X_LG);
      if (c.primitives.empty()) {
        im.Add(ToShape(c), kRobotGroup, d.links[l].name, frame.body, X_BG, options.robot_material);
        continue;
      }
      // The mesh's primitives collide analytically, as one compound: one patch per partner,
      // as the mesh itself gave.
      for (const robot::CollisionPrimitive& p : c.primitives) {
        const auto [shape, X_GP] = ToShape(p);
        im.Add(shape, kRobotGroup, d.links[l].name, frame.body,
               X_BG * robot::ToTransform(X_GP), options.robot_material, next_compound);
      }
      ++next_compound;
    }
  }
  std::vector<std::string> names;
  auto unique = [&names](const std::string& name) {
    for (const auto& n : names)
      if (n == name) throw Error("contact: two parts are named '" + name + "'");
    names.push_back(name);
  };
  for (const EnvironmentPart& p : parts) {
    unique(p.name);
    p.material.Validate("environment part '" + p.name + "'");
    im.Add(p.shape, kEnvironmentGroup, p.name, SimTK::GroundIndex,
           robot::ToTransform(p.X_WP), p.material);
  }
  im.body_parts = body_parts;  // stable from here: geoms point to their area_at
  for (const BodyPartGeometry& b : im.body_parts) {
    unique(b.name);
    const std::string where = "body part '" + b.name + "'";
    b.material.Validate(where);
    if (b.area_materials.size() != b.areas.size())
      throw Error("contact: " + where + ": area_materials has " +
                  std::to_string(b.area_materials.size()) + " entries for " +
                  std::to_string(b.areas.size()) + " areas (must be parallel)");
    for (size_t k = 0; k < b.areas.size(); ++k) {
      if (b.areas[k].empty()) throw Error("contact: " + where + ": areas[" + std::to_string(k) + "] is empty");
      for (size_t j = 0; j < k; ++j)
        if (b.areas[j] == b.areas[k])
          throw Error("contact: " + where + ": area '" + b.areas[k] + "' is listed twice in areas");
      b.area_materials[k].Validate(where + " area_materials['" + b.areas[k] + "']");
    }
    im.Add(b.shape, kBodyPartGroup, b.name, SimTK::MobilizedBodyIndex(b.body),
           robot::ToTransform(b.X_BG), b.material, -1, &b);
  }
  for (const auto& [first, second] : options.excluded_pairs) {
    int matched = 0;
    for (size_t a = 0; a < im.geoms.size(); ++a) {
      for (size_t b = 0; b < im.geoms.size(); ++b) {
        if (im.geoms[a].name == first && im.geoms[b].name == second) {
          im.world.ExcludePair(static_cast<int>(a), static_cast<int>(b));
          ++matched;
        }
      }
    }
    if (matched == 0)
      throw Error("contact: excluded pair ('" + first + "', '" + second + "') names no bodies");
  }
  im.Finish();
  SimTK::Force::Custom(*forces, new ContactForceElement(impl_));
}

ContactModel::~ContactModel() = default;

std::vector<PairReport> ContactModel::CalcContacts(const SimTK::State& state, bool fixed_pairs) const {
  std::vector<PairReport> out;
  for (const auto& e : impl_->Evaluate(state, fixed_pairs)) out.push_back(impl_->Report(e));
  return out;
}

const std::vector<EnvironmentPart>& ContactModel::parts() const { return impl_->parts; }

void ContactModel::ResetStiction() { impl_->anchors.clear(); }

void ContactModel::UpdateStiction(const SimTK::State& state) {
  if (impl_->options.friction_model == FrictionModel::kStiction) impl_->UpdateAnchors(state);
}

}  // namespace clampsim::contact
