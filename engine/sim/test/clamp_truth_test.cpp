// Tests of the clamp truth (sim/clamp_truth.h) on synthetic contact reports, against verdicts,
// forces and times worked out by hand.
#include "sim/clamp_truth.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"

namespace clampsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

ClampTruth MakeTruth(ClampTruthOptions o = {}, double dt = 0.01) {
  return ClampTruth(
      o, dt, [](const std::string& n) { return n.rfind("link", 0) == 0; },
      [](const std::string& n) { return n == "wall" || n == "floor"; }, {{"hand", "hand"}});
}

// A robot link pressing body part `part`; d_W: the direction of the force on the part.
contact::PairReport LinkOnPart(const std::string& link, const std::string& part,
                               const Eigen::Vector3d& d_W, double f) {
  contact::PairReport r;
  r.link = link;
  r.part = part;
  r.n_W = -d_W.normalized();  // from the part into the link
  r.normal_force = f;
  r.f_C_W = f * r.n_W;
  return r;
}

// Body part `part` bearing on environment part `env`; d_W: the force on the part.
contact::PairReport PartOnEnv(const std::string& part, const std::string& env,
                              const Eigen::Vector3d& d_W, double f) {
  contact::PairReport r;
  r.link = part;
  r.part = env;
  r.n_W = d_W.normalized();  // from the environment into the part
  r.normal_force = f;
  r.f_C_W = f * r.n_W;
  return r;
}

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kZ = Eigen::Vector3d::UnitZ();

// Tests that a part pressed by a link against a wall, normals opposing, is clamped with the
// smaller normal force, and that the wall and the link are named.
TEST(ClampTruthTest, PartBetweenLinkAndWallIsClamped) {
  ClampTruth t = MakeTruth();
  contact::PairReport press = LinkOnPart("link7", "hand", kX, 30);
  press.body_area = "palm_d";
  t.Update(0, {press, PartOnEnv("hand", "wall", -kX, 26)}, {}, nullptr);
  EXPECT_TRUE(t.clamped("hand"));
  EXPECT_DOUBLE_EQ(t.force("hand"), 26);
  ASSERT_EQ(t.episodes().size(), 1u);
  const ClampEpisode& e = t.episodes()[0];
  EXPECT_EQ(e.part, "hand");
  EXPECT_EQ(e.region, "hand");
  EXPECT_EQ(e.body_area, "palm_d");  // where the link presses
  EXPECT_EQ(e.links, std::set<std::string>{"link7"});
  EXPECT_EQ(e.against, std::set<std::string>{"wall"});
  EXPECT_FALSE(e.end_step.has_value());
}

// Tests that the episode's body area is the one pressed at its peak: the link slides from the
// palm onto the fingers' area and squeezes harder there.
TEST(ClampTruthTest, BodyAreaIsTheOnePressedAtThePeak) {
  ClampTruth t = MakeTruth();
  contact::PairReport palm = LinkOnPart("link7", "hand", kX, 30);
  palm.body_area = "palm_d";
  contact::PairReport pad = LinkOnPart("link7", "hand", kX, 50);
  pad.body_area = "forefinger_pad_d";
  t.Update(0, {palm, PartOnEnv("hand", "wall", -kX, 30)}, {}, nullptr);
  EXPECT_EQ(t.episodes()[0].body_area, "palm_d");
  t.Update(1, {pad, PartOnEnv("hand", "wall", -kX, 50)}, {}, nullptr);
  t.Update(2, {palm, PartOnEnv("hand", "wall", -kX, 30)}, {}, nullptr);
  ASSERT_EQ(t.episodes().size(), 1u);
  EXPECT_EQ(t.episodes()[0].body_area, "forefinger_pad_d");
  EXPECT_EQ(t.episodes()[0].peak_step, 1);
  EXPECT_DOUBLE_EQ(t.episodes()[0].peak_force, 50);
}

// Tests that a part pushed by a link with no other contact, or with a robot link touching the
// wall beside it, is not clamped.
TEST(ClampTruthTest, FreePushIsNotClamped) {
  ClampTruth t = MakeTruth();
  t.Update(0, {LinkOnPart("link7", "hand", kX, 40), PartOnEnv("link6", "wall", -kX, 40)}, {},
           nullptr);
  EXPECT_FALSE(t.clamped("hand"));
  EXPECT_FALSE(t.clamped("wall"));
  EXPECT_EQ(t.force("hand"), 0);
  EXPECT_TRUE(t.episodes().empty());
}

