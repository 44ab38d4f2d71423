-- The press of scripts/hand_wall_press.lua on a person's hand instead of the box hand: a 50th
-- percentile man stands beside the robot with his right side to the thesis' wall, the right arm
-- forward and the wrist bent so the back of the fingers leans on the wall; the flexible Panda,
-- under joint impedance control, moves the same way and presses the palm. The hand swings at
-- the wrist, the palm is clamped between the flange and the wall.
--   clampsim run scripts/human_hand_wall_press.lua [--set duration=3] [--set compliant_base=true]
-- summary.json results: peak_hand_force_N (palm and fingers, from the robot), wrist_turn_rad.
local duration = clampsim.param("duration", 3)
-- The person's trunk is held (fixed_joints "base"): the press moves his arm, not his stance.
-- compliant_base = true stands him on the compliant base instead (the peak moves by about 1%).
local compliant_base = clampsim.param("compliant_base", false)
local sim = clampsim.new{ duration = duration }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/wall.lua")
-- Facing +y (yaw pi/2), beside the robot: the right arm reaches forward (+y) across the
-- robot's path, its back of the hand toward the wall (+x), the palm toward the robot. The
-- person stands 0.5 m lower than the robot's base (the wall's scene has no floor).
local fixed_joints = { "neck", "shoulder_l", "elbow_l", "wrist_l", "hip_r", "hip_l", "knee_r",
                       "knee_l" }
if not compliant_base then table.insert(fixed_joints, 1, "base") end
local human = sim:human{ sex = "male", percentile = 50, position = { 0.211, -0.574, -0.46 },
                         yaw = math.pi / 2,
                         joints = { shoulder_r_flexion = 0.9, wrist_r_flexion = -0.25 },
                         -- Only the pressed arm moves: the other joints are held (a faster run).
                         fixed_joints = fixed_joints }
sim:zones_from_human(human, { segments = { "hand_r", "forearm_r" } })
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local ctl = panda:controller("joint_impedance", { q_d = home })
sim:at(0.2, function() ctl:set_target({ 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }, 2.0) end)
sim:log{ "t", "q", "x_flange", "contact.hand_r.force", "contact.hand_r.pressure",
         "contact.fingers_r.force", "human.wrist_r_flexion", "human.elbow_r" }
local peak = 0
local wrist0 = human:joint_angle("wrist_r_flexion")
local wrist_turn = 0
sim:every(0.01, function(s)
  local f = 0
  for _, c in ipairs(s:contacts()) do
    if c.part == "hand_r" or c.part == "fingers_r" then f = f + c.normal_force end
  end
  peak = math.max(peak, f)
  wrist_turn = math.max(wrist_turn, math.abs(human:joint_angle("wrist_r_flexion") - wrist0))
end)
sim:run()
sim:record("peak_hand_force_N", peak)
sim:record("wrist_turn_rad", wrist_turn)
-- The palm is clamped against the wall, and the hand turns at the wrist as it is pressed.
clampsim.expect_ge("human_hand_wall_press: palm pressed (N)", peak, 50)
clampsim.expect_ge("human_hand_wall_press: wrist turned (rad)", wrist_turn, 0.05)
-- The clamp truth sees the hand segment (palm pressed by the link, fingers on the wall)
-- clamped against the wall, and the other hand never.
local clamped_right, clamped_left, truth_peak = false, false, 0
for _, e in ipairs(sim:clamp_truth()) do
  if e.part == "hand_r" and e.against[1] == "wall" then
    clamped_right = true
    truth_peak = math.max(truth_peak, e.peak_force)
  end
  if e.part == "hand_l" then clamped_left = true end
end
clampsim.expect_ge("human_hand_wall_press: right hand clamped against the wall (1/0)", clamped_right and 1 or 0, 1)
clampsim.expect_le("human_hand_wall_press: left hand clamped (1/0)", clamped_left and 1 or 0, 0)
clampsim.expect_ge("human_hand_wall_press: clamping force (N)", truth_peak, 20)
return sim
