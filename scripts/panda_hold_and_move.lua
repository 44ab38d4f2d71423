-- Default experiment: the flexible-joint Panda starts at rest at its home pose under gravity,
-- holds it, then moves through two joint targets under joint impedance control.
-- Logs link angles q, motor angles theta, joint torques tau_J, commands and tracking error.
--   clampsim run scripts/panda_hold_and_move.lua [--set joints=rigid] [--set duration=4]
local joints = clampsim.param("joints", "flexible")
local friction = clampsim.param("friction", false)

local sim = clampsim.new{ dt = 1e-3, duration = 8, seed = 1 }
local panda = sim:robot("robots/panda/panda.urdf", { joints = joints, friction = friction })

local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
local target_a = { 0.5, -0.3, 0.3, -2.2, -0.2, 1.9, 0.5 }
local target_b = { -0.4, 0.1, -0.3, -1.9, 0.3, 2.1, 1.0 }

panda:set_q(home)  -- at rest, springs preloaded with gravity
local ctl = panda:controller("joint_impedance", { q_d = home, damping_ratio = 1.0 })

sim:log{ "t", "q", "theta", "tau_J", "tau_d", "q_d", "e" }
sim:at(2.0, function() ctl:set_target(target_a, 2.0) end)
sim:at(5.0, function() ctl:set_target(target_b, 2.0) end)

-- Figures for summary.json: the worst tracking error while holding still at the end.
local worst_hold_error = 0
sim:every(0.01, function(s)
  if s:time() >= 7.5 then
    local q, q_d = panda:q(), ctl:target()
    for i = 1, #q do worst_hold_error = math.max(worst_hold_error, math.abs(q_d[i] - q[i])) end
  end
end)

-- --set figures=true: the README's figures, a snapshot mid-move with the target as a ghost
-- robot and a plot of the tracking error (needs gnuplot-nox). The log is the same either way.
local figures = clampsim.param("figures", false)
if figures then
  sim:snapshot{ at = 3.0, file = "snapshot_t3.png", width = 640, height = 480,
                camera = "iso", overlays = { "target", "label" } }
end

sim:run()
sim:record("hold_error_max_rad", worst_hold_error)
if figures then
  sim:plot{ file = "tracking_error.png", y = { "e.1", "e.2", "e.4", "e.6" }, ylabel = "e = q_d - q (rad)",
            title = "joint tracking error, default experiment", width = 640, height = 360 }
end
