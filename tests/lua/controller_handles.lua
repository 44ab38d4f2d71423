-- A Controller object keeps the controller it was created as: once a later robot:controller
-- replaced it, using it is an error that says so. While a clamp monitor runs it owns the force
-- limit, so ctl:set_force_limit is an error that says so.
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
local function fails(pattern, fn)
  local ok, err = pcall(fn)
  assert(not ok, "expected an error matching '" .. pattern .. "'")
  assert(tostring(err):find(pattern, 1, true), tostring(err))
end

local sim = clampsim.new{ duration = 0.01 }
local robot = sim:robot("robots/panda/panda.urdf")
robot:set_q(home)
local first = robot:controller("joint_impedance", {})
assert(first:name() == "joint_impedance")
local second = robot:controller("pd_gravity", {})
fails("this controller was replaced by a later robot:controller", function() first:set_target(home, 0) end)
fails("this controller was replaced", function() first:name() end)
second:set_target(home, 0.5)
assert(second:name() == "pd_gravity")
sim:run()

local monitored = clampsim.new{ duration = 0.01 }
local panda = monitored:robot("robots/panda/panda.urdf")
monitored:environment("environments/wall.lua")
monitored:clamp_monitor{ depth = 4, r_fine = 0.01, r_coarse = 0.03, env_r_fine = 0.03, env_r_coarse = 0.08 }
panda:set_q(home)
local ccic = panda:controller("ccic", {})
fails("this run has a clamp monitor, which sets the force limit", function() ccic:set_force_limit(50, true) end)
monitored:run()
