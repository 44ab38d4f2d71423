-- Thesis Sec. 3.2.1, Figs. 3.30-3.32, in simulation: a foam block of known size but unknown
-- pose stands in for a body part on the wall; the monitor knows the wall and, through a zone
-- over the whole workspace, only the block's smallest and largest dimension (4.8 / 14.1 cm).
-- The end-effector (link 7) moves into the block
--   run "side":    along -y, into the block's side (the thesis: flagged 0.14 s and 4.4 cm before
--                  contact, with SAT);
--   run "head_on": along +x, straight at the block's face with the block in its worst-case pose,
--                  orthogonal to the wall (the thesis: 40 ms and 5 mm, with GJK).
-- For each run: the time the monitor first flags link 7, the time of first real contact (the
-- contact module), and how far the flange travelled in between.
--   clampsim run scripts/thesis/foam_block.lua
-- summary.json: foam_block.<run>.{t_flag, t_contact, lead_s, travel_m}; foam_block_<run>.csv
-- holds the time series (danger, contact force, flange position).
local items = "scripts/thesis/data/foam_block_items.lua"
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }

-- Joint poses (rad) before and after the strike; the block's pose on the wall (its largest
-- face on the wall for "side", standing out of the wall for "head_on").
local press = { 0, 0.2, 0, -1.6, 0, 1.8, math.pi / 4 }  -- the wrist at the wall (x = 0.55)
local function between(a, b, s)
  local q = {}
  for i = 1, 7 do q[i] = a[i] + s * (b[i] - a[i]) end
  return q
end
local reach = between(home, press, 0.6)  -- the flange about 5 cm before the wall
local function turned(q, j1)
  local out = { table.unpack(q) }
  out[1] = j1
  return out
end
local runs = {
  { key = "side", distance = "sat", start = turned(reach, 0.45), goal = turned(reach, -0.15),
    block = { xyz = { 0.55 - 0.024, 0.0, 0.58 }, rpy = { 0, 0, 0.05 } } },
  { key = "head_on", distance = "gjk", start = home, goal = press,
    block = { xyz = { 0.55 - 0.0705, 0.0, 0.60 }, rpy = { 0, 0, math.pi / 2 } } },
}

local out = clampsim.new{}
for _, run in ipairs(runs) do
  local sim = clampsim.new{ duration = 3, out = "" }
  local panda = sim:robot("robots/panda/panda.urdf")
  sim:environment("environments/wall.lua")
  sim:bodypart("foam_block", { name = "foam", pose = run.block, mount = "fixed", database = items,
                               dissipation = 5, friction = 0.8 })
  sim:zone{ name = "cell", box = { center = { 0.3, 0, 0.6 }, size = { 2, 2, 1.6 } },
            items = { "foam_block" }, database = items }
  sim:clamp_monitor{ distance = run.distance, link_pairs = false }
  panda:set_q(run.start)
  local ctl = panda:controller("joint_impedance", { q_d = run.start })
  sim:at(0.2, function() ctl:set_target(run.goal, 2.5) end)
  -- Snapshots (registered before the callback that stops the run at the first contact):
  -- side: the set-up (Fig. 3.29) and the monitor's first flagged leaf pair (our counterpart of
  -- Fig. 3.13's boxes); head_on: the start pose and the strike (Fig. 3.31 a, b).
  local figure = out:out_dir() .. "/"
  if run.key == "side" then
    sim:snapshot{ at = 0, file = figure .. "fig_3_29.png", overlays = { "label" } }
    sim:snapshot{ on = "clamp", file = figure .. "fig_3_13.png", overlays = { "clamp", "label" } }
  else
    sim:snapshot{ at = 0, file = figure .. "fig_3_31a.png", overlays = { "label" } }
    sim:snapshot{ on = "contact", part = "foam", file = figure .. "fig_3_31b.png",
                  overlays = { "contacts", "label" } }
  end
  local t_flag, t_contact, p_flag, p_contact, rows = nil, nil, nil, nil, {}
  sim:every(1e-3, function(s)
    local danger = s:clamp_state().links.panda_link7.danger
    local f = 0
    for _, c in ipairs(s:contacts()) do
      if c.part == "foam" then f = f + c.normal_force end
    end
    local p = panda:fk("panda_link8").xyz
    if danger and not t_flag then t_flag, p_flag = s:time(), p end
    if f > 0 and not t_contact then
      t_contact, p_contact = s:time(), p
      s:stop("first contact with the foam block")
    end
    rows[#rows + 1] = { s:time(), danger and 1 or 0, f, p[1], p[2], p[3] }
  end)
  sim:run()
  out:write_csv("foam_block_" .. run.key .. ".csv", { "t", "danger_link7", "foam_force", "x", "y", "z" }, rows)
  assert(t_contact, run.key .. ": the end-effector never touched the block")
  local key = "foam_block." .. run.key
  out:record(key .. ".t_contact", t_contact)
  if t_flag then
    local travel = math.sqrt((p_contact[1] - p_flag[1]) ^ 2 + (p_contact[2] - p_flag[2]) ^ 2 +
                             (p_contact[3] - p_flag[3]) ^ 2)
    out:record(key .. ".t_flag", t_flag)
    out:record(key .. ".lead_s", t_contact - t_flag)
    out:record(key .. ".travel_m", travel)
    print(("%-8s flagged at %.3f s, first contact at %.3f s: %.0f ms and %.1f mm earlier")
          :format(run.key, t_flag, t_contact, 1e3 * (t_contact - t_flag), 1e3 * travel))
  else
    -- Never flagged: null in summary.json (an empty cell in results.csv).
    out:record(key .. ".t_flag", nil)
    out:record(key .. ".lead_s", nil)
    out:record(key .. ".travel_m", nil)
    print(("%-8s first contact at %.3f s, never flagged"):format(run.key, t_contact))
  end
end
out:run()
