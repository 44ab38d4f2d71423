-- A script with a syntax error on line 3, for the CLI's error path.
local sim = clampsim.new{}
local x = = 1
