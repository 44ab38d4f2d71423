// Lua bindings of engine/render: sim:snapshot (off-screen images during a run) and sim:plot
// (gnuplot line plots of a CSV). Both only read the simulation, so a run logs the same data
// with or without them. Also replaces sim:run by a render of the set-up under
// `clampsim render`.
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "lua/bindings.h"
#include "lua/lua_util.h"
#include "render/plot.h"
#include "render/renderer.h"
#include "render/scene_view.h"

namespace clampsim::lua {
namespace {

namespace fs = std::filesystem;

// Where a snapshot or plot goes: relative paths land in the simulation's output folder.
std::string OutputPath(const sim::Simulation& sim, const std::string& file) {
  if (fs::path(file).is_absolute() || sim.options().out_dir.empty()) return file;
  return (fs::path(sim.options().out_dir) / file).string();
}

// "{t}" in a file name becomes the time in ms (zero padded), so periodic snapshots sort.
std::string Expand(const std::string& file, double t) {
  const size_t at = file.find("{t}");
  if (at == std::string::npos) return file;
  std::ostringstream ms;
  ms << std::setw(7) << std::setfill('0') << static_cast<long long>(std::llround(t * 1e3));
  return file.substr(0, at) + ms.str() + file.substr(at + 3);
}

struct SnapshotSpec {
  std::string file;
  std::string camera_name;  // empty: `camera` holds an explicit camera
  render::Camera camera;
  int width = 800, height = 600;
  render::Overlays overlays;
};

void WriteSnapshot(sim::Simulation& sim, const SnapshotSpec& spec) {
  const render::SceneView view = render::BuildSceneView(sim, spec.overlays);
  const render::Camera cam =
      spec.camera_name.empty() ? spec.camera : render::NamedCamera(spec.camera_name, view);
  const std::string path = OutputPath(sim, Expand(spec.file, sim.time()));
  if (!sim.options().out_dir.empty()) fs::create_directories(sim.options().out_dir);
  render::WritePng(render::Render(view, cam, spec.width, spec.height), path);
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
void ReadCamera(lua_State* L, int table, const std::string& ctx, SnapshotSpec* spec) {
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
    spec->camera_name = "iso";
  } else {
    throw Error(ctx + ": camera must be a name or {eye, target, up, fov}");
  }
  lua_pop(L, 1);
}

void ReadImageFields(lua_State* L, int table, const std::string& ctx, SnapshotSpec* spec) {
  ReadCamera(L, table, ctx, spec);
  const double w = OptNumberField(L, table, "width", spec->width, ctx);
  const double h = OptNumberField(L, table, "height", spec->height, ctx);
  if (!(w >= render::kMinImageSize && w <= render::kMaxImageSize && h >= render::kMinImageSize &&
        h <= render::kMaxImageSize) ||
      w != std::floor(w) || h != std::floor(h))
    throw Error(ctx + ": width and height must be whole numbers of px in [" +
                std::to_string(render::kMinImageSize) + ", " +
                std::to_string(render::kMaxImageSize) + "], got " + FormatNumber(w) + "x" +
                FormatNumber(h));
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
  spec->overlays.arrow_scale = OptNumberField(L, table, "arrow_scale", spec->overlays.arrow_scale, ctx);
  if (!(spec->overlays.arrow_scale > 0)) throw Error(ctx + ": arrow_scale must be > 0 m/N");
}

// The output folder must exist (or be the simulation's own, made at the start).
void CheckWritable(const sim::Simulation& sim, const std::string& file, const std::string& ctx) {
  const fs::path p(OutputPath(sim, Expand(file, 0)));
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!sim.options().out_dir.empty() && dir == fs::path(sim.options().out_dir)) return;
  if (!fs::is_directory(dir))
    throw Error(ctx + ": cannot write '" + p.string() + "': folder '" + dir.string() +
                "' does not exist");
}

double TotalForce(const sim::Simulation& sim) {
  double f = 0;
  for (const contact::PairReport& c : sim.Contacts()) f += c.f_C_W.norm();
  return f;
}

// sim:snapshot{at = t | every = period | on = "contact" | "peak_force" | "clamp", file, camera, width,
//              height, overlays, arrow_scale}
int l_snapshot(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:snapshot";
    CheckKeys(L, 2,
              {"at", "every", "on", "file", "camera", "width", "height", "overlays",
               "arrow_scale"},
              ctx);
    const int triggers = HasField(L, 2, "at") + HasField(L, 2, "every") + HasField(L, 2, "on");
    if (triggers != 1) throw Error(ctx + ": give exactly one of at, every, on");
    SnapshotSpec spec;
    spec.file = OptStringField(L, 2, "file", "", ctx);
    if (spec.file.empty()) throw Error(ctx + ": file must name the PNG to write");
    ReadImageFields(L, 2, ctx, &spec);
    CheckWritable(*sim, spec.file, ctx);
    if (HasField(L, 2, "at")) {
      sim->At(OptNumberField(L, 2, "at", 0, ctx),
              [spec](sim::Simulation& s) { WriteSnapshot(s, spec); });
    } else if (HasField(L, 2, "every")) {
      const double period = OptNumberField(L, 2, "every", 0, ctx);
      if (!(period > 0)) throw Error(ctx + ": every must be a positive period in s");
      if (spec.file.find("{t}") == std::string::npos) {
        // Each frame its own file: "name.png" becomes "name_{t}.png".
        const fs::path p(spec.file);
        spec.file = (p.parent_path() / (p.stem().string() + "_{t}" + p.extension().string())).string();
      }
      sim->Every(period, [spec](sim::Simulation& s) { WriteSnapshot(s, spec); });
    } else {
      const std::string on = OptStringField(L, 2, "on", "", ctx);
      // Events are checked at every control step on the state at t_k.
      if (on == "contact") {
        auto fired = std::make_shared<bool>(false);
        sim->Every(sim->options().dt, [spec, fired](sim::Simulation& s) {
          if (*fired || s.Contacts().empty()) return;
          *fired = true;
          WriteSnapshot(s, spec);
        });
      } else if (on == "peak_force") {
        // Rewritten at each new maximum of the summed contact force: at the end of the run the
        // file shows the peak.
        auto peak = std::make_shared<double>(0.0);
        sim->Every(sim->options().dt, [spec, peak](sim::Simulation& s) {
          const double f = TotalForce(s);
          if (!(f > *peak)) return;
          *peak = f;
          WriteSnapshot(s, spec);
        });
      } else if (on == "clamp") {
        // The first step the clamp monitor flags a link (it runs after the callbacks, so the
        // snapshot shows the step it was flagged in, at t_k + dt).
        if (!sim->clamp_monitor())
          throw Error(ctx + ": on = 'clamp' needs the clamp monitor (call sim:clamp_monitor first)");
        auto fired = std::make_shared<bool>(false);
        sim->Every(sim->options().dt, [spec, fired](sim::Simulation& s) {
          if (*fired || !s.clamp_monitor()->any_danger()) return;
          *fired = true;
          WriteSnapshot(s, spec);
        });
      } else {
        throw Error(ctx + ": on = '" + on + "': expected 'contact', 'peak_force' or 'clamp'");
      }
    }
    return 0;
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

// sim:plot{file, csv = "log.csv", x = "t", y = {...}, kind, title, xlabel, ylabel, hlines,
//          width, height}: after the run (the log is complete then).
int l_plot(lua_State* L) {
  return Guard(L, [L] {
    SimPtr& sim = CheckSim(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    const std::string ctx = "sim:plot";
    CheckKeys(L, 2,
              {"file", "csv", "x", "y", "kind", "title", "xlabel", "ylabel", "hlines", "width",
               "height"},
              ctx);
    render::PlotSpec spec;
    spec.file = OutputPath(*sim, OptStringField(L, 2, "file", "", ctx));
    spec.csv = OutputPath(*sim, OptStringField(L, 2, "csv", "log.csv", ctx));
    spec.x = OptStringField(L, 2, "x", spec.x, ctx);
    if (lua_getfield(L, 2, "y") != LUA_TNIL) spec.y = StringList(L, -1, ctx + " y");
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "hlines") != LUA_TNIL) spec.hlines = NumberList(L, -1, ctx + " hlines");
    lua_pop(L, 1);
    spec.kind = OptStringField(L, 2, "kind", spec.kind, ctx);
    spec.title = OptStringField(L, 2, "title", "", ctx);
    spec.xlabel = OptStringField(L, 2, "xlabel", "", ctx);
    spec.ylabel = OptStringField(L, 2, "ylabel", "", ctx);
    spec.width = static_cast<int>(OptNumberField(L, 2, "width", spec.width, ctx));
    spec.height = static_cast<int>(OptNumberField(L, 2, "height", spec.height, ctx));
    if (OptStringField(L, 2, "file", "", ctx).empty())
      throw Error(ctx + ": file must name the PNG to write");
    if (GetContext(L).render.active()) return 0;  // `clampsim render`: nothing was run
    if (sim->status() == sim::RunStatus::kRunning)
      throw Error(ctx + ": call after sim:run(), when the log is complete");
    render::Plot(spec);
    lua_pushstring(L, spec.file.c_str());
    return 1;
  });
}

// Under `clampsim render`: sim:run() renders the set-up instead of running.
int l_run_or_render(lua_State* L) {
  const RenderRequest& req = GetContext(L).render;
  if (!req.active()) {
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
    return lua_gettop(L);
  }
  return Guard(L, [L, &req] {
    SimPtr& sim = CheckSim(L, 1);
    if (req.on_setup) {
      req.on_setup(*sim);
      return 0;
    }
    SnapshotSpec spec;
    spec.file = req.file;
    spec.camera_name = req.camera;
    spec.width = req.width;
    spec.height = req.height;
    spec.overlays = render::Overlays::FromNames(req.overlays);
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
  static const luaL_Reg sim_methods[] = {{"snapshot", l_snapshot}, {"plot", l_plot},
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
