// The renderer on a small fixed scene (Panda at home, a box the hand rests on, a zone, a joint
// target away from q): golden images per overlay kind, determinism, a silhouette that follows
// q, and bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../../sim/test/panda_test_support.h"
#include "common/error.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#include "sim/simulation.h"

namespace clampsim::render {
namespace {

namespace fs = std::filesystem;
const std::string kGoldenDir = std::string(CLAMPSIM_SOURCE_DIR) + "/engine/render/test/golden";
constexpr int kW = 160, kH = 120;

std::unique_ptr<sim::Simulation> MakeScene() {
  sim::SimulationOptions o;
  auto s = std::make_unique<sim::Simulation>(o);
  s->AddRobot(robot::LoadUrdf(sim::test::kPandaUrdf), sim::test::PandaDrive(1.0, 0.0),
              robot::RobotOptions{});
  // A soft block whose top lies 2 mm above the lowest point of the hand: one shallow contact.
  double z_min = 1e9;
  Eigen::Vector2d xy(0, 0);
  SceneView robot_only;
  AddRobot(*s, sim::test::PandaHome(), Eigen::Vector4d::Ones(), &robot_only);
  for (const DrawItem& it : robot_only.items)
    for (const auto& v : it.mesh->vertices) {
      const Eigen::Vector3d p = it.X_WM * v;
      if (p.x() > 0.2 && p.z() < z_min) {  // the hand, not the base
        z_min = p.z();
        xy = p.head<2>();
      }
    }
  contact::EnvironmentPart block;
  block.name = "block";
  block.shape = contact::Shape::Box(0.2, 0.2, 0.1);
  block.X_WP.translation() = Eigen::Vector3d(xy.x(), xy.y(), z_min + 0.002 - 0.05);
  block.material.stiffness = 5e4;  // about 100 N: a 0.2 m arrow
  s->AddEnvironmentPart(block);
  scene::Zone zone;
  zone.name = "shared";
  zone.size = Eigen::Vector3d(0.4, 0.6, 0.3);
  zone.X_WZ.translation() = Eigen::Vector3d(0.45, 0, 0.25);
  zone.items = {"m_hand"};
  const scene::IsoRegion region{"hand", 140, 75000, 0.6, "test"};
  scene::BodyPartItem item;
  item.name = "m_hand";
  item.size_min = 0.01;
  item.size_max = 0.1;
  item.f_max = 140;
  item.region = "hand";
  item.shape = contact::Shape::Box(0.08, 0.1, 0.03);
  const scene::BodyPartDatabase db("test", {region}, {item});
  s->AddZone(zone, db);
  sim::BodyPartSpec hand;
  hand.name = "hand";
  hand.item = item;
  hand.region = region;
  hand.fixed = true;
  hand.X_WP.translation() = Eigen::Vector3d(xy.x(), xy.y() + 0.14, z_min + 0.002 + 0.016);
  s->AddBodyPart(hand);
  Eigen::VectorXd q_d = sim::test::PandaHome();
  q_d(0) += 0.6;
  q_d(1) += 0.3;
  s->SetController(std::make_unique<control::JointImpedanceController>(
      q_d, Eigen::VectorXd::Constant(7, 100), Eigen::VectorXd::Ones(7)));
  s->SetConfiguration(sim::test::PandaHome(), Eigen::VectorXd::Zero(7), true);
  return s;
}

Image RenderScene(sim::Simulation& s, const std::vector<std::string>& overlays,
                  const std::string& camera = "iso", int w = kW, int h = kH) {
  const SceneView view = BuildSceneView(s, Overlays::FromNames(overlays));
  return Render(view, NamedCamera(camera, view), w, h);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Fraction of pixels whose largest channel difference exceeds `tolerance`.
double DifferingFraction(const Image& a, const Image& b, int tolerance) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgb.size() != b.rgb.size()) return 1;
  int64_t differing = 0;
  for (size_t p = 0; p < a.rgb.size(); p += 3) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a.rgb[p + k]) - int(b.rgb[p + k])));
    differing += d > tolerance;
  }
  return static_cast<double>(differing) / (a.width * a.height);
}

// Pixels that are not the background colour.
double ForegroundFraction(const Image& a) {
  const Image bg = [&] {
    Image i = a;
    for (size_t p = 0; p < i.rgb.size(); p += 3) {
      i.rgb[p] = a.rgb[0];
      i.rgb[p + 1] = a.rgb[1];
      i.rgb[p + 2] = a.rgb[2];
    }
    return i;
  }();
  return DifferingFraction(a, bg, 8);
}

class GoldenTest : public ::testing::TestWithParam<std::string> {};