// Tests that a part pushed sideways while it rests on the floor (normals at 90 deg) is not
// clamped, and that the angle threshold (135 deg by default) separates 130 from 140 deg.
TEST(ClampTruthTest, SidewaysPushOnTheFloorIsNotClamped) {
  ClampTruth t = MakeTruth();
  t.Update(0, {LinkOnPart("link7", "hand", kX, 40), PartOnEnv("hand", "floor", kZ, 10)}, {},
           nullptr);
  EXPECT_FALSE(t.clamped("hand"));
  for (const double deg : {130.0, 140.0}) {
    // The floor pushes up (+z); the link's force is `deg` from it, in the x-z plane.
    const double a = deg * kPi / 180;
    const Eigen::Vector3d d(std::sin(a), 0, std::cos(a));
    t.Update(1, {LinkOnPart("link7", "hand", d, 40), PartOnEnv("hand", "floor", kZ, 35)}, {},
             nullptr);
    EXPECT_EQ(t.clamped("hand"), deg > 135) << deg << " deg";
  }
  ClampTruthOptions wide;
  wide.angle = 125 * kPi / 180;
  ClampTruth w = MakeTruth(wide);
  const double a = 130 * kPi / 180;
  w.Update(0, {LinkOnPart("link7", "hand", {std::sin(a), 0, std::cos(a)}, 40),
               PartOnEnv("hand", "floor", kZ, 35)},
           {}, nullptr);
  EXPECT_TRUE(w.clamped("hand"));
}

// Tests that grazing contact below min_force on either side does not count.
TEST(ClampTruthTest, ForceFloor) {
  ClampTruth t = MakeTruth();  // min_force 1 N
  t.Update(0, {LinkOnPart("link7", "hand", kX, 30), PartOnEnv("hand", "wall", -kX, 0.5)}, {},
           nullptr);
  EXPECT_FALSE(t.clamped("hand"));
  t.Update(1, {LinkOnPart("link7", "hand", kX, 0.9), PartOnEnv("hand", "wall", -kX, 30)}, {},
           nullptr);
  EXPECT_FALSE(t.clamped("hand"));
  t.Update(2, {LinkOnPart("link7", "hand", kX, 1.0), PartOnEnv("hand", "wall", -kX, 1.0)}, {},
           nullptr);
  EXPECT_TRUE(t.clamped("hand"));
}

// The wall's force on the hand per step (the link presses with 50 N throughout); no entry: the
// hand does not touch the wall.
ClampTruth RunWallForces(const std::vector<double>& wall, ClampTruthOptions o = {}) {
  ClampTruth t = MakeTruth(o);
  for (size_t k = 0; k < wall.size(); ++k) {
    std::vector<contact::PairReport> pairs = {LinkOnPart("link7", "hand", kX, 50)};
    if (wall[k] > 0) pairs.push_back(PartOnEnv("hand", "wall", -kX, wall[k]));
    t.Update(static_cast<std::int64_t>(k), pairs, {}, nullptr);
  }
  return t;
}

// Tests the hysteresis: a press whose force oscillates between the release force (0.5 N) and
// min_force (1 N) after reaching min_force is one episode, still under way; the same signal
// without hysteresis (release_fraction 1) is one episode per rise above 1 N.
TEST(ClampTruthTest, ForceOscillatingBetweenThresholdsIsOneEpisode) {
  // Step 0 below min_force: no clamp yet; step 1 reaches it; then 0.55..1.2 N.
  const std::vector<double> wall = {0.8, 1.2, 0.6, 0.9, 0.55, 1.1, 0.7, 0.95, 0.6, 1.05};
  ClampTruth t = RunWallForces(wall);
  ASSERT_EQ(t.episodes().size(), 1u);
  EXPECT_EQ(t.episodes()[0].start_step, 1);
  EXPECT_FALSE(t.episodes()[0].end_step.has_value());
  EXPECT_DOUBLE_EQ(t.episodes()[0].peak_force, 1.2);
  EXPECT_TRUE(t.clamped("hand"));
  EXPECT_DOUBLE_EQ(t.force("hand"), 1.05);
  ClampTruthOptions none;
  none.release_fraction = 1;
  // Above 1 N at steps 1, 5 and 9: three episodes, [1, 2), [5, 6), [9, open).
  ClampTruth u = RunWallForces(wall, none);
  ASSERT_EQ(u.episodes().size(), 3u);
  EXPECT_EQ(*u.episodes()[0].end_step, 2);
  EXPECT_EQ(u.episodes()[1].start_step, 5);
  EXPECT_EQ(u.episodes()[2].start_step, 9);
}

