-- A results-only regression script for tests/cli/goldens.cmake: physics figures next to
-- wall-clock ones, and an expectation that fails under --set fail=true.
local sim = clampsim.new{ duration = 0 }
local fail = clampsim.param("fail", false)
sim:record("peak_force_N", 248.58670876)
sim:record("lead_s", 0.125)           -- a simulated duration: physics
sim:record("rtf", 2.6118)             -- wall clock
sim:record("wall_time_s", 1.25)       -- wall clock
sim:record("monitor.mean_us", 210.5)  -- wall clock
sim:record("render_s", 0.4)           -- wall clock
clampsim.expect_true("the run is sound", not fail)
sim:run()
