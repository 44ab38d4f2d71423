-- Regression: every function the Lua module registers is in engine/lua/README.md: the
-- clampsim.* functions and the methods of each object type (sim, robot, controller, human,
-- body part), read from the module itself, each found in the README as `prefix:name` (or
-- `clampsim.name`). A function added without its documentation fails here, naming it.
local readme = assert(io.open("engine/lua/README.md")):read("a")
local registry = debug.getregistry()
local types = {
  { "sim:", "clampsim.Simulation" },
  { "robot:", "clampsim.Robot" },
  { "ctl:", "clampsim.Controller" },
  { "human:", "clampsim.Human" },
  { "part:", "clampsim.BodyPart" },
}
local missing, checked = {}, 0
local function check(prefix, methods)
  for name, f in pairs(methods) do
    if type(f) == "function" and not name:match("^__") then
      checked = checked + 1
      -- `prefix:name...`, or in a row of several: `clampsim.expect_le(...)`, `expect_ge(...)`.
      if not readme:find("`" .. prefix .. name, 1, true)
         and not readme:find("`" .. name .. "(", 1, true) then
        missing[#missing + 1] = prefix .. name
      end
    end
  end
end
check("clampsim.", clampsim)
for _, t in ipairs(types) do
  local mt = registry[t[2]]
  assert(type(mt) == "table", "no metatable " .. t[2] .. ": the type list here is out of date")
  local methods = type(mt.__index) == "table" and mt.__index or mt
  check(t[1], methods)
end
table.sort(missing)
assert(checked > 80, "too few functions found (" .. checked .. "): the reading here is broken")
assert(#missing == 0, #missing .. " functions the module registers are not in engine/lua/README.md: "
       .. table.concat(missing, ", "))
print(("docs: all %d registered functions are in engine/lua/README.md"):format(checked))
