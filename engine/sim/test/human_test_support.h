#pragma once
// Shared by the tests that place the anthropometric human: the project's body-part database
// and a person built from bodyparts/human.lua.
#include <filesystem>
#include <memory>
#include <string>

#include "lua/human_file.h"
#include "lua/scene_files.h"
#include "sim/simulation.h"

namespace clampsim::sim::test {

// The project's body-part database: regions and Table A.2 areas.
inline const scene::BodyPartDatabase& HumanDatabase() {
  static const scene::BodyPartDatabase db = [] {
    std::unique_ptr<lua_State, void (*)(lua_State*)> L(luaL_newstate(), lua_close);
    luaL_openlibs(L.get());
    return lua::LoadBodyPartDatabase(L.get(), std::string(CLAMPSIM_SOURCE_DIR) + "/bodyparts/database.lua");
  }();
  return db;
}

// A person of the table's `options` (default: a standing 50th percentile man) at X_WH.
inline HumanSpec MakePerson(const human::HumanOptions& options, const Eigen::Isometry3d& X_WH) {
  HumanSpec spec;
  spec.model = human::BuildHuman(
      lua::LoadAnthropometryFile(std::string(CLAMPSIM_SOURCE_DIR) + "/bodyparts/human.lua"), options);
  spec.X_WH = X_WH;
  for (const auto& r : HumanDatabase().regions()) spec.regions[r.name] = r;
  for (const auto& a : HumanDatabase().areas()) spec.areas[a.id] = a;
  spec.mesh_dir = (std::filesystem::temp_directory_path() / "clampsim-human-test").string();
  return spec;
}

}  // namespace clampsim::sim::test
