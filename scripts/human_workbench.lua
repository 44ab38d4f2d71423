-- A person at a workbench: a seated 50th percentile man at the side of environments/table.lua
-- rests his right forearm across the table's edge; the flexible Panda, under CCIC (thesis
-- Table 3.7) with the force limit of the zones built around the person's arm, moves its flange
-- down onto the forearm and presses it against the table. The ISO/TS 15066 report judges the
-- forearm's contact (lower arms and wrists: 160 N quasi-static).
--   clampsim run scripts/human_workbench.lua [--set duration=4]
-- summary.json results: peak_forearm_force_N, forearm_contact_s.
local duration = clampsim.param("duration", 4)
local sim = clampsim.new{ duration = duration }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/table.lua")
-- Facing -y at the table's side (y = 0.6): the right forearm lies along -y over the edge.
-- `rest` lowers him until the forearm lies on the table (and lifts the hand at the wrist
-- where it would reach into it); human:placement() says where he went.
local human = sim:human{ sex = "male", percentile = 50, posture = "seated",
                         position = { 0.734, 0.84, 0 }, yaw = -math.pi / 2,
                         joints = { shoulder_r_flexion = 0.69, elbow_r = 0.88 },
                         rest = { segment = "forearm_r", on = "table" } }
sim:zones_from_human(human, { segments = { "forearm_r", "hand_r", "upper_arm_r" } })
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local ctl = panda:controller("ccic", { f_max_clamp = 50, f_max_free = 100 })
local p0 = panda:fk("panda_link8").xyz
local above = { 0.50, 0.48, -0.02 }
local into = { 0.50, 0.48, -0.17 }
ctl:targets{ { xyz = p0, duration = 0.2 }, { xyz = above, duration = 1.0 }, { xyz = into, duration = 1.0 } }
sim:log{ "t", "q", "x_flange", "contact.forearm_r.force", "contact.forearm_r.pressure",
         "human.elbow_r", "human.shoulder_r_flexion", "ctl.f_max" }
local peak, t_contact = 0, 0
sim:every(0.01, function(s)
  for _, c in ipairs(s:contacts()) do
    if c.part == "forearm_r" then
      peak = math.max(peak, c.normal_force)
      t_contact = t_contact + 0.01
    end
  end
end)
sim:run()
sim:record("peak_forearm_force_N", peak)
sim:record("forearm_contact_s", t_contact)
clampsim.expect_ge("human_workbench: forearm pressed (N)", peak, 10)
return sim
