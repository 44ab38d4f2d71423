// Lua bindings of engine/render: sim:snapshot (off-screen images of a run), sim:video (an MP4
// of a run) and sim:plot (gnuplot plots of a CSV). The tables become render::SnapshotSpec and
// a trigger; render::Recorder (render/recorder.h) captures and draws. Also replaces sim:run by
// a render of the set-up under `clampsim render` (or by a run recorded to video under
// `clampsim render --video`).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "lua/bindings.h"
#include "lua/lua_util.h"
#include "render/plot.h"
#include "render/renderer.h"
#include "render/scene_view.h"

namespace clampsim::lua {
namespace {

namespace fs = std::filesystem;

// The image `clampsim render` asks for (its --camera, --width, --height, --overlays).
render::SnapshotSpec RequestSpec(const RenderRequest& req, const std::string& file) {
  render::SnapshotSpec spec;
  spec.file = file;
  spec.camera_name = req.camera;
  spec.width = req.width;
  spec.height = req.height;
  spec.overlays = render::Overlays::FromNames(req.overlays);
  return spec;
}

render::Recorder& RecorderOf(lua_State* L, const sim::Simulation& sim) {
  auto& slot = GetContext(L).recorders[&sim];
  if (!slot) slot = std::make_shared<render::Recorder>();
  return *slot;
}

std::vector<std::string> StringList(lua_State* L, int index, const std::string& what) {
  std::vector<std::string> out;
  if (lua_type(L, index) == LUA_TSTRING) return {lua_tostring(L, index)};
  if (!lua_istable(L, index)) throw Error(what + ": expected a string or a list of strings");
  for (int i = 1; i <= static_cast<int>(lua_rawlen(L, index)); ++i) {
    lua_rawgeti(L, index, i);
    if (lua_type(L, -1) != LUA_TSTRING) throw Error(what + ": expected a list of strings");
    out.push_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  return out;
}

// camera = "iso" | {eye, target, up, fov} (fov in degrees); the view is checked now.
void ReadCamera(lua_State* L, int table, const std::string& ctx, render::SnapshotSpec* spec) {
  const int type = lua_getfield(L, table, "camera");
  if (type == LUA_TSTRING) {
    spec->camera_name = lua_tostring(L, -1);
    bool known = false;
    for (const std::string& n : render::CameraNames()) known = known || n == spec->camera_name;
    if (!known) render::NamedCamera(spec->camera_name, render::SceneView{});  // throws
  } else if (type == LUA_TTABLE) {
    const int t = lua_gettop(L);
    CheckKeys(L, t, {"eye", "target", "up", "fov"}, ctx + " camera");
    if (!HasField(L, t, "eye") || !HasField(L, t, "target"))
      throw Error(ctx + ": camera needs eye and target");
    render::Camera& c = spec->camera;
    c.eye = OptVectorField(L, t, "eye", 3, c.eye, ctx + " camera");
    c.target = OptVectorField(L, t, "target", 3, c.target, ctx + " camera");
    c.up = OptVectorField(L, t, "up", 3, c.up, ctx + " camera");
    c.fov_deg = OptNumberField(L, t, "fov", c.fov_deg, ctx + " camera");
    try {
      c.Validate();
    } catch (const Error& e) {
      throw Error(ctx + ": " + e.what());
    }
  } else if (type == LUA_TNIL) {
    spec->camera_name = "auto";
  } else {
    throw Error(ctx + ": camera must be a name or {eye, target, up, fov}");
  }
  lua_pop(L, 1);
}

void ReadImageFields(lua_State* L, int table, const std::string& ctx,
                     render::SnapshotSpec* spec) {
  ReadCamera(L, table, ctx, spec);
  const double w = OptNumberField(L, table, "width", spec->width, ctx);
  const double h = OptNumberField(L, table, "height", spec->height, ctx);
  if (!(w >= render::kMinImageSize && w <= render::kMaxImageSize && h >= render::kMinImageSize &&
        h <= render::kMaxImageSize) ||
      w != std::floor(w) || h != std::floor(h))
    throw Error(ctx + ": width and height must be whole numbers of px in [" +
                std::to_string(render::kMinImageSize) + ", " +
                std::to_string(render::kMaxImageSize) + "], got " + FormatExact(w) + "x" +
                FormatExact(h));
  spec->width = static_cast<int>(w);
  spec->height = static_cast<int>(h);
  if (lua_getfield(L, table, "overlays") != LUA_TNIL) {
    try {
      spec->overlays = render::Overlays::FromNames(StringList(L, -1, ctx + " overlays"));
    } catch (const Error& e) {
      throw Error(ctx + ": " + e.what());
    }
  }
  lua_pop(L, 1);
  if (HasField(L, table, "arrow_scale")) {
    spec->overlays.arrow_scale = OptNumberField(L, table, "arrow_scale", 0, ctx);
    if (!(spec->overlays.arrow_scale > 0) || !std::isfinite(spec->overlays.arrow_scale))
      throw Error(ctx + ": arrow_scale must be > 0 m/N (leave it out for automatic arrows)");
  }
}

// A request after the run has ended would never be drawn: an error, not a silent no-op.
void CheckBeforeEnd(const sim::Simulation& sim, const std::string& ctx) {
  const sim::RunStatus s = sim.status();
  if (s != sim::RunStatus::kNotRun && s != sim::RunStatus::kRunning)
    throw Error(ctx + ": the run has already ended (" + sim::RunStatusName(s) +
                "): ask for snapshots and videos before sim:run()");
}

// The output folder must exist, or be the output folder of one of the script's simulations
// (made when it writes; a helper simulation with out = "" may draw into another's).
void CheckWritable(lua_State* L, const sim::Simulation& sim, const std::string& file,
                   const std::string& ctx) {
  const fs::path p(render::OutputPath(sim, render::ExpandTime(file, 0), ctx));
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  for (const SimPtr& other : GetContext(L).sims)
    if (!other->options().out_dir.empty() &&
        dir.lexically_normal() == fs::path(other->options().out_dir).lexically_normal())
      return;
  if (!fs::is_directory(dir))
    throw Error(ctx + ": cannot write '" + p.string() + "': folder '" + dir.string() +
                "' does not exist");
}

// sim:snapshot{at = t | every = period | on = "contact" | "peak_force" | "clamp", part, file,
//              camera, width, height, overlays, arrow_scale}
int l_snapshot(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:snapshot";
    CheckBeforeEnd(*sim, ctx);
    CheckKeys(L, 2,
              {"at", "every", "on", "part", "file", "camera", "width", "height", "overlays",
               "arrow_scale"},
              ctx);
    const int triggers = HasField(L, 2, "at") + HasField(L, 2, "every") + HasField(L, 2, "on");
    if (triggers != 1) throw Error(ctx + ": give exactly one of at, every, on");
    render::SnapshotSpec spec;
    spec.file = OptStringField(L, 2, "file", "", ctx);
    if (spec.file.empty()) throw Error(ctx + ": file must name the PNG to write");
    ReadImageFields(L, 2, ctx, &spec);
    CheckWritable(L, *sim, spec.file, ctx);
    const std::string part = OptStringField(L, 2, "part", "", ctx);
    const std::string on = OptStringField(L, 2, "on", "", ctx);
    if (HasField(L, 2, "part")) {
      if (on != "contact" && on != "peak_force")
        throw Error(ctx + ": part needs on = 'contact' or 'peak_force'");
      render::CheckSnapshotPart(*sim, part, ctx);
    }
    render::SnapshotTrigger trigger;
    double value = 0;
    if (HasField(L, 2, "at")) {
      trigger = render::SnapshotTrigger::kAt;
      value = OptNumberField(L, 2, "at", 0, ctx);
    } else if (HasField(L, 2, "every")) {
      trigger = render::SnapshotTrigger::kEvery;
      value = OptNumberField(L, 2, "every", 0, ctx);
      if (!(value > 0) || !std::isfinite(value))
        throw Error(ctx + ": every must be a positive period in s");
    } else if (on == "contact") {
      trigger = render::SnapshotTrigger::kContact;
    } else if (on == "peak_force") {
      trigger = render::SnapshotTrigger::kPeakForce;
    } else if (on == "clamp") {
      trigger = render::SnapshotTrigger::kClamp;
    } else {
      throw Error(ctx + ": on = '" + on + "': expected 'contact', 'peak_force' or 'clamp'");
    }
    RecorderOf(L, *sim).AddSnapshot(*sim, spec, trigger, value, part);
    return 0;
  });
}

// sim:video{file, fps = 30, speed = 1, camera = "auto", width = 640, height = 480, overlays}:
// a frame every speed / fps s of simulated time from now on, encoded after the run.
int l_video(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:video";
    CheckBeforeEnd(*sim, ctx);
    CheckKeys(L, 2, {"file", "fps", "speed", "camera", "width", "height", "overlays", "arrow_scale"},
              ctx);
    render::SnapshotSpec spec;
    spec.width = 640;
    spec.height = 480;
    spec.file = OptStringField(L, 2, "file", "", ctx);
    if (spec.file.empty()) throw Error(ctx + ": file must name the MP4 to write");
    ReadImageFields(L, 2, ctx, &spec);
    if (spec.width % 2 || spec.height % 2)
      throw Error(ctx + ": width and height must be even (the H.264 encoder's 4:2:0 format), got " +
                  std::to_string(spec.width) + "x" + std::to_string(spec.height));
    spec.overlays.label = true;  // time and force
    const double fps = OptNumberField(L, 2, "fps", 30, ctx);
    const double speed = OptNumberField(L, 2, "speed", 1, ctx);
    if (!(fps >= 1 && fps <= 240))
      throw Error(ctx + ": fps must lie in [1, 240], got " + FormatExact(fps));
    if (!(speed > 0) || !std::isfinite(speed))
      throw Error(ctx + ": speed (simulated s per video s) must be > 0, got " +
                  FormatExact(speed));
    CheckWritable(L, *sim, spec.file, ctx);
    spec.file = render::OutputPath(*sim, spec.file, ctx);
    RecorderOf(L, *sim).AddVideo(*sim, spec, fps, speed);
    return 0;
  });
}

}  // namespace

