-- Regression: no README quotes a measured figure that the code can change. Every number
-- followed by N, ms or us, and every PASS or FAIL, in README.md and engine/*/README.md must be
-- one of the documented constants below (a default, a limit of the standard, a parameter, a
-- figure of the thesis, or a worked example computed from those), listed with why it may
-- stand. Measured figures belong in the bench output or a suite's REPORT.md. An entry that no
-- README holds any longer fails too, so the list stays the READMEs' own.
local allowed = {
  ["engine/batch/README.md"] = {
    ["2 N"] = "not a force: `--shard K/N` runs K, K + N, K + 2N, ...",
  },
  ["engine/cli/README.md"] = {
    ["FAIL"] = "the format of clampsim test's output, with placeholders",
    ["0.1 ms"] = "the tight reference's step bound (bench sim, bench integrators)",
    ["10 us"] = "the contact benches' tight reference step bound",
    ["1 ms"] = "the control period",
    ["0.9 ms"] = "the thesis' mean clamp identification time, cited as the thesis'",
    ["10 ms"] = "the thesis' maximum identification time, cited as the thesis'",
    ["50 N"] = "f_max while clamping is possible, the thesis' Table 3.3 default",
  },
  ["engine/contact/README.md"] = {
    ["10 us"] = "the tight reference's step bound",
    ["1 ms"] = "the control period",
    ["1.3e5 N"] = "the tissue stiffness of the hand (2 k_eff), a parameter",
    ["1.3e6 N"] = "that stiffness times the stiction ratio 10, a worked example",
    ["2 N"] = "a worked example of a light touch, with its depth from the contact law",
    ["1.7 N"] = "the touch below which stiction_min_stretch acts, derived from its parameters",
    ["100 N"] = "the same threshold on the wall, derived from its parameters",
    ["250 N"] = "a worked example of the friction damper's time constant",
    ["50 us"] = "that time constant, computed from mu f_n / v_slip and the hand's mass",
    ["52190 N"] = "the wrist's stiction stiffness computed from the earlier parameters",
    ["5 N"] = "the foam block's assumed stiffness, 5 N/mm",
  },
  ["engine/control/README.md"] = {
    ["1 N"] = "not a force: J M^-1 N^T, the null-space projector",
    ["6 N"] = "the contact flag's threshold (thesis), a default",
    ["3 N"] = "its release threshold, a default",
    ["4.8 N"] = "the thesis' reported steady error, cited as the thesis'",
  },
  ["engine/lua/README.md"] = {
    ["1e6 N"] = "the links' contact stiffness default, 1e6 N/m",
    ["200 N"] = "a body part's mount stiffness default, 200 N/m",
    ["6 N"] = "the contact threshold default",
    ["5 N"] = "K_null default, 5 N m/rad (thesis 2.76)",
    ["4.47 N"] = "D_null default, 4.47 N m s/rad (thesis 2.76)",
    ["50 N"] = "f_max_clamp default (thesis Table 3.3)",
    ["100 N"] = "f_max_free default",
    ["10 ms"] = "the momentum observer's time constant at its default gain",
  },
  ["engine/report/README.md"] = {
    ["50 ms"] = "the episode merge window, a constant of the report",
    ["130 N"] = "ISO/TS 15066 Table A.2: the lower legs' F_qs",
    ["140 N"] = "ISO/TS 15066 Table A.2: the hands' F_qs",
    ["260 N"] = "ISO/TS 15066 Table A.2: the palm's p_qs (N/cm^2)",
    ["100 N"] = "the force hand_edge_pressure.lua applies, a test input",
    ["333.3 N"] = "that force over the bar's 3 x 10 mm end: a flat punch's F / A, a closed form",
  },
  ["engine/sim/README.md"] = {
    ["1 N"] = "the clamp truth's min_force default",
    ["0.5 N"] = "its release force at the default release_fraction",
    ["10 us"] = "the tight reference's step bound",
    ["250 N"] = "a worked example of the regularized friction's damping",
  },
}

local files = { "README.md" }
local list = assert(io.popen("ls engine/*/README.md"))
for f in list:lines() do files[#files + 1] = f end
list:close()
assert(#files > 10, "too few READMEs found (" .. #files .. "): run from the source folder")

local bad, used, found = {}, {}, 0
local function check(file, figure, line)
  found = found + 1
  local ok = allowed[file] and allowed[file][figure]
  if ok then
    used[file .. "|" .. figure] = true
  else
    bad[#bad + 1] = ("%s:%d: '%s'"):format(file, line, figure)
  end
end
for _, file in ipairs(files) do
  local n = 0
  for line in io.lines(file) do
    n = n + 1
    -- A number (1.3e6, 0.5, 250) then, after at most one space, a word: N, ms or us.
    for num, unit in line:gmatch("(%d[%d%.]*e?%-?%d*)%s?(%a+)") do
      if unit == "N" or unit == "ms" or unit == "us" then check(file, num .. " " .. unit, n) end
    end
    for word in line:gmatch("%f[%w](%u+)%f[%W]") do
      if word == "PASS" or word == "FAIL" then check(file, word, n) end
    end
  end
end
local stale = {}
for file, figures in pairs(allowed) do
  for figure in pairs(figures) do
    if not used[file .. "|" .. figure] then stale[#stale + 1] = file .. ": '" .. figure .. "'" end
  end
end
table.sort(stale)
clampsim.expect_true("the reading finds the READMEs' figures", found > 40)
clampsim.expect_true(#bad .. " figures in the READMEs are not documented constants (measured "
                     .. "figures belong in the bench output or REPORT.md): " .. table.concat(bad, "; "),
                     #bad == 0)
clampsim.expect_true(#stale .. " allowed figures no README holds any more (remove them here): "
                     .. table.concat(stale, "; "), #stale == 0)
