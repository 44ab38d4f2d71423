// Scripts end to end through the Lua layer: bad input gives exact messages naming the file,
// line or parameter; failed runs still leave a summary and a flushed log; runs are
// deterministic; the controller hook and parameters work.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "lua/drive_params_file.h"
#include "lua/script.h"
#include "robot/robot_description.h"

namespace clampsim::lua {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = CLAMPSIM_SOURCE_DIR;
const std::string kPanda = kRoot + "/robots/panda/panda.urdf";

class ScriptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("clampsim_script_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  // Runs a script and returns the first line of its error message ("" on success); the rest
  // is the traceback.
  std::string RunForError(const std::string& path, std::map<std::string, std::string> sets = {}) {
    const std::string message = RunForFullError(path, std::move(sets));
    return message.substr(0, message.find('\n'));
  }
  std::string RunForFullError(const std::string& path,
                              std::map<std::string, std::string> sets = {}) {
    ScriptOptions options;
    options.path = path;
    options.out_dir = (dir_ / "out").string();
    options.sets = std::move(sets);
    try {
      RunScript(options);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  nlohmann::json Summary() {
    std::ifstream in(dir_ / "out" / "summary.json");
    return nlohmann::json::parse(in);
  }
  std::string Slurp(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

// Tests that a missing URDF file is an error naming the script line and the file.
TEST_F(ScriptTest, MissingUrdfNamesTheFile) {
  const std::string script = Write("s.lua",
                                   "local sim = clampsim.new{}\n"
                                   "sim:robot('no/such/robot.urdf')\n");
  EXPECT_EQ(RunForError(script),
            script + ":2: URDF file 'no/such/robot.urdf' not found");
}

// Tests that a malformed URDF is an error naming the file and urdfdom's reason.
TEST_F(ScriptTest, MalformedUrdfNamesTheFileAndReason) {
  const std::string urdf = Write("bad.urdf", "<robot name='x'><link name='a'></robot>");
  EXPECT_THROW(
      {
        try {
          robot::LoadUrdf(urdf);
        } catch (const Error& e) {
          const std::string message = e.what();
          EXPECT_EQ(message.rfind("URDF file '" + urdf + "' is malformed: ", 0), 0u) << message;
          EXPECT_GT(message.size(), urdf.size() + 30) << "no reason given: " << message;
          throw;
        }
      },
      Error);
}

// Tests that a URDF naming a missing mesh is an error naming the link, mesh and path.
TEST_F(ScriptTest, MissingMeshNamesLinkAndPath) {
  const std::string urdf = Write("mesh.urdf", R"(<robot name="m">
  <link name="base"><visual><geometry><mesh filename="meshes/gone.stl"/></geometry></visual></link>
</robot>)");
  try {
    robot::LoadUrdf(urdf);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "URDF '" + urdf + "': link 'base' names mesh 'meshes/gone.stl', which does not " +
                  "exist (looked for '" + (dir_ / "meshes/gone.stl").string() + "')");
  }
}

// Tests that a negative or NaN stiffness in the drive file names the parameter and the joint.
TEST_F(ScriptTest, BadStiffnessNamesParameterAndJoint) {
  const robot::RobotDescription panda = robot::LoadUrdf(kPanda);
  std::string flexible;
  {
    std::ifstream in(kRoot + "/robots/panda/flexible.lua");
    std::stringstream s;
    s << in.rdbuf();
    flexible = s.str();
  }
  const std::string original = "panda_joint3 = { K = 10000,";
  ASSERT_NE(flexible.find(original), std::string::npos);
  std::string negative = flexible, nan = flexible;
  negative.replace(negative.find(original), original.size(), "panda_joint3 = { K = -5,");
  nan.replace(nan.find(original), original.size(), "panda_joint3 = { K = 0/0,");
  const std::string neg_path = Write("negative.lua", negative);
  const std::string nan_path = Write("nan.lua", nan);
  try {
    LoadDriveParams(neg_path, panda);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), neg_path + ": joints.panda_joint3.K = -5 is invalid: " +
                                         "expected a positive finite stiffness in Nm/rad");
  }
  try {
    LoadDriveParams(nan_path, panda);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), nan_path + ": joints.panda_joint3.K = nan is invalid: " +
                                         "expected a positive finite stiffness in Nm/rad");
  }
  // The same through a script, with the script line in front.
  const std::string script =
      Write("s.lua", "local sim = clampsim.new{}\nsim:robot('" + kPanda + "', { params = '" +
                         neg_path + "' })\n");
  EXPECT_EQ(RunForError(script), script + ":2: " + neg_path +
                                     ": joints.panda_joint3.K = -5 is invalid: expected a " +
                                     "positive finite stiffness in Nm/rad");
}

// Tests that a Lua syntax error names the script and the line.
TEST_F(ScriptTest, SyntaxErrorNamesScriptAndLine) {
  const std::string script = Write("syntax.lua", "local a = 1\nlocal b = = 2\n");
  EXPECT_EQ(RunForError(script), script + ":2: unexpected symbol near '='");
}