void FlushRenders(ScriptContext& context, sim::Simulation& sim) {
  auto it = context.recorders.find(&sim);
  // Under `clampsim render` a missing contact is expected: the run is not simulated.
  if (it != context.recorders.end()) it->second->Flush(sim, !context.render.active());
}

double RenderSeconds(const ScriptContext& context, const sim::Simulation& sim) {
  auto it = context.recorders.find(&sim);
  return it == context.recorders.end() ? 0.0 : it->second->render_seconds();
}

namespace {

// sim:rendered(): what the snapshots and videos drawn so far show, {file, trigger, part, t,
// force, frames} each (part and force for on = "contact" / "peak_force").
int l_rendered(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    const std::vector<render::Rendered>& rendered = RecorderOf(L, *sim).rendered();
    lua_createtable(L, static_cast<int>(rendered.size()), 0);
    for (size_t i = 0; i < rendered.size(); ++i) {
      const render::Rendered& r = rendered[i];
      lua_createtable(L, 0, 6);
      SetStringField(L, "file", r.file);
      SetStringField(L, "trigger", r.trigger);
      SetStringField(L, "part", r.part);
      SetNumberField(L, "t", r.t);
      SetNumberField(L, "force", r.force);
      SetNumberField(L, "frames", r.frames);
      lua_rawseti(L, -2, static_cast<int>(i) + 1);
    }
    return 1;
  });
}

