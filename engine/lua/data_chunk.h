#pragma once
// Lua data files (environments, body-part databases, humans, drive parameters, sweeps) are
// data, not code: they run in an environment of pure functions only (math, string, table,
// utf8 and the basic functions that touch nothing outside the file, plus a dofile that reads
// another data file the same way), as text, never as a precompiled chunk. So no content of theirs can open a file, start a program or load code;
// an attempt is an error naming the file and line ("attempt to call a nil value (global
// 'os')"). Scripts, by contrast, are code and may do anything (README.md, "What runs").
#include <string>

#include <lua.hpp>

namespace clampsim::lua {

// Loads and runs the data file `path` (`what` names it in errors) in such an environment and
// leaves its one returned value on the stack. Throws Error with Lua's message (file:line).
void RunDataChunk(lua_State* L, const std::string& path, const std::string& what);

}  // namespace clampsim::lua
