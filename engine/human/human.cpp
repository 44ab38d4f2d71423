#include "human/human.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::human {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Clearance between the soles and the floor (and the seat) at the start, m: the base holds
// the person, and the start must not overlap the environment.
constexpr double kFloorClearance = 0.002;

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

double Get(const std::map<std::string, double>& m, const std::string& key, const std::string& what) {
  const auto it = m.find(key);
  if (it == m.end()) throw Error("human table: " + what + " '" + key + "' missing");
  return it->second;
}

// Inertia of a uniform solid about its centre: elliptic cylinder of semi-axes a (x), b (y),
// height h (z).
Eigen::Matrix3d EllipticCylinderInertia(double m, double a, double b, double h) {
  return Eigen::Vector3d(m * (b * b / 4 + h * h / 12), m * (a * a / 4 + h * h / 12),
                         m * (a * a + b * b) / 4)
      .asDiagonal();
}

// Adds a point mass distribution (m, com, inertia about its com) to an accumulated one.
void AddMass(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c, double* M,
             Eigen::Vector3d* C, Eigen::Matrix3d* I_C) {
  const double total = *M + m;
  const Eigen::Vector3d com = (*M * *C + m * c) / total;
  // Both inertias to the new centre (parallel axes), then summed.
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  *I_C = *I_C + shift(*M, *C - com) + I_c + shift(m, c - com);
  *C = com;
  *M = total;
}

// A limb's inertia about its centre of mass: Winter's radius of gyration across the axis;
// along it, a solid cylinder of the limb's radius (Winter gives none).
Eigen::Matrix3d LimbInertia(double m, double gyration_length, double r) {
  const double transverse = m * gyration_length * gyration_length;
  return Eigen::Vector3d(transverse, transverse, 0.5 * m * r * r).asDiagonal();
}

// The radius of a cylinder of the segment's mass, density and length.
double VolumeRadius(double m, double density, double length) {
  return std::sqrt(m / (density * kPi * length));
}

SegmentGeometry Geometry(const std::string& name, const contact::Shape& shape,
                         const Eigen::Vector3d& p_SG, const std::string& region) {
  SegmentGeometry g;
  g.name = name;
  g.shape = shape;
  g.X_SG.translation() = p_SG;
  g.region = region;
  return g;
}

SegmentGeometry MeshGeometry(const std::string& name, geometry::TriangleMesh mesh,
                             const Eigen::Vector3d& p_SG, const std::string& region) {
  SegmentGeometry g = Geometry(name, contact::Shape::Mesh(""), p_SG, region);
  g.mesh = std::move(mesh);
  return g;
}

// Capsule along the segment from its joint (z = 0) to z = -length, reaching half its radius
// past each end (the caps overlap the neighbours, which never collide with it).
SegmentGeometry LimbCapsule(const std::string& name, double r, double length,
                            const std::string& region) {
  return Geometry(name, contact::Shape::Capsule(r, std::max(length - r, 1e-3)),
                  Eigen::Vector3d(0, 0, -length / 2), region);
}

// Which of a box's faces a point in its frame is on: 0 +-x, 1 +-y, 2 +-z (the nearest plane
// relative to the half sides).
int BoxFace(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d rel = p.cwiseAbs().cwiseQuotient(half);
  int face = 0;
  if (rel.y() > rel(face)) face = 1;
  if (rel.z() > rel(face)) face = 2;
  return face;
}

}  // namespace

const std::vector<std::string>& DimensionNames() {
  static const std::vector<std::string> names = {
      "stature",          "shoulder_height",   "elbow_height",
      "sitting_height",   "popliteal_height",  "elbow_grip_length",
      "buttock_knee_length", "body_depth",     "thigh_height"};
  return names;
}

const std::vector<std::string>& SegmentNames() {
  static const std::vector<std::string> names = {"head_neck", "thorax", "abdomen", "pelvis",
                                                 "upper_arm", "forearm", "hand",   "thigh",
                                                 "shank",     "foot"};
  return names;
}

const std::vector<std::string>& ProportionNames() {
  static const std::vector<std::string> names = {"head_height",  "hand_length", "shoulder_breadth",
                                                 "hip_breadth",  "foot_length", "foot_breadth",
                                                 "ankle_height"};
  return names;
}

