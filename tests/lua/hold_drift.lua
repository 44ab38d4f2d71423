-- Regression: the flexible Panda, plant friction on, holds its home pose under a
-- gravity-compensated PD law for 5 s with less than 1e-4 rad drift on every joint.
local sim = clampsim.new{ duration = 5 }
local panda = sim:robot("robots/panda/panda.urdf", { joints = "flexible", friction = true })
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
panda:controller("pd_gravity", { q_d = home })
local drift = 0
sim:every(0.01, function()
  local q = panda:q()
  for i = 1, 7 do drift = math.max(drift, math.abs(q[i] - home[i])) end
end)
sim:run()
sim:record("drift_rad", drift)
assert(drift < 1e-4, ("hold drifted %.3g rad"):format(drift))
