// The anthropometric human in snapshots: its segment geometries are drawn in skin colour where
// the simulation says they are, the "auto" camera frames them, a frame keeps its instant's
// pose, and event snapshots track the human's segment geometries as body parts.
#include <cmath>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "common/error.h"
#include "render/recorder.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#include "render/test/recorder_test_support.h"
#include "sim/test/human_test_support.h"
#include "sim/test/panda_test_support.h"

namespace clampsim::render {
namespace {

namespace fs = std::filesystem;
constexpr int kW = 160, kH = 200;

// The pusher plate (a one-link robot at the origin, its +x face at x = 0.01) and a standing
// man facing -y whose right forearm's outer side presses 1 mm into that face.
std::unique_ptr<sim::Simulation> MakeScene(bool with_human = true) {
  auto s = std::make_unique<sim::Simulation>(sim::SimulationOptions{});
  sim::test::AddRigidPusher(s.get());
  if (with_human) {
    const Eigen::Isometry3d X_WH0(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()));
    sim::HumanSpec person = sim::test::MakePerson(human::HumanOptions{}, X_WH0);
    person.overlap_tolerance = 0.01;
    const human::HumanModel& m = person.model;
    const int i = m.FindSegment("forearm_r");
    const human::SegmentGeometry& g = m.segments[i].geometries.at(0);
    const Eigen::Isometry3d X_WG = X_WH0 * human::RestPoses(m)[i] * g.X_SG;
    const double r = g.shape.size.x();
    const Eigen::Vector3d p_W = X_WG * Eigen::Vector3d(0, -r, 0);  // the outer (right) side
    EXPECT_LT((X_WG.linear() * -Eigen::Vector3d::UnitY()).x(), -0.9);  // facing the plate
    person.X_WH.translation() = Eigen::Vector3d(0.009, 0, 0) - p_W;
    s->AddHuman(person);
  }
  s->SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  return s;
}

// In front of the person (facing -y), the whole body in view.
Camera FrontCamera(const sim::Simulation& s) {
  Camera c;
  c.target = s.human()->X_WH.translation() + Eigen::Vector3d(0, 0, 0.9);
  c.eye = c.target + Eigen::Vector3d(0, -4, 0.3);
  return c;
}

// The pixel (column, row) that p_W projects to in a kW x kH image.
Eigen::Vector2d Project(const Camera& c, const Eigen::Vector3d& p_W) { return ProjectToPixel(c, kW, kH, p_W); }

// Skin: red over green over blue, blue well below red (the shaded skin colour keeps its hue;
// the grey robot, the blue-grey background and the environment's beige do not have it).
bool IsSkin(const Image& img, int col, int row) {
  const uint8_t* p = &img.rgb[(static_cast<size_t>(row) * img.width + col) * 3];
  return p[0] > 40 && p[0] > p[1] && p[1] > p[2] && p[0] - p[2] > 0.25 * p[0];
}

// Tests that the human's segment geometries are drawn in skin colour inside the projection of
// their simulated poses: the thorax's and the head's centres are skin, a point beside the
// head is not, the skin spans the projected body, and a scene without the human has no skin.
TEST(HumanRender, SegmentsAreDrawnAtTheirPosesInSkinColour) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, {});
  const Camera cam = FrontCamera(*s);
  const Image img = Render(view, cam, kW, kH);
  // The projected box of every geometry's bounds at the simulation's pose.
  Eigen::AlignedBox2d body;
  for (const human::Segment& seg : s->human()->model.segments)
    for (const human::SegmentGeometry& g : seg.geometries) {
      const Eigen::Isometry3d X_WG = s->HumanGeometryPose(g.name);
      const Eigen::AlignedBox3d box = human::GeometryBounds(g);
      for (int k = 0; k < 8; ++k)
        body.extend(Project(cam, X_WG * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k))));
    }
  Eigen::AlignedBox2d skin;
  int skin_pixels = 0, outside = 0;
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) {
      if (!IsSkin(img, col, row)) continue;
      ++skin_pixels;
      const Eigen::Vector2d px(col + 0.5, row + 0.5);
      skin.extend(px);
      outside += body.exteriorDistance(px) > 2;
    }
  EXPECT_GT(skin_pixels, 0.03 * kW * kH);
  EXPECT_EQ(outside, 0);
  EXPECT_GT(skin.sizes().y(), 0.85 * body.sizes().y());
  EXPECT_GT(skin.sizes().x(), 0.6 * body.sizes().x());
  for (const std::string name : {"thorax", "head", "pelvis"}) {
    const Eigen::Vector2d c = Project(cam, s->HumanGeometryPose(name).translation());
    EXPECT_TRUE(IsSkin(img, int(c.x()), int(c.y()))) << name << " at " << c.transpose();
  }
  // 0.5 m to the person's left of the head (+x): background.
  const Eigen::Vector2d beside =
      Project(cam, s->HumanGeometryPose("head").translation() + Eigen::Vector3d(0.5, 0, 0));
  EXPECT_FALSE(IsSkin(img, int(beside.x()), int(beside.y())));
  // The same camera without the human: no skin anywhere.
  auto empty = MakeScene(false);
  const Image bare = Render(BuildSceneView(*empty, {}), cam, kW, kH);
  int bare_skin = 0;
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) bare_skin += IsSkin(bare, col, row);
  EXPECT_EQ(bare_skin, 0);
}

