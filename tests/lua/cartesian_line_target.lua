-- Regression: ctl:set_cartesian_target moves a joint controller's target so that the flange
-- runs on the straight line to the goal with its orientation kept: at every control step the
-- forward kinematics of ctl:target() lies within 0.5 mm of the line and 1e-3 rad of the start
-- orientation; the target reaches the goal, and the arm (joint impedance, flexible joints)
-- follows it to within 5 mm after it has settled. A goal out of reach is a named error.
local sim = clampsim.new{ duration = 3 }
local r = sim:robot("robots/panda/panda.urdf")
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
r:set_q(home)
local ctl = r:controller("joint_impedance", { q_d = home })
local start = r:fk("panda_link8", home)
local goal = { start.xyz[1], start.xyz[2] + 0.25, start.xyz[3] - 0.15 }
local line = { goal[1] - start.xyz[1], goal[2] - start.xyz[2], goal[3] - start.xyz[3] }
local len = math.sqrt(line[1] ^ 2 + line[2] ^ 2 + line[3] ^ 2)

local function off_line(p)
  local d = { p[1] - start.xyz[1], p[2] - start.xyz[2], p[3] - start.xyz[3] }
  local along = (d[1] * line[1] + d[2] * line[2] + d[3] * line[3]) / len
  local dist2 = d[1] ^ 2 + d[2] ^ 2 + d[3] ^ 2 - along ^ 2
  return math.sqrt(math.max(0, dist2)), along
end
local function rotation_angle(Ra, Rb)  -- angle of Ra Rb^T
  local tr = 0
  for i = 0, 2 do
    for k = 0, 2 do tr = tr + Ra[3 * i + k + 1] * Rb[3 * i + k + 1] end
  end
  return math.acos(math.max(-1, math.min(1, (tr - 1) / 2)))
end

local worst_line, worst_rot, last_along = 0, 0, -1
sim:at(0.2, function() ctl:set_cartesian_target{ xyz = goal, duration = 1.5 } end)
sim:every(0.001, function()
  local t = r:fk("panda_link8", ctl:target())
  local d, along = off_line(t.xyz)
  worst_line = math.max(worst_line, d)
  worst_rot = math.max(worst_rot, rotation_angle(t.rotation, start.rotation))
  assert(along >= last_along - 1e-9, "the target went back along the line")
  last_along = along
end)
sim:log{ "t", "x_flange" }
sim:run()
local final = r:fk("panda_link8", ctl:target())
local reached = math.sqrt((final.xyz[1] - goal[1]) ^ 2 + (final.xyz[2] - goal[2]) ^ 2 + (final.xyz[3] - goal[3]) ^ 2)
local actual = r:fk("panda_link8")
local follow = math.sqrt((actual.xyz[1] - goal[1]) ^ 2 + (actual.xyz[2] - goal[2]) ^ 2 + (actual.xyz[3] - goal[3]) ^ 2)
print(("line target: %.2e m off the line at worst, %.2e rad off the orientation, goal %.2e m, arm %.1f mm")
      :format(worst_line, worst_rot, reached, 1e3 * follow))
assert(worst_line < 5e-4, "the target left the line by " .. worst_line .. " m")
assert(worst_rot < 1e-3, "the orientation turned by " .. worst_rot .. " rad")
assert(reached < 1e-6, "the target ended " .. reached .. " m from the goal")
assert(follow < 5e-3, "the arm ended " .. follow .. " m from the goal")

local ok, err = pcall(function() ctl:set_cartesian_target{ xyz = { 2, 0, 0.5 }, duration = 1 } end)
assert(not ok and err:find("leaves what 'panda_link8' reaches", 1, true), tostring(err))
