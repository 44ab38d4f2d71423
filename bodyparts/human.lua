-- Anthropometric human model (sim:human): body dimensions by sex and percentile, segment
-- mass fractions, centres of mass, radii of gyration and densities, proportions, and the
-- passive joints. SI units: m, kg, N m/rad, N m s/rad, rad. engine/human/README.md says how
-- the segments are built from these figures; every figure below is cited or stated as an
-- assumption with its reason.
local din = "DIN 33402-2:2005-12, unclothed adults 18-65 (Germany), as reproduced in " ..
            "https://www.scribd.com/document/559379488 (Din 33402 Ergonomia, module 2-1, table " ..
            "'Nach DIN 33402-2: 2005-12')"
local winter = "Winter, Biomechanics and Motor Control of Human Movement, 4th ed. (2009), " ..
               "Table 4.1 (Dempster 1955 via Miller and Nelson; Plagenhoef)"
local drillis = "Winter (2009) Fig. 4.1: segment lengths as fractions of body height H " ..
                "(Drillis and Contini 1966)"
local must = "Must, Dallal and Dietz (1991), BMI percentiles by age and sex (NHANES I), " ..
             "ages 40-44, as reproduced in https://ptdocz.com/doc/1676793"
return {
  source = "bodyparts/human.lua",
  sexes = { "male", "female" },
  percentiles = { 5, 50, 95 },

  -- DIN 33402-2 body dimensions, m (the table gives cm). Keys:
  --   stature (4 Koerperhoehe), shoulder_height (6 Schulterhoehe), elbow_height
  --   (7 Ellbogenhoehe ueber der Standflaeche), sitting_height (11 Koerpersitzhoehe),
  --   popliteal_height (14 Laenge des Unterschenkels mit Fuss), elbow_grip_length
  --   (15 Ellbogen-Griffachsen-Abstand), buttock_knee_length (17 Gesaess-Knie-Laenge),
  --   body_depth (2 Koerpertiefe), thigh_height (19 Oberschenkelhoehe).
  dimensions_source = din,
  dimensions = {
    male = {
      [5]  = { stature = 1.650, shoulder_height = 1.345, elbow_height = 1.025,
               sitting_height = 0.855, popliteal_height = 0.410, elbow_grip_length = 0.325,
               buttock_knee_length = 0.565, body_depth = 0.260, thigh_height = 0.130 },
      [50] = { stature = 1.750, shoulder_height = 1.450, elbow_height = 1.100,
               sitting_height = 0.910, popliteal_height = 0.450, elbow_grip_length = 0.350,
               buttock_knee_length = 0.610, body_depth = 0.285, thigh_height = 0.150 },
      [95] = { stature = 1.855, shoulder_height = 1.550, elbow_height = 1.175,
               sitting_height = 0.965, popliteal_height = 0.490, elbow_grip_length = 0.390,
               buttock_knee_length = 0.655, body_depth = 0.380, thigh_height = 0.180 },
    },
    female = {
      [5]  = { stature = 1.535, shoulder_height = 1.260, elbow_height = 0.960,
               sitting_height = 0.810, popliteal_height = 0.375, elbow_grip_length = 0.295,
               buttock_knee_length = 0.545, body_depth = 0.245, thigh_height = 0.125 },
      [50] = { stature = 1.625, shoulder_height = 1.345, elbow_height = 1.020,
               sitting_height = 0.860, popliteal_height = 0.415, elbow_grip_length = 0.315,
               buttock_knee_length = 0.590, body_depth = 0.290, thigh_height = 0.145 },
      [95] = { stature = 1.720, shoulder_height = 1.425, elbow_height = 1.080,
               sitting_height = 0.910, popliteal_height = 0.450, elbow_grip_length = 0.350,
               buttock_knee_length = 0.640, body_depth = 0.345, thigh_height = 0.175 },
    },
  },

  -- Body mass, kg = bmi * stature^2 (rule: the median BMI of the sex at every stature
  -- percentile; DIN 33402-2's body mass is not in the reproduction cited above).
  bmi_source = must,
  bmi = { male = 25.49, female = 23.74 },

  -- Dempster's segment parameters as Winter tabulates them: mass as a fraction of body mass,
  -- centre of mass from the proximal end and radius of gyration about the centre of mass as
  -- fractions of the segment length, density in kg/m^3. The trunk's three parts have no
  -- radius of gyration in the table: their inertia is that of their solid shapes (gyration 0
  -- here). Head and neck: centre of mass at the ear canal (1.000 from C7-T1).
  segments_source = winter,
  segments = {
    head_neck = { mass = 0.081,  com = 1.000, gyration = 0.495, density = 1110 },
    thorax    = { mass = 0.216,  com = 0.82,  gyration = 0,     density = 920 },
    abdomen   = { mass = 0.139,  com = 0.44,  gyration = 0,     density = 1010 },
    pelvis    = { mass = 0.142,  com = 0.105, gyration = 0,     density = 1010 },
    upper_arm = { mass = 0.028,  com = 0.436, gyration = 0.322, density = 1070 },
    forearm   = { mass = 0.016,  com = 0.430, gyration = 0.303, density = 1130 },
    hand      = { mass = 0.006,  com = 0.506, gyration = 0.297, density = 1160 },
    thigh     = { mass = 0.100,  com = 0.433, gyration = 0.323, density = 1050 },
    shank     = { mass = 0.0465, com = 0.433, gyration = 0.302, density = 1090 },
    foot      = { mass = 0.0145, com = 0.50,  gyration = 0.475, density = 1100 },
  },

  -- Drillis and Contini's proportions, fractions of stature, for the dimensions the DIN table
  -- above does not give.
  proportions_source = drillis,
  proportions = {
    head_height = 0.130,       -- vertex to chin
    hand_length = 0.108,       -- wrist to fingertip
    shoulder_breadth = 0.259,  -- across the shoulders
    hip_breadth = 0.191,
    foot_length = 0.152,
    foot_breadth = 0.055,
    ankle_height = 0.039,
  },

  -- Assumptions of this project: ratios where no cited table gives a dimension.
  assumptions = {
    head_breadth = 0.67,      -- of head height: typical adult ratio (about 15 of 23 cm)
    head_depth = 0.85,        -- of head height: glabella to back of the head (about 19.5 cm)
    neck_radius = 0.35,       -- of head breadth: a neck of about 11 cm across
    palm_length = 0.55,       -- of hand length: wrist to the knuckles; the fingers are the rest
    hand_breadth = 0.45,      -- of hand length, across the knuckles (about 8.5 of 19 cm)
    hand_thickness = 0.16,    -- of hand length: the palm about 3 cm thick, the fingers 0.7 of it
    thumb_length = 0.33,      -- of hand length: the thumb's root at the palm's edge to its tip (about 6 of 19 cm)
    thumb_radius = 0.05,      -- of hand length: a thumb about 2 cm thick
    grip_axis = 0.4,          -- of hand length from the wrist: the grip axis of DIN's elbow-grip
    thorax_height = 0.45,     -- of the seat-to-shoulder height (thorax, abdomen, pelvis)
    abdomen_height = 0.25,
    pelvis_height = 0.30,
    thorax_depth = 0.85,      -- of DIN's body depth (the body depth is the deepest, the belly)
    abdomen_depth = 0.80,
    pelvis_depth = 0.75,
    heel = 0.25,              -- of foot length: the ankle above a point a quarter from the heel
  },

  -- Passive joints: stiffness about the posture the person holds, damping, range of motion
  -- (rad, anatomical signs: flexion forward, abduction away from the body, rotation inward or
  -- to the right for the neck). Passive joint figures are scarce in the literature; these are
  -- assumptions of this project, each chosen for the behaviour it gives (stated per joint).
  -- The person holds the posture against gravity (muscle tone): each segment's weight is
  -- carried at its centre of mass, so the springs act only on what contact adds.
  joints = {
    -- Stiff enough that a pushed head turns by about 0.1 rad under 5 N m; damped near critical
    -- for the head's inertia about the neck.
    neck = { stiffness = 40, damping = 1.5,
             range = { flexion = { -0.6, 0.9 }, lateral = { -0.6, 0.6 }, rotation = { -1.2, 1.2 } } },
    -- A relaxed shoulder: the arm yields to a push of a few newtons by tens of degrees; damped
    -- to about half of critical for the arm's inertia (about 0.35 kg m^2).
    shoulder = { stiffness = 15, damping = 2.0,
                 range = { flexion = { -0.9, 2.8 }, abduction = { -0.5, 1.4 }, rotation = { -1.2, 1.2 } } },
    -- The forearm and hand (about 0.08 kg m^2 about the elbow) at about half of critical.
    elbow = { stiffness = 8, damping = 0.8, range = { flexion = { 0, 2.5 } } },
    -- A relaxed wrist: the hand (about 0.5 kg) swings at about 2 Hz when pushed.
    wrist = { stiffness = 1.5, damping = 0.04,
              range = { flexion = { -1.2, 1.2 }, deviation = { -0.4, 0.5 } } },
    -- Hips and knees hold seated and leaning postures: stiffer than the arm.
    hip = { stiffness = 150, damping = 6,
            range = { flexion = { -0.4, 2.0 }, abduction = { -0.4, 0.8 }, rotation = { -0.7, 0.7 } } },
    knee = { stiffness = 100, damping = 4, range = { flexion = { 0, 2.3 } } },
  },

  -- The compliant base: the pelvis held at its rest pose on the floor by a spring-damper in
  -- translation and rotation. Assumption: a person's stance yields about 1 cm under 200 N and
  -- 0.1 rad under 100 N m, damped near critical for the body's mass and inertia.
  base = { stiffness = 2e4, damping = 2500, rotational_stiffness = 1000, rotational_damping = 150 },

  -- Postures: coordinate rest angles over the standing zero pose (every other coordinate 0).
  -- The arms hang slightly abducted (0.12 rad), clear of the hips.
  postures = {
    standing = { shoulder_r_abduction = 0.12, shoulder_l_abduction = 0.12, elbow_r = 0.15,
                 elbow_l = 0.15 },
    seated = { hip_r_flexion = 1.5708, hip_l_flexion = 1.5708, knee_r = 1.5708, knee_l = 1.5708,
               shoulder_r_abduction = 0.12, shoulder_l_abduction = 0.12, elbow_r = 0.15,
               elbow_l = 0.15 },
  },
}
