-- Regression: data files (environments, body-part databases, humans, drive parameters,
-- sweeps) never run anything. A data file that tries os.execute, io.open, require, load,
-- loadfile, string.dump or a precompiled chunk fails with a message naming the file and line,
-- the command it tried never runs, and the shipped data files, which only compute, still load.
local dir = os.tmpname()
os.remove(dir)
os.execute("mkdir -p '" .. dir .. "'")
local marker = dir .. "/ran"

local function write(name, text)
  local f = assert(io.open(dir .. "/" .. name, "w"))
  f:write(text)
  f:close()
  return dir .. "/" .. name
end

local attempts = {
  { "os.execute('touch " .. marker .. "')", "global 'os'" },
  { "io.open('" .. marker .. "', 'w'):close()", "global 'io'" },
  { "require('os').execute('touch " .. marker .. "')", "global 'require'" },
  { "load('os.execute([[touch " .. marker .. "]])')()", "global 'load'" },
  { "loadfile('" .. marker .. "')", "global 'loadfile'" },
  { "string.dump(function() end)", "field 'dump'" },
  { "collectgarbage('count')", "global 'collectgarbage'" },
  { "debug.getinfo(1)", "global 'debug'" },
  { "package.loadlib('libc.so.6', 'system')", "global 'package'" },
  { "_G.os.execute('touch " .. marker .. "')", "global '_G'" },
}
for k, a in ipairs(attempts) do
  local file = write("env" .. k .. ".lua", a[1] .. "\nreturn {parts = {}}\n")
  local sim = clampsim.new{ duration = 0.01, out = "" }
  local ok, err = pcall(function() sim:environment(file) end)
  assert(not ok, file .. ": a data file ran " .. a[1])
  assert(err:find(file .. ":1:", 1, true), "the error names the file and line: " .. err)
  assert(err:find(a[2], 1, true), "the error says what was missing (" .. a[2] .. "): " .. err)
  -- The same file as a body-part database and as a human.
  for _, load in ipairs{
    function() sim:bodypart("m_hand", { database = file }) end,
    function() sim:human{ data = file } end,
  } do
    local ok2, err2 = pcall(load)
    assert(not ok2 and err2:find(file .. ":1:", 1, true), "not refused: " .. tostring(err2))
  end
end

-- A precompiled chunk is code, not data: refused before it runs.
local bytes = string.dump(function() os.execute("touch " .. marker) return { parts = {} } end)
local binary = write("binary.lua", bytes)
local sim = clampsim.new{ duration = 0.01, out = "" }
local ok, err = pcall(function() sim:environment(binary) end)
assert(not ok and err:find("attempt to load a binary chunk", 1, true), tostring(err))

-- A drive-parameter file may start from the shipped one (dofile of data), but not run code.
local drive = write("drive.lua", "local p = dofile('robots/panda/flexible.lua')\n" ..
                                 "p.joints.panda_joint1.K = 2 * p.joints.panda_joint1.K\nreturn p\n")
local s2 = clampsim.new{ duration = 0.01, out = "" }
s2:robot("robots/panda/panda.urdf", { params = drive })
local evil = write("evil_drive.lua", "local p = dofile('robots/panda/flexible.lua')\n" ..
                                     "os.execute('touch " .. marker .. "')\nreturn p\n")
local s3 = clampsim.new{ duration = 0.01, out = "" }
ok, err = pcall(function() s3:robot("robots/panda/panda.urdf", { params = evil }) end)
assert(not ok and err:find(evil .. ":2:", 1, true), tostring(err))

-- Shipped data files compute (math, string, table) and load.
for _, file in ipairs{ "environments/wall.lua", "environments/table.lua",
                       "environments/thesis_shapes.lua", "environments/foam_block.lua" } do
  clampsim.new{ duration = 0.01, out = "" }:environment(file)
end

local f = io.open(marker)
assert(f == nil, "a data file ran a command: " .. marker .. " exists")
os.execute("rm -rf '" .. dir .. "'")
print("data files: " .. #attempts .. " attempts and a binary chunk refused, nothing ran")