// sim:render_time(): wall time (s) spent drawing snapshots and videos, not part of the run's.
int l_render_time(lua_State* L) {
  return Guard(L, [L] {
    lua_pushnumber(L, RenderSeconds(GetContext(L), *CheckSim(L, 1)));
    return 1;
  });
}

std::vector<double> NumberList(lua_State* L, int index, const std::string& what) {
  std::vector<double> out;
  if (lua_type(L, index) == LUA_TNUMBER) return {CheckFiniteArg(L, index, what)};
  if (!lua_istable(L, index)) throw Error(what + ": expected a number or a list of numbers");
  const Eigen::VectorXd v = ToVector(L, index, -1, what);
  out.assign(v.data(), v.data() + v.size());
  return out;
}

// hlines = {65, 130} or {{65, "f_max head"}, {130, "2 F_qs"}}.
std::vector<render::HLine> HLines(lua_State* L, int index, const std::string& what) {
  std::vector<render::HLine> out;
  if (lua_type(L, index) == LUA_TNUMBER) return {{lua_tonumber(L, index), ""}};
  if (!lua_istable(L, index)) throw Error(what + ": expected a list of numbers or {value, label}");
  for (int i = 1; i <= static_cast<int>(lua_rawlen(L, index)); ++i) {
    lua_rawgeti(L, index, i);
    render::HLine h;
    if (lua_type(L, -1) == LUA_TNUMBER) {
      h.value = lua_tonumber(L, -1);
    } else if (lua_istable(L, -1)) {
      lua_rawgeti(L, -1, 1);
      lua_rawgeti(L, -2, 2);
      if (lua_type(L, -2) != LUA_TNUMBER || !(lua_isnil(L, -1) || lua_type(L, -1) == LUA_TSTRING))
        throw Error(what + " " + std::to_string(i) + ": expected {value, \"label\"}");
      h.value = lua_tonumber(L, -2);
      if (lua_type(L, -1) == LUA_TSTRING) h.label = lua_tostring(L, -1);
      lua_pop(L, 2);
    } else {
      throw Error(what + " " + std::to_string(i) + ": expected a number or {value, \"label\"}");
    }
    if (!std::isfinite(h.value)) throw Error(what + " " + std::to_string(i) + ": not a finite number");
    out.push_back(h);
    lua_pop(L, 1);
  }
  return out;
}

