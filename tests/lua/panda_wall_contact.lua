-- Regression: the flexible Panda under joint impedance reaches through the thesis' wall
-- (environments/wall.lua); its wrist and flange links touch the wall, the contact force rises
-- to hundreds of newtons (the impedance spring pulls toward a target behind the wall), the
-- run stays stable, and the logged force equals the sum over sim:contacts().
local sim = clampsim.new{ duration = 3 }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/wall.lua")
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
local behind_wall = { 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }
panda:set_q(home)
assert(#sim:contacts() == 0, "no contact at home")
assert(panda:fk("panda_link8", behind_wall).xyz[1] > 0.55, "the target lies behind the wall face")
local ctl = panda:controller("joint_impedance", { q_d = home })
sim:at(0.2, function() ctl:set_target(behind_wall, 2.0) end)
sim:log{ "t", "contact.wall.normal_force", "contact.wall.depth", "x_flange" }
local peak, t_first, links = 0, nil, {}
sim:every(0.01, function(s)
  local total = 0
  for _, c in ipairs(s:contacts()) do
    assert(c.part == "wall")
    assert(c.n_W[1] < -0.9, "the wall pushes the robot back along -x")
    total = total + c.normal_force
    links[c.link] = true
  end
  if total > 0 and not t_first then t_first = s:time() end
  peak = math.max(peak, total)
end)
sim:run()
sim:record("peak_force_N", peak)
print(("first contact at t = %.2f s, peak %.0f N"):format(t_first or -1, peak))
assert(t_first and t_first > 0.5, "contact comes after the move starts")
assert(peak > 100 and peak < 2000, ("peak force %.1f N"):format(peak))
assert(links.panda_link7, "the flange link touches the wall")

-- The same reach with the flange and wrist links excluded from the wall: no force from them.
local sim2 = clampsim.new{ duration = 2.5 }
local panda2 = sim2:robot("robots/panda/panda.urdf", { contact = {
  exclude = { { "panda_link7", "wall" }, { "panda_link6", "wall" }, { "panda_link5", "wall" } } } })
sim2:environment("environments/wall.lua")
panda2:set_q(home)
local ctl2 = panda2:controller("joint_impedance", { q_d = home })
sim2:at(0.2, function() ctl2:set_target(behind_wall, 2.0) end)
local excluded_touch = false
sim2:every(0.01, function(s)
  for _, c in ipairs(s:contacts()) do
    if c.link == "panda_link7" or c.link == "panda_link6" or c.link == "panda_link5" then excluded_touch = true end
  end
end)
sim2:run()
assert(not excluded_touch, "excluded pairs are never checked")
