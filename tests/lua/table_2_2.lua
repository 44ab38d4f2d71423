-- Regression: thesis Table 2.2 from the closed forms (App. B.1) and from simulation (rk4):
-- within 2% of the thesis' overshoots (its zeros within 0.1% of f_max), and the closed forms
-- against the simulation within 0.1% of f_max over the whole contact phase.
local m, k, f_max, x_e, v0 = 10, 200, 100, 0.6, -1.12
local d_u = 2 * math.sqrt(m * k)
local cases = { { 1e3, d_u, 40.6 }, { 1e3, 2 * math.sqrt(m * 1e3), 0 }, { 1e3, 3 * math.sqrt(m * 1e3), 0 },
                { 1e4, d_u, 278.1 }, { 1e4, 2 * math.sqrt(m * 1e4), 63.5 }, { 1e4, 3 * math.sqrt(m * 1e4), 20.9 } }
for _, c in ipairs(cases) do
  local k_e, d, thesis = c[1], c[2], c[3]
  local p = { m = m, k = k, d = d, f_max = f_max, k_e = k_e, x_e = x_e, x_d = -1, v0 = v0, duration = 1.5 }
  local cf = clampsim.closed_form_1d(p)
  p.integrator, p.substeps = "rk4", 10
  local sim = clampsim.point_mass_1d(p)
  local tolerance = thesis > 0 and 0.02 * thesis or 1e-3 * f_max
  for _, value in ipairs{ cf.overshoot, sim.overshoot } do
    assert(math.abs(value - thesis) <= tolerance,
           ("k_e = %g, d = %g: overshoot %.3f N, thesis %.1f N"):format(k_e, d, value, thesis))
  end
  local worst = 0
  for r, row in ipairs(sim.rows) do
    if row[1] >= sim.t_contact_end then break end
    worst = math.max(worst, math.abs(row[4] - cf.rows[r][4]))
  end
  assert(worst <= 1e-3 * f_max, ("k_e = %g, d = %g: |closed - sim| = %.3g N"):format(k_e, d, worst))
end
-- Bad input is a clear error.
local ok, err = pcall(clampsim.closed_form_1d, { f_max = -1 })
assert(not ok and err:find("f_max must be > 0"), err)
ok, err = pcall(clampsim.point_mass_1d, { integrator = "rk45" })
assert(not ok and err:find("expected 'euler' or 'rk4'"), err)
ok, err = pcall(clampsim.point_mass_1d, { k_e_typo = 1 })
assert(not ok and err:find("unknown field 'k_e_typo'"), err)
