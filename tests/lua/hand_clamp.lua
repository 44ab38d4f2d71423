-- Regression (clamping physics): the flexible Panda's wrist pushes a spring-mounted hand
-- (m_hand, ISO hands and fingers: k_eff 75 N/mm, m_eff 0.6 kg) toward the thesis' wall.
-- In free space the push meets about the mount spring's force; with the wall behind the
-- hand, the hand is clamped and the force rises far above it.
local function run(with_wall)
  local sim = clampsim.new{ duration = 3 }
  local panda = sim:robot("robots/panda/panda.urdf")
  if with_wall then sim:environment("environments/wall.lua") end
  local rest = { 0.534, 0, 0.60 }  -- palm facing -x, 1 mm off the wall face at x = 0.55
  local hand = sim:bodypart("m_hand", { name = "hand", pose = { xyz = rest, rpy = { 0, math.pi / 2, 0 } },
                                        stiffness = 200 })
  local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
  panda:set_q(home)
  local ctl = panda:controller("joint_impedance", { q_d = home })
  sim:at(0.2, function() ctl:set_target({ 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }, 2.0) end)
  sim:log{ "t", "contact.hand.normal_force", "contact.hand.count" }
  local peak, last = 0, 0
  sim:every(0.005, function(s)
    local f = 0
    for _, c in ipairs(s:contacts()) do
      if c.part == "hand" then f = f + c.normal_force end
    end
    peak, last = math.max(peak, f), f
  end)
  sim:run()
  local displacement = hand:position()[1] - rest[1]
  return peak, last, displacement
end

local free_peak, free_last, free_dx = run(false)
local spring = 200 * free_dx
print(("free space: hand pushed %.1f mm, contact %.1f N, mount spring %.1f N, peak %.1f N")
      :format(free_dx * 1e3, free_last, spring, free_peak))
assert(free_dx > 0.005, "the robot pushed the hand away")
assert(math.abs(free_last - spring) < 0.15 * spring + 0.5, "free-space push meets the mount spring")

local wall_peak = run(true)
print(("against the wall: peak %.1f N"):format(wall_peak))
assert(wall_peak > 3 * free_peak and wall_peak > 5 * spring, "clamped against the wall, the force rises far above")
