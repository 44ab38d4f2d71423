#include "human/human.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "geometry/mesh.h"
#include "lua/human_file.h"

namespace clampsim::human {
namespace {

const Anthropometry& Table() {
  static const Anthropometry t =
      lua::LoadAnthropometryFile(std::string(CLAMPSIM_SOURCE_DIR) + "/bodyparts/human.lua");
  return t;
}

// DIN 33402-2:2005-12, unclothed adults 18-65, cm, as the data file cites it: stature,
// shoulder height, elbow height, sitting height, lower leg with foot, elbow-grip length,
// buttock-knee length, body depth, thigh height (5th, 50th, 95th percentile).
struct DinRow {
  const char* sex;
  int percentile;
  double cm[9];
};
const DinRow kDin[] = {
    {"male", 5, {165.0, 134.5, 102.5, 85.5, 41.0, 32.5, 56.5, 26.0, 13.0}},
    {"male", 50, {175.0, 145.0, 110.0, 91.0, 45.0, 35.0, 61.0, 28.5, 15.0}},
    {"male", 95, {185.5, 155.0, 117.5, 96.5, 49.0, 39.0, 65.5, 38.0, 18.0}},
    {"female", 5, {153.5, 126.0, 96.0, 81.0, 37.5, 29.5, 54.5, 24.5, 12.5}},
    {"female", 50, {162.5, 134.5, 102.0, 86.0, 41.5, 31.5, 59.0, 29.0, 14.5}},
    {"female", 95, {172.0, 142.5, 108.0, 91.0, 45.0, 35.0, 64.0, 34.5, 17.5}},
};
// Must et al. (1991), median BMI at ages 40-44.
double Bmi(const std::string& sex) { return sex == "male" ? 25.49 : 23.74; }

HumanModel Build(const std::string& sex, int percentile, const std::string& posture = "standing") {
  HumanOptions o;
  o.sex = sex;
  o.percentile = percentile;
  o.posture = posture;
  return BuildHuman(Table(), o);
}

double SegmentMass(const HumanModel& m, const std::string& name) {
  return m.segments.at(m.FindSegment(name)).mass;
}

// Tests that every sex and percentile row carries DIN 33402-2's figures and the segment
// lengths follow from them by the stated rules.
TEST(Human, DimensionsAreTheCitedTable) {
  for (const DinRow& row : kDin) {
    SCOPED_TRACE(std::string(row.sex) + " " + std::to_string(row.percentile));
    const HumanModel m = Build(row.sex, row.percentile);
    const auto& names = DimensionNames();
    for (size_t k = 0; k < names.size(); ++k)
      EXPECT_DOUBLE_EQ(m.dimensions.at(names[k]), row.cm[k] / 100) << names[k];
    const double H = row.cm[0] / 100;
    EXPECT_DOUBLE_EQ(m.stature, H);
    EXPECT_DOUBLE_EQ(m.lengths.at("upper_arm"), (row.cm[1] - row.cm[2]) / 100);
    EXPECT_DOUBLE_EQ(m.lengths.at("thigh"), (row.cm[0] - row.cm[3] - row.cm[4]) / 100);
    // Drillis and Contini: hand length 0.108 H, head height 0.130 H.
    EXPECT_DOUBLE_EQ(m.lengths.at("hand"), 0.108 * H);
    EXPECT_DOUBLE_EQ(m.lengths.at("head"), 0.130 * H);
    // The standing chain reaches the DIN shoulder height and stature.
    EXPECT_NEAR(m.lengths.at("hip_height") + m.lengths.at("trunk") - row.cm[8] / 200,
                row.cm[1] / 100, 1e-12);
  }
}

// Tests that the masses are Winter's fractions of the body mass, BMI x stature^2, and sum to it.
TEST(Human, MassesAreWintersFractionsAndSumToTheBodyMass) {
  for (const DinRow& row : kDin) {
    SCOPED_TRACE(std::string(row.sex) + " " + std::to_string(row.percentile));
    const HumanModel m = Build(row.sex, row.percentile);
    const double H = row.cm[0] / 100;
    const double M = Bmi(row.sex) * H * H;
    EXPECT_DOUBLE_EQ(m.body_mass, M);
    EXPECT_NEAR(SegmentMass(m, "trunk"), (0.216 + 0.139 + 0.142) * M, 1e-12);
    EXPECT_NEAR(SegmentMass(m, "head"), 0.081 * M, 1e-12);
    for (const char* side : {"_r", "_l"}) {
      EXPECT_NEAR(SegmentMass(m, std::string("upper_arm") + side), 0.028 * M, 1e-12);
      EXPECT_NEAR(SegmentMass(m, std::string("forearm") + side), 0.016 * M, 1e-12);
      EXPECT_NEAR(SegmentMass(m, std::string("hand") + side), 0.006 * M, 1e-12);
      EXPECT_NEAR(SegmentMass(m, std::string("thigh") + side), 0.100 * M, 1e-12);
      EXPECT_NEAR(SegmentMass(m, std::string("shank") + side), (0.0465 + 0.0145) * M, 1e-12);
    }
    double sum = 0;
    for (const Segment& s : m.segments) sum += s.mass;
    EXPECT_NEAR(sum, M, 1e-9 * M);
  }
}

// Tests that limb radii give each limb its Winter mass at its Winter density.
TEST(Human, LimbRadiiHoldTheSegmentMassAtItsDensity) {
  const HumanModel m = Build("male", 50);
  const double kPi = 3.14159265358979323846;
  const double r = m.lengths.at("r_forearm"), L = m.lengths.at("forearm");
  EXPECT_NEAR(1130 * kPi * r * r * L, 0.016 * m.body_mass, 1e-12);
  // An adult forearm is 6 to 9 cm across.
  EXPECT_GT(2 * r, 0.06);
  EXPECT_LT(2 * r, 0.09);
}

// Tests that the generated meshes are closed and outward and have an ellipsoid's volume.
TEST(Human, GeneratedMeshesAreClosedOutward) {
  const geometry::TriangleMesh e = MakeRoundedEllipticCylinder(0.1, 0.07, 0.24, 0.12, 48, 24);
  const geometry::MeshCheck c = geometry::CheckMesh(e);
  EXPECT_TRUE(c.outward()) << geometry::Describe(c);
  const double kPi = 3.14159265358979323846;
  EXPECT_NEAR(c.volume, 4.0 / 3 * kPi * 0.1 * 0.07 * 0.12, 0.01 * c.volume);
  const geometry::MeshCheck t = geometry::CheckMesh(MakeRoundedEllipticCylinder(0.12, 0.18, 0.3, 0.03));
  EXPECT_TRUE(t.outward()) << geometry::Describe(t);
  for (const Segment& s : Build("female", 5).segments) {
    for (const SegmentGeometry& g : s.geometries) {
      if (g.shape.type == contact::ShapeType::kMesh) {
        EXPECT_TRUE(geometry::CheckMesh(g.mesh).outward()) << g.name;
      }
    }
  }
}

// Tests that the standing person's soles and the seated person's thighs are where the
// posture puts them.
TEST(Human, PosturesPlaceFeetOnTheFloorAndThighsLevel) {
  for (const std::string posture : {"standing", "seated"}) {
    const HumanModel m = Build("male", 95, posture);
    const auto X = RestPoses(m);
    const int shank = m.FindSegment("shank_r"), thigh = m.FindSegment("thigh_r");
    const Eigen::Vector3d sole = X[shank] * Eigen::Vector3d(0, 0, -m.lengths.at("shank") -
                                                                  0.039 * m.stature);
    EXPECT_NEAR(sole.z(), 0.002, posture == "standing" ? 2e-3 : 1e-5) << posture;  // 1.5708 rad
    if (posture == "seated") {
      const Eigen::Vector3d knee = X[thigh] * Eigen::Vector3d(0, 0, -m.lengths.at("thigh"));
      EXPECT_NEAR(knee.z(), X[thigh].translation().z(), 1e-5);
      EXPECT_NEAR(knee.x(), m.lengths.at("thigh"), 1e-6);
    }
  }
}

// Tests that every one of ISO/TS 15066 Table A.2's 29 areas lies on some segment surface.
TEST(Human, EveryTableA2AreaIsOnTheBody) {
  const char* kAreas[] = {
      "middle_of_forehead", "temple", "masticatory_muscle", "neck_muscle", "seventh_neck_muscle",
      "shoulder_joint", "fifth_lumbar_vertebra", "sternum", "pectoral_muscle", "abdominal_muscle",
      "pelvic_bone", "deltoid_muscle", "humerus", "radial_bone", "forearm_muscle", "arm_nerve",
      "forefinger_pad_d", "forefinger_pad_nd", "forefinger_end_joint_d", "forefinger_end_joint_nd",
      "thenar_eminence", "palm_d", "palm_nd", "back_of_hand_d", "back_of_hand_nd", "thigh_muscle",
      "kneecap", "middle_of_shin", "calf_muscle"};
  const HumanModel m = Build("male", 50);
  for (const char* area : kAreas) {
    bool found = false;
    for (const Segment& s : m.segments)
      for (const SegmentGeometry& g : s.geometries)
        for (const std::string& a : g.areas) found = found || a == area;
    EXPECT_TRUE(found) << area;
  }
}

// Tests that the feet, which Table A.2 does not cover, carry their own area "foot" (not the
// shin's), in the lower legs' region.
TEST(Human, FeetHaveTheirOwnArea) {
  const HumanModel m = Build("male", 50);
  int feet = 0;
  for (const Segment& s : m.segments)
    for (const SegmentGeometry& g : s.geometries)
      if (g.name == "foot_r" || g.name == "foot_l") {
        EXPECT_EQ(g.areas, std::vector<std::string>{"foot"}) << g.name;
        EXPECT_EQ(g.region, "lower_legs") << g.name;
        ++feet;
      }
  EXPECT_EQ(feet, 2);
}

// Tests that bad options name the field and list the valid values.
TEST(Human, BadOptionsNameTheFieldAndTheValidValues) {
  auto message = [](HumanOptions o) {
    try {
      BuildHuman(Table(), o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  HumanOptions o;
  o.sex = "robot";
  EXPECT_NE(message(o).find("sex = 'robot': expected one of 'male', 'female'"), std::string::npos);
  o = HumanOptions();
  o.percentile = 99;
  EXPECT_NE(message(o).find("'5', '50', '95'"), std::string::npos) << message(o);
  o = HumanOptions();
  o.posture = "kneeling";
  EXPECT_NE(message(o).find("'seated', 'standing'"), std::string::npos) << message(o);
  o = HumanOptions();
  o.joints["ankle_r"] = 0.1;
  EXPECT_NE(message(o).find("no joint coordinate 'ankle_r' (valid: 'neck_flexion'"), std::string::npos)
      << message(o);
  o = HumanOptions();
  o.joints["elbow_r"] = 3.0;
  EXPECT_NE(message(o).find("elbow_r = 3 rad is outside its range"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace clampsim::human