render::Range RangeField(lua_State* L, int table, const char* key, const std::string& ctx) {
  render::Range r = render::NoRange();
  if (lua_getfield(L, table, key) != LUA_TNIL) {
    const std::vector<double> v = NumberList(L, -1, ctx + " " + key);
    if (v.size() != 2) throw Error(ctx + ": " + key + " must be {lo, hi}");
    r = {v[0], v[1]};
  }
  lua_pop(L, 1);
  return r;
}

// One panel's fields of sim:plot (the top level, or one of subplots).
void ReadPanel(lua_State* L, int t, const std::string& ctx, render::PlotPanel* p) {
  if (lua_getfield(L, t, "y") != LUA_TNIL) p->y = StringList(L, -1, ctx + " y");
  lua_pop(L, 1);
  if (lua_getfield(L, t, "y2") != LUA_TNIL) p->y2 = StringList(L, -1, ctx + " y2");
  lua_pop(L, 1);
  if (lua_getfield(L, t, "hlines") != LUA_TNIL) p->hlines = HLines(L, -1, ctx + " hlines");
  lua_pop(L, 1);
  p->kind = OptStringField(L, t, "kind", p->kind, ctx);
  p->title = OptStringField(L, t, "title", p->title, ctx);
  p->ylabel = OptStringField(L, t, "ylabel", p->ylabel, ctx);
  p->y2label = OptStringField(L, t, "y2label", p->y2label, ctx);
  p->yrange = RangeField(L, t, "yrange", ctx);
  p->y2range = RangeField(L, t, "y2range", ctx);
  p->logy = OptBoolField(L, t, "logy", p->logy, ctx);
  p->weight = OptNumberField(L, t, "weight", p->weight, ctx);
}