// Tests that the "auto" camera frames the human: every segment geometry's centre lies in the
// focus box.
TEST(HumanRender, AutoCameraFramesTheHuman) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, {});
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(FocusBounds(view, &lo, &hi));
  const Eigen::AlignedBox3d focus(lo, hi);
  for (const std::string& name : BodyPartNames(*s))
    EXPECT_TRUE(focus.contains(s->HumanGeometryPose(name).translation())) << name;
  EXPECT_GT(FocusRadius(view), 0.8);  // half a 1.75 m person at least
}

// Tests that a captured frame draws the human as it was at its instant, not as it is when
// drawn: after the elbow bends, the old frame renders as before and the new state differs.
TEST(HumanRender, FrameKeepsTheHumansPoseOfItsInstant) {
  auto s = MakeScene();
  const Camera cam = FrontCamera(*s);
  const SceneFrame before = CaptureFrame(*s, {});
  const Image then = Render(BuildSceneView(*s, before, {}), cam, kW, kH);
  s->AddHumanJointTarget("elbow_r", 1.4, 0.2);
  s->Step(400);
  EXPECT_GT(s->HumanJointAngle("elbow_r"), 1.0);
  const Image again = Render(BuildSceneView(*s, before, {}), cam, kW, kH);
  EXPECT_EQ(then.rgb, again.rgb);
  const Image now = Render(BuildSceneView(*s, {}), cam, kW, kH);
  int moved = 0;  // pixels of skin then and not now, or now and not then: the forearm's
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) moved += IsSkin(now, col, row) != IsSkin(then, col, row);
  EXPECT_GT(moved, 20);
}

// Tests that contact and peak-force snapshots take a human segment geometry as their part
// (the frame of its first contact and of its largest force, recorded independently here), that
// the default part includes the human's, and that an unknown part lists the human's names.
TEST(HumanRender, EventSnapshotsTrackHumanSegments) {
  SnapshotSpec spec;
  spec.width = kW;
  spec.height = kH;
  spec.overlays = Overlays::FromNames({"contacts"});
  const test::SnapshotFolder folder("clampsim-human-render", spec);
  auto file = [&](const std::string& name) { return folder.Spec(name); };
  auto s = MakeScene();
  Recorder recorder;
  CheckSnapshotPart(*s, "forearm_r", "sim:snapshot");
  CheckSnapshotPart(*s, "fingers_l", "sim:snapshot");
  recorder.AddSnapshot(*s, file("peak.png"), SnapshotTrigger::kPeakForce, 0, "forearm_r");
  recorder.AddSnapshot(*s, file("peak_any.png"), SnapshotTrigger::kPeakForce, 0, "");
  recorder.AddSnapshot(*s, file("contact.png"), SnapshotTrigger::kContact, 0, "forearm_r");
  recorder.AddSnapshot(*s, file("hand.png"), SnapshotTrigger::kContact, 0, "hand_l");
  // The plate's force on the forearm at every step, summed over its contacts.
  double best = 0, t_best = -1, t_first = -1;
  s->Every(s->options().dt, [&](sim::Simulation& sim) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    bool touching = false;
    for (const contact::PairReport& c : sim.Contacts())
      if (c.part == "forearm_r" && c.link == "plate") f += c.f_C_W, touching = true;
    if (touching && t_first < 0) t_first = sim.time();
    if (f.norm() > best) best = f.norm(), t_best = sim.time();
  });
  s->Step(30);
  recorder.Flush(*s, true);
  ASSERT_GT(best, 1);  // the plate pressed the forearm
  std::map<std::string, Rendered> by_file = test::RenderedByFile(recorder);
  ASSERT_EQ(by_file.size(), 3u);
  for (const std::string f : {"peak.png", "peak_any.png"}) {
    EXPECT_EQ(by_file[f].part, "forearm_r") << f;
    EXPECT_DOUBLE_EQ(by_file[f].t, t_best) << f;
    EXPECT_NEAR(by_file[f].force, best, 1e-9 * best) << f;
  }
  EXPECT_EQ(by_file["contact.png"].part, "forearm_r");
  EXPECT_DOUBLE_EQ(by_file["contact.png"].t, t_first);
  EXPECT_FALSE(fs::exists(folder.dir / "hand.png"));  // never touched: a warning
  ASSERT_EQ(s->warnings().size(), 1u);
  EXPECT_NE(s->warnings()[0].find("no contact on 'hand_l'"), std::string::npos);
  // The drawn peak shows the human.
  const Image peak = ReadPng((folder.dir / "peak.png").string());
  int skin = 0;
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) skin += IsSkin(peak, col, row);
  EXPECT_GT(skin, 0.05 * kW * kH);
  try {
    CheckSnapshotPart(*s, "trunk", "sim:snapshot");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("part = 'trunk': no body part, human segment geometry or "
                                         "environment part of that name (body parts: none; human "
                                         "segment geometries: pelvis, abdomen, thorax, head, neck, "),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace clampsim::render
