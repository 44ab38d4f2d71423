-- The flexible Panda's flange presses a spring-mounted abdominal region (m_abdominal_region, a
-- 34 x 25 x 22 cm box) against the thesis' wall under joint impedance control, and logs the
-- contact force on it. The box's back is 1 mm off the wall's face (x = 0.55 m); the joint
-- target lies `reach` of the way from home toward the pose of scripts/hand_wall_press.lua
-- (joint space), so the impedance spring presses the box into the wall with a few hundred
-- newtons.
--   clampsim run scripts/abdomen_wall_press.lua [--set duration=3] [--set reach=0.5]
local duration = clampsim.param("duration", 3)
local reach = clampsim.param("reach", 0.5)  -- fraction of the way to the hand press pose
local sim = clampsim.new{ duration = duration }
-- The base 0.15 m behind the origin (as in scripts/thesis/chest_clamp.lua) leaves room for the
-- 22 cm deep box between the flange and the wall.
local panda = sim:robot("robots/panda/panda.urdf", { base = { xyz = { -0.15, 0, 0 } } })
sim:environment("environments/wall.lua")
sim:bodypart("m_abdominal_region", { name = "abdomen",
                                     pose = { xyz = { 0.55 - 0.001 - 0.11, 0, 0.60 }, rpy = { 0, math.pi / 2, 0 } } })
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
local press = { 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }
local target = {}
for i = 1, 7 do target[i] = home[i] + reach * (press[i] - home[i]) end
panda:set_q(home)
local ctl = panda:controller("joint_impedance", { q_d = home })
sim:at(0.2, function() ctl:set_target(target, 1.0) end)
sim:log{ "t", "q", "tau_J", "x_flange", "contact.abdomen.force", "contact.wall.force" }
local peak = 0
sim:every(0.01, function(s)
  for _, c in ipairs(s:contacts()) do
    if c.part == "abdomen" then peak = math.max(peak, c.normal_force) end
  end
end)
sim:run()
sim:record("peak_abdomen_force_N", peak)
return sim
