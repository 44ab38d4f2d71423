#include "render/recorder.h"

#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "common/child_process.h"
#include "common/error.h"
#include "common/format.h"
#include "common/interrupt.h"
#include "sim/simulation.h"

namespace clampsim::render {
namespace {

namespace fs = std::filesystem;

// One snapshot to draw after the run: captured frames, or a tracked event still open.
struct ImageJob {
  SnapshotSpec spec;
  SnapshotTrigger trigger = SnapshotTrigger::kAt;
  std::string part;                     // contact / peak_force: the part asked for ("": any)
  std::vector<std::string> candidates;  // the parts tracked ("": all contacts summed)
  std::map<std::string, double> best_force;
  std::map<std::string, SceneFrame> best_frame;
  bool fired = false;
  std::vector<std::pair<std::string, SceneFrame>> frames;  // (path, frame) to draw
};

struct VideoJob {
  SnapshotSpec spec;
  double fps = 30, speed = 1;
  std::vector<SceneFrame> frames;
};

bool IsEvent(SnapshotTrigger t) {
  return t == SnapshotTrigger::kContact || t == SnapshotTrigger::kPeakForce;
}

// The parts an event tracks: the one asked for, else every body part and human segment
// geometry, else (a scene without either) all contacts summed under "".
std::vector<std::string> Candidates(const sim::Simulation& sim, const std::string& part) {
  if (!part.empty()) return {part};
  std::vector<std::string> out = BodyPartNames(sim);
  if (out.empty()) out.push_back("");
  return out;
}

// Called at every control step on the state at t_k: contact keeps the first step with a force
// on a tracked part; peak_force replaces the frame kept for a part at each new maximum.
void TrackEvent(ImageJob* job, sim::Simulation& s) {
  const bool peak = job->trigger == SnapshotTrigger::kPeakForce;
  if (!peak && job->fired) return;
  if (job->candidates.empty()) job->candidates = Candidates(s, job->part);
  const std::vector<contact::PairReport>& contacts = s.Contacts();
  if (contacts.empty()) return;
  for (const std::string& name : job->candidates) {
    const double f = ContactForceOn(contacts, name);
    if (!(f > 0) || (peak && !(f > job->best_force[name]))) continue;
    job->best_force[name] = f;
    job->best_frame[name] = CaptureFrame(s, job->spec.overlays, &contacts);
    if (!peak) {
      job->fired = true;
      break;
    }
  }
}

// One camera for the whole video: "auto" frames the union of every frame's focus, from the
// direction that sees the contact of the frame with the largest contact force (ContactCamera);
// "closeup" is that frame's closeup.
Camera VideoCamera(const sim::Simulation& sim, const VideoJob& job) {
  if (job.spec.camera_name.empty()) return job.spec.camera;
  const SceneFrame* peak = &job.frames.front();
  double peak_force = 0;
  for (const SceneFrame& f : job.frames)
    for (const contact::PairReport& c : f.contacts)
      if (c.normal_force > peak_force) {
        peak_force = c.normal_force;
        peak = &f;
      }
  if (job.spec.camera_name != "auto") {
    const SceneFrame& f = job.spec.camera_name == "closeup" ? *peak : job.frames.front();
    return NamedCamera(job.spec.camera_name, BuildSceneView(sim, f, job.spec.overlays));
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  bool any = false;
  for (const SceneFrame& f : job.frames) {
    Eigen::Vector3d a, b;
    if (!FocusBounds(BuildSceneView(sim, f, job.spec.overlays), &a, &b)) continue;
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
    any = true;
  }
  const SceneView view = BuildSceneView(sim, *peak, job.spec.overlays);
  return any ? ContactCamera(view, lo, hi, 35, kMinFocusRadius) : NamedCamera("iso", view);
}

// Pipes the frames as raw RGB into ffmpeg (H.264 in MP4), written to a temporary name and
// renamed, so a failed or interrupted encoding never leaves a partial video under its name.
void EncodeVideo(const sim::Simulation& sim, const VideoJob& job) {
  const std::string what = "sim:video '" + job.spec.file + "'";
  if (job.frames.empty()) throw Error(what + ": no frame was captured");
  if (!ProgramOnPath("ffmpeg")) throw Error(what + ": ffmpeg not found: install Debian's ffmpeg");
  const Camera cam = VideoCamera(sim, job);
  CreateParentFolder(job.spec.file, what);
  const std::string tmp = job.spec.file + ".part";
  // Writable before ffmpeg starts: a folder that is not is named here, not in ffmpeg's words.
  if (std::FILE* probe = std::fopen(tmp.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw Error(what + ": cannot write '" + tmp + "': " + std::strerror(errno));
  }
  // "file:" so that no part of the name is read as an ffmpeg protocol.
  const std::string target = "file:" + fs::absolute(tmp).string();
  ChildProcess ffmpeg({"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f",
                       "rawvideo", "-pix_fmt", "rgb24", "-s",
                       std::to_string(job.spec.width) + "x" + std::to_string(job.spec.height),
                       "-framerate", FormatExact(job.fps), "-i", "-", "-an", "-c:v", "libx264",
                       "-preset", "veryfast", "-crf", "23", "-pix_fmt", "yuv420p", "-movflags",
                       "+faststart", "-f", "mp4", target},
                      true, what);
  // Should a frame not end after a signal, the watchdog takes ffmpeg and the part with it.
  const AbandonAction abandon([pid = ffmpeg.pid(), tmp](int) {
    kill(-pid, SIGKILL);
    std::remove(tmp.c_str());
  });
  std::string failure;
  try {
    for (const SceneFrame& f : job.frames) {
      ThrowIfInterrupted();
      const Image img = Render(BuildSceneView(sim, f, job.spec.overlays), cam, job.spec.width,
                               job.spec.height);
      if (!ffmpeg.Write(img.rgb.data(), img.rgb.size())) break;  // ffmpeg's message follows
    }
  } catch (...) {
    ffmpeg.Kill();
    ffmpeg.Wait();
    std::remove(tmp.c_str());
    throw;
  }
  failure = ffmpeg.Wait();
  if (!failure.empty()) {
    std::remove(tmp.c_str());
    throw Error(what + ": not written: " + failure);
  }
  CommitTemporary(tmp, job.spec.file, what);
}

}  // namespace

const char* TriggerName(SnapshotTrigger trigger) {
  switch (trigger) {
    case SnapshotTrigger::kAt: return "at";
    case SnapshotTrigger::kEvery: return "every";
    case SnapshotTrigger::kContact: return "contact";
    case SnapshotTrigger::kPeakForce: return "peak_force";
    case SnapshotTrigger::kClamp: return "clamp";
  }
  return "unknown";
}

std::string OutputPath(const sim::Simulation& sim, const std::string& file,
                       const std::string& what) {
  if (fs::path(file).is_absolute() || sim.options().out_dir.empty()) return file;
  const fs::path inside = fs::path(file).lexically_normal();
  if (inside.empty() || *inside.begin() == ".." || inside == ".")
    throw Error(what + ": '" + file + "' is not a file inside the output folder '" +
                sim.options().out_dir +
                "': give a name inside it, or an absolute path to write elsewhere on purpose");
  return (fs::path(sim.options().out_dir) / inside).string();
}

std::string InputPath(const sim::Simulation& sim, const std::string& file) {
  if (fs::path(file).is_absolute() || sim.options().out_dir.empty()) return file;
  return (fs::path(sim.options().out_dir) / file).string();
}

std::string ExpandTime(const std::string& file, double t) {
  const size_t at = file.find("{t}");
  if (at == std::string::npos) return file;
  std::ostringstream ms;
  ms << std::setw(7) << std::setfill('0') << static_cast<long long>(std::llround(t * 1e3));
  return file.substr(0, at) + ms.str() + file.substr(at + 3);
}

void CheckSnapshotPart(const sim::Simulation& sim, const std::string& part,
                       const std::string& context) {
  auto list = [&part](const std::vector<std::string>& names, std::string* out) {
    for (const std::string& n : names) {
      if (n == part) return true;
      *out += (out->empty() ? "" : ", ") + n;
    }
    return false;
  };
  std::vector<std::string> body_parts, human_parts, env_parts;
  for (const sim::BodyPartSpec& b : sim.body_parts()) body_parts.push_back(b.name);
  const std::vector<std::string> all = BodyPartNames(sim);
  human_parts.assign(all.begin() + body_parts.size(), all.end());
  for (const contact::EnvironmentPart& e : sim.environment()) env_parts.push_back(e.name);
  std::string bodies, human, env;
  if (list(body_parts, &bodies) || list(human_parts, &human) || list(env_parts, &env)) return;
  throw Error(context + ": part = '" + part + "': no body part, human segment geometry or " +
              "environment part of that name (body parts: " + (bodies.empty() ? "none" : bodies) +
              (sim.human() ? "; human segment geometries: " + human : "") +
              "; environment parts: " + (env.empty() ? "none" : env) +
              "; add the part before sim:snapshot)");
}

void DrawSnapshot(const sim::Simulation& sim, const SnapshotSpec& spec, const SceneFrame& frame,
                  const std::string& path) {
  const SceneView view = BuildSceneView(sim, frame, spec.overlays);
  const Camera cam = spec.camera_name.empty() ? spec.camera : NamedCamera(spec.camera_name, view);
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty()) fs::create_directories(dir);
  WritePng(Render(view, cam, spec.width, spec.height), path);
}

struct Recorder::Impl {
  std::vector<std::shared_ptr<ImageJob>> images;
  std::vector<std::shared_ptr<VideoJob>> videos;
  std::vector<Rendered> rendered;
  double render_s = 0;
};

Recorder::Recorder() : impl_(std::make_unique<Impl>()) {}
Recorder::~Recorder() = default;

void Recorder::AddSnapshot(sim::Simulation& sim, SnapshotSpec spec, SnapshotTrigger trigger,
                           double value, const std::string& part) {
  auto job = std::make_shared<ImageJob>();
  job->trigger = trigger;
  job->part = part;
  if (trigger == SnapshotTrigger::kEvery && spec.file.find("{t}") == std::string::npos) {
    // Each frame its own file: "name.png" becomes "name_{t}.png".
    const fs::path p(spec.file);
    spec.file = (p.parent_path() / (p.stem().string() + "_{t}" + p.extension().string())).string();
  }
  job->spec = std::move(spec);
  impl_->images.push_back(job);
  // Callbacks only capture frames (q, positions, contacts): cheap, drawn after the run.
  auto capture = [job](sim::Simulation& s) {
    job->frames.emplace_back(OutputPath(s, ExpandTime(job->spec.file, s.time()), "sim:snapshot"),
                             CaptureFrame(s, job->spec.overlays));
  };
  switch (trigger) {
    case SnapshotTrigger::kAt:
      sim.At(value, capture);
      break;
    case SnapshotTrigger::kEvery:
      Demand(value > 0, "snapshot period " + FormatExact(value) + " s");
      sim.Every(value, capture);
      break;
    case SnapshotTrigger::kContact:
    case SnapshotTrigger::kPeakForce:
      sim.Every(sim.options().dt, [job](sim::Simulation& s) { TrackEvent(job.get(), s); });
      break;
    case SnapshotTrigger::kClamp:
      // The monitor runs after the callbacks, so the frame shows the step it flagged in, at
      // t_k + dt.
      if (!sim.clamp_monitor())
        throw Error("sim:snapshot: on = 'clamp' needs the clamp monitor (call sim:clamp_monitor "
                    "first)");
      sim.Every(sim.options().dt, [job, capture](sim::Simulation& s) {
        if (job->fired || !s.clamp_monitor()->any_danger()) return;
        job->fired = true;
        capture(s);
      });
      break;
  }
}

void Recorder::AddVideo(sim::Simulation& sim, SnapshotSpec spec, double fps, double speed) {
  auto job = std::make_shared<VideoJob>();
  job->spec = std::move(spec);
  job->fps = fps;
  job->speed = speed;
  impl_->videos.push_back(job);
  auto capture = [job](sim::Simulation& s) {
    job->frames.push_back(CaptureFrame(s, job->spec.overlays));
  };
  sim.At(sim.time(), capture);
  sim.Every(speed / fps, capture);
}

bool Recorder::HasVideo(const std::string& file) const {
  for (const auto& v : impl_->videos)
    if (v->spec.file == file) return true;
  return false;
}

void Recorder::Flush(sim::Simulation& sim, bool warn_missing) {
  Impl& im = *impl_;
  const auto start = std::chrono::steady_clock::now();
  bool drew = false;
  for (const std::shared_ptr<ImageJob>& job : im.images) {
    const std::string trigger = TriggerName(job->trigger);
    // Events: the frame of the part asked for, else of the part with the largest force.
    if (!job->best_frame.empty()) {
      std::string part = job->part;
      if (part.empty()) {
        double best = -1;
        for (const auto& [name, f] : job->best_force)
          if (f > best) best = f, part = name;
      }
      auto frame = job->best_frame.find(part);
      if (frame != job->best_frame.end()) {
        job->frames.emplace_back(OutputPath(sim, ExpandTime(job->spec.file, frame->second.t), "sim:snapshot"),
                                 frame->second);
        im.rendered.push_back({job->frames.back().first, trigger, part, frame->second.t,
                               job->best_force[part], 1});
      }
      job->best_frame.clear();
      job->best_force.clear();
      job->fired = true;  // drawn: a later flush has nothing to say
    } else if (IsEvent(job->trigger) && !job->fired && job->frames.empty() && warn_missing) {
      const std::string warning = "sim:snapshot " + job->spec.file + ": no contact" +
                                  (job->part.empty() ? "" : " on '" + job->part + "'") +
                                  " during the run: not written";
      std::fprintf(stderr, "clampsim: %s\n", warning.c_str());
      sim.AddWarning(warning);
      job->fired = true;  // said once
    }
    for (const auto& [path, frame] : job->frames) {
      DrawSnapshot(sim, job->spec, frame, path);
      drew = true;
      if (!IsEvent(job->trigger)) im.rendered.push_back({path, trigger, "", frame.t, 0, 1});
    }
    job->frames.clear();
  }
  for (const std::shared_ptr<VideoJob>& job : im.videos) {
    if (job->frames.empty()) continue;
    EncodeVideo(sim, *job);
    drew = true;
    im.rendered.push_back({job->spec.file, "video", "", job->frames.front().t, 0,
                           static_cast<int>(job->frames.size())});
    job->frames.clear();
  }
  if (!drew) return;
  im.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sim.SetRenderSeconds(im.render_s);  // kept out of the run's wall time and rtf
}

const std::vector<Rendered>& Recorder::rendered() const { return impl_->rendered; }
double Recorder::render_seconds() const { return impl_->render_s; }

}  // namespace clampsim::render