// Tests that a force falling below the release force ends the episode, and that a new one
// starts only when the force reaches min_force again (not at the release force): two
// episodes, [1, 3) and [5, open); release_fraction 0.3 (0.3 N) keeps step 2's 0.4 N in.
TEST(ClampTruthTest, ForceBelowReleaseEndsTheEpisode) {
  const std::vector<double> wall = {0, 1.5, 0.4, 0.8, 0.9, 1.0, 0.6};
  ClampTruth t = RunWallForces(wall);
  ASSERT_EQ(t.episodes().size(), 2u);
  EXPECT_EQ(t.episodes()[0].start_step, 1);
  EXPECT_EQ(*t.episodes()[0].end_step, 2);
  EXPECT_EQ(t.episodes()[1].start_step, 5);
  EXPECT_FALSE(t.episodes()[1].end_step.has_value());
  ClampTruthOptions low;
  low.release_fraction = 0.3;
  ClampTruth u = RunWallForces(wall, low);
  ASSERT_EQ(u.episodes().size(), 1u);
  EXPECT_FALSE(u.episodes()[0].end_step.has_value());
  // The release force applies to the link's push as much as to the wall's.
  ClampTruth v = MakeTruth();
  v.Update(0, {LinkOnPart("link7", "hand", kX, 2), PartOnEnv("hand", "wall", -kX, 2)}, {}, nullptr);
  v.Update(1, {LinkOnPart("link7", "hand", kX, 0.6), PartOnEnv("hand", "wall", -kX, 2)}, {}, nullptr);
  EXPECT_TRUE(v.clamped("hand"));
  v.Update(2, {LinkOnPart("link7", "hand", kX, 0.4), PartOnEnv("hand", "wall", -kX, 2)}, {}, nullptr);
  EXPECT_FALSE(v.clamped("hand"));
  ASSERT_EQ(v.episodes().size(), 1u);
  EXPECT_EQ(*v.episodes()[0].end_step, 2);
}

// Tests a part squeezed between two robot links (each named as the other's counterpart), and
// that two patches of one link on opposite faces are not a clamp.
TEST(ClampTruthTest, BetweenTwoLinks) {
  ClampTruth t = MakeTruth();
  t.Update(0, {LinkOnPart("link7", "hand", kX, 12), LinkOnPart("link7", "hand", -kX, 12)}, {},
           nullptr);
  EXPECT_FALSE(t.clamped("hand"));
  t.Update(1, {LinkOnPart("link5", "hand", kX, 12), LinkOnPart("link7", "hand", -kX, 20)}, {},
           nullptr);
  EXPECT_TRUE(t.clamped("hand"));
  EXPECT_DOUBLE_EQ(t.force("hand"), 12);
  const std::set<std::string> both{"link5", "link7"};
  EXPECT_EQ(t.episodes()[0].links, both);
  EXPECT_EQ(t.episodes()[0].against, both);
}

// Tests the support hook: a segment pressed against a neighbour held at its joint limit.
TEST(ClampTruthTest, SupportFromAJointLimit) {
  ClampTruth t = MakeTruth();
  t.Update(0, {LinkOnPart("link7", "forearm", kZ, 30)}, {{"forearm", "elbow_limit", -kZ, 25}},
           nullptr);
  EXPECT_TRUE(t.clamped("forearm"));
  EXPECT_DOUBLE_EQ(t.force("forearm"), 25);
  EXPECT_EQ(t.episodes()[0].against, std::set<std::string>{"elbow_limit"});
  EXPECT_EQ(t.episodes()[0].region, "");  // not among the regions given
}

// Tests episode splitting and the peak: clamped at steps 2-4 (forces 5, 9, 7) and from 7 on
// (4, 6): two episodes, [2, 5) with peak 9 N at step 3 and [7, open) with 6 N at step 8.
TEST(ClampTruthTest, EpisodesAndPeak) {
  ClampTruth t = MakeTruth();
  const std::map<int, double> clamp_force = {{2, 5}, {3, 9}, {4, 7}, {7, 4}, {8, 6}};
  for (int k = 0; k < 9; ++k) {
    std::vector<contact::PairReport> pairs = {LinkOnPart("link7", "hand", kX, 50)};
    const auto f = clamp_force.find(k);
    if (f != clamp_force.end()) pairs.push_back(PartOnEnv("hand", "wall", -kX, f->second));
    t.Update(k, pairs, {}, nullptr);
  }
  ASSERT_EQ(t.episodes().size(), 2u);
  const ClampEpisode& a = t.episodes()[0];
  const ClampEpisode& b = t.episodes()[1];
  EXPECT_EQ(a.start_step, 2);
  ASSERT_TRUE(a.end_step.has_value());
  EXPECT_EQ(*a.end_step, 5);
  EXPECT_DOUBLE_EQ(a.peak_force, 9);
  EXPECT_EQ(a.peak_step, 3);
  EXPECT_EQ(b.start_step, 7);
  EXPECT_FALSE(b.end_step.has_value());
  EXPECT_DOUBLE_EQ(b.peak_force, 6);
  EXPECT_EQ(b.peak_step, 8);
  EXPECT_FALSE(t.has_monitor());
}

