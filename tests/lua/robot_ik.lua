-- Regression: robot:ik reaches a flange pose given by xyz and rpy, and by xyz and R, to 1e-6,
-- checked by robot:fk, within the joint limits; a point of another link (p_L) too; a target out
-- of reach gives nil and a message with the residual.
local sim = clampsim.new{ duration = 0.01, out = "" }
local r = sim:robot("robots/panda/panda.urdf")
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
r:set_q(home)
local limits = r:limits()
local function within(q)
  for i = 1, #q do
    assert(q[i] >= limits.q_min[i] and q[i] <= limits.q_max[i], "joint " .. i .. " beyond its limits")
  end
end
local function distance(a, b)
  return math.sqrt((a[1] - b[1]) ^ 2 + (a[2] - b[2]) ^ 2 + (a[3] - b[3]) ^ 2)
end

local q, info = r:ik{ xyz = { 0.5, 0.1, 0.3 }, rpy = { math.pi, 0, 0 } }
assert(q, info)
within(q)
local fk = r:fk("panda_link8", q)
assert(distance(fk.xyz, { 0.5, 0.1, 0.3 }) < 1e-6, "position not reached")
-- rpy = (pi, 0, 0): the flange's z axis points down, its x axis along W's x.
local R = fk.rotation
assert(math.abs(R[9] + 1) < 1e-6 and math.abs(R[1] - 1) < 1e-6, "orientation not reached")

-- The same orientation given as R, from another start.
local q2 = assert(r:ik{ xyz = { 0.4, -0.2, 0.5 }, R = R, q0 = home })
within(q2)
assert(distance(r:fk("panda_link8", q2).xyz, { 0.4, -0.2, 0.5 }) < 1e-6)

-- A point 0.1 m along link 7's z, position only.
local q3 = assert(r:ik{ xyz = { 0.3, 0.3, 0.6 }, link = "panda_link7", p_L = { 0, 0, 0.1 } })
local X7 = r:fk("panda_link7", q3)
local p = { X7.xyz[1] + 0.1 * X7.rotation[3], X7.xyz[2] + 0.1 * X7.rotation[6],
            X7.xyz[3] + 0.1 * X7.rotation[9] }
assert(distance(p, { 0.3, 0.3, 0.6 }) < 1e-6, "the link point was not placed")

local none, message = r:ik{ xyz = { 2, 0, 0.3 } }
assert(none == nil and message:find("best residual", 1, true), tostring(message))
print("robot:ik: three targets reached, one out of reach reported: " .. message)
