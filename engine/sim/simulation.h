#pragma once
// Simulation: the robot (plant), its controller's model and controller, the scene around it
// (scene_assembly.h), the clamp monitor, and the fixed-period control loop over an
// error-controlled integrator. The step's stages, in order, with what each reads and writes,
// are described once, in engine/sim/README.md, and spelled out in simulation.cpp's StepOnce.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contact/contact_model.h"
#include "control/joint_controllers.h"
#include "human/human.h"
#include "sim/human_placement.h"
#include "report/iso_ts_15066.h"
#include "robot/rigid_model.h"
#include "robot/robot.h"
#include "scene/body_parts.h"
#include "sim/clamp_monitor.h"
#include "sim/clamp_truth.h"

namespace clampsim::sim {

struct SimulationOptions {
  double dt = 1e-3;          // control period, s
  double duration = 10;      // s
  uint64_t seed = 1;
  std::string out_dir;       // empty: no files are written
  // rkm (RungeKuttaMerson), rk3, rkf (RungeKuttaFeldberg), se2 (SemiExplicitEuler2), all under
  // error control; fixed (SemiExplicitEuler, `substeps` equal steps per control period).
  std::string integrator = "rk3";
  double substeps = 1;       // fixed only: steps per control period, an integer >= 1
  double accuracy = 1e-3;    // integrator relative accuracy (not used by fixed)
  double max_step = 0;       // largest integrator step, s (0: the control period)
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);
  double max_speed = 100;    // rad/s; a faster joint means the run diverged
  double max_energy = 1e5;   // J; more mechanical energy means the run diverged
  bool progress = false;     // one progress line on stderr
  std::string script;        // for the summary
  std::map<std::string, std::string> parameters;  // for the summary
};

// A body part placed in the scene: fixed to the world, or on a spring-damper to a rest pose
// that stands for the person's arm or body (it translates, it does not rotate; the mount also
// carries the part's weight). Its contact faces get stiffness 2 k_eff: clamped between two
// rigid surfaces, the part then deforms as ISO/TS 15066's effective spring k_eff.
struct BodyPartSpec {
  std::string name;  // instance name, used in logs and reports ("hand")
  scene::BodyPartItem item;
  scene::IsoRegion region;
  // The ISO/TS 15066 body areas of the item's geometry model, parallel to
  // scene::AreaMap(item).areas; empty: the part reports no body area.
  std::vector<scene::IsoBodyArea> areas;
  bool fixed = false;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  // pose (the rest pose if sprung)
  double mount_stiffness = 200;  // N/m. Assumption: a relaxed arm holding its posture
  double mount_damping = -1;     // N s/m; < 0: critical for m_eff, 2 sqrt(k m)
  double dissipation = 1.0;      // contact Hunt-Crossley c, s/m. Assumption: soft tissue
  double friction = 0.5;         // skin on the robot's covers. Assumption
  double overlap_tolerance = 1e-3;  // m, allowed overlap with the environment at start
};

// An anthropometric human (engine/human) placed in the scene: its segments on passive
// joints, the trunk held at its rest pose on the floor by a spring-damper (the compliant base),
// each segment's weight carried at its centre of mass (the person holds the posture). Every
// segment geometry is a body part for contact and the ISO/TS 15066 report, each of its body
// areas (human.h) with faces of stiffness 2 k_eff of the area (as BodyPartSpec).
struct HumanSpec {
  std::string name = "human";
  human::HumanModel model;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // the person's frame on the floor
  std::map<std::string, scene::IsoRegion> regions;  // by name: the segments' regions
  std::map<std::string, scene::IsoBodyArea> areas;  // by id: the Table A.2 areas on them
  std::string mesh_dir;          // where the generated meshes (head, trunk) are written
  double dissipation = 1.0;      // contact Hunt-Crossley c, s/m. Assumption: soft tissue
  double friction = 0.5;         // skin on the robot's covers. Assumption
  double overlap_tolerance = 1e-3;  // m, allowed overlap with the scene at the start
  // Set: the person is placed so that a segment rests on a part (human_placement.h) when
  // added; `placement` then says where it went.
  std::optional<RestRequest> rest;
  std::optional<Placement> placement;
};

struct SensorNoise {  // standard deviations of additive Gaussian noise
  double q = 0, qdot = 0, theta = 0, tau_J = 0;
};

// How a run ended. kInterrupted: by SIGINT or SIGTERM (run_guard.h); kExited: the script called
// os.exit; kError: an error during the run, or in the script after it.
enum class RunStatus {
  kNotRun, kRunning, kCompleted, kStopped, kDiverged, kError, kInterrupted, kExited
};
const char* RunStatusName(RunStatus status);  // "completed", ... as summary.json says

