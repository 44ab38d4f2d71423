-- Runs a thesis script from a Lua regression as `clampsim run SCRIPT --set ...` would, with the
-- given parameters, and returns the simulations it made in order (so their clamp truth and
-- contacts can be checked after their runs). on_new(sim, index), if given, sees each one as it
-- is made (before the script adds anything to it). Not a test: tests/lua/*.lua only.
return function(script, overrides, on_new)
  local param, new = clampsim.param, clampsim.new
  local sims = {}
  clampsim.param = function(name, default)
    if overrides[name] ~= nil then return overrides[name] end
    return param(name, default)
  end
  clampsim.new = function(options)
    local sim = new(options)
    sims[#sims + 1] = sim
    if on_new then on_new(sim, #sims) end
    return sim
  end
  local ok, err = pcall(dofile, clampsim.resolve(script))
  clampsim.param, clampsim.new = param, new
  if not ok then error(err, 0) end
  return sims
end
