// Lua bindings of engine/clamp.
#include "lua/bindings.h"

namespace clampsim::lua {

void RegisterClamp(lua_State* /*L*/) {}

}  // namespace clampsim::lua
