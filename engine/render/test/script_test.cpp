// sim:snapshot and sim:plot from scripts: snapshots at a time, periodic and on events; a run
// logs byte-identical CSV with and without them; bad input is a clear error; `clampsim
// render` mode renders the set-up without running it.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "lua/script.h"
#include "render/renderer.h"

namespace clampsim::lua {
namespace {

namespace fs = std::filesystem;

// The hand pressed against the wall (scripts/hand_wall_press.lua), with snapshots when
// `snap` is set.
const char* kScene = R"(
local snap = clampsim.param("snap", false)
local sim = clampsim.new{ duration = clampsim.param("duration", 3) }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/wall.lua")
sim:bodypart("m_hand", { name = "hand", pose = { xyz = { 0.534, 0, 0.60 }, rpy = { 0, math.pi / 2, 0 } } })
sim:zone{ name = "cell", box = { center = { 0.5, 0, 0.5 }, size = { 1, 1.6, 1 } }, items = { "m_hand" } }
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local ctl = panda:controller("joint_impedance", { q_d = home })
sim:at(0.2, function() ctl:set_target({ 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }, 2.0) end)
sim:log{ "t", "q", "tau_J", "contact.hand.force", "contact.wall.force" }
if snap then
  local o = { "zones", "contacts", "target" }
  sim:snapshot{ at = 0.5, file = "at.png", width = 160, height = 120, overlays = o }
  sim:snapshot{ every = 1.0, file = "every.png", width = 160, height = 120, camera = "front" }
  sim:snapshot{ on = "contact", file = "contact.png", width = 160, height = 120, overlays = o }
  sim:snapshot{ on = "peak_force", file = "peak.png", width = 160, height = 120, overlays = o,
                camera = { eye = { -1.0, -1.6, 1.3 }, target = { 0.5, 0, 0.5 }, fov = 40 } }
end
sim:run()
if snap then
  sim:plot{ file = "force.png", y = { "contact.hand.force" }, ylabel = "N", hlines = { 140 },
            width = 400, height = 300 }
end
)";

class SnapshotScript : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("clampsim_render_script_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));  // per process: checkouts may run the suite at once
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string Run(const std::string& script, const std::string& out,
                  std::map<std::string, std::string> sets = {}) {
    ScriptOptions o;
    o.path = script;
    o.out_dir = (dir_ / out).string();
    o.sets = std::move(sets);
    try {
      RunScript(o);
    } catch (const Error& e) {
      const std::string m = e.what();
      return m.substr(0, m.find('\n'));
    }
    return "";
  }
  static std::string Bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  fs::path dir_;
};

TEST_F(SnapshotScript, SnapshotsFireAndDoNotChangeTheLog) {
  const std::string script = Write("scene.lua", kScene);
  ASSERT_EQ(Run(script, "plain"), "");
  ASSERT_EQ(Run(script, "snap", {{"snap", "true"}}), "");
  const std::string log = Bytes(dir_ / "plain" / "log.csv");
  EXPECT_GT(log.size(), 10000u);
  EXPECT_EQ(log, Bytes(dir_ / "snap" / "log.csv"));
  for (const std::string f : {"at.png", "every_0001000.png", "every_0002000.png",
                              "contact.png", "peak.png", "force.png"}) {
    ASSERT_TRUE(fs::exists(dir_ / "snap" / f)) << f;
  }
  const render::Image at = render::ReadPng((dir_ / "snap" / "at.png").string());
  EXPECT_EQ(at.width, 160);
  EXPECT_EQ(at.height, 120);
  const render::Image plot = render::ReadPng((dir_ / "snap" / "force.png").string());
  EXPECT_EQ(plot.width, 400);
  EXPECT_EQ(plot.height, 300);
  // The contact frame comes before the peak: they differ.
  EXPECT_NE(Bytes(dir_ / "snap" / "contact.png"), Bytes(dir_ / "snap" / "at.png"));
}

TEST_F(SnapshotScript, BadInputIsAClearError) {
  const std::string head =
      "local sim = clampsim.new{ duration = 0.01 }\n"
      "sim:robot('robots/panda/panda.urdf')\n";
  auto error = [&](const std::string& line) {
    return Run(Write("bad.lua", head + line + "\n"), "bad");
  };
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', overlays = { 'obb' } }")
                .find("unknown overlay 'obb'"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', width = 0 }").find("width and height"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', height = 100000 }").find("width and height"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', camera = { eye = {0, 0, 2}, "
                  "target = {0, 0, 0}, up = {0, 0, 1} } }")
                .find("up is parallel"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = '/nonexistent_dir/a.png' }")
                .find("cannot write '/nonexistent_dir/a.png'"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', camera = 'back' }")
                .find("unknown camera 'back'"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ on = 'clamp', file = 'a.png' }").find("clamp monitor"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, every = 1, file = 'a.png' }").find("exactly one"),
            std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, file = 'a.png', zoom = 2 }").find("zoom"),
            std::string::npos);
  EXPECT_NE(error("sim:log{ 't' } sim:run() sim:plot{ file = 'p.png', y = { 'nope' } }").find("no column 'nope'"),
            std::string::npos);
  EXPECT_NE(error("sim:video{ file = 'v.mp4', width = 101 }").find("width and height must be even"),
            std::string::npos);
  EXPECT_NE(error("sim:video{ file = 'v.mp4', fps = 0 }").find("fps must lie in [1, 240]"),
            std::string::npos);
  EXPECT_NE(error("sim:video{ file = 'v.mp4', speed = -1 }").find("speed"), std::string::npos);
  EXPECT_NE(error("sim:snapshot{ at = 0, part = 'wall', file = 'a.png' }").find("part needs on"),
            std::string::npos);
  EXPECT_NE(error("sim:log{ 't' } sim:run() sim:plot{ file = 'p.png', y = { 't' }, xrange = { 1, 0 } }")
                .find("must have lo < hi"),
            std::string::npos);
  EXPECT_NE(error("sim:log{ 't' } sim:run() sim:plot{ file = 'p.png', y = { 't' }, hlines = { { 'x' } } }")
                .find("expected {value, \"label\"}"),
            std::string::npos);
  EXPECT_NE(error("sim:log{ 't' } sim:run() sim:plot{ file = 'p.png', y = { 't' }, subplots = { { y = { 't' } } } }")
                .find("with subplots, give y, y2 and hlines per panel"),
            std::string::npos);
}

