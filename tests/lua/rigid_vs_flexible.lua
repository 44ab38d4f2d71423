-- Regression: under the same joint impedance controller the flexible Panda (torque loop
-- K_T = 5) tracks the same motion as the rigid one to within 5 mrad; the motor side leads
-- the link side by tau_J / K.
local function run(joints)
  local sim = clampsim.new{ duration = 3 }
  local panda = sim:robot("robots/panda/panda.urdf", { joints = joints })
  local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
  panda:set_q(home)
  local ctl = panda:controller("joint_impedance", { q_d = home })
  sim:at(0.5, function() ctl:set_target({ 0.5, -0.3, 0.3, -2.2, -0.2, 1.9, 0.5 }, 1.5) end)
  local trace = {}
  sim:every(0.05, function() trace[#trace + 1] = panda:q() end)
  sim:run()
  return trace, panda
end
local rigid = run("rigid")
local flexible, panda = run("flexible")
local worst = 0
for k = 1, #rigid do
  for i = 1, 7 do worst = math.max(worst, math.abs(rigid[k][i] - flexible[k][i])) end
end
print(("max |q_flexible - q_rigid| = %.3g rad"):format(worst))
assert(worst < 5e-3, "flexible and rigid runs differ too much")
assert(worst > 0, "flexible and rigid runs are identical: the flexible model is not active")
local q, theta, tau = panda:q(), panda:theta(), panda:tau_J()
local K = { 1e4, 1e4, 1e4, 1e4, 5e3, 5e3, 5e3 }
for i = 1, 7 do
  assert(math.abs((theta[i] - q[i]) * K[i] - tau[i]) < 1e-9 * math.max(1, math.abs(tau[i])),
         "tau_J = K (theta - q)")
end
