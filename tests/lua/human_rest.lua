-- sim:human's rest: the workbench scene placed in one call (a seated man's right forearm on
-- environments/table.lua, his position given only in x and y), checked against the geometry
-- itself: the forearm capsule reaches into the table's top by the resting overlap, and at the run's start
-- the forearm touches the table while no other part of him overlaps anything. Then the same by
-- turning the elbow instead of lowering the person.
local table_top = -0.22 + 0.02  -- environments/table.lua: the top's centre z plus half its thickness

-- How far a limb's capsule reaches into the table's top box: its radius less the distance
-- from its axis segment to the box. The capsule (human.cpp's LimbCapsule) lies along the
-- segment frame's -z, centred at length / 2 from the joint, its cylinder length - r long;
-- segment_pose("forearm_r") is the segment's frame (the geometry of that name shares it). A point's distance to a box is convex along a segment,
-- so a ternary search finds the minimum.
local box_lo = { 0.25, -0.6, -0.24 }
local box_hi = { 1.05, 0.6, table_top }
local function box_distance(p)
  local s = 0
  for k = 1, 3 do
    local d = math.max(box_lo[k] - p[k], 0, p[k] - box_hi[k])
    s = s + d * d
  end
  return math.sqrt(s)
end
local function capsule_depth(human, segment, length, r)
  local pose = human:segment_pose(segment)
  local half = (length - r) / 2
  local R = pose.rotation
  local function at(u)
    return box_distance{ pose.xyz[1] + u * R[3], pose.xyz[2] + u * R[6], pose.xyz[3] + u * R[9] }
  end
  local a, b = -length / 2 - half, -length / 2 + half
  for _ = 1, 200 do
    local m1, m2 = a + (b - a) / 3, b - (b - a) / 3
    if at(m1) < at(m2) then b = m2 else a = m1 end
  end
  return r - at((a + b) / 2)
end

local function place(rest, z, joints)
  local sim = clampsim.new{ duration = 0.01 }
  local panda = sim:robot("robots/panda/panda.urdf")
  sim:environment("environments/table.lua")
  local human = sim:human{ posture = "seated", position = { 0.734, 0.84, z }, yaw = -math.pi / 2,
                           joints = joints, rest = rest }
  local home = { 0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4 }
  panda:set_q(home)
  panda:controller("joint_impedance", { q_d = home })
  return sim, human
end

local sim, human = place({ segment = "forearm_r", on = "table" }, 0,
                         { shoulder_r_flexion = 0.69, elbow_r = 0.88 })
local p = human:placement()
local info = human:info()
clampsim.expect_true("the forearm is what rests", p.touching == "forearm_r")
clampsim.expect_true("resting overlap in (0, 0.1 mm]", p.depth > 0 and p.depth <= 1e-4)
clampsim.expect_near("the person moved by what the placement says", p.position[3], p.moved, 1e-12)
clampsim.expect_near("x and y kept", p.position[1] + p.position[2], 0.734 + 0.84, 1e-12)
clampsim.expect_near("the capsule reaches into the table by the resting overlap (m)",
                     capsule_depth(human, "forearm_r", info.lengths.forearm, info.lengths.r_forearm), p.depth, 1e-6)
clampsim.expect_true("the hand was lifted at the wrist", #p.posed == 1 and p.posed[1]:find("^wrist_r") ~= nil)
clampsim.expect_near("the joint angles reported are the pose's",
                     human:joint_reference(p.posed[1]), p.joints[p.posed[1]], 1e-12)
-- The run starts: no overlap error, the forearm touching, nothing else deeper than touching.
local forearm_depth, other_depth = 0, 0
sim:at(0, function(s)
  for _, c in ipairs(s:contacts()) do
    if c.link == "forearm_r" or c.part == "forearm_r" then forearm_depth = math.max(forearm_depth, c.depth)
    else other_depth = math.max(other_depth, c.depth) end
  end
end)
sim:run()
clampsim.expect_true("the forearm touches the table at the start", forearm_depth > 0)
clampsim.expect_le("nothing else reaches into the table (m)", other_depth, 1e-4)

-- By the elbow: the person stays at the given height, the elbow turns to the nearest angle at
-- which the forearm rests on the table.
local sim2, human2 = place({ segment = "forearm_r", on = "table", joint = "elbow_r" }, -0.95,
                           { shoulder_r_flexion = 0.69, elbow_r = 1.2 })
local p2 = human2:placement()
local info2 = human2:info()
clampsim.expect_near("height kept", p2.position[3], -0.95, 1e-12)
clampsim.expect_near("the elbow moved by what the placement says", p2.joints.elbow_r - 1.2, p2.moved, 1e-12)
clampsim.expect_true("the elbow turned", math.abs(p2.moved) > 0.05)
clampsim.expect_near("by the elbow: the capsule reaches into the table by the resting overlap (m)",
                     capsule_depth(human2, "forearm_r", info2.lengths.forearm, info2.lengths.r_forearm),
                     p2.depth, 1e-6)
