local sim = clampsim.new{duration = 0.05}
local r = sim:robot("robots/panda/panda.urdf")
local home = {0, -math.pi/4, 0, -3*math.pi/4, 0, math.pi/2, math.pi/4}
