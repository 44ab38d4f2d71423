// MuJoCo runs of the benchmark scenes (bench_mujoco.h). The URDF is loaded by MuJoCo's own URDF
// reader (meshes as convex hulls), saved as MJCF, and the contact scene's wall and hand are added
// to that MJCF's world body, so both simulators see the same robot description.
#include "cli/bench_mujoco.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <unistd.h>

#include <mujoco/mujoco.h>

namespace clampsim::cli {
namespace {

namespace fs = std::filesystem;
constexpr int kDofs = 7;

// MuJoCo's warnings (e.g. an unstable step) go into the run's note instead of a
// MUJOCO_LOG.TXT in the working directory.
std::string g_warnings;
void CollectWarning(const char* message) {
  if (g_warnings.size() < 500) g_warnings += std::string(g_warnings.empty() ? "" : "; ") + message;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads the URDF through MuJoCo (mesh folder set, inertias kept) and returns its MJCF text, or
// "" with *error set.
std::string UrdfToMjcf(const std::string& urdf, const fs::path& tmp, std::string* error) {
  std::string text = ReadText(urdf);
  const size_t robot = text.find("<robot");
  const size_t open_end = robot == std::string::npos ? robot : text.find('>', robot);
  if (open_end == std::string::npos) {
    *error = "'" + urdf + "' has no <robot> element";
    return "";
  }
  const fs::path mesh_dir = fs::absolute(fs::path(urdf).parent_path() / "meshes");
  text.insert(open_end + 1, "<mujoco><compiler meshdir=\"" + mesh_dir.string() +
                                "\" discardvisual=\"true\" fusestatic=\"false\"/></mujoco>");
  const fs::path copy = tmp / "robot.urdf", mjcf = tmp / "robot.xml";
  std::ofstream(copy) << text;
  char err[1000] = "";
  mjModel* m = mj_loadXML(copy.string().c_str(), nullptr, err, sizeof(err));
  if (!m) {
    *error = std::string("MuJoCo could not load '") + urdf + "': " + err;
    return "";
  }
  mj_saveLastXML(mjcf.string().c_str(), m, err, sizeof(err));
  mj_deleteModel(m);
  return ReadText(mjcf);
}

mjModel* Compile(const std::string& mjcf, const fs::path& tmp, std::string* error) {
  const fs::path path = tmp / "scene.xml";
  std::ofstream(path) << mjcf;
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.string().c_str(), nullptr, err, sizeof(err));
  if (!m) *error = std::string("MuJoCo could not compile the scene: ") + err;
  return m;
}

struct Target {
  double t_start;
  std::vector<double> from, to;
  double duration;
};

// Joint impedance with gravity and Coriolis compensation from MuJoCo's bias forces, the gains of
// bench sim's bare loop, minimum-jerk set-points; torques into qfrc_applied.
void Control(const mjModel* m, mjData* d, const std::vector<Target>& targets) {
  static const double K[kDofs] = {600, 600, 600, 600, 250, 150, 50};
  const Target* active = &targets[0];
  for (const Target& t : targets)
    if (d->time >= t.t_start) active = &t;
  const double x = std::clamp((d->time - active->t_start) / active->duration, 0.0, 1.0);
  const double s = x * x * x * (10 - 15 * x + 6 * x * x);
  const double rate = x >= 1 ? 0 : (30 * x * x - 60 * x * x * x + 30 * x * x * x * x) / active->duration;
  for (int i = 0; i < kDofs; ++i) {
    const double q_d = active->from[i] + s * (active->to[i] - active->from[i]);
    const double qd_d = rate * (active->to[i] - active->from[i]);
    const int qa = m->jnt_qposadr[i], va = m->jnt_dofadr[i];
    const double mii = d->qM[m->dof_Madr[va]];
    const double D = 2 * std::sqrt(K[i] * mii);
    // Clamped to the Panda URDF's effort limits, as the bare Simbody loop clamps to tau_max.
    static const double tau_max[kDofs] = {87, 87, 87, 87, 12, 12, 12};
    d->qfrc_applied[va] = std::clamp(
        K[i] * (q_d - d->qpos[qa]) + D * (qd_d - d->qvel[va]) + d->qfrc_bias[va], -tau_max[i], tau_max[i]);
  }
}

const std::vector<double> kHome = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4};

MujocoRun Run(const std::string& mjcf, const fs::path& tmp, const std::vector<Target>& targets,
              double duration, const char* hand_geom) {
  MujocoRun run;
  std::string error;
  g_warnings.clear();
  mju_user_warning = CollectWarning;
  mjModel* m = Compile(mjcf, tmp, &error);
  if (!m) {
    run.note = error;
    return run;
  }
  m->opt.timestep = 1e-3;
  m->opt.integrator = mjINT_RK4;
  const int hand = hand_geom ? mj_name2id(m, mjOBJ_GEOM, hand_geom) : -1;
  const int wall = hand_geom ? mj_name2id(m, mjOBJ_GEOM, "wall") : -1;
  // As in clampsim, links do not collide with each other (neighbours overlap at the joints):
  // the robot's geoms touch only the scene's. Free motion: no contact at all.
  if (!hand_geom) m->opt.disableflags |= mjDSBL_CONTACT;
  for (int g = 0; g < m->ngeom; ++g)
    if (g != hand && g != wall) m->geom_conaffinity[g] = 0;
  mjData* d = mj_makeData(m);
  for (int i = 0; i < kDofs; ++i) d->qpos[m->jnt_qposadr[i]] = kHome[i];
  mj_forward(m, d);
  const auto start = std::chrono::steady_clock::now();
  const long steps = std::lround(duration / m->opt.timestep);
  for (long k = 0; k < steps; ++k) {
    Control(m, d, targets);
    mj_step(m, d);
    if (hand < 0) continue;
    double f = 0;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const bool with_hand = con.geom1 == hand || con.geom2 == hand;
      const bool with_wall = con.geom1 == wall || con.geom2 == wall;
      if (!with_hand || with_wall) continue;
      mjtNum force[6];
      mj_contactForce(m, d, c, force);
      f += force[0];
    }
    run.peak_force = std::max(run.peak_force, f);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.rtf = duration / wall_s;
  run.available = true;
  run.note = "MuJoCo " + std::to_string(mj_version()) + ", URDF through MuJoCo's reader, rigid joints, RK4, 1 ms";
  if (!g_warnings.empty()) run.note += "; MuJoCo warned: " + g_warnings;
  mj_deleteData(d);
  mj_deleteModel(m);
  return run;
}

fs::path TempDir() {
  const fs::path tmp = fs::temp_directory_path() / ("clampsim-mujoco-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  return tmp;
}

}  // namespace

MujocoRun RunMujocoFree(const std::string& urdf, double duration) {
  const fs::path tmp = TempDir();
  std::string error;
  const std::string mjcf = UrdfToMjcf(urdf, tmp, &error);
  MujocoRun run;
  if (mjcf.empty()) {
    run.note = error;
  } else {
    const std::vector<double> a = {0.5, -0.3, 0.3, -2.2, -0.2, 1.9, 0.5};
    const std::vector<double> b = {-0.4, 0.1, -0.3, -1.9, 0.3, 2.1, 1.0};
    run = Run(mjcf, tmp, {{0, kHome, kHome, 1}, {2, kHome, a, 2}, {5, a, b, 2}}, duration, nullptr);
  }
  fs::remove_all(tmp);
  return run;
}

MujocoRun RunMujocoHandWall(const std::string& urdf) {
  const fs::path tmp = TempDir();
  std::string error;
  std::string mjcf = UrdfToMjcf(urdf, tmp, &error);
  MujocoRun run;
  const size_t end = mjcf.rfind("</worldbody>");
  if (mjcf.empty() || end == std::string::npos) {
    run.note = mjcf.empty() ? error : "MuJoCo's MJCF of the URDF has no world body";
  } else {
    // environments/wall.lua's wall; the hand of scripts/hand_wall_press.lua (m_hand, a
    // 0.11 x 0.085 x 0.03 m box, thin along x) on a 200 N/m slide along x.
    mjcf.insert(end,
                "<geom name=\"wall\" type=\"box\" size=\"0.05 0.8 0.8\" pos=\"0.6 0 0.8\"/>\n"
                "<body name=\"hand\" pos=\"0.534 0 0.6\">\n"
                "  <joint name=\"hand_mount\" type=\"slide\" axis=\"1 0 0\" stiffness=\"200\" damping=\"20\"/>\n"
                "  <geom name=\"hand\" type=\"box\" size=\"0.015 0.0425 0.055\" mass=\"0.4\"/>\n"
                "</body>\n");
    const std::vector<double> press = {0, 0.2, 0, -1.6, 0, 1.8, M_PI / 4};
    run = Run(mjcf, tmp, {{0, kHome, kHome, 1}, {0.2, kHome, press, 2}}, 3.0, "hand");
  }
  fs::remove_all(tmp);
  return run;
}

}  // namespace clampsim::cli
