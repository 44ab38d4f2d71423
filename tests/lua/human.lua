-- The human from Lua: its names, its masses summing to the body mass, a minimum-jerk joint
-- trajectory reaching its angles, zones built around its segments, and the logged angles.
local sim = clampsim.new{ duration = 4 }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/wall.lua")
local human = sim:human{ sex = "female", percentile = 95, position = { -0.2, 0.9, 0 }, yaw = -math.pi / 2 }
local info = human:info()
local sum = 0
for _, m in pairs(info.segment_masses) do sum = sum + m end
clampsim.expect_near("segment masses sum to the body mass", sum, info.mass, 1e-9)
clampsim.expect_near("body mass = BMI x stature^2", info.mass, 23.74 * 1.72 ^ 2, 1e-9)
clampsim.expect_true("12 segments", #human:segments() == 12)
clampsim.expect_true("21 geometries", #human:geometries() == 21)
local zones = sim:zones_from_human(human, { segments = { "hand_r", "forearm_r" }, margin = 0.03 })
clampsim.expect_true("two zones", #zones == 2 and zones[1] == "human.hand_r")
local hand = human:segment_pose("hand_r").xyz
local fingers = human:segment_pose("fingers_r").xyz  -- a geometry: its frame
local z = sim:zone_limits(fingers)
clampsim.expect_near("the hand's zone holds m_hand", z.f_max, 140, 1e-9)
sim:zone{ name = "cell", box = { center = { 2, 2, 2 }, size = { 0.1, 0.1, 0.1 } }, items = { "m_head" } }
panda:set_q{ 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:controller("joint_impedance", { q_d = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 } })
human:joint_trajectory{ { joints = { elbow_r = 0.8, shoulder_r_flexion = 0.3 }, duration = 0.5 },
                        { joints = { elbow_r = 1.2 }, duration = 0.4 } }
sim:log{ "t", "human.elbow_r", "human.elbow_r.ref", "human.shoulder_r_flexion" }
sim:run()
clampsim.expect_near("elbow reference at the last waypoint", human:joint_reference("elbow_r"), 1.2, 1e-12)
clampsim.expect_near("elbow settled at its target", human:joint_angle("elbow_r"), 1.2, 2e-3)
clampsim.expect_near("shoulder held its waypoint", human:joint_angle("shoulder_r_flexion"), 0.3, 2e-3)
clampsim.expect_near("elbow at rest", human:joint_rate("elbow_r"), 0, 2e-3)
clampsim.expect_true("hand moved up", human:segment_pose("hand_r").xyz[3] > hand[3] + 0.1)