TEST_F(SnapshotScript, RenderModeRendersTheSetUpWithoutRunning) {
  const std::string script = Write("scene.lua", kScene);
  ScriptOptions o;
  o.path = script;
  o.out_dir = (dir_ / "render").string();
  o.render.file = (dir_ / "setup.png").string();
  o.render.width = 200;
  o.render.height = 150;
  o.render.overlays = {"zones"};
  RunScript(o);
  const render::Image img = render::ReadPng(o.render.file);
  EXPECT_EQ(img.width, 200);
  EXPECT_FALSE(fs::exists(dir_ / "render" / "log.csv") &&
               fs::file_size(dir_ / "render" / "log.csv") > 1000);
}

// Tests that on = "peak_force" draws the frame of the body part's own peak (by default the
// part with the largest peak; part = names one), on = "contact" the part's first contact, that
// both are drawn after the run, and that the drawing time is recorded as render_s.
TEST_F(SnapshotScript, EventSnapshotsShowThePartsOwnPeakAndContact) {
  const std::string script = Write("peak.lua", R"lua(
local sim = clampsim.new{ duration = 1.6 }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/wall.lua")
sim:bodypart("m_hand", { name = "hand", pose = { xyz = { 0.534, 0, 0.60 }, rpy = { 0, math.pi / 2, 0 } } })
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local ctl = panda:controller("joint_impedance", { q_d = home })
sim:at(0.2, function() ctl:set_target({ 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }, 1.0) end)
local o = { "contacts", "label" }
sim:snapshot{ on = "peak_force", file = "peak.png", width = 160, height = 120, overlays = o }
sim:snapshot{ on = "peak_force", part = "wall", file = "peak_wall.png", width = 160, height = 120 }
sim:snapshot{ on = "contact", part = "hand", file = "contact_hand.png", width = 160, height = 120 }
-- The independent record: each part's summed force at every step, and its first contact.
local best, first = { hand = { f = 0 }, wall = { f = 0 } }, nil
sim:every(1e-3, function(s)
  local sum = { hand = { 0, 0, 0 }, wall = { 0, 0, 0 } }
  for _, c in ipairs(s:contacts()) do
    local v = sum[c.part]
    if v then for k = 1, 3 do v[k] = v[k] + c.f_C_W[k] end end
    if c.part == "hand" and not first then first = s:time() end
  end
  for name, v in pairs(sum) do
    local f = math.sqrt(v[1] ^ 2 + v[2] ^ 2 + v[3] ^ 2)
    if f > best[name].f then best[name] = { f = f, t = s:time() } end
  end
end)
sim:run()
assert(best.hand.f > 10 and best.wall.f > 10, "the hand is not clamped")
local by_file = {}
for _, r in ipairs(sim:rendered()) do by_file[r.file:match("[^/]+$")] = r end
local p, w, c = by_file["peak.png"], by_file["peak_wall.png"], by_file["contact_hand.png"]
assert(p and w and c, "not every snapshot was drawn")
assert(p.part == "hand" and p.t == best.hand.t and math.abs(p.force - best.hand.f) < 1e-9 * best.hand.f,
       ("peak.png: %s at %g s (%g N), the hand's peak at %g s (%g N)"):format(p.part, p.t, p.force, best.hand.t, best.hand.f))
assert(w.part == "wall" and w.t == best.wall.t, ("peak_wall.png at %g s, the wall's peak at %g s"):format(w.t, best.wall.t))
assert(c.part == "hand" and c.t == first, ("contact_hand.png at %g s, first contact at %g s"):format(c.t, first))
assert(sim:render_time() > 0, "render_s not measured")
)lua");
  EXPECT_EQ(Run(script, "peak"), "");
  for (const std::string f : {"peak.png", "peak_wall.png", "contact_hand.png"})
    EXPECT_TRUE(fs::exists(dir_ / "peak" / f)) << f;
  // An unknown part is named with the valid ones.
  const std::string bad = Write("bad_part.lua",
      "local sim = clampsim.new{ duration = 0.01 }\n"
      "sim:robot('robots/panda/panda.urdf')\n"
      "sim:environment('environments/wall.lua')\n"
      "sim:snapshot{ on = 'peak_force', part = 'head', file = 'a.png' }\n");
  const std::string message = Run(bad, "bad_part");
  EXPECT_NE(message.find("part = 'head': no body part, human segment geometry or environment "
                         "part of that name (body parts: none; environment parts: "),
            std::string::npos)
      << message;
}

