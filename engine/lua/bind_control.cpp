// Lua bindings of engine/control's plant-independent laws.
#include "lua/bindings.h"

namespace clampsim::lua {

void RegisterControl(lua_State* /*L*/) {}

}  // namespace clampsim::lua
