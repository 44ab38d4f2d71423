-- Body-part database: ISO/TS 15066 body regions and the thesis' configuration items.
-- SI units: forces in N, stiffness in N/m, masses in kg, sizes in m.
--
-- Regions: ISO/TS 15066:2016 Annex A body model, quasi-static force limits F_qs (clamping),
-- effective spring constants k_eff and effective masses m_eff, as widely reproduced in the
-- literature (collected in shared/reference/human_limits.md).
--
-- Areas: the 29 specific body areas of ISO/TS 15066:2016 Table A.2, each in its region, with
-- its quasi-static pressure limit p_qs (N/m^2: the table's N/cm^2 x 1e4) and its transient
-- limit p_transient = 2 p_qs (the table's footnote), except on the skull, forehead and face,
-- where the standard permits no transient contact (p_transient = 0; Annex A.3.2, and Table
-- A.2 gives those areas no transient value). The values are those of
-- shared/reference/human_limits.md, checked one by one against two public reproductions of
-- Table A.2: the docstring table of a ROS ISO/TS 15066 safety controller (dominant-side values,
-- all 29 areas with their region's force) and research notes citing
-- ISO_TS_15066_2016_en.pdf, Table A.2 footnotes a-d (non-dominant values: forefinger pad 270,
-- end joint 220, back of the hand 190 N/cm^2; no transient values for skull and face; A.3.2).
-- The values are the 75th percentile of pain onset in one study of 100 adults (footnote a).
-- A contact on an area uses its region's k_eff as tissue stiffness: Table A.2 gives no
-- per-area stiffness (an area may set its own `k_eff`, N/m, with its source). An area the
-- table does not have (the foot) sets table_a2 = false, has no number, and says in `note`
-- where its assumed limits come from.
--
-- Items: the thesis' configuration items, Table 3.3 (sizes from Tilley's anthropometric tables,
-- 1st to 99th percentile of US adults 20-65; f_max as the thesis attaches it). size_min: no
-- dimension of the part is smaller; size_max: none is larger. Each item names the ISO region
-- whose stiffness and effective mass the simulation gives it, and a geometry model whose every
-- dimension lies within [size_min, size_max]. The geometry models are assumptions of this
-- project: simple shapes of typical adult proportions. `area` is the body area a contact on the
-- model is reported on and judged by; `face_areas` names other areas on a box's faces.
local iso = "ISO/TS 15066:2016 Annex A (shared/reference/human_limits.md)"
local a2 = "ISO/TS 15066:2016 Table A.2 (shared/reference/human_limits.md)"
local function area(number, id, name, region, p_qs_N_per_cm2, transient, sided)
  return { number = number, id = id, name = name, region = region, p_qs = p_qs_N_per_cm2 * 1e4,
           p_transient = transient and 2 * p_qs_N_per_cm2 * 1e4 or 0,
           dominant_side_specific = sided, source = a2 }
end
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
  areas = {
    -- No transient contact on the skull, forehead and face (Table A.2).
    area(1,  "middle_of_forehead",      "middle of forehead",         "skull_and_forehead", 130, false, false),
    area(2,  "temple",                  "temple",                     "skull_and_forehead", 110, false, false),
    area(3,  "masticatory_muscle",      "masticatory muscle",         "face",               110, false, false),
    area(4,  "neck_muscle",             "neck muscle",                "neck",               140, true, false),
    area(5,  "seventh_neck_muscle",     "seventh neck muscle",        "neck",               210, true, false),
    area(6,  "shoulder_joint",          "shoulder joint",             "back_and_shoulders", 160, true, false),
    area(7,  "fifth_lumbar_vertebra",   "fifth lumbar vertebra",      "back_and_shoulders", 210, true, false),
    area(8,  "sternum",                 "sternum",                    "chest",              120, true, false),
    area(9,  "pectoral_muscle",         "pectoral muscle",            "chest",              170, true, false),
    area(10, "abdominal_muscle",        "abdominal muscle",           "abdomen",            140, true, false),
    area(11, "pelvic_bone",             "pelvic bone",                "pelvis",             210, true, false),
    area(12, "deltoid_muscle",          "deltoid muscle",             "upper_arms_and_elbows", 190, true, false),
    area(13, "humerus",                 "humerus",                    "upper_arms_and_elbows", 220, true, false),
    area(14, "radial_bone",             "radial bone",                "lower_arms_and_wrists", 190, true, false),
    area(15, "forearm_muscle",          "forearm muscle",             "lower_arms_and_wrists", 180, true, false),
    area(16, "arm_nerve",               "arm nerve",                  "lower_arms_and_wrists", 180, true, false),
    area(17, "forefinger_pad_d",        "forefinger pad D",           "hands_and_fingers",  300, true, true),
    area(18, "forefinger_pad_nd",       "forefinger pad ND",          "hands_and_fingers",  270, true, true),
    area(19, "forefinger_end_joint_d",  "forefinger end joint D",     "hands_and_fingers",  280, true, true),
    area(20, "forefinger_end_joint_nd", "forefinger end joint ND",    "hands_and_fingers",  220, true, true),
    area(21, "thenar_eminence",         "thenar eminence",            "hands_and_fingers",  200, true, false),
    area(22, "palm_d",                  "palm D",                     "hands_and_fingers",  260, true, true),
    area(23, "palm_nd",                 "palm ND",                    "hands_and_fingers",  260, true, true),
    area(24, "back_of_hand_d",          "back of the hand D",         "hands_and_fingers",  200, true, true),
    area(25, "back_of_hand_nd",         "back of the hand ND",        "hands_and_fingers",  190, true, true),
    area(26, "thigh_muscle",            "thigh muscle",               "thighs_and_knees",   250, true, false),
    area(27, "kneecap",                 "kneecap",                    "thighs_and_knees",   220, true, false),
    area(28, "middle_of_shin",          "middle of shin",             "lower_legs",         220, true, false),
    area(29, "calf_muscle",             "calf muscle",                "lower_legs",         210, true, false),
    -- Not in Table A.2: the foot. Table A.2 and Annex A stop at the lower legs, but a robot
    -- reaching low meets the human model's feet. Assumption of this project: the foot takes
    -- the limits of its neighbouring region, the lower legs (F_qs 130 N, the region's), and
    -- the lower of that region's two area pressures, the calf muscle's 210 N/cm^2 (transient
    -- 2 p_qs), since no study behind the standard measured the foot. The ISO report marks it.
    { id = "foot", name = "foot (not in Table A.2)", region = "lower_legs", p_qs = 210e4,
      p_transient = 2 * 210e4, table_a2 = false,
      note = "not in ISO/TS 15066 Table A.2: limits assumed from the lower legs (F_qs 130 N, " ..
             "the calf muscle's p_qs 210 N/cm^2)",
      source = "assumption, from " .. a2 .. " lower legs" },
  },
  items = {
    -- A flat hand: 11 x 8.5 x 3 cm box (palm and fingers together), within [1.3, 11.7] cm.
    -- The dominant hand: its +z face is the palm, -z the back of the hand; the four edges
    -- count as palm.
    { name = "m_hand", size_min = 0.013, size_max = 0.117, f_max = 140,
      region = "hands_and_fingers", box = { 0.11, 0.085, 0.03 }, source = thesis,
      area = "palm_d", face_areas = { ["-z"] = "back_of_hand_d" } },
    -- A head: sphere of 19 cm diameter, within [14.2, 25.1] cm; f_max 65 N is the face's F_qs.
    -- The face's one area in Table A.2, the masticatory muscle (the cheek).
    { name = "m_head", size_min = 0.142, size_max = 0.251, f_max = 65,
      region = "face", sphere = 0.095, source = thesis, area = "masticatory_muscle" },
    -- The abdominal region: 34 x 25 x 22 cm box, within [20.1, 42.9] cm.
    { name = "m_abdominal_region", size_min = 0.201, size_max = 0.429, f_max = 110,
      region = "abdomen", box = { 0.34, 0.25, 0.22 }, source = thesis, area = "abdominal_muscle" },
    -- Above the legs (trunk and arms as one item): a 45 x 30 x 24 cm box standing in for the
    -- chest; the item's f_max is the thesis' 65 N, below the chest's F_qs. Its area is the
    -- sternum, the chest's lower pressure limit (120 against the pectoral muscle's 170 N/cm^2).
    { name = "m_above_legs", size_min = 0.013, size_max = 0.523, f_max = 65,
      region = "chest", box = { 0.45, 0.30, 0.24 }, source = thesis, area = "sternum" },
    -- A lower leg section: cylinder of 14 cm diameter and 19 cm length, within [7.6, 19.7] cm.
    -- Its area is the middle of the shin, the front a robot reaching low meets.
    { name = "m_legs", size_min = 0.076, size_max = 0.197, f_max = 130,
      region = "lower_legs", cylinder = { 0.07, 0.19 }, source = thesis, area = "middle_of_shin" },
  },
}