// Tests that a runtime error names script and line and carries a traceback, also from a
// callback inside sim:run(), and that the failed run still writes its summary and log.
TEST_F(ScriptTest, RuntimeErrorNamesScriptLineAndKeepsOutputs) {
  const std::string script = Write("runtime.lua",
                                   "local sim = clampsim.new{ duration = 1 }\n"
                                   "local p = sim:robot('" + kPanda + "')\n"
                                   "sim:log{ 't', 'q' }\n"
                                   "sim:at(0.25, function(s)\n"
                                   "  undefined_function()\n"
                                   "end)\n"
                                   "sim:run()\n");
  const std::string message = RunForFullError(script);
  EXPECT_EQ(message.rfind(script + ":5: attempt to call a nil value (global 'undefined_function')",
                          0),
            0u)
      << message;
  EXPECT_NE(message.find("stack traceback:"), std::string::npos) << message;
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary["status"], "error");
  EXPECT_EQ(summary["reason"].get<std::string>().rfind(script + ":5: attempt to call", 0), 0u);
  EXPECT_DOUBLE_EQ(summary["t_end"].get<double>(), 0.25);
  // The log is flushed up to the failing step: header plus rows for t = 0 ... 0.249.
  std::ifstream log(dir_ / "out" / "log.csv");
  int lines = 0;
  for (std::string line; std::getline(log, line);) ++lines;
  EXPECT_EQ(lines, 1 + 250);
}

// Tests that an unknown controller name is an error listing the known ones.
TEST_F(ScriptTest, UnknownControllerListsKnownOnes) {
  const std::string script = Write("ctl.lua",
                                   "local sim = clampsim.new{}\n"
                                   "local p = sim:robot('" + kPanda + "')\n"
                                   "p:controller('telepathy')\n");
  EXPECT_EQ(RunForError(script),
            script + ":3: robot:controller: unknown controller 'telepathy' (known: pd_gravity, " +
                "joint_impedance, lua, ccic, comparative, cartesian_impedance)");
}

// Tests that unknown fields and signals are errors naming them.
TEST_F(ScriptTest, UnknownFieldsAndSignalsAreNamed) {
  const std::string field = Write("field.lua", "clampsim.new{ durtion = 3 }\n");
  EXPECT_EQ(RunForError(field),
            field + ":1: clampsim.new: unknown field 'durtion' (known: dt, duration, seed, out, "
                    "integrator, substeps, accuracy, max_step, gravity, max_speed, progress, "
                    "max_integrator_steps, max_step_wall_time)");
  const std::string signal = Write("signal.lua",
                                   "local sim = clampsim.new{}\n"
                                   "sim:robot('" + kPanda + "')\n"
                                   "sim:log{ 't', 'qq' }\n");
  EXPECT_EQ(RunForError(signal).rfind(signal + ":3: sim:log: unknown signal 'qq' (known: t, q,", 0),
            0u);
}

// Tests that the same script and seed give byte-identical logs, with sensor noise on, and that
// another seed changes them.
TEST_F(ScriptTest, SameSeedGivesIdenticalLogs) {
  const std::string script = Write("noisy.lua",
      "local sim = clampsim.new{ duration = 0.5, seed = clampsim.param('seed', 1) }\n"
      "local p = sim:robot('" + kPanda + "', { noise = { q = 1e-4, qdot = 1e-3, tau_J = 0.05 } })\n"
      "p:set_q{ 0, -0.785, 0, -2.356, 0, 1.571, 0.785 }\n"
      "p:controller('joint_impedance')\n"
      "sim:log{ 't', 'q', 'theta', 'tau_J', 'tau_d' }\n"
      "sim:run()\n");
  auto run = [&](const std::string& out, const std::string& seed) {
    ScriptOptions options;
    options.path = script;
    options.out_dir = (dir_ / out).string();
    options.sets = {{"seed", seed}};
    RunScript(options);
    return Slurp(dir_ / out / "log.csv");
  };
  const std::string a = run("a", "7"), b = run("b", "7"), c = run("c", "8");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Tests that a Lua controller function drives the robot: a PD law written in the script
// holds the home pose, reading sensors and the model from the robot.
TEST_F(ScriptTest, LuaControllerHookDrivesTheRobot) {
  const std::string script = Write("hook.lua", R"(
local sim = clampsim.new{ duration = 1 }
local p = sim:robot(')" + kPanda + R"(')
local home = { 0, -0.785, 0, -2.356, 0, 1.571, 0.785 }
p:set_q(home)
local calls = 0
p:controller('lua', { fn = function(s, robot)
  calls = calls + 1
  local g = robot:gravity_torques(s.q)
  local tau = {}
  for i = 1, 7 do tau[i] = g[i] + 200 * (home[i] + 0.05 - s.q[i]) - 20 * s.qdot[i] end
  return tau
end })
sim:run()
local q = p:q()
local worst = 0
for i = 1, 7 do worst = math.max(worst, math.abs(q[i] - home[i] - 0.05)) end
sim:record('calls', calls)
sim:record('worst', worst)
)");
  EXPECT_EQ(RunForError(script), "");
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary["results"]["calls"].get<double>(), 1000);
  // The PD moved every joint by 0.05 rad; residual error from the finite gains stays small.
  EXPECT_LT(summary["results"]["worst"].get<double>(), 0.01);
}

