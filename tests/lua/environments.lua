-- Regression: every shipped environment loads, the Panda at home touches none of them, and a
-- link driven down into the table of thesis_shapes meets it with a force the script can read.
for _, file in ipairs{ "environments/wall.lua", "environments/table.lua",
                       "environments/thesis_shapes.lua", "environments/foam_block.lua" } do
  local sim = clampsim.new{ duration = 0.01 }
  sim:robot("robots/panda/panda.urdf")
  sim:environment(file)
  sim:get_robot():set_q{ 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
  sim:run()
  assert(#sim:contacts() == 0, file .. ": the Panda at home touches the environment")
end

local sim = clampsim.new{ duration = 2.5 }
local panda = sim:robot("robots/panda/panda.urdf")
sim:environment("environments/thesis_shapes.lua")
local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
panda:set_q(home)
local ctl = panda:controller("joint_impedance", { q_d = home })
-- Reach down and forward: the flange target lies below the table top.
sim:at(0.1, function() ctl:set_target({ 0, 1.2, 0, -1.4, 0, 1.4, math.pi / 4 }, 1.5) end)
local touched = {}
sim:every(0.01, function(s)
  for _, c in ipairs(s:contacts()) do touched[c.part] = math.max(touched[c.part] or 0, c.normal_force) end
end)
sim:run()
local names = {}
for part, f in pairs(touched) do names[#names + 1] = ("%s %.0f N"):format(part, f) end
print("touched: " .. table.concat(names, ", "))
assert(next(touched) ~= nil, "reaching down, the Panda touches the workcell")