// sim:plot{file, csv = "log.csv", x = "t", y = {...}, y2, kind, title, xlabel, ylabel, y2label,
//          hlines, xrange, yrange, y2range, logx, logy, subplots = {{y, ...}, ...}, width,
//          height}: after the run (the log is complete then).
int l_plot(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:plot";
    CheckKeys(L, 2,
              {"file", "csv", "x", "y", "y2", "kind", "title", "xlabel", "ylabel", "y2label",
               "hlines", "xrange", "yrange", "y2range", "logx", "logy", "subplots", "width",
               "height"},
              ctx);
    render::PlotSpec spec;
    spec.file = render::OutputPath(*sim, OptStringField(L, 2, "file", "", ctx), ctx);
    spec.csv = render::InputPath(*sim, OptStringField(L, 2, "csv", "log.csv", ctx));
    spec.x = OptStringField(L, 2, "x", spec.x, ctx);
    spec.xlabel = OptStringField(L, 2, "xlabel", "", ctx);
    spec.xrange = RangeField(L, 2, "xrange", ctx);
    spec.logx = OptBoolField(L, 2, "logx", false, ctx);
    ReadPanel(L, 2, ctx, &spec);
    if (lua_getfield(L, 2, "subplots") != LUA_TNIL) {
      if (!lua_istable(L, -1)) throw Error(ctx + ": subplots must be a list of panels");
      if (HasField(L, 2, "y") || HasField(L, 2, "y2") || HasField(L, 2, "hlines"))
        throw Error(ctx + ": with subplots, give y, y2 and hlines per panel");
      const int list = lua_gettop(L);
      for (int i = 1; i <= static_cast<int>(lua_rawlen(L, list)); ++i) {
        lua_rawgeti(L, list, i);
        const std::string pctx = ctx + " subplot " + std::to_string(i);
        if (!lua_istable(L, -1)) throw Error(pctx + ": expected a table");
        CheckKeys(L, lua_gettop(L),
                  {"y", "y2", "kind", "title", "ylabel", "y2label", "hlines", "yrange", "y2range",
                   "logy", "weight"},
                  pctx);
        render::PlotPanel panel;
        ReadPanel(L, lua_gettop(L), pctx, &panel);
        spec.subplots.push_back(panel);
        lua_pop(L, 1);
      }
      if (spec.subplots.empty()) throw Error(ctx + ": subplots is empty");
    }
    lua_pop(L, 1);
    const double w = OptNumberField(L, 2, "width", spec.width, ctx);
    const double h = OptNumberField(L, 2, "height", spec.height, ctx);
    if (w != std::floor(w) || h != std::floor(h) || !std::isfinite(w) || !std::isfinite(h))
      throw Error(ctx + ": width and height must be whole numbers of px");
    spec.width = static_cast<int>(w);
    spec.height = static_cast<int>(h);
    if (OptStringField(L, 2, "file", "", ctx).empty())
      throw Error(ctx + ": file must name the PNG to write");
    spec.Validate();
    if (GetContext(L).render.active()) return 0;  // `clampsim render`: nothing was run
    if (sim->status() == sim::RunStatus::kRunning)
      throw Error(ctx + ": call after sim:run(), when the log is complete");
    render::Plot(spec);
    lua_pushstring(L, spec.file.c_str());
    return 1;
  });
}

// Under `clampsim render`: sim:run() renders the set-up instead of running, or (--video)
// runs with a video recorder. Otherwise sim:run() runs, then draws what it captured.
int l_run_or_render(lua_State* L) {
  const RenderRequest& req = GetContext(L).render;
  if (!req.active()) {
    SimPtr sim;  // a copy: the call below pops the argument
    Guard(L, [L, &req, &sim] {
      sim = CheckSim(L, 1);
      if (req.video.empty()) return 0;
      // `clampsim render --video`: the script's first simulation that runs is recorded.
      for (const auto& [s, recorder] : GetContext(L).recorders)
        if (recorder->HasVideo(req.video)) return 0;
      render::SnapshotSpec spec = RequestSpec(req, req.video);
      spec.overlays.label = true;
      RecorderOf(L, *sim).AddVideo(*sim, spec, req.fps, req.speed);
      return 0;
    });
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
    const int results = lua_gettop(L);
    Guard(L, [L, &sim] {
      FlushRenders(GetContext(L), *sim);
      return 0;
    });
    return results;
  }
  return Guard(L, [L, &req] {
    SimPtr& sim = CheckSim(L, 1);
    if (req.on_setup) {
      req.on_setup(*sim);
      return 0;
    }
    const render::SnapshotSpec spec = RequestSpec(req, req.file);
    const render::SceneView view = render::BuildSceneView(*sim, spec.overlays);
    render::WritePng(render::Render(view, render::NamedCamera(spec.camera_name, view),
                                    spec.width, spec.height),
                     spec.file);
    return 0;
  });
}

}  // namespace

void RegisterRender(lua_State* L) {
  luaL_getmetatable(L, kSimType);
  lua_getfield(L, -1, "__index");
  static const luaL_Reg sim_methods[] = {{"snapshot", l_snapshot},
                                         {"video", l_video},
                                         {"rendered", l_rendered},
                                         {"render_time", l_render_time},
                                         {"plot", l_plot},
                                         {nullptr, nullptr}};
  luaL_setfuncs(L, sim_methods, 0);
  // Only run: a script stepping in a loop until some time would never end if step() did
  // nothing.
  lua_getfield(L, -1, "run");  // the original, as the upvalue
  lua_pushcclosure(L, l_run_or_render, 1);
  lua_setfield(L, -2, "run");
  lua_pop(L, 2);
}

}  // namespace clampsim::lua
