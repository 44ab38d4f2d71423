-- Regression: the OBB distance functions on analytic cases. Separated axis-aligned boxes get
-- the exact gap; overlapping boxes get 0 and overlap = true; d~max bounds the farthest
-- corner-to-corner distance from above; the exact references agree; bad boxes name the field.
local function box(center, half, rotation)
  return { center = center, half = half, rotation = rotation }
end
local function near(x, y, tol, what)
  assert(math.abs(x - y) <= tol, ("%s: %.17g, expected %.17g"):format(what, x, y))
end

-- Separated along x by 5 - 1 - 0.5 = 3.5 m.
local a = box({ 0, 0, 0 }, { 1, 2, 3 })
local b = box({ 5, 0.5, -1 }, { 0.5, 1, 1 })
local d_min, d_max, overlap = clampsim.obb_distance(a, b)
near(d_min, 3.5, 1e-12, "d_min of separated boxes")
assert(overlap == false, "separated boxes overlap")
-- Farthest corners: (-1, -2, 3) of a and (5.5, 1.5, -2) of b.
local far = math.sqrt(6.5 ^ 2 + 3.5 ^ 2 + 5 ^ 2)
assert(d_max >= far - 1e-12, ("d_max %.17g < corner distance %.17g"):format(d_max, far))
local e_min, e_max, e_overlap = clampsim.obb_distance_exact(a, b)
near(e_min, 3.5, 1e-6, "exact d_min")
near(e_max, far, 1e-12, "exact d_max")
assert(e_overlap == false)
assert(clampsim.obb_overlap(a, b) == false)

-- Overlapping, and a rotated box: 0 and overlap = true for both methods.
local c = 0.5 * math.sqrt(2)
local rz45 = { c, -c, 0, c, c, 0, 0, 0, 1 }
for _, other in ipairs({ box({ 1.5, 0, 0 }, { 1, 1, 1 }), box({ 1.2, 1.2, 0 }, { 1, 1, 1 }, rz45) }) do
  local cube = box({ 0, 0, 0 }, { 1, 1, 1 })
  local dm, dx, ov = clampsim.obb_distance(cube, other)
  assert(dm == 0 and ov == true, "overlapping boxes: d_min " .. dm)
  local em, ex, eov = clampsim.obb_distance_exact(cube, other)
  assert(em == 0 and eov == true, "exact: overlapping boxes")
  assert(dx >= ex - 1e-12, "d_max below the exact maximum")
  assert(clampsim.obb_overlap(cube, other))
end

-- A rotated box next to a cube: d~min <= exact <= d~min of the thesis' single system bound.
local r = box({ 3, 0, 0 }, { 1, 1, 1 }, rz45)
local dm = clampsim.obb_distance(box({ 0, 0, 0 }, { 1, 1, 1 }), r)
local dt = clampsim.obb_distance(box({ 0, 0, 0 }, { 1, 1, 1 }), r, { systems = "thesis" })
near(dm, 2 - math.sqrt(2), 1e-12, "corner of a 45-degree box against a face")
assert(dt <= dm + 1e-12)

-- The batch evaluator, small and without timing.
local res = clampsim.obb_random_pairs{ n = 200, seed = 3, repeats = 0, samples = true }
assert(res.pairs == 200 and #res.samples == 200 and res.overlap_mismatches == 0)
assert(res.d_min_approx.e_mean < 0.05 and res.d_max_approx.e_mean < 0.1)

-- Bad input names the field.
local function fails(pattern, f, ...)
  local ok, message = pcall(f, ...)
  assert(not ok, "expected an error matching " .. pattern)
  assert(tostring(message):find(pattern, 1, true), "message: " .. tostring(message))
end
local cube = box({ 0, 0, 0 }, { 1, 1, 1 })
fails("box a (argument 1): field 'half' must hold finite numbers >= 0", clampsim.obb_distance,
      box({ 0, 0, 0 }, { 1, -1, 1 }), cube)
fails("box b (argument 2): field 'half': element 2 = nan must be a finite number", clampsim.obb_distance_exact,
      cube, box({ 0, 0, 0 }, { 1, 0 / 0, 1 }))
fails("field 'rotation' must be orthonormal", clampsim.obb_distance, cube,
      box({ 0, 0, 0 }, { 1, 1, 1 }, { 1, 0.1, 0, 0, 1, 0, 0, 0, 1 }))
fails("field 'rotation': expected 9 numbers, got 3", clampsim.obb_distance, cube,
      box({ 0, 0, 0 }, { 1, 1, 1 }, { 1, 0, 0 }))
fails("field 'center' is required", clampsim.obb_overlap, { half = { 1, 1, 1 } }, cube)
fails("unknown field 'size'", clampsim.obb_distance, { center = { 0, 0, 0 }, size = { 1, 1, 1 } }, cube)
