// The renderer on a small fixed scene (Panda at home, a box the hand rests on, a zone, a joint
// target away from q): golden images per overlay kind, determinism, a silhouette that follows
// q, and bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <unistd.h>

#include <gtest/gtest.h>

#include "../../sim/test/panda_test_support.h"
#include "common/error.h"
#include "render/recorder.h"
#include "render/test/recorder_test_support.h"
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
  // The auto camera: the contact's arrow is depth-tested, and at the whole-scene framing of a
  // 160x120 image it is a few pixels.
  const Image plain = RenderScene(*s, {}, "auto");
  for (const std::string kind : {"zones", "contacts", "target", "label"})
    EXPECT_GT(DifferingFraction(plain, RenderScene(*s, {kind}, "auto"), 12), 0.001) << kind;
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

// Tests that the "auto" camera frames the focus (end-effector, body part, contact) with a
// margin: every corner of the focus box projects inside the image, and the focus fills more
// of it than under the whole-scene iso camera.
TEST(Render, AutoCameraFramesTheFocusWithAMargin) {
  auto s = MakeScene();
  SceneView view = BuildSceneView(*s, Overlays::FromNames({"contacts"}));
  // A 1.6 m wall behind the robot, as in the thesis' scenes: the iso camera frames it too.
  view.items.push_back({BoxMesh(Eigen::Vector3d(0.1, 1.6, 1.6)),
                        Eigen::Isometry3d(Eigen::Translation3d(0.9, 0, 0.8)),
                        Eigen::Vector4d(0.7, 0.7, 0.6, 1)});
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(FocusBounds(view, &lo, &hi));
  const Camera autocam = NamedCamera("auto", view), iso = NamedCamera("iso", view);
  // The focus box's half-diagonal as seen from each eye, as a fraction of the half field of
  // view: the pinhole projection of the box's corners.
  auto extent = [&](const Camera& c) {
    const Eigen::Vector3d f = (c.target - c.eye).normalized();
    const Eigen::Vector3d r = f.cross(c.up).normalized(), u = r.cross(f);
    const double t = std::tan(c.fov_deg * M_PI / 360), aspect = double(kW) / kH;
    double worst = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z());
      const Eigen::Vector3d d = p - c.eye;
      const double depth = d.dot(f);
      EXPECT_GT(depth, 0);
      worst = std::max({worst, std::abs(d.dot(u)) / (depth * t),
                        std::abs(d.dot(r)) / (depth * t * aspect)});
    }
    return worst;
  };
  const double a = extent(autocam);
  EXPECT_LT(a, 0.95);  // inside the image, with a margin
  EXPECT_GT(a, 0.3);   // and not a few pixels
  EXPECT_GT(a, 1.5 * extent(iso));
}

// Tests that automatic force arrows fit what the auto camera frames (at most half its focus
// radius, whatever the force) and are depth-tested like solids, not drawn over them.
TEST(Render, AutomaticArrowsFitTheFrameAndAreDepthTested) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, Overlays::FromNames({"contacts"}));
  const double radius = FocusRadius(view);
  int arrows = 0;
  for (const DrawItem& it : view.items) {
    if (!it.unbounded || it.rgba != Eigen::Vector4d(0.90, 0.10, 0.10, 1)) continue;
    ++arrows;
    EXPECT_FALSE(it.on_top);
    double length = 0;
    for (const Eigen::Vector3d& v : it.mesh->vertices) length = std::max(length, v.z());
    EXPECT_LE(length, 0.5 * radius + 1e-9);
    EXPECT_GT(length, 0.01);
  }
  EXPECT_GT(arrows, 0);
}

// Tests the recorder's schedule on a run: an `at` snapshot is drawn at its step, `every`
// names each frame by its time, `contact` on the block keeps the first step of the block's
// contact, and a contact snapshot on a part never touched is a warning of the run, not a file.
TEST(Recorder, SchedulesDrawsAndWarns) {
  SnapshotSpec spec;
  spec.width = kW;
  spec.height = kH;
  spec.camera_name = "iso";
  const test::SnapshotFolder folder("clampsim-recorder", spec);
  const fs::path& tmp = folder.dir;
  auto file = [&](const std::string& name) { return folder.Spec(name); };
  auto s = MakeScene();
  Recorder recorder;
  recorder.AddSnapshot(*s, file("at.png"), SnapshotTrigger::kAt, 0.003, "");
  recorder.AddSnapshot(*s, file("every.png"), SnapshotTrigger::kEvery, 0.002, "");
  recorder.AddSnapshot(*s, file("block.png"), SnapshotTrigger::kContact, 0, "block");
  recorder.AddSnapshot(*s, file("hand.png"), SnapshotTrigger::kContact, 0, "hand");
  s->Step(5);  // steps at t = 0 ... 0.004 s; callbacks from t = dt
  recorder.Flush(*s, true);
  EXPECT_TRUE(fs::exists(tmp / "at.png"));
  EXPECT_TRUE(fs::exists(tmp / "every_0000002.png"));
  EXPECT_TRUE(fs::exists(tmp / "every_0000004.png"));
  EXPECT_TRUE(fs::exists(tmp / "block.png"));
  EXPECT_FALSE(fs::exists(tmp / "hand.png"));
  std::map<std::string, Rendered> by_file = test::RenderedByFile(recorder);
  ASSERT_EQ(by_file.size(), 4u);
  EXPECT_EQ(by_file["at.png"].trigger, "at");
  EXPECT_DOUBLE_EQ(by_file["at.png"].t, 0.003);
  EXPECT_DOUBLE_EQ(by_file["every_0000004.png"].t, 0.004);
  EXPECT_EQ(by_file["block.png"].trigger, "contact");
  EXPECT_EQ(by_file["block.png"].part, "block");
  EXPECT_DOUBLE_EQ(by_file["block.png"].t, 0.001);
  EXPECT_GT(by_file["block.png"].force, 0);
  ASSERT_EQ(s->warnings().size(), 1u);
  EXPECT_EQ(s->warnings()[0], "sim:snapshot " + (tmp / "hand.png").string() +
                                  ": no contact on 'hand' during the run: not written");
  EXPECT_GT(recorder.render_seconds(), 0);
  EXPECT_EQ(s->render_seconds(), recorder.render_seconds());
  EXPECT_THROW(CheckSnapshotPart(*s, "elbow", "sim:snapshot"), Error);
}

}  // namespace
}  // namespace clampsim::render