// Tests that --set overrides clampsim.new fields and clampsim.param defaults, and that
// the summary records the parameters.
TEST_F(ScriptTest, SetOverridesParameters) {
  const std::string script = Write("set.lua",
                                   "local k = clampsim.param('gain', 3)\n"
                                   "local sim = clampsim.new{ duration = 5 }\n"
                                   "sim:robot('" + kPanda + "')\n"
                                   "sim:run()\n"
                                   "sim:record('gain', k)\n");
  EXPECT_EQ(RunForError(script, {{"duration", "0.01"}, {"gain", "4.5"}}), "");
  const nlohmann::json summary = Summary();
  EXPECT_DOUBLE_EQ(summary["duration"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(summary["results"]["gain"].get<double>(), 4.5);
  EXPECT_EQ(summary["parameters"]["gain"], "4.5");
  EXPECT_EQ(summary["status"], "completed");
}

// Tests that a results-only simulation (no robot) writes tables and a summary.
TEST_F(ScriptTest, ResultsOnlySimulationWritesTablesAndSummary) {
  const std::string script = Write("results.lua",
                                   "local sim = clampsim.new{}\n"
                                   "sim:write_csv('t.csv', { 'a', 'b' }, { { 1, 2 }, { 3, 4.5 } })\n"
                                   "sim:run()\n"
                                   "sim:record('x', 3)\n"
                                   "sim:write_csv('bad.csv', { 'a' }, { { 1, 2 } })\n");
  EXPECT_EQ(RunForError(script), script + ":5: sim:write_csv 'bad.csv': row 1 has 2 values for 1 columns");
  EXPECT_EQ(Slurp(dir_ / "out" / "t.csv"), "a,b\n1,2\n3,4.5\n");
  // The script failed after the run: the summary says so, and keeps the figures.
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary["status"], "error");
  EXPECT_NE(summary["reason"].get<std::string>().find("the script failed after this run"),
            std::string::npos);
  EXPECT_EQ(summary["results"]["x"].get<double>(), 3);
}

// Tests that scene input errors name the script line and the bad entry.
TEST_F(ScriptTest, SceneErrorsAreNamed) {
  const std::string item = Write("item.lua",
                                 "local sim = clampsim.new{}\n"
                                 "sim:robot('" + kPanda + "')\n"
                                 "sim:bodypart('m_tail')\n");
  EXPECT_EQ(RunForError(item), item + ":3: unknown body-part item 'm_tail' (known: m_hand, m_head, "
                                      "m_abdominal_region, m_above_legs, m_legs)");
  const std::string zone = Write("zone.lua",
                                 "local sim = clampsim.new{}\n"
                                 "sim:zone{ name = 'cell', box = { center = { 0, 0, 0 }, size = { 1, 1, 1 } } }\n");
  EXPECT_EQ(RunForError(zone), zone + ":2: zone 'cell' holds no body-part items");
  const std::string stiffness = Write("stiff.lua",
                                      "local sim = clampsim.new{}\n"
                                      "sim:environment{ parts = { { name = 'w', box = { 1, 1, 1 }, "
                                      "material = { stiffness = -1 } } } }\n");
  EXPECT_EQ(RunForError(stiffness),
            stiffness + ":2: sim:environment part 'w' material: stiffness = -1 is invalid: "
                        "expected a positive finite stiffness in N/m^exponent");
  const std::string mesh = Write("mesh.lua",
                                 "local sim = clampsim.new{}\n"
                                 "sim:robot('" + kPanda + "')\n"
                                 "sim:environment{ parts = { { name = 'm', mesh = 'no/such.stl' } } }\n"
                                 "sim:run()\n");
  EXPECT_EQ(RunForError(mesh), mesh + ":3: mesh file 'no/such.stl' not found");
}

// Tests that two simulations of one script get separate output folders.
TEST_F(ScriptTest, SecondSimulationGetsItsOwnFolder) {
  const std::string script = Write("two.lua",
                                   "for i = 1, 2 do\n"
                                   "  local sim = clampsim.new{ duration = 0.01 }\n"
                                   "  sim:robot('" + kPanda + "')\n"
                                   "  sim:run()\n"
                                   "end\n");
  ScriptOptions options;
  options.path = script;
  options.out_dir = (dir_ / "out").string();
  const ScriptOutcome outcome = RunScript(options);
  ASSERT_EQ(outcome.out_dirs.size(), 2u);
  EXPECT_EQ(outcome.out_dirs[0], (dir_ / "out").string());
  EXPECT_EQ(outcome.out_dirs[1], (dir_ / "out").string() + "-2");
  EXPECT_TRUE(fs::exists(dir_ / "out-2" / "summary.json"));
}

}  // namespace
}  // namespace clampsim::lua
