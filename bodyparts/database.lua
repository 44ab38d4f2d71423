-- Body-part database: ISO/TS 15066 body regions and the thesis' configuration items.
-- SI units: forces in N, stiffness in N/m, masses in kg, sizes in m.
--
-- Regions: ISO/TS 15066:2016 Annex A body model, quasi-static force limits F_qs (clamping),
-- effective spring constants k_eff and effective masses m_eff, as widely reproduced in the
-- literature (collected in shared/reference/human_limits.md). Pressure limits are not
-- included: no cited per-area figures yet.
--
-- Items: the thesis' configuration items, Table 3.3 (sizes from Tilley's anthropometric tables,
-- 1st to 99th percentile of US adults 20-65; f_max as the thesis attaches it). size_min: no
-- dimension of the part is smaller; size_max: none is larger. Each item names the ISO region
-- whose stiffness and effective mass the simulation gives it, and a geometry model whose every
-- dimension lies within [size_min, size_max]. The geometry models are assumptions of this
-- project: simple shapes of typical adult proportions.
local iso = "ISO/TS 15066:2016 Annex A (shared/reference/human_limits.md)"
local thesis = "thesis Table 3.3 (Tilley; ISO/TS 15066)"
return {
  source = "bodyparts/database.lua",
  regions = {
    { name = "skull_and_forehead",   F_qs = 130, k_eff = 150e3, m_eff = 4.4, source = iso },
    { name = "face",                 F_qs = 65,  k_eff = 75e3,  m_eff = 4.4, source = iso },
    { name = "neck",                 F_qs = 150, k_eff = 50e3,  m_eff = 1.2, source = iso },
    { name = "back_and_shoulders",   F_qs = 210, k_eff = 35e3,  m_eff = 40,  source = iso },
    { name = "chest",                F_qs = 140, k_eff = 25e3,  m_eff = 40,  source = iso },
    { name = "abdomen",              F_qs = 110, k_eff = 10e3,  m_eff = 40,  source = iso },
    { name = "pelvis",               F_qs = 180, k_eff = 25e3,  m_eff = 40,  source = iso },
    { name = "upper_arms_and_elbows", F_qs = 150, k_eff = 30e3, m_eff = 3,   source = iso },
    { name = "lower_arms_and_wrists", F_qs = 160, k_eff = 40e3, m_eff = 2,   source = iso },
    { name = "hands_and_fingers",    F_qs = 140, k_eff = 75e3,  m_eff = 0.6, source = iso },
    { name = "thighs_and_knees",     F_qs = 220, k_eff = 50e3,  m_eff = 75,  source = iso },
    { name = "lower_legs",           F_qs = 130, k_eff = 60e3,  m_eff = 75,  source = iso },
  },
  items = {
    -- A flat hand: 11 x 8.5 x 3 cm box (palm and fingers together), within [1.3, 11.7] cm.
    { name = "m_hand", size_min = 0.013, size_max = 0.117, f_max = 140,
      region = "hands_and_fingers", box = { 0.11, 0.085, 0.03 }, source = thesis },
    -- A head: sphere of 19 cm diameter, within [14.2, 25.1] cm; f_max 65 N is the face's F_qs.
    { name = "m_head", size_min = 0.142, size_max = 0.251, f_max = 65,
      region = "face", sphere = 0.095, source = thesis },
    -- The abdominal region: 34 x 25 x 22 cm box, within [20.1, 42.9] cm.
    { name = "m_abdominal_region", size_min = 0.201, size_max = 0.429, f_max = 110,
      region = "abdomen", box = { 0.34, 0.25, 0.22 }, source = thesis },
    -- Above the legs (trunk and arms as one item): a 45 x 30 x 24 cm box standing in for the
    -- chest; the item's f_max is the thesis' 65 N, below the chest's F_qs.
    { name = "m_above_legs", size_min = 0.013, size_max = 0.523, f_max = 65,
      region = "chest", box = { 0.45, 0.30, 0.24 }, source = thesis },
    -- A lower leg section: cylinder of 14 cm diameter and 19 cm length, within [7.6, 19.7] cm.
    { name = "m_legs", size_min = 0.076, size_max = 0.197, f_max = 130,
      region = "lower_legs", cylinder = { 0.07, 0.19 }, source = thesis },
  },
}
