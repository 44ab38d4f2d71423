#pragma once
// The anthropometric human (README.md): segments sized from a cited table for one sex and
// percentile, their masses and inertias from Dempster's fractions, rounded contact shapes,
// passive joints, and the ISO/TS 15066 Table A.2 body area of every surface point. Pure
// geometry and data: engine/sim builds the Simbody bodies from a HumanModel.
//
// Frames: every segment frame S has its origin at the segment's proximal joint and, in the
// zero pose (standing upright, arms hanging, palms facing the thighs, thumbs forward), the
// axes of the person's frame H: x forward, y to the person's left, z up.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "contact/collision_world.h"
#include "geometry/mesh.h"

namespace clampsim::human {

// One segment row of Dempster's table as Winter gives it.
struct SegmentFractions {
  double mass = 0;      // fraction of body mass
  double com = 0;       // centre of mass from the proximal end, fraction of segment length
  double gyration = 0;  // radius of gyration about the centre of mass, fraction of length
  double density = 0;   // kg/m^3
};

struct JointParams {
  double stiffness = 0, damping = 0;  // N m/rad, N m s/rad, per coordinate
  std::map<std::string, std::pair<double, double>> range;  // coordinate suffix -> (lo, hi), rad
};

// bodyparts/human.lua, as read by engine/lua.
struct Anthropometry {
  std::string source;
  std::vector<std::string> sexes;
  std::vector<int> percentiles;
  // "male" -> percentile -> dimension name -> m
  std::map<std::string, std::map<int, std::map<std::string, double>>> dimensions;
  std::map<std::string, double> bmi;  // kg/m^2, per sex
  std::map<std::string, SegmentFractions> segments;
  std::map<std::string, double> proportions;  // fractions of stature
  std::map<std::string, double> assumptions;
  std::map<std::string, JointParams> joints;  // neck, shoulder, elbow, wrist, hip, knee
  double base_stiffness = 0, base_damping = 0, base_rot_stiffness = 0, base_rot_damping = 0;
  std::map<std::string, std::map<std::string, double>> postures;  // coordinate rest angles
};

// The names a table must hold (the loader checks them).
const std::vector<std::string>& DimensionNames();
const std::vector<std::string>& SegmentNames();      // keys of Anthropometry::segments
const std::vector<std::string>& ProportionNames();
const std::vector<std::string>& AssumptionNames();
const std::vector<std::string>& JointNames();        // keys of Anthropometry::joints

struct HumanOptions {
  std::string sex = "male";
  int percentile = 50;
  std::string posture = "standing";
  std::string dominant = "right";  // "right" or "left"
  // Coordinate rest angles over the posture's, rad (anatomical signs, see README.md).
  std::map<std::string, double> joints;
  // Joints held rigid at their rest angles ("knee_r", "neck", ...): the segment beyond one is
  // part of its parent's body (fewer bodies: a faster simulation). "base" holds the trunk at
  // its rest pose: no compliant base.
  std::vector<std::string> fixed_joints;
};

// One scalar joint coordinate. Simbody's q = angle / sign; `axis` is the mobilizer axis
// (0, 1, 2) it rotates about.
struct Coordinate {
  std::string name;  // "elbow_r", "shoulder_r_flexion", ...
  double sign = 1;
  double lower = 0, upper = 0;  // anatomical range, rad
  double stiffness = 0, damping = 0;
  double rest = 0;              // anatomical rest angle of the posture, rad
};

enum class JointType { kGimbal, kUniversal, kPin };

// A contact geometry of a segment: a primitive, or a generated closed mesh.
struct SegmentGeometry {
  std::string name;  // unique in the human: "forearm_r", "fingers_l", ...
  contact::Shape shape;  // kMesh: `mesh` holds the surface (no file yet)
  geometry::TriangleMesh mesh;
  Eigen::Isometry3d X_SG = Eigen::Isometry3d::Identity();  // geometry frame in the segment
  std::string region;               // the ISO/TS 15066 region of the segment
  std::vector<std::string> areas;   // Table A.2 area ids on this surface
  std::function<int(const Eigen::Vector3d& p_G)> area_at;  // index into areas; no allocation
};

struct Segment {
  std::string name;  // "trunk", "head", "upper_arm_r", ...
  int parent = -1;   // index of the parent segment; -1: the base (on the floor)
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();  // joint in the parent frame, zero pose
  JointType joint_type = JointType::kPin;
  std::string joint;  // joint name ("elbow_r"); empty for the base
  bool fixed = false;  // the joint is held rigid at its rest angles (HumanOptions::fixed_joints)
  // Mobilizer frame F in the parent (and M in the segment): its axes in H. Gimbal: x, y, z
  // Euler axes; universal: x then y; pin: z.
  Eigen::Matrix3d R_HF = Eigen::Matrix3d::Identity();
  std::vector<Coordinate> coordinates;
  double mass = 0;                                     // kg
  Eigen::Vector3d com_S = Eigen::Vector3d::Zero();      // m
  Eigen::Matrix3d inertia_S = Eigen::Matrix3d::Zero();  // about the centre of mass, kg m^2
  std::vector<SegmentGeometry> geometries;
};

struct HumanModel {
  std::string sex, posture, dominant;
  int percentile = 0;
  double stature = 0, body_mass = 0;
  std::map<std::string, double> dimensions;  // the table row used, m
  // Segment lengths between joints and the limb radii the shapes use, m (for tests, docs).
  std::map<std::string, double> lengths;
  std::vector<Segment> segments;  // parents before children; segments[0] is the trunk (base)
  // The base (trunk frame at the hip-joint midpoint) in the person's frame H whose origin is
  // on the floor below the pelvis: its height for the posture.
  Eigen::Vector3d p_HB = Eigen::Vector3d::Zero();
  double base_stiffness = 0, base_damping = 0, base_rot_stiffness = 0, base_rot_damping = 0;
  bool base_fixed = false;  // fixed_joints "base": the trunk held rigid at its rest pose

  int FindSegment(const std::string& name) const;  // -1 if none
  // All coordinate names, in segment order.
  std::vector<std::string> CoordinateNames() const;
};

// Builds the model; throws clampsim::Error naming the option and listing the valid values
// for an unknown sex, percentile, posture, dominant side or joint coordinate.
HumanModel BuildHuman(const Anthropometry& table, const HumanOptions& options);

// A segment's pose in its parent's frame at its rest angles, X_PS.
Eigen::Isometry3d RestJointPose(const Segment& segment);
// The segment poses X_HS at the model's rest angles (the start pose), in the person's frame H;
// the same rotations as the Simbody mobilizers (gimbal: body-fixed x-y-z of F).
std::vector<Eigen::Isometry3d> RestPoses(const HumanModel& model);
// The bounding box of a geometry in its own frame G.
Eigen::AlignedBox3d GeometryBounds(const SegmentGeometry& g);

// A closed, outward surface: an elliptic cylinder of semi-axes a (x) and b (y) and height h
// along z, centred at the origin, whose ends are rounded over `cap` (0 < cap <= h/2; cap =
// h/2 gives an ellipsoid). `around` vertices per ring.
geometry::TriangleMesh MakeRoundedEllipticCylinder(double a, double b, double h, double cap,
                                                   int around = 24, int rings_per_cap = 6);

}  // namespace clampsim::human
