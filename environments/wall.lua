-- The thesis' wall (Sec. 3.2: "a wall-like environment whose pose is known to the robot",
-- modelled as a single cuboid): 10 cm thick, 1.6 m wide, 1.6 m tall, its face 0.55 m in front of
-- the Panda's base (world x), standing on the floor.
-- Material: assumption, a stiff padded wall: 1e6 N/m (1 mm per kN), light Hunt-Crossley
-- dissipation, friction 0.5.
return {
  name = "wall",
  parts = {
    { name = "wall", box = { 0.1, 1.6, 1.6 }, pose = { xyz = { 0.6, 0, 0.8 } },
      material = { stiffness = 1e6, dissipation = 0.5, friction = 0.5 } },
  },
}
