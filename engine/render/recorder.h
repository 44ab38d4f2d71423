#pragma once
// The snapshots and videos of a run: light frames (scene_view.h, SceneFrame) captured by
// callbacks while the simulation steps, drawn after it, so rendering neither changes the run's
// data nor its wall time; the drawing time goes to the summary as `render_s`.
#include <memory>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/scene_view.h"

namespace clampsim::sim {
class Simulation;
}

namespace clampsim::render {

struct SnapshotSpec {
  std::string file;         // relative paths land in the simulation's output folder
  std::string camera_name;  // empty: `camera` holds an explicit camera
  Camera camera;
  int width = 800, height = 600;
  Overlays overlays;
};

enum class SnapshotTrigger {
  kAt,         // once at the first step t_k >= time
  kEvery,      // every period s; "{t}" in the file name becomes the time in ms
  // Body parts here include the human's segment geometries (BodyPartNames).
  kContact,    // the first step with a force on the part (or any body part)
  kPeakForce,  // the step of the largest force on the part (or the body part with the largest)
  kClamp,      // the first step the clamp monitor flags a link
};
const char* TriggerName(SnapshotTrigger trigger);  // at, every, contact, peak_force, clamp

// What one drawn image or video shows.
struct Rendered {
  std::string file, trigger, part;  // part: of contact / peak_force snapshots
  double t = 0, force = 0;
  int frames = 1;
};

// Where a snapshot, video or plot goes: a relative path inside the simulation's output
// folder; one that climbs out of it ("../x.png") is an error, an absolute path is taken as
// given (on purpose). InputPath: a file read (a plot's CSV), relative to the same folder.
std::string OutputPath(const sim::Simulation& sim, const std::string& file,
                       const std::string& what);
std::string InputPath(const sim::Simulation& sim, const std::string& file);
// "{t}" in a file name becomes the time in ms, zero padded, so periodic snapshots sort.
std::string ExpandTime(const std::string& file, double t);
// Throws clampsim::Error naming `context` unless `part` is a body part, a human segment
// geometry or an environment part of the scene now, listing them.
void CheckSnapshotPart(const sim::Simulation& sim, const std::string& part,
                       const std::string& context);

class Recorder {
 public:
  Recorder();
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Schedules a snapshot on `sim` (its callbacks capture frames). `value`: the time (kAt) or
  // the period (kEvery, > 0); `part` only for kContact / kPeakForce ("" : every body part).
  void AddSnapshot(sim::Simulation& sim, SnapshotSpec spec, SnapshotTrigger trigger,
                   double value, const std::string& part);
  // A frame every speed / fps s of simulated time from now on, encoded to MP4 after the run
  // through Debian's ffmpeg. `spec.file` as given (not moved into the output folder).
  void AddVideo(sim::Simulation& sim, SnapshotSpec spec, double fps, double speed);
  bool HasVideo(const std::string& file) const;

  // Draws and encodes what was captured so far. A contact snapshot that never saw contact is
  // a warning of the run (Simulation::AddWarning) when `warn_missing`. Adds the drawing time
  // to render_seconds() and tells the simulation.
  void Flush(sim::Simulation& sim, bool warn_missing);
  const std::vector<Rendered>& rendered() const;
  double render_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A still image of `frame` drawn to `path` as PNG, creating its folder.
void DrawSnapshot(const sim::Simulation& sim, const SnapshotSpec& spec, const SceneFrame& frame,
                  const std::string& path);

}  // namespace clampsim::render