// One golden image per overlay kind ("none": the plain scene). Regenerate deliberately with
// CLAMPSIM_UPDATE_GOLDEN=1.
TEST_P(GoldenTest, MatchesCommittedImage) {
  auto s = MakeScene();
  const std::string kind = GetParam();
  std::vector<std::string> overlays;
  if (kind != "none") overlays.push_back(kind);
  const Image img = RenderScene(*s, overlays);
  const std::string path = kGoldenDir + "/" + kind + ".png";
  const char* update = std::getenv("CLAMPSIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    WritePng(img, path);
    GTEST_SKIP() << "wrote " << path;
  }
  ASSERT_TRUE(fs::exists(path)) << path << ": run with CLAMPSIM_UPDATE_GOLDEN=1 to create it";
  const Image golden = ReadPng(path);
  EXPECT_LT(DifferingFraction(img, golden, 12), 0.005) << kind;
  EXPECT_GT(ForegroundFraction(img), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Overlays, GoldenTest,
                         ::testing::Values("none", "zones", "contacts", "target", "label"));

TEST(Render, OverlaysChangeTheImage) {
  auto s = MakeScene();
  ASSERT_FALSE(s->Contacts().empty());  // the scene has its contact
  const Image plain = RenderScene(*s, {});
  for (const std::string kind : {"zones", "contacts", "target", "label"})
    EXPECT_GT(DifferingFraction(plain, RenderScene(*s, {kind}), 12), 0.001) << kind;
}

TEST(Render, TwiceGivesIdenticalPngBytes) {
  auto s = MakeScene();
  const std::string a = (fs::temp_directory_path() / "clampsim_render_a.png").string();
  const std::string b = (fs::temp_directory_path() / "clampsim_render_b.png").string();
  WritePng(RenderScene(*s, {"zones", "contacts", "target"}, "iso", 320, 240), a);
  WritePng(RenderScene(*s, {"zones", "contacts", "target"}, "iso", 320, 240), b);
  const std::string bytes_a = ReadBytes(a);
  EXPECT_GT(bytes_a.size(), 1000u);
  EXPECT_EQ(bytes_a, ReadBytes(b));
}

TEST(Render, SilhouetteFollowsQ) {
  auto s = MakeScene();
  // A fixed camera, so only the robot can change the image.
  const SceneView view0 = BuildSceneView(*s, {});
  const Camera cam = NamedCamera("front", view0);
  const Image a = Render(view0, cam, kW, kH);
  Eigen::VectorXd q = sim::test::PandaHome();
  q(0) += 0.9;
  q(3) += 0.8;
  s->SetConfiguration(q, Eigen::VectorXd::Zero(7), true);
  const Image b = Render(BuildSceneView(*s, {}), cam, kW, kH);
  EXPECT_GT(ForegroundFraction(a), 0.05);  // not blank
  EXPECT_GT(DifferingFraction(a, b, 24), 0.02);  // not frozen
  s->SetConfiguration(sim::test::PandaHome(), Eigen::VectorXd::Zero(7), true);
  EXPECT_EQ(DifferingFraction(a, Render(BuildSceneView(*s, {}), cam, kW, kH), 0), 0);
}

TEST(Render, EveryNamedCameraSeesTheScene) {
  auto s = MakeScene();
  for (const std::string& name : CameraNames())
    EXPECT_GT(ForegroundFraction(RenderScene(*s, {}, name)), 0.05) << name;
}

TEST(Render, BadInputIsAClearError) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, {});
  Camera c;
  c.eye = Eigen::Vector3d(0, 0, 3);
  c.target = Eigen::Vector3d(0, 0, 0);
  c.up = Eigen::Vector3d(0, 0, 1);
  try {
    Render(view, c, kW, kH);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("up is parallel"), std::string::npos) << e.what();
  }
  c.up = Eigen::Vector3d(1, 0, 0);
  c.target = c.eye;
  EXPECT_THROW(Render(view, c, kW, kH), Error);
  const Camera ok = NamedCamera("iso", view);
  for (auto [w, h] : {std::pair{0, 100}, {100, 0}, {100000, 100}, {100, 5000}}) {
    try {
      Render(view, ok, w, h);
      FAIL() << w << "x" << h;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("image size"), std::string::npos) << e.what();
    }
  }
  try {
    WritePng(Render(view, ok, kW, kH), "/nonexistent_dir/x.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.png"), std::string::npos);
  }
  try {
    Overlays::FromNames({"obb"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown overlay 'obb'"), std::string::npos);
  }
  EXPECT_THROW(NamedCamera("back", view), Error);
  c = ok;
  c.fov_deg = 0;
  EXPECT_THROW(Render(view, c, kW, kH), Error);
}

TEST(Render, BuildingAViewDoesNotChangeTheState) {
  auto a = MakeScene();
  auto b = MakeScene();
  for (int k = 0; k < 20; ++k) {
    a->Step(1);
    b->Step(1);
    BuildSceneView(*b, Overlays::FromNames(Overlays::Names()));
  }
  EXPECT_EQ(a->q(), b->q());
  EXPECT_EQ(a->theta(), b->theta());
}

}  // namespace
}  // namespace clampsim::render
