// The cameras that look at a contact. The scene: a seated man at the side of the table
// nearest the iso view, his right forearm resting on it (sim:human's rest) and the Panda's flange
// pressed onto the forearm. OpenGL's depth test (RenderItemIds) is the truth of what a pixel
// shows; the ray casts the cameras choose by (CastViewRay) are checked against it.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "render/renderer.h"
#include "render/scene_view.h"
#include "robot/inverse_kinematics.h"
#include "sim/test/human_test_support.h"
#include "sim/test/panda_test_support.h"

namespace clampsim::render {
namespace {

constexpr int kW = 320, kH = 240;

// The man facing +y at y = -0.84, his right forearm across the table's edge, so that the iso
// view (from -x, -y and above) looks at the contact through his back; the robot's flange lowered in 2 mm steps (by inverse kinematics, pointing
// down) onto the top of the forearm until a link touches it (link7's collision shapes end
// short of the flange).
std::unique_ptr<sim::Simulation> MakeScene() {
  auto s = std::make_unique<sim::Simulation>(sim::SimulationOptions{});
  const robot::RobotDescription panda = robot::LoadUrdf(sim::test::kPandaUrdf);
  robot::RobotOptions rigid;
  rigid.joints = robot::JointMode::kRigid;
  s->AddRobot(panda, sim::test::PandaDrive(0, 0), rigid);
  contact::EnvironmentPart table;  // environments/table.lua
  table.name = "table";
  table.shape = contact::Shape::Box(0.8, 1.2, 0.04);
  table.X_WP.translation() = Eigen::Vector3d(0.65, 0, -0.22);
  s->AddEnvironmentPart(table);
  human::HumanOptions o;
  o.posture = "seated";
  o.joints = {{"shoulder_r_flexion", 0.69}, {"elbow_r", 0.88}};
  Eigen::Isometry3d X_WH(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  X_WH.translation() = Eigen::Vector3d(0.266, -0.84, 0);
  sim::HumanSpec person = sim::test::MakePerson(o, X_WH);
  person.rest = sim::RestRequest{"forearm_r", "table", ""};
  s->AddHuman(person);

  const Eigen::Isometry3d X_WG = s->HumanGeometryPose("forearm_r");  // the capsule's centre
  const double r = s->human()->model.lengths.at("r_forearm");
  const robot::RigidModel& model = s->model();
  robot::IkTarget target;
  target.link = static_cast<int>(model.description().links.size()) - 1;  // panda_link8, the flange
  target.R_WL = Eigen::Vector3d(1, -1, -1).asDiagonal();  // its z pointing down
  Eigen::VectorXd q = sim::test::PandaHome();
  for (double h = 0.02; h > -0.06; h -= 0.002) {  // panda_link8 has no collision shape
    target.p_W = X_WG.translation() + Eigen::Vector3d(0, 0, r + h);
    const robot::IkResult ik = robot::SolveIk(model, target, q);
    EXPECT_TRUE(ik.ok) << "flange " << h << " m above the forearm";
    q = ik.q;
    s->SetConfiguration(q, Eigen::VectorXd::Zero(7), false);
    for (const contact::PairReport& c : s->Contacts())
      if (c.part == "forearm_r" && c.link.rfind("panda_", 0) == 0) return s;
  }
  ADD_FAILURE() << "no link touched the forearm";
  return s;
}

// The pixel's centre as a ray from the eye (the inverse of ProjectToPixel).
Eigen::Vector3d PixelRay(const Camera& c, double col, double row) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d right = f.cross(c.up).normalized(), up = right.cross(f);
  const double t = std::tan(c.fov_deg * M_PI / 360);
  const double x = (2 * (col + 0.5) / kW - 1) * t * kW / kH, y = (1 - 2 * (row + 0.5) / kH) * t;
  return (f + x * right + y * up).normalized();
}

std::string OwnerAt(const SceneView& view, const Camera& c, const Eigen::Vector3d& p_W) {
  const std::vector<int> ids = RenderItemIds(view, c, kW, kH);
  const Eigen::Vector2d px = ProjectToPixel(c, kW, kH, p_W);
  const int col = static_cast<int>(px.x()), row = static_cast<int>(px.y());
  if (col < 0 || col >= kW || row < 0 || row >= kH) return "(outside the image)";
  const int id = ids[static_cast<size_t>(row) * kW + col];
  return id < 0 ? "(background)" : view.items[id].owner;
}

// Tests that the "auto" camera sees the contact where the iso direction sees the man's back:
// from the iso direction the pixel at the projected contact point shows a part of the man
// other than the forearm; from the direction "auto" chooses it shows the pressing link or the
// forearm. "closeup" shows them too, nearer.
TEST(ContactCamera, AutoAndCloseupSeeTheContactTheIsoViewHides) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, {});
  const ViewContact* main = MainContact(view);
  ASSERT_NE(main, nullptr);
  ASSERT_EQ(main->part, "forearm_r");
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(FocusBounds(view, &lo, &hi));
  const std::string iso = OwnerAt(view, FocusCamera(lo, hi), main->p_W);
  EXPECT_NE(iso, main->link);
  EXPECT_NE(iso, "forearm_r");
  EXPECT_FALSE(iso.rfind("panda_", 0) == 0) << iso;  // the man hides it
  const Camera automatic = NamedCamera("auto", view);
  const std::string seen = OwnerAt(view, automatic, main->p_W);
  EXPECT_TRUE(seen == main->link || seen == "forearm_r") << seen;
  const Camera closeup = NamedCamera("closeup", view);
  const std::string close = OwnerAt(view, closeup, main->p_W);
  EXPECT_TRUE(close == main->link || close == "forearm_r") << close;
  EXPECT_LT((closeup.eye - closeup.target).norm(), 0.5 * (automatic.eye - automatic.target).norm());
}

// Tests the ray casts against OpenGL: through every 4th pixel of the auto camera's image, the
// first solid CastViewRay meets is the item the depth test shows, but for pixels on an edge
// (where the pixel's centre and its rasterized coverage differ): at most 2% of them.
TEST(ContactCamera, RayCastsAgreeWithTheDepthTest) {
  auto s = MakeScene();
  const SceneView view = BuildSceneView(*s, {});
  const Camera c = NamedCamera("auto", view);
  const std::vector<int> ids = RenderItemIds(view, c, kW, kH);
  int checked = 0, differ = 0, solid = 0;
  for (int row = 0; row < kH; row += 4)
    for (int col = 0; col < kW; col += 4) {
      const ViewHit hit = CastViewRay(view, c.eye, PixelRay(c, col, row), 100);
      const int id = ids[static_cast<size_t>(row) * kW + col];
      ++checked;
      solid += id >= 0;
      differ += hit.item != id;
    }
  EXPECT_GT(solid, checked / 20);  // the image is not empty
  EXPECT_LE(differ, checked / 50) << differ << " of " << checked;
}

// Tests the cameras without a contact: "closeup" is "auto", and "auto" keeps the iso
// direction.
TEST(ContactCamera, WithoutAContactCloseupIsAuto) {
  auto s = MakeScene();
  SceneView view = BuildSceneView(*s, {});
  view.contacts.clear();
  Eigen::Vector3d lo, hi;
  ASSERT_TRUE(FocusBounds(view, &lo, &hi));
  const Camera iso = FocusCamera(lo, hi), automatic = NamedCamera("auto", view),
               closeup = NamedCamera("closeup", view);
  EXPECT_LT((automatic.eye - iso.eye).norm(), 1e-12);
  EXPECT_LT((closeup.eye - iso.eye).norm(), 1e-12);
}

}  // namespace
}  // namespace clampsim::render
