-- A seated woman's right forearm pressed onto environments/table.lua, placed in one call
-- (sim:human's rest), under joint impedance (the default: a straight line of the flange
-- through robot:ik, ctl:set_cartesian_target) or under CCIC (thesis Table 3.7, --set ctl=ccic).
-- `y` moves the press along the forearm (0.42: onto the hand's thenar beside it) and `z` sets
-- the flange's lowest point; the ISO/TS 15066 table names each failed check's deciding sample.
--   clampsim run scripts/human_forearm_press.lua [--set ctl=ccic] [--set y=0.42 --set z=-0.19]
-- summary.json results: peak_forearm_force_N.
local ctlname = clampsim.param("ctl", "joint_impedance")
local y = clampsim.param("y", 0.48)
local sim = clampsim.new{ duration = clampsim.param("duration", 5) }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/table.lua")
local human = sim:human{ sex = "female", posture = "seated", position = { 0.734, 0.84, 0 },
                         yaw = -math.pi / 2, joints = { shoulder_r_flexion = 0.69, elbow_r = 0.88 },
                         rest = { segment = "forearm_r", on = "table" } }
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local above = { 0.50, y, -0.02 }
-- The flange pointing down reaches z = -0.15 here within the joint limits; the CCIC's target
-- may lie beyond what the arm reaches (its spring stops at the forearm).
local into = { 0.50, y, clampsim.param("z", ctlname == "ccic" and -0.17 or -0.15) }
if ctlname == "ccic" then
  local ctl = panda:controller("ccic", { f_max_clamp = 50, f_max_free = 100 })
  ctl:targets{ { xyz = above, duration = 1.0 }, { xyz = into, duration = 1.0 } }
elseif ctlname == "joint_impedance" then
  local ctl = panda:controller("joint_impedance", { q_d = home })
  local down = { math.pi, 0, 0 }
  sim:at(0, function() ctl:set_cartesian_target{ xyz = above, rpy = down, duration = 1.0 } end)
  sim:at(1.2, function() ctl:set_cartesian_target{ xyz = into, rpy = down, duration = 1.0 } end)
else
  error("human_forearm_press.lua: --set ctl must be joint_impedance or ccic, not '" .. tostring(ctlname) .. "'")
end
local peak = 0
sim:every(0.01, function(s)
  for _, c in ipairs(s:contacts()) do
    if c.part == "forearm_r" then peak = math.max(peak, c.normal_force) end
  end
end)
sim:run()
sim:record("peak_forearm_force_N", peak)
clampsim.expect_ge("human_forearm_press: forearm pressed (N)", peak, 10)
return sim
