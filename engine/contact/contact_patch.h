#pragma once
// The contact patch of a touching pair and its pressure, from the penetration geometry: what
// ISO/TS 15066 Annex A's pressure film would see, where ODE's contact points only say where the
// bodies touch (a capsule on a hand gives one or two points, whose hull has no area).
//
// The model (Hertz theory, Johnson, Contact Mechanics, 1985, ch. 4): two elastic bodies whose
// undeformed surfaces overlap by o(x, y) (along the contact normal, at a point x, y of the
// contact plane) with o_max at the centre touch where o > o_max / 2, and the pressure there is
// p = p0 sqrt((o - o_max / 2) / (o_max / 2)), scaled so that it integrates to the normal force.
// For quadric surfaces this is Hertz's solution itself. The depth it is taken at is the
// overlap's, or (given the tissue's modulus, see EstimatePatch) Hertz's depth for the force.
// - A sphere of radius R into a half-space (eqs. 4.22-4.23): a = sqrt(R delta),
//   p0 = 3 F / (2 pi a^2).
// - Two crossed or tilted curved surfaces: Hertz's ellipse, semi-axes sqrt(R' delta) and
//   sqrt(R'' delta) for the relative principal radii R', R''.
// - A cylinder's side of length L (a line contact, eq. 4.43): half-width b = sqrt(R delta),
//   p0 = 2 F / (pi b L). That is Hertz's b = sqrt(4 F R / (pi L E*)) for the tissue modulus
//   E* = 4 k / (pi L) at which Hertz's line law is the contact law f = k delta of the pair.
// - A flat face (a flat punch): the whole face at any depth, p = F / A.
// - Meshes: the same rule on the overlap the rays measure, so a flat mesh face gets its whole
//   area and a curved one Hertz's (half the geometric intersection area of a paraboloid).
// The overlap is measured by casting rays along the normal at points of the contact plane: a
// star of 8 half-rays finds the patch's extent, second differences its curvature (the
// principal directions, the kind of contact, Hertz's equivalent radius), then chords across
// it (rows at Chebyshev nodes, so an ellipse's area is integrated exactly) give area and
// pressure.
#include <functional>

#include <Eigen/Core>

namespace clampsim::contact {

struct PatchPressure {
  double area = 0;           // m^2, > 0 for a touching pair
  double mean_pressure = 0;  // N/m^2, normal force / area
  double peak_pressure = 0;  // N/m^2, the model's maximum (>= mean_pressure)
  double overlap = 0;        // m, the largest overlap sampled (o_max)
  int rays = 0;              // overlap evaluations made (two rays each)
  bool floored = false;      // the area is min_area, not the measured one
};

// The overlap of the two bodies along the normal at a point of the contact plane (m; < 0 or
// NaN where they do not overlap there).
using OverlapAt = std::function<double(const Eigen::Vector3d& p_W)>;

// The patch about p_WC in the plane normal to n_W, searched out to `max_extent` m from it (the
// smaller body's size). `overlap(p_WC)` should be the pair's depth; when it is not positive
// (ODE's point lies off the overlap), the deepest of a few points about it is taken instead.
// Every touching pair gets an area: a pair whose overlap the rays miss entirely (ODE's sharp
// box edge on a body part whose box the rays see rounded, collision_world.h SetEdgeRadius) gets
// Hertz's disc for a sphere of `fallback_radius` (the rounded edge's; HertzDisc, for the force
// when `modulus` is given, else at the pair's depth), flagged by rays < 0 in the result.
// `modulus` > 0 (the tissue's effective modulus E*, Pa) makes the patch Hertz's for the force
// rather than for the overlap: where the contact law's overlap is the whole deflection of a
// body part (ISO/TS 15066's k_eff), Hertz's law with E* gives the depth that carries F, and the
// patch is measured at that depth (a point contact: a = (3 F R / 4 E*)^(1/3); a line contact:
// b = sqrt(4 F R / (pi L E*)); a flat face: its area at any depth), up to ten overlaps deep
// (a light touch, where the linear law is stiffer than Hertz's); a lighter touch's patch,
// measured there, grows to Hertz's depth as a quadric's (area ~ d for a point contact,
// ~ sqrt(d) for a line), so its pressure falls with the force. 0: the patch at the overlap's
// depth. The curvature is taken about the middle of the patch's longest chord through
// p_WC, so a line contact whose point ODE put at one end is still a line.
// `min_area` > 0 bounds the area from below (a faceted mesh touched less deeply than its
// facets' sagitta shows one facet's corner, where the surface it stands for is smooth): a
// patch measured smaller gets that area and the peak 1.5 x its mean (a sphere's).
PatchPressure EstimatePatch(const OverlapAt& overlap, const Eigen::Vector3d& p_WC,
                            const Eigen::Vector3d& n_W, double depth, double normal_force,
                            double max_extent, double fallback_radius, double min_area = 0,
                            double modulus = 0);

// Hertz's disc for a sphere of radius R with its peak 1.5 x the mean: at a depth, pi R depth,
// or, given the tissue's modulus E* (> 0), for the force, pi (3 F R / 4 E*)^(2/3), so that its
// pressure falls with the force as Hertz's does. The patch of a pair that is not measured
// (and the fallback above, with the modulus given there), flagged by rays = 0.
PatchPressure HertzDisc(double depth, double normal_force, double radius, double modulus = 0);

}  // namespace clampsim::contact