class Simulation {
 public:
  using Callback = std::function<void(Simulation&)>;

  explicit Simulation(const SimulationOptions& options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const SimulationOptions& options() const;
  double time() const;
  int64_t step_count() const;

  // --- Scene assembly (scene_assembly.h), before the run ---
  // Adds the robot (one per simulation). The controller's model gets the same description and
  // drive parameters.
  void AddRobot(const robot::RobotDescription& robot, const robot::DriveParams& drive,
                const robot::RobotOptions& options);
  bool has_robot() const;
  const robot::Robot& robot() const;
  const robot::RigidModel& model() const;
  // Static environment parts the robot can touch, and the contact settings.
  void AddEnvironmentPart(const contact::EnvironmentPart& part);
  void SetContactOptions(const contact::ContactOptions& options);
  const std::vector<contact::EnvironmentPart>& environment() const;
  void AddBodyPart(const BodyPartSpec& spec);
  const std::vector<BodyPartSpec>& body_parts() const;
  Eigen::Vector3d BodyPartPosition(const std::string& name) const;  // p_WP now
  void SetBodyPartRest(const std::string& name, const Eigen::Vector3d& p_W);  // sprung parts
  // The human (one per simulation), before the run. Segment and coordinate names are the
  // model's (HumanModel); unknown names throw Error listing the valid ones.
  void AddHuman(const HumanSpec& spec);
  const HumanSpec* human() const;  // nullptr without one
  Eigen::Isometry3d HumanSegmentPose(const std::string& segment) const;  // X_WS now
  // The pose of a segment geometry's frame (the contact shape), X_WG now.
  Eigen::Isometry3d HumanGeometryPose(const std::string& geometry) const;
  double HumanJointAngle(const std::string& coordinate) const;      // anatomical, rad
  double HumanJointRate(const std::string& coordinate) const;       // rad/s
  double HumanJointReference(const std::string& coordinate) const;  // the spring's rest now
  // The human's joints pressed past their range by a robot link on the segment beyond them,
  // as the clamp truth's supports on that segment ("joint_limit:<joint>", README.md); none
  // without a human or before the run.
  std::vector<PartSupport> HumanJointLimitSupports() const;
  // Queues a minimum-jerk move of the coordinate's rest angle to `angle` over `duration` s,
  // starting when the previous queued move of that coordinate ends (now if none).
  void AddHumanJointTarget(const std::string& coordinate, double angle, double duration);
  // A constant point force on a human segment (p_S in the segment frame, f_W in W), held
  // until ClearExternalForces, as AddExternalForce on a link.
  void AddHumanForce(const std::string& segment, const Eigen::Vector3d& p_S,
                     const Eigen::Vector3d& f_W);
  // Collaborative zones (thesis 2.1.1); the database resolves their items.
  void AddZone(const scene::Zone& zone, const scene::BodyPartDatabase& db);
  scene::ZoneLimits ZoneLimitsAt(const Eigen::Vector3d& p_W,
                                 std::vector<std::string>* zone_names = nullptr) const;
  const std::vector<scene::Zone>& zones() const;
  // The clamp monitor (clamp_monitor.h): add the robot, the environment and the zones first;
  // it builds or loads its trees here, and is evaluated every control step between the
  // callbacks and the controller (callbacks at t_k see the state of step k-1).
  void AddClampMonitor(const ClampMonitorOptions& options);
  const ClampMonitor* clamp_monitor() const;
  ClampMonitor* mutable_clamp_monitor();  // replays, benches
  // Ground truth of clamping (clamp_truth.h), updated in the samples stage of every step of a
  // run with body parts; nullptr before the first step or without body parts. Its options
  // are set before the run.
  void SetClampTruthOptions(const ClampTruthOptions& options);
  const ClampTruth* clamp_truth() const;

  // --- State between steps (before or during a run, from callbacks) ---
  void SetConfiguration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, bool preload);
  void SetMotorState(const Eigen::VectorXd& theta, const Eigen::VectorXd& thetadot);
  bool started() const;  // the system is built (state set or run begun)
  Eigen::VectorXd q() const;
  Eigen::VectorXd qdot() const;
  Eigen::VectorXd theta() const;
  Eigen::VectorXd thetadot() const;
  Eigen::VectorXd tau_J() const;
  Eigen::VectorXd tau_d() const;        // the torque held in the State (the last integrated)
  Eigen::VectorXd tau_m() const;        // motor torque of the internal torque loop
  Eigen::VectorXd tau_friction() const;
  const Eigen::VectorXd& command() const;  // this step's limited tau_d (the log's tau_d)
  Eigen::Isometry3d LinkPose(int link) const;  // X_WL of the plant's link now
  double energy() const;
  control::JointSensors ReadSensors();  // with noise: what a controller would see now
  // This step's contact report: every touching (link or part, part) pair on the state now,
  // computed once per state and shared by the log, the ISO samples, snapshots, scripts and
  // the controller's ground-truth contact point.
  const std::vector<contact::PairReport>& Contacts() const;