const std::vector<std::string>& AssumptionNames() {
  static const std::vector<std::string> names = {
      "head_breadth",   "head_depth",    "neck_radius",   "palm_length",   "hand_breadth",
      "hand_thickness", "thumb_length",  "thumb_radius",  "grip_axis",     "thorax_height",
      "abdomen_height", "pelvis_height", "thorax_depth",  "abdomen_depth", "pelvis_depth",
      "heel"};
  return names;
}

const std::vector<std::string>& JointNames() {
  static const std::vector<std::string> names = {"neck", "shoulder", "elbow", "wrist", "hip", "knee"};
  return names;
}

int HumanModel::FindSegment(const std::string& name) const {
  for (size_t i = 0; i < segments.size(); ++i)
    if (segments[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> HumanModel::CoordinateNames() const {
  std::vector<std::string> names;
  for (const Segment& s : segments)
    for (const Coordinate& c : s.coordinates) names.push_back(c.name);
  return names;
}

Eigen::Isometry3d RestJointPose(const Segment& s) {
  Eigen::Matrix3d R_FM = Eigen::Matrix3d::Identity();
  const auto& c = s.coordinates;
  for (size_t k = 0; k < c.size(); ++k) {
    const int axis = s.joint_type == JointType::kPin ? 2 : static_cast<int>(k);
    R_FM = R_FM * Eigen::AngleAxisd(c[k].rest / c[k].sign, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = s.p_PJ;
  X.linear() = s.R_HF * R_FM * s.R_HF.transpose();
  return X;
}

std::vector<Eigen::Isometry3d> RestPoses(const HumanModel& model) {
  std::vector<Eigen::Isometry3d> X_HS;
  for (const Segment& s : model.segments) {
    if (s.parent < 0) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = model.p_HB;
      X_HS.push_back(X);
    } else {
      X_HS.push_back(X_HS[s.parent] * RestJointPose(s));
    }
  }
  return X_HS;
}

Eigen::AlignedBox3d GeometryBounds(const SegmentGeometry& g) {
  Eigen::AlignedBox3d box;
  const Eigen::Vector3d& size = g.shape.size;
  switch (g.shape.type) {
    case contact::ShapeType::kBox: box.extend(size / 2); box.extend(-size / 2); break;
    case contact::ShapeType::kSphere: box.extend(Eigen::Vector3d::Constant(size.x()));
                                      box.extend(Eigen::Vector3d::Constant(-size.x())); break;
    case contact::ShapeType::kCapsule:
    case contact::ShapeType::kCylinder: {
      const double half = size.y() / 2 + (g.shape.type == contact::ShapeType::kCapsule ? size.x() : 0);
      box.extend(Eigen::Vector3d(size.x(), size.x(), half));
      box.extend(Eigen::Vector3d(-size.x(), -size.x(), -half));
      break;
    }
    default:
      for (const auto& v : g.mesh.vertices) box.extend(v);
  }
  return box;
}

geometry::TriangleMesh MakeRoundedEllipticCylinder(double a, double b, double h, double cap,
                                                   int around, int rings_per_cap) {
  if (!(a > 0 && b > 0 && h > 0 && cap > 0 && cap <= h / 2 + 1e-12) || around < 3 ||
      rings_per_cap < 1)
    throw Error("rounded elliptic cylinder: need a, b, h > 0 and 0 < cap <= h/2 (a = " +
                FormatExact(a) + ", b = " + FormatExact(b) + ", h = " + FormatExact(h) +
                ", cap = " + FormatExact(cap) + ")");
  const double straight = std::max(h / 2 - cap, 0.0);
  // Rings from the bottom up: (scale of the ellipse, z).
  std::vector<std::pair<double, double>> rings;
  for (int k = 1; k <= rings_per_cap; ++k) {
    const double phi = kPi / 2 * k / rings_per_cap;
    rings.emplace_back(std::sin(phi), -straight - cap * std::cos(phi));
  }
  if (straight > 1e-12) rings.emplace_back(1.0, straight);
  for (int k = rings_per_cap - 1; k >= 1; --k) {
    const double phi = kPi / 2 * k / rings_per_cap;
    rings.emplace_back(std::sin(phi), straight + cap * std::cos(phi));
  }
  geometry::TriangleMesh mesh;
  mesh.vertices.emplace_back(0, 0, -h / 2);
  for (const auto& [s, z] : rings)
    for (int j = 0; j < around; ++j) {
      const double theta = 2 * kPi * j / around;
      mesh.vertices.emplace_back(a * s * std::cos(theta), b * s * std::sin(theta), z);
    }
  const int top = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, h / 2);
  auto at = [around](int ring, int j) { return 1 + ring * around + (j % around); };
  const int n = static_cast<int>(rings.size());
  for (int j = 0; j < around; ++j) {
    mesh.triangles.emplace_back(0, at(0, j + 1), at(0, j));
    for (int r = 0; r + 1 < n; ++r) {
      mesh.triangles.emplace_back(at(r, j), at(r, j + 1), at(r + 1, j + 1));
      mesh.triangles.emplace_back(at(r, j), at(r + 1, j + 1), at(r + 1, j));
    }
    mesh.triangles.emplace_back(top, at(n - 1, j), at(n - 1, j + 1));
  }
  return mesh;
}

HumanModel BuildHuman(const Anthropometry& t, const HumanOptions& o) {
  HumanModel h;
  if (std::find(t.sexes.begin(), t.sexes.end(), o.sex) == t.sexes.end())
    throw Error("sim:human: sex = '" + o.sex + "': expected one of " + Join(t.sexes));
  const auto& by_percentile = t.dimensions.at(o.sex);
  const auto row = by_percentile.find(o.percentile);
  if (row == by_percentile.end()) {
    std::vector<std::string> valid;
    for (const auto& [p, unused] : by_percentile) valid.push_back(std::to_string(p));
    throw Error("sim:human: percentile = " + std::to_string(o.percentile) + " is not in the " +
                t.source + " tables for sex '" + o.sex + "': expected one of " + Join(valid));
  }
  const auto posture = t.postures.find(o.posture);
  if (posture == t.postures.end()) {
    std::vector<std::string> valid;
    for (const auto& [name, unused] : t.postures) valid.push_back(name);
    throw Error("sim:human: posture = '" + o.posture + "': expected one of " + Join(valid));
  }
  if (o.dominant != "right" && o.dominant != "left")
    throw Error("sim:human: dominant = '" + o.dominant + "': expected one of 'right', 'left'");
  h.sex = o.sex;
  h.percentile = o.percentile;
  h.posture = o.posture;
  h.dominant = o.dominant;
  h.dimensions = row->second;
  auto dim = [&](const std::string& k) { return Get(row->second, k, "dimension"); };
  const double H = dim("stature");
  h.stature = H;
  h.body_mass = Get(t.bmi, o.sex, "bmi of sex") * H * H;
  const double M = h.body_mass;
  auto P = [&](const std::string& k) { return Get(t.proportions, k, "proportion") * H; };
  auto A = [&](const std::string& k) { return Get(t.assumptions, k, "assumption"); };
  auto F = [&](const std::string& k) -> const SegmentFractions& {
    const auto it = t.segments.find(k);
    if (it == t.segments.end()) throw Error("human table: segment '" + k + "' missing");
    return it->second;
  };
  auto mass = [&](const std::string& k) { return F(k).mass * M; };

  // --- Lengths (README.md: the rules) ---
  const double hand_length = P("hand_length");
  const double palm_length = A("palm_length") * hand_length;
  const double finger_length = hand_length - palm_length;
  const double hand_breadth = A("hand_breadth") * hand_length;
  const double hand_thickness = A("hand_thickness") * hand_length;
  const double upper_arm = dim("shoulder_height") - dim("elbow_height");
  const double forearm = dim("elbow_grip_length") - A("grip_axis") * hand_length;
  const double ankle = P("ankle_height");
  const double thigh_height = dim("thigh_height");
  const double shank = dim("popliteal_height") + thigh_height / 2 - ankle;
  const double thigh = H - dim("sitting_height") - dim("popliteal_height");
  const double hip_height = ankle + shank + thigh;  // standing, hip joint above the floor
  const double seat_z = -thigh_height / 2;           // seat surface in the trunk frame
  const double trunk_height = dim("shoulder_height") - (hip_height - thigh_height / 2);
  const double shoulder_z = seat_z + trunk_height;
  const double head_height = P("head_height");
  const double head_breadth = A("head_breadth") * head_height;
  const double head_depth = A("head_depth") * head_height;
  const double neck_length = H - dim("shoulder_height") - head_height;
  const double neck_radius = A("neck_radius") * head_breadth;
  const double foot_length = P("foot_length"), foot_breadth = P("foot_breadth");
  if (!(upper_arm > 0 && forearm > 0 && shank > 0 && thigh > 0 && trunk_height > 0 &&
        neck_length > 0))
    throw Error("human table: the " + o.sex + " " + std::to_string(o.percentile) +
                "th percentile row gives a non-positive segment length");
  const double r_upper_arm = VolumeRadius(mass("upper_arm"), F("upper_arm").density, upper_arm);
  const double r_forearm = VolumeRadius(mass("forearm"), F("forearm").density, forearm);
  const double r_thigh = VolumeRadius(mass("thigh"), F("thigh").density, thigh);
  const double r_shank = VolumeRadius(mass("shank"), F("shank").density, shank);
  const double shoulder_y = P("shoulder_breadth") / 2 - r_upper_arm;
  const double hip_y = P("hip_breadth") / 2 - r_thigh;
  h.lengths = {{"upper_arm", upper_arm},     {"forearm", forearm},       {"hand", hand_length},
               {"palm", palm_length},        {"thigh", thigh},           {"shank", shank},
               {"trunk", trunk_height},      {"neck", neck_length},      {"head", head_height},
               {"r_upper_arm", r_upper_arm}, {"r_forearm", r_forearm},   {"r_thigh", r_thigh},
               {"r_shank", r_shank},         {"hip_height", hip_height}, {"shoulder_y", shoulder_y},
               {"hip_y", hip_y}};

  // Coordinates: name suffix, mobilizer axis order, sign per side (+1 left, -1 right).
  auto joint = [&](const std::string& kind) -> const JointParams& {
    const auto it = t.joints.find(kind);
    if (it == t.joints.end()) throw Error("human table: joint '" + kind + "' missing");
    return it->second;
  };
  auto coordinate = [&](const std::string& name, const std::string& kind, const std::string& dof,
                        double sign) {
    const JointParams& j = joint(kind);
    const auto range = j.range.find(dof);
    if (range == j.range.end())
      throw Error("human table: joint '" + kind + "' has no range for '" + dof + "'");
    Coordinate c;
    c.name = name;
    c.sign = sign;
    c.lower = range->second.first;
    c.upper = range->second.second;
    c.stiffness = j.stiffness;
    c.damping = j.damping;
    return c;
  };
  // Mobilizer frames (columns: the F axes in H). Gimbal: flexion about y first, then x, then
  // -z, so that the singular middle angle is the abduction, kept well below 90 degrees.
  Eigen::Matrix3d R_gimbal, R_elbow, R_knee;
  R_gimbal << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  R_elbow << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // pin axis -y: flexion brings the forearm forward
  R_knee << 0, 1, 0, 0, 0, 1, 1, 0, 0;    // pin axis +y: flexion takes the shank backward
  auto segment = [](const std::string& name, int parent, const std::string& joint_name,
                    JointType type, const Eigen::Matrix3d& R_HF, const Eigen::Vector3d& p_PJ) {
    Segment s;
    s.name = name;
    s.parent = parent;
    s.joint = joint_name;
    s.joint_type = type;
    s.R_HF = R_HF;
    s.p_PJ = p_PJ;
    return s;
  };
  // A limb's mass, centre of mass and inertia from its table row.
  auto limb_mass = [&](Segment* s, const std::string& key, double length, double r) {
    s->mass = mass(key);
    s->com_S = Eigen::Vector3d(0, 0, -F(key).com * length);
    s->inertia_S = LimbInertia(s->mass, F(key).gyration * length, r);
  };
  // Shoulder and hip: flexion forward, abduction away from the body, rotation inward.
  auto ball = [&](const std::string& joint_name, const std::string& kind, double side) {
    return std::vector<Coordinate>{coordinate(joint_name + "_flexion", kind, "flexion", -1),
                                   coordinate(joint_name + "_abduction", kind, "abduction", side),
                                   coordinate(joint_name + "_rotation", kind, "rotation", side)};
  };

  // --- Trunk (the base): pelvis, abdomen and thorax on one body (no lumbar joint) ---
  {
    Segment s;
    s.name = "trunk";
    const double body_depth = dim("body_depth");
    const double thorax_breadth = 2 * shoulder_y;
    const double pelvis_breadth = P("hip_breadth");
    const double abdomen_breadth = (thorax_breadth + pelvis_breadth) / 2;
    const double sum = A("thorax_height") + A("abdomen_height") + A("pelvis_height");
    if (std::abs(sum - 1) > 1e-9)
      throw Error("human table: thorax_height + abdomen_height + pelvis_height must be 1, got " +
                  FormatExact(sum));
    struct Part { const char* name; const char* region; double breadth, depth, z0, z1; };
    const double z_pa = seat_z + A("pelvis_height") * trunk_height;
    const double z_at = z_pa + A("abdomen_height") * trunk_height;
    const Part parts[] = {
        {"pelvis", "pelvis", pelvis_breadth, A("pelvis_depth") * body_depth, seat_z, z_pa},
        {"abdomen", "abdomen", abdomen_breadth, A("abdomen_depth") * body_depth, z_pa, z_at},
        {"thorax", "chest", thorax_breadth, A("thorax_depth") * body_depth, z_at, shoulder_z}};
    double m_total = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const Part& p : parts) {
      const double a = p.depth / 2, b = p.breadth / 2, band = p.z1 - p.z0;
      const double m = mass(p.name);
      // Winter's centre of mass from the upper (proximal) end of the band.
      const Eigen::Vector3d c(0, 0, p.z1 - F(p.name).com * band);
      AddMass(m, c, EllipticCylinderInertia(m, a, b, band), &m_total, &com, &I);
      // The straight part covers the band; rounded ends reach beyond it, except below the
      // pelvis (the seat).
      const double cap = 0.25 * std::min(a, b);
      const double lo = std::string(p.name) == "pelvis" ? 0 : cap;
      const double height = band + lo + cap;
      SegmentGeometry g = MeshGeometry(
          p.name, MakeRoundedEllipticCylinder(a, b, height, std::min(cap, height / 2)),
          Eigen::Vector3d(0, 0, p.z0 - lo + height / 2), p.region);
      const std::string name = p.name;
      if (name == "thorax") {
        g.areas = {"sternum", "pectoral_muscle", "shoulder_joint"};
        g.area_at = [b](const Eigen::Vector3d& q) {
          if (q.x() < 0) return 2;
          return std::abs(q.y()) < 0.2 * b ? 0 : 1;
        };
      } else if (name == "abdomen") {
        g.areas = {"abdominal_muscle", "fifth_lumbar_vertebra"};
        g.area_at = [](const Eigen::Vector3d& q) { return q.x() < 0 ? 1 : 0; };
      } else {
        g.areas = {"pelvic_bone", "fifth_lumbar_vertebra"};
        g.area_at = [a](const Eigen::Vector3d& q) { return q.x() < -0.3 * a ? 1 : 0; };
      }
      s.geometries.push_back(std::move(g));
    }
    s.mass = m_total;
    s.com_S = com;
    s.inertia_S = I;
    h.segments.push_back(std::move(s));
  }
  // --- Head and neck on the neck joint at the top of the thorax ---
  {
    Segment s = segment("head", 0, "neck", JointType::kGimbal, R_gimbal,
                        Eigen::Vector3d(0, 0, shoulder_z));
    s.coordinates = {coordinate("neck_flexion", "neck", "flexion", 1),
                     coordinate("neck_lateral", "neck", "lateral", 1),
                     coordinate("neck_rotation", "neck", "rotation", 1)};
    const double centre = neck_length + head_height / 2;  // the ear canal's height, about
    s.mass = mass("head_neck");
    s.com_S = Eigen::Vector3d(0, 0, F("head_neck").com * centre);
    const double a = head_depth / 2, b = head_breadth / 2, c = head_height / 2;
    const double rg = F("head_neck").gyration * centre;
    s.inertia_S = Eigen::Vector3d(s.mass * rg * rg, s.mass * rg * rg,
                                  0.2 * s.mass * (a * a + b * b)).asDiagonal();
    SegmentGeometry head = MeshGeometry("head", MakeRoundedEllipticCylinder(a, b, 2 * c, c),
                                        Eigen::Vector3d(0, 0, centre), "skull_and_forehead");
    head.areas = {"middle_of_forehead", "temple", "masticatory_muscle"};
    head.area_at = [a, b, c](const Eigen::Vector3d& q) {
      if (q.z() >= 0) return q.x() > 0.3 * a && std::abs(q.y()) < 0.5 * b ? 0 : 1;
      return q.x() > -0.3 * a && q.z() > -c ? 2 : 1;
    };
    s.geometries.push_back(std::move(head));
    SegmentGeometry neck = Geometry("neck", contact::Shape::Capsule(neck_radius, centre),
                                    Eigen::Vector3d(0, 0, centre / 2), "neck");
    neck.areas = {"neck_muscle", "seventh_neck_muscle"};
    neck.area_at = [](const Eigen::Vector3d& q) { return q.x() < 0 ? 1 : 0; };
    s.geometries.push_back(std::move(neck));
    h.segments.push_back(std::move(s));
  }
  // --- Arms and legs, right then left ---
  for (const double side : {-1.0, 1.0}) {
    const std::string sfx = side < 0 ? "_r" : "_l";
    const bool dominant = (side < 0) == (o.dominant == "right");
    const std::string dn = dominant ? "_d" : "_nd";
    // +1 when y points to the body's midline from this side (the palms face it).
    const double medial = -side;
    const int trunk = 0;
    // Upper arm.
    Segment ua = segment("upper_arm" + sfx, trunk, "shoulder" + sfx, JointType::kGimbal, R_gimbal,
                         Eigen::Vector3d(0, side * shoulder_y, shoulder_z));
    ua.coordinates = ball(ua.joint, "shoulder", side);
    limb_mass(&ua, "upper_arm", upper_arm, r_upper_arm);
    SegmentGeometry gua = LimbCapsule(ua.name, r_upper_arm, upper_arm, "upper_arms_and_elbows");
    gua.areas = {"deltoid_muscle", "humerus"};
    // The deltoid: the top third of the segment (the geometry frame is at mid-arm).
    gua.area_at = [upper_arm](const Eigen::Vector3d& q) { return q.z() > upper_arm / 6 ? 0 : 1; };
    ua.geometries.push_back(std::move(gua));
    const int i_ua = static_cast<int>(h.segments.size());
    h.segments.push_back(std::move(ua));
    // Forearm.
    Segment fa = segment("forearm" + sfx, i_ua, "elbow" + sfx, JointType::kPin, R_elbow,
                         Eigen::Vector3d(0, 0, -upper_arm));
    fa.coordinates = {coordinate(fa.joint, "elbow", "flexion", 1)};
    limb_mass(&fa, "forearm", forearm, r_forearm);
    SegmentGeometry gfa = LimbCapsule(fa.name, r_forearm, forearm, "lower_arms_and_wrists");
    // Thumb side (+x in the zero pose): radial bone; palm side: forearm muscle (flexors);
    // little-finger side: arm nerve (the ulnar nerve); back: forearm muscle (extensors).
    gfa.areas = {"radial_bone", "forearm_muscle", "arm_nerve"};
    gfa.area_at = [medial](const Eigen::Vector3d& q) {
      const double y = medial * q.y();
      if (std::abs(q.x()) >= std::abs(y)) return q.x() >= 0 ? 0 : 2;
      return 1;
    };
    fa.geometries.push_back(std::move(gfa));
    const int i_fa = static_cast<int>(h.segments.size());
    h.segments.push_back(std::move(fa));
    // Hand: palm and fingers, the palm facing the midline, the thumb side forward.
    Segment hd = segment("hand" + sfx, i_fa, "wrist" + sfx, JointType::kUniversal,
                         Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -forearm));
    hd.coordinates = {coordinate(hd.joint + "_flexion", "wrist", "flexion", medial),
                      coordinate(hd.joint + "_deviation", "wrist", "deviation", -1)};
    hd.mass = mass("hand");
    hd.com_S = Eigen::Vector3d(0, 0, -F("hand").com * palm_length);
    {
      const double rg = F("hand").gyration * palm_length;
      hd.inertia_S = Eigen::Vector3d(hd.mass * rg * rg, hd.mass * rg * rg,
                                     hd.mass * (hand_breadth * hand_breadth +
                                                hand_thickness * hand_thickness) / 12)
                         .asDiagonal();
    }
    const Eigen::Vector3d palm_half(hand_breadth / 2, hand_thickness / 2, palm_length / 2);
    SegmentGeometry palm = Geometry(
        "hand" + sfx, contact::Shape::Box(hand_breadth, hand_thickness, palm_length),
        Eigen::Vector3d(0, 0, -palm_length / 2), "hands_and_fingers");
    palm.areas = {"thenar_eminence", "palm" + dn, "back_of_hand" + dn};
    palm.area_at = [palm_half, medial](const Eigen::Vector3d& q) {
      const int face = BoxFace(q, palm_half);
      const bool palmar = medial * q.y() > 0;
      if (face == 1) {
        if (!palmar) return 2;
        return q.x() > 0 && q.z() > 0 ? 0 : 1;  // thumb side, near the wrist: the thenar
      }
      if (face == 0 && q.x() > 0) return 0;  // the thumb's edge
      return 2;
    };
    hd.geometries.push_back(std::move(palm));
    const double finger_thickness = 0.7 * hand_thickness;
    const Eigen::Vector3d finger_half(hand_breadth / 2, finger_thickness / 2, finger_length / 2);
    SegmentGeometry fingers = Geometry(
        "fingers" + sfx, contact::Shape::Box(hand_breadth, finger_thickness, finger_length),
        Eigen::Vector3d(0, 0, -palm_length - finger_length / 2), "hands_and_fingers");
    // The index finger is the thumb-side quarter; its distal phalanx the last 35 %.
    fingers.areas = {"forefinger_pad" + dn, "forefinger_end_joint" + dn, "palm" + dn,
                     "back_of_hand" + dn};
    fingers.area_at = [finger_half, medial](const Eigen::Vector3d& q) {
      const int face = BoxFace(q, finger_half);
      const bool index = q.x() > finger_half.x() / 2;
      const bool distal = q.z() < -finger_half.z() * 0.3;
      const bool palmar = medial * q.y() > 0;
      if (face == 1) {
        if (index && distal) return palmar ? 0 : 1;
        return palmar ? 2 : 3;
      }
      if (face == 2 && q.z() < 0) return index ? 0 : 2;  // the fingertips
      if (face == 0 && q.x() > 0 && distal) return 1;    // the index finger's side
      return 3;
    };
    hd.geometries.push_back(std::move(fingers));
    // The thumb: a capsule in the palm's plane from the palm's thumb edge, 0.4 of the palm from
    // the wrist, toward the fingertips and 30 degrees forward (assumption: a relaxed hand's
    // thumb along the index finger), reaching thumb_length from its root. Its frame T: z from
    // the root to the tip, y the palm's normal axis. Table A.2 has no thumb: its distal half
    // takes the forefinger's areas (pad on the palm side, end joint on the back and sides),
    // its base the thenar eminence (the thumb's ball) and the back of the hand.
    const double thumb_r = A("thumb_radius") * hand_length;
    const double thumb_axis = A("thumb_length") * hand_length - thumb_r;  // root to tip centre
    const Eigen::Matrix3d R_ST = Eigen::AngleAxisd(kPi * 5 / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d p_root(hand_breadth / 2 - thumb_r, 0, -0.4 * palm_length);
    SegmentGeometry thumb = Geometry("thumb" + sfx, contact::Shape::Capsule(thumb_r, thumb_axis),
                                     p_root + R_ST.col(2) * (thumb_axis / 2), "hands_and_fingers");
    thumb.X_SG.linear() = R_ST;
    thumb.areas = {"forefinger_pad" + dn, "forefinger_end_joint" + dn, "thenar_eminence",
                   "back_of_hand" + dn};
    thumb.area_at = [medial](const Eigen::Vector3d& q) {
      const bool palmar = medial * q.y() > 0;
      if (q.z() > 0) return palmar ? 0 : 1;
      return palmar ? 2 : 3;
    };
    hd.geometries.push_back(std::move(thumb));
    h.segments.push_back(std::move(hd));
    // Thigh.
    Segment th = segment("thigh" + sfx, trunk, "hip" + sfx, JointType::kGimbal, R_gimbal,
                         Eigen::Vector3d(0, side * hip_y, 0));
    th.coordinates = ball(th.joint, "hip", side);
    limb_mass(&th, "thigh", thigh, r_thigh);
    SegmentGeometry gth = LimbCapsule(th.name, r_thigh, thigh, "thighs_and_knees");
    gth.areas = {"thigh_muscle", "kneecap"};
    // The kneecap: the front of the lowest fifth (the geometry frame is at mid-thigh).
    gth.area_at = [thigh](const Eigen::Vector3d& q) { return q.x() > 0 && q.z() < -0.3 * thigh ? 1 : 0; };
    th.geometries.push_back(std::move(gth));
    const int i_th = static_cast<int>(h.segments.size());
    h.segments.push_back(std::move(th));
    // Shank with the foot (no ankle joint).
    Segment sh = segment("shank" + sfx, i_th, "knee" + sfx, JointType::kPin, R_knee,
                         Eigen::Vector3d(0, 0, -thigh));
    sh.coordinates = {coordinate(sh.joint, "knee", "flexion", 1)};
    {
      double m = 0;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
      AddMass(mass("shank"), Eigen::Vector3d(0, 0, -F("shank").com * shank),
              LimbInertia(mass("shank"), F("shank").gyration * shank, r_shank), &m, &c, &I);
      const double m_foot = mass("foot"), rg = F("foot").gyration * foot_length;
      const Eigen::Vector3d c_foot(foot_length * (F("foot").com - A("heel")), 0, -shank - ankle / 2);
      AddMass(m_foot, c_foot,
              Eigen::Vector3d(m_foot * (foot_breadth * foot_breadth + ankle * ankle) / 12,
                              m_foot * rg * rg, m_foot * rg * rg).asDiagonal(),
              &m, &c, &I);
      sh.mass = m;
      sh.com_S = c;
      sh.inertia_S = I;
    }
    SegmentGeometry gsh = LimbCapsule(sh.name, r_shank, shank, "lower_legs");
    gsh.areas = {"middle_of_shin", "calf_muscle"};
    gsh.area_at = [](const Eigen::Vector3d& q) { return q.x() < 0 ? 1 : 0; };
    sh.geometries.push_back(std::move(gsh));
    // Table A.2 has no area on the foot: its own "foot", of the lower legs' region, with
    // limits assumed from that region (bodyparts/database.lua).
    SegmentGeometry foot = Geometry(
        "foot" + sfx, contact::Shape::Box(foot_length, foot_breadth, ankle),
        Eigen::Vector3d(foot_length * (0.5 - A("heel")), 0, -shank - ankle / 2), "lower_legs");
    foot.areas = {"foot"};
    sh.geometries.push_back(std::move(foot));
    h.segments.push_back(std::move(sh));
  }

  // --- Posture: the table's rest angles, then the options' ---
  const std::vector<std::string> names = h.CoordinateNames();
  auto set_rest = [&](const std::string& name, double angle, const std::string& where) {
    for (Segment& s : h.segments)
      for (Coordinate& c : s.coordinates) {
        if (c.name != name) continue;
        if (!std::isfinite(angle) || angle < c.lower || angle > c.upper)
          throw Error(where + ": " + name + " = " + FormatExact(angle) + " rad is outside its range [" +
                      FormatExact(c.lower) + ", " + FormatExact(c.upper) + "]");
        c.rest = angle;
        return;
      }
    throw Error(where + ": no joint coordinate '" + name + "' (valid: " + Join(names) + ")");
  };
  for (const auto& [name, angle] : posture->second)
    set_rest(name, angle, t.source + " posture '" + o.posture + "'");
  for (const auto& [name, angle] : o.joints) set_rest(name, angle, "sim:human joints");

  for (const std::string& name : o.fixed_joints) {
    if (name == "base") {
      h.base_fixed = true;
      continue;
    }
    bool found = false;
    for (Segment& s : h.segments) {
      if (s.joint != name) continue;
      s.fixed = found = true;
    }
    if (!found) {
      std::vector<std::string> valid = {"base"};
      for (const Segment& s : h.segments)
        if (!s.joint.empty()) valid.push_back(s.joint);
      throw Error("sim:human fixed_joints: no joint '" + name + "' (valid: " + Join(valid) + ")");
    }
  }

  // Standing: the soles on the floor; seated: the thighs on a seat at popliteal height.
  const double base_z = o.posture == "seated" ? dim("popliteal_height") + thigh_height / 2
                                              : hip_height;
  h.p_HB = Eigen::Vector3d(0, 0, base_z + kFloorClearance);
  h.base_stiffness = t.base_stiffness;
  h.base_damping = t.base_damping;
  h.base_rot_stiffness = t.base_rot_stiffness;
  h.base_rot_damping = t.base_rot_damping;
  return h;
}

}  // namespace clampsim::human
