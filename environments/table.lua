-- A table in front of the Panda: an 80 x 120 cm top, 4 cm thick, its surface 0.2 m below the
-- robot's base plate, reaching from 0.25 m to 1.05 m in world x.
-- Material: assumption, a wooden top: 1e6 N/m, light dissipation, friction 0.4.
return {
  name = "table",
  parts = {
    { name = "table", box = { 0.8, 1.2, 0.04 }, pose = { xyz = { 0.65, 0, -0.22 } },
      material = { stiffness = 1e6, dissipation = 0.5, friction = 0.4 } },
  },
}
