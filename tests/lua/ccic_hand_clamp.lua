-- Regression (Sec. 3.2.3 hand clamping, the monitor driving the controller; the scene of
-- scripts/thesis/hand_clamp.lua): the flexible Panda's flange moves along +x toward the wall with
-- a hand (m_hand, braced) lying on it, in an m_hand zone, exact controller model. For both laws
-- the clamp monitor flags before the first contact, the controller's f_max switches from
-- f_max_free (100 N) to f_max_clamp (50 N) at that moment, and the steady contact force on the
-- hand, measured by the contact module, stays at or below 50 N + 2%. Coarse trees, no cache.
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
local duration = 1.6

local function clamp(law, contact_point, velocity)
  local sim = clampsim.new{ duration = duration, out = "" }
  local panda = sim:robot("robots/panda/panda.urdf")
  sim:environment("environments/wall.lua")
  sim:bodypart("m_hand", { name = "hand", pose = { xyz = { 0.534, 0, 0.59 }, rpy = { 0, math.pi / 2, 0 } },
                           mount = "fixed" })
  sim:zone{ name = "cell", box = { center = { 0.5, 0, 0.5 }, size = { 1, 1.6, 1 } }, items = { "m_hand" } }
  sim:clamp_monitor{ depth = 4, r_fine = 0.01, r_coarse = 0.03, env_r_fine = 0.03, env_r_coarse = 0.08,
                     cache = false, velocity = velocity }
  panda:set_q(home)
  local ctl = panda:controller(law, { contact_point = contact_point or "ground_truth", zone_f_max = false,
                                      f_max_clamp = 50, f_max_free = 100 })
  local p0 = panda:fk("panda_link8").xyz
  ctl:targets{ { xyz = p0, duration = 0.2 }, { xyz = { 0.70, p0[2], p0[3] } } }
  local r = { steady = {} }
  local was_free = false
  sim:every(1e-3, function(s)
    local t, f_max = s:time(), ctl:state().f_max
    if s:clamp_state().danger and not r.t_flag then r.t_flag = t end
    if f_max == 100 then was_free = true end
    if was_free and f_max == 50 and not r.t_switch then r.t_switch = t end
    local f = 0
    for _, c in ipairs(s:contacts()) do
      if c.part == "hand" then f = f + c.normal_force end
    end
    if f > 0 and not r.t_contact then r.t_contact, r.f_max_at_contact = t, f_max end
    if t >= duration - 0.4 then
      r.steady[#r.steady + 1] = f
      -- Distance from the controlled point to the deepest touching point on the hand.
      local best
      for _, c in ipairs(s:contacts()) do
        if c.part == "hand" and (not best or c.depth > best.depth) then best = c end
      end
      local x, flange = ctl:state().x, panda:fk("panda_link8").xyz
      if best then
        local d, e = 0, 0
        for i = 1, 3 do d, e = d + (x[i] - best.p_WC[i]) ^ 2, e + (x[i] - flange[i]) ^ 2 end
        r.point_error = math.max(r.point_error or 0, math.sqrt(d))
        r.off_flange = math.max(r.off_flange or 0, math.sqrt(e))
      end
    end
  end)
  sim:run()
  return r
end

for _, law in ipairs{ "ccic", "comparative" } do
  local r = clamp(law)
  assert(r.t_flag and r.t_contact, law .. ": flagged and touched")
  assert(r.t_flag < r.t_contact, ("%s: flag at %.3f s, first contact at %.3f s"):format(law, r.t_flag, r.t_contact))
  assert(r.t_switch == r.t_flag, ("%s: f_max switched at %s s, flag at %.3f s"):format(law, tostring(r.t_switch), r.t_flag))
  assert(r.f_max_at_contact == 50, law .. ": f_max at contact " .. r.f_max_at_contact)
  local hi, sum = 0, 0
  for _, f in ipairs(r.steady) do hi, sum = math.max(hi, f), sum + f end
  local mean = sum / #r.steady
  print(("%-11s flag %.3f s, contact %.3f s, steady %.2f N (max %.2f N)"):format(law, r.t_flag, r.t_contact, mean, hi))
  assert(hi <= 1.02 * 50, law .. ": steady clamping force above 50 N + 2%")
  assert(mean >= 0.8 * 50, law .. ": the law presses the hand up to its limit, not far below")
end

-- Fig. 3.30's heuristic (contact_point = "obb_centre"): the controlled point is the centre of
-- link 7's leaf OBB in the monitor's dangerous pair (held while the resting link is not
-- flagged), not the flange. The coarse trees' leaves span several cm (depth 4), so it lies
-- within 10 cm of the true contact here, with the thesis' monitor (one velocity per link, as
-- Fig. 3.30 ran). With the conservative default velocities more leaves stay dangerous and the
-- first one found lay 130 mm from the contact: the heuristic takes a dangerous leaf, not the
-- closest.
local r = clamp("ccic", "obb_centre", "link")
print(("obb_centre: controlled point %.1f mm from the deepest contact, %.1f mm from the flange")
      :format(1e3 * r.point_error, 1e3 * r.off_flange))
assert(r.point_error < 0.10, "obb_centre point far from the contact: " .. r.point_error)
assert(r.off_flange > 0.005, "obb_centre gave the flange point")
