-- Regression: the model queries a script can use agree with each other and with the
-- published frame check: flange at (0.088, 0, 0.926) m for q = 0; the Jacobian matches finite
-- differences of forward kinematics; M is symmetric and M-bar adds the rotors; Lambda is a
-- symmetric 6 x 6 matrix; gravity has no torque about the vertical joint 1.
local sim = clampsim.new{ duration = 0 }
local panda = sim:robot("robots/panda/panda.urdf")
local zero = { 0, 0, 0, 0, 0, 0, 0 }
local flange = panda:fk("panda_link8", zero).xyz
local expected = { 0.088, 0, 0.926 }
for i = 1, 3 do
  assert(math.abs(flange[i] - expected[i]) < 1e-12, ("flange[%d] = %.15g"):format(i, flange[i]))
end

local q = { 0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.6 }
local p_L = { 0.01, 0.02, 0.05 }
local J = panda:jacobian("panda_link7", p_L, q)
-- Point on link 7 in world: X_WL * p_L.
local function point(qq)
  local X = panda:fk("panda_link7", qq)
  local R, p = X.rotation, X.xyz
  return { p[1] + R[1] * p_L[1] + R[2] * p_L[2] + R[3] * p_L[3],
           p[2] + R[4] * p_L[1] + R[5] * p_L[2] + R[6] * p_L[3],
           p[3] + R[7] * p_L[1] + R[8] * p_L[2] + R[9] * p_L[3] }
end
local h = 1e-6
for j = 1, 7 do
  local qp, qm = {}, {}
  for i = 1, 7 do qp[i] = q[i]; qm[i] = q[i] end
  qp[j] = q[j] + h; qm[j] = q[j] - h
  local a, b = point(qp), point(qm)
  for r = 1, 3 do
    local fd = (a[r] - b[r]) / (2 * h)
    assert(math.abs(fd - J[r][j]) < 1e-7, ("J[%d][%d] = %.9g, finite difference %.9g"):format(r, j, J[r][j], fd))
  end
end

local M = panda:mass_matrix(q)
for r = 1, 7 do
  for c = 1, 7 do assert(math.abs(M[r][c] - M[c][r]) < 1e-12, "M not symmetric") end
  assert(M[r][r] > 0, "M diagonal not positive")
end
local Mbar = panda:mbar(q)
for r = 1, 7 do assert(Mbar[r][r] > M[r][r], "Mbar must add the reflected rotor inertia") end

local Lambda = panda:lambda("panda_link7", p_L, q)
local g = panda:gravity_torques(q)
assert(math.abs(g[1]) < 1e-9, "joint 1 axis is vertical: no gravity torque")
assert(#Lambda == 6 and #Lambda[1] == 6, "Lambda is 6 x 6")
for r = 1, 6 do
  for c = 1, 6 do assert(math.abs(Lambda[r][c] - Lambda[c][r]) < 1e-6 * math.abs(Lambda[r][r]) + 1e-9, "Lambda symmetric") end
end
print("model queries agree")
