-- A workcell of seven parts near the Panda's reach, standing in for the environment of the
-- thesis' simulations (Fig. 3.4, "a collection of geometric primitives"): a table top with
-- boxes, a cylinder, a sphere and a meshed wedge on it, and a side wall. Poses in the robot
-- base frame. Materials: assumption, stiff (1e6 N/m) with light dissipation; friction 0.5.
local stiff = { stiffness = 1e6, dissipation = 0.5, friction = 0.5 }
return {
  name = "thesis_shapes",
  parts = {
    { name = "table",    box = { 0.8, 1.4, 0.04 },  pose = { xyz = { 0.55, 0, -0.02 } }, material = stiff },
    { name = "box_a",    box = { 0.15, 0.15, 0.3 }, pose = { xyz = { 0.5, 0.35, 0.15 } }, material = stiff },
    { name = "box_b",    box = { 0.3, 0.1, 0.12 },  pose = { xyz = { 0.65, -0.1, 0.06 }, rpy = { 0, 0, 0.4 } }, material = stiff },
    { name = "cylinder", cylinder = { 0.06, 0.4 },  pose = { xyz = { 0.45, -0.4, 0.2 } }, material = stiff },
    { name = "sphere",   sphere = 0.08,             pose = { xyz = { 0.75, 0.25, 0.08 } }, material = stiff },
    { name = "wedge",    mesh = "environments/meshes/wedge.obj", pose = { xyz = { 0.3, -0.25, 0 } }, material = stiff },
    { name = "side_wall", box = { 0.8, 0.05, 0.8 }, pose = { xyz = { 0.5, -0.75, 0.4 } }, material = stiff },
  },
}
