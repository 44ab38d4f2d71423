-- The thesis' foam block on the wall (Fig. 3.29): 14.1 x 11.3 x 4.8 cm, attached with its
-- largest face to the wall of environments/wall.lua (face at x = 0.55), slightly turned.
-- Material: assumption, an open-cell packaging foam: about 5 N/mm for a block this size
-- (5e3 N/m), strongly damped (Hunt-Crossley c = 5 s/m), friction 0.8.
return {
  name = "foam_block",
  parts = {
    { name = "wall", box = { 0.1, 1.6, 1.6 }, pose = { xyz = { 0.6, 0, 0.8 } },
      material = { stiffness = 1e6, dissipation = 0.5, friction = 0.5 } },
    { name = "foam", box = { 0.048, 0.141, 0.113 }, pose = { xyz = { 0.55 - 0.024, 0.0, 0.6 }, rpy = { 0, 0, 0.05 } },
      material = { stiffness = 5e3, dissipation = 5, friction = 0.8 } },
  },
}