// Tests the monitor's record, dt = 0.01 s, horizon 0.03 s (3 steps), steps 0..19:
// - link7 flagged at steps 1-6, clamp A by link7 at steps 5-8: flagged before, flagged run
//   from step 1, lead 4 steps; step 1 itself is a false alarm (A begins 4 steps after it, one
//   past the horizon; decided at step 5), steps 2-4 are followed;
// - link7 flagged at 12 and 13, no clamp within 3 steps: both false alarms (decided at 16, 17);
// - link3 flagged at 16, clamp B by link7 at step 18: followed within the horizon, but B is
//   missed (link7's last run ended at 13, and link3 is not B's link);
// - link3 flagged at 19, the run ends: pending.
TEST(ClampTruthTest, MonitorRecord) {
  ClampTruthOptions o;
  o.horizon = 0.03;
  ClampTruth t = MakeTruth(o, 0.01);
  for (int k = 0; k < 20; ++k) {
    std::vector<contact::PairReport> pairs;
    if ((k >= 5 && k <= 8) || k == 18)
      pairs = {LinkOnPart("link7", "hand", kX, 30), PartOnEnv("hand", "wall", -kX, 20)};
    std::vector<std::string> flags;
    if ((k >= 1 && k <= 6) || k == 12 || k == 13) flags = {"link7"};
    if (k == 16 || k == 19) flags = {"link3"};
    t.Update(k, pairs, {}, &flags);
    const std::map<int, int> false_alarms_by = {{4, 0}, {5, 1}, {15, 1}, {16, 2}};
    if (false_alarms_by.count(k)) {
      EXPECT_EQ(t.monitor_record().false_alarm_steps, false_alarms_by.at(k)) << "step " << k;
    }
  }
  ASSERT_TRUE(t.has_monitor());
  ASSERT_EQ(t.episodes().size(), 2u);
  const ClampEpisode& a = t.episodes()[0];
  EXPECT_TRUE(a.flagged_before);
  EXPECT_EQ(a.flag_start_step, 1);
  EXPECT_EQ(a.start_step - a.flag_start_step, 4);
  EXPECT_EQ(*a.end_step, 9);
  const ClampEpisode& b = t.episodes()[1];
  EXPECT_FALSE(b.flagged_before);
  EXPECT_EQ(*b.end_step, 19);
  const MonitorRecord& r = t.monitor_record();
  EXPECT_EQ(r.clamps, 2);
  EXPECT_EQ(r.flagged, 1);
  EXPECT_EQ(r.missed, 1);
  EXPECT_EQ(r.flagged_steps, 10);
  EXPECT_EQ(r.false_alarm_steps, 3);
  EXPECT_EQ(r.pending_steps, 1);
}

// Tests that the options are checked where they enter, NaN included.
TEST(ClampTruthTest, BadOptions) {
  const auto bad = [](double angle, double min_force, double horizon) {
    ClampTruthOptions o;
    o.angle = angle;
    o.min_force = min_force;
    o.horizon = horizon;
    EXPECT_THROW(CheckClampTruthOptions(o, "test"), Error) << angle << " " << min_force << " "
                                                           << horizon;
  };
  bad(kPi / 2, 1, 1);
  bad(4, 1, 1);
  bad(std::nan(""), 1, 1);
  bad(3, -1, 1);
  bad(3, std::nan(""), 1);
  bad(3, 1, -0.1);
  bad(3, 1, INFINITY);
  for (const double release : {-0.1, 1.1, std::nan("")}) {
    ClampTruthOptions o;
    o.release_fraction = release;
    EXPECT_THROW(CheckClampTruthOptions(o, "test"), Error) << release;
  }
  ClampTruthOptions ok;
  ok.release_fraction = 0;
  ok.angle = kPi;
  ok.min_force = 0;
  ok.horizon = 0;
  EXPECT_NO_THROW(CheckClampTruthOptions(ok, "test"));
}

}  // namespace
}  // namespace clampsim::sim