  void SetController(std::unique_ptr<control::JointController> controller);
  control::JointController* controller();
  const control::JointController* controller() const;
  // Counts SetController calls: a handle to a controller knows whether it was replaced.
  uint64_t controller_generation() const;
  void SetNoise(const SensorNoise& noise);
  // A constant force f_W (N, in W) on the plant's link `link` at the point p_L (m, link frame),
  // held until cleared: a known push for observer tests and scripted disturbances. Several
  // forces add up. The controller's model never sees it.
  void AddExternalForce(int link, const Eigen::Vector3d& p_L, const Eigen::Vector3d& f_W);
  void ClearExternalForces();

  // --- Script hooks and outputs ---
  // Callbacks: every `period` s starting at t = period, or once at the first step t_k >= t.
  void Every(double period, Callback fn);
  void At(double t, Callback fn);
  // Log columns by signal name (see SignalNames(), signals.h); vectors expand to name.1 ...
  void Log(const std::vector<std::string>& signals, double every = 0);
  static std::vector<std::string> SignalNames();
  const std::string& log_path() const;  // empty without a log file
  // A named figure for summary.json ("results"), set by scripts.
  void Record(const std::string& key, double value);
  const std::map<std::string, double>& results() const;
  // Writes a table (e.g. a thesis table or a time series computed by a script) as CSV into
  // the output folder; returns its path.
  std::string WriteTable(const std::string& name, const std::vector<std::string>& columns,
                         const std::vector<std::vector<double>>& rows) const;

  // --- The loop ---
  // Runs to the duration (or until stopped); Step runs n control steps. Both write the log;
  // Run also writes summary.json. Errors are recorded in the summary and re-thrown. Without a
  // robot, Run only writes the summary (a results-only simulation).
  void Run();
  void Step(int64_t n);
  void Stop(const std::string& reason);
  // Writes summary.json and closes the log; later calls do nothing. Run() calls it.
  void Finish(RunStatus status, const std::string& reason);
  // The run's true end once its script is over, when it differs from what Finish recorded:
  // an interrupt (`signal`), os.exit (`exit_code`), an error after the run. Closes the log if
  // open and rewrites summary.json.
  void Conclude(RunStatus status, const std::string& reason, int signal = 0, int exit_code = -1);
  RunStatus status() const;
  const std::string& stop_reason() const;
  int end_signal() const;  // the signal of an interrupted run, else 0
  int exit_code() const;   // the os.exit code of an exited run, else -1
  // Warnings about the run (printed on stderr by whoever raises them), listed in summary.json.
  void AddWarning(const std::string& message);
  const std::vector<std::string>& warnings() const;
  double wall_time() const;  // s in the loop; rendering is not part of it
  // Wall time spent drawing the run's snapshots and videos (after the run), for the summary.
  void SetRenderSeconds(double s);
  double render_seconds() const;
  // The ISO/TS 15066 verdict on every contact episode of a body part so far (sampled at
  // every control step; open episodes count as ongoing). Empty without body parts. Once the
  // run has ended other than completed or stopped, the report is marked incomplete: the
  // contacts it would have had are unknown.
  report::IsoReport iso_report() const;
  int64_t integrator_steps() const;
  // What the error-controlled integrator did so far: steps attempted (taken plus rejected),
  // the rejections by its error test, and its realizations of the state derivative.
  struct IntegratorWork {
    int64_t attempted = 0, error_test_failures = 0, realizations = 0;
  };
  IntegratorWork integrator_work() const;

 private:
  struct Impl;
  // The stages of one control step (README.md): each a line of StepOnce.
  void StepOnce();
  bool RunDueCallbacks(double t);
  void UpdateHumanTargets(double t);
  void EvaluateClampMonitor(const control::JointSensors& sensors);
  std::optional<control::ContactPoint> CalcContactHint(const control::JointController& controller,
                                                       const control::JointSensors& sensors) const;
  Eigen::VectorXd CalcControllerTorque(control::JointSensors sensors, double t);
  void LimitCommand(Eigen::VectorXd* tau) const;
  void WriteSamples();
  void Integrate(const Eigen::VectorXd& tau);
  void WarnIfStiff();  // at the run's end (Conclude), once
  void CheckDivergence();
  void EnsureStarted();
  void StartIntegrator();

  std::unique_ptr<Impl> impl_;
};

}  // namespace clampsim::sim