// Tests that a script's snapshot draws the human (skin-coloured pixels), that part = a human
// segment geometry is accepted, and that an unknown part lists the human's geometries.
TEST_F(SnapshotScript, HumanSegmentsAreDrawnAndNamedAsParts) {
  const std::string head =
      "local sim = clampsim.new{ duration = 0.01 }\n"
      "sim:robot('robots/panda/panda.urdf')\n"
      "sim:environment('environments/wall.lua')\n"
      "sim:human{ position = { -1.5, 0, -0.4 }, fixed_joints = { 'neck', 'shoulder_r', "
      "'shoulder_l', 'elbow_r', 'elbow_l', 'wrist_r', 'wrist_l', 'hip_r', 'hip_l', 'knee_r', "
      "'knee_l' } }\n";
  const std::string ok = Write("human.lua", head +
      "sim:snapshot{ at = 0, file = 'human.png', width = 160, height = 120, camera = 'iso' }\n"
      "sim:snapshot{ on = 'peak_force', part = 'forearm_r', file = 'peak.png' }\n"
      "sim:run()\n");
  ASSERT_EQ(Run(ok, "human"), "");
  const render::Image img = render::ReadPng((dir_ / "human" / "human.png").string());
  int skin = 0;
  for (size_t p = 0; p < img.rgb.size(); p += 3) {
    const int r = img.rgb[p], g = img.rgb[p + 1], b = img.rgb[p + 2];
    skin += r > 40 && r > g && g > b && r - b > 0.25 * r;
  }
  EXPECT_GT(skin, 100);
  EXPECT_FALSE(fs::exists(dir_ / "human" / "peak.png"));  // never touched
  const std::string message = Run(Write("bad_human_part.lua", head +
      "sim:snapshot{ on = 'contact', part = 'trunk', file = 'a.png' }\n"), "bad_human_part");
  EXPECT_NE(message.find("part = 'trunk': no body part, human segment geometry or environment "
                         "part of that name (body parts: none; human segment geometries: "
                         "pelvis, abdomen, thorax, head, neck, upper_arm_r, "),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace clampsim::lua
