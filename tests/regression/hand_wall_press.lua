-- Regression: the hand-wall press (scripts/hand_wall_press.lua). The flexible Panda's wrist
-- pushes a spring-mounted hand (m_hand) against the thesis' wall under joint impedance
-- control; the hand is clamped. Checks the clamping physics and, end to end, the ISO/TS 15066
-- report: its peak is the peak of the logged contact.hand.force, sampled at the same steps.
--   clampsim test tests/regression/hand_wall_press.lua [--update-goldens]
local sim = dofile(clampsim.resolve("scripts/hand_wall_press.lua"))

-- The largest value of a log.csv column and its time.
local function column_max(path, name)
  local file = assert(io.open(path))
  local header, index = file:read("l"), nil
  local i = 0
  for column in header:gmatch("[^,]+") do
    i = i + 1
    if column == name then index = i end
  end
  assert(index, "log has no column " .. name)
  local best, t_best = -math.huge, nil
  for line in file:lines() do
    local fields = {}
    for v in line:gmatch("[^,]+") do fields[#fields + 1] = tonumber(v) end
    if fields[index] > best then best, t_best = fields[index], fields[1] end
  end
  file:close()
  return best, t_best
end

local log_peak, t_log_peak = column_max(sim:out_dir() .. "/log.csv", "contact.hand.force")
local iso = sim:iso_report()
clampsim.expect_ge("ISO contact episodes with the hand", #iso.contacts, 1)
local peak, t_peak, first = 0, nil, iso.contacts[1] or { t_start = nil }
for _, c in ipairs(iso.contacts) do
  if c.peak_force_N > peak then peak, t_peak = c.peak_force_N, c.t_peak end
end
clampsim.expect_near("ISO peak force = logged contact.hand.force peak (N)", peak, log_peak, 1e-9 * log_peak)
clampsim.expect_near("ISO peak time = time of the logged peak (s)", t_peak, t_log_peak, 1e-9)
-- The move starts at 0.2 s; the hand sits 1 mm in front of the wall and is reached later.
clampsim.expect_before("the move starts before the first contact", 0.2, first.t_start)
-- Clamped against the wall, the force rises far above the 200 N/m mount's few newtons.
clampsim.expect_ge("peak hand force while clamped (N)", sim:result("peak_hand_force_N"), 50)
clampsim.expect_le("peak hand force while clamped (N)", sim:result("peak_hand_force_N"), 400)
clampsim.expect_near("zone f_max at the hand (Table 3.3, N)", sim:result("zone_f_max_N"), 140, 0)
-- The verdict is consistent with the figures: fail exactly when a phase exceeds its limit.
for i, c in ipairs(iso.contacts) do
  local over = c.transient.peak_force_N > c.transient.limit_N or
               (c.quasi_static.peak_force_N or 0) > c.quasi_static.limit_N
  clampsim.expect_true(("ISO contact %d verdict matches its figures"):format(i), c.pass == not over)
end
-- Golden figures (tests/regression/goldens/hand_wall_press.json).
sim:record("iso.contacts", #iso.contacts)
sim:record("iso.peak_force_N", peak)
sim:record("iso.t_first_contact", first.t_start)  -- nil (null): never
sim:record("iso.pass", iso.pass and 1 or 0)
