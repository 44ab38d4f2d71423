#include "contact/contact_patch.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace clampsim::contact {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kStar = 8;        // half-rays of the star, 45 degrees apart
constexpr int kBisections = 9;  // extent to 1/512 of its bracket (a face ends in a step)
constexpr int kRows = 8;        // chords across the patch
constexpr int kRowSamples = 9;  // uniform samples along a row, before its crossings are refined
constexpr int kRowBisections = 6;
constexpr int kChordNodes = 6;  // nodes of the pressure integral along a chord
// The deepest Hertz depth measured, in overlaps (EstimatePatch with a modulus): beyond it the
// shapes' gap far from their contact would shape the patch, so a lighter touch's patch is the
// one measured there, scaled to Hertz's depth as a quadric's (Measure).
constexpr double kHertzDepthReach = 10;

struct Sampler {
  const OverlapAt& overlap;
  double shift = 0;  // added to every overlap (see EstimatePatch)
  int evaluations = 0;
  double o_max = -INFINITY;
  Eigen::Vector3d p_max = Eigen::Vector3d::Zero();
  double At(const Eigen::Vector3d& p) {
    ++evaluations;
    const double o = overlap(p) + shift;
    if (!std::isfinite(o)) return -INFINITY;
    if (o > o_max) {
      o_max = o;
      p_max = p;
    }
    return o;
  }
};

// The crossing of the level between s_in (inside) and s_out (outside) along the line c + s d:
// `bisections` halvings, then the linear interpolation of the level between the bracket's ends.
double Crossing(Sampler& f, const Eigen::Vector3d& c, const Eigen::Vector3d& d, double s_in,
                double o_in, double s_out, double o_out, double level, int bisections) {
  for (int i = 0; i < bisections; ++i) {
    const double s = 0.5 * (s_in + s_out), o = f.At(c + s * d);
    (o > level ? s_in : s_out) = s;
    (o > level ? o_in : o_out) = o;
  }
  // Linear interpolation of the level where the overlap crosses it smoothly; the bracket's
  // middle where it steps down (a face's rim, a ray that misses), whose crossing lies anywhere
  // in the bracket.
  const double above = o_in - level, below = level - o_out;
  if (!(below <= 4 * above)) return 0.5 * (s_in + s_out);
  return s_in + (s_out - s_in) * above / (above + below);
}

// The largest s in (0, max_s] with overlap(c + s d) > level, given overlap(c) > level: doubling
// from `s0` to bracket the edge, then its crossing.
double Extent(Sampler& f, const Eigen::Vector3d& c, const Eigen::Vector3d& d, double level,
              double s0, double max_s) {
  double s_in = 0, o_in = f.At(c), s_out = std::min(s0, max_s), o_out = f.At(c + s_out * d);
  while (o_out > level) {
    if (s_out >= max_s) return max_s;  // still inside at the search's limit
    s_in = s_out;
    o_in = o_out;
    s_out = std::min(2 * s_out, max_s);
    o_out = f.At(c + s_out * d);
  }
  return Crossing(f, c, d, s_in, o_in, s_out, o_out, level, kBisections);
}

struct Integrals {
  double area = 0;     // of the region overlap > level
  double profile = 0;  // of sqrt(overlap - level) over it
  // The region's first and second moments in the rows' (u, v) about the centre.
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  // The angle from u to the region's long axis (0 for a region as round as not).
  double LongAxisAngle() const {
    const double mu = su / area, mv = sv / area;
    const double cuu = suu / area - mu * mu, cvv = svv / area - mv * mv, cuv = suv / area - mu * mv;
    const double spread = std::hypot(cuu - cvv, 2 * cuv);
    if (!(spread > 0.5 * (cuu + cvv))) return 0;  // aspect below about 1.7
    return 0.5 * std::atan2(2 * cuv, cuu - cvv);
  }
};

// Rows across the patch along v (Chebyshev nodes: v = mid + half sin(phi), so that an
// ellipse's area, and Hertz's profile over it, are integrated exactly by the midpoint rule in
// phi), each a chord along u found by sampling and bisection.
Integrals IntegrateRows(Sampler& f, const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                        const Eigen::Vector3d& v, double v_lo, double v_hi, double u_reach,
                        double level, int rows) {
  Integrals out;
  const double v_mid = 0.5 * (v_hi - v_lo), v_half = 0.5 * (v_hi + v_lo);  // v in [-v_lo, v_hi]
  for (int j = 0; j < rows; ++j) {
    const double phi = -kPi / 2 + (j + 0.5) * kPi / rows;
    const double v_j = v_mid + v_half * std::sin(phi);
    const double dv = v_half * std::cos(phi) * kPi / rows;
    const Eigen::Vector3d row = c + v_j * v;
    std::array<double, kRowSamples> o{};
    int first = -1, last = -1;
    const double step = 2 * u_reach / (kRowSamples - 1);
    for (int i = 0; i < kRowSamples; ++i) {
      o[i] = f.At(row + (-u_reach + i * step) * u);
      if (o[i] > level) {
        if (first < 0) first = i;
        last = i;
      }
    }
    if (first < 0) continue;  // the row misses the patch (between the samples at most)
    const double u_first = -u_reach + first * step, u_last = -u_reach + last * step;
    const double lo = first == 0 ? u_first
                                 : Crossing(f, row, u, u_first, o[first], u_first - step,
                                            o[first - 1], level, kRowBisections);
    const double hi = last == kRowSamples - 1
                          ? u_last
                          : Crossing(f, row, u, u_last, o[last], u_last + step, o[last + 1],
                                     level, kRowBisections);
    const double chord = hi - lo;
    if (!(chord > 0)) continue;
    out.area += chord * dv;
    const double mid = 0.5 * (lo + hi);
    out.su += chord * mid * dv;
    out.sv += chord * v_j * dv;
    out.suu += chord * (mid * mid + chord * chord / 12) * dv;
    out.svv += chord * v_j * v_j * dv;
    out.suv += chord * mid * v_j * dv;
    // The profile along the chord, u = mid + half sin(psi): sqrt(1 - x^2) becomes cos^2 psi.
    double sum = 0;
    for (int k = 0; k < kChordNodes; ++k) {
      const double psi = -kPi / 2 + (k + 0.5) * kPi / kChordNodes;
      const double u_k = 0.5 * (lo + hi) + 0.5 * chord * std::sin(psi);
      sum += std::sqrt(std::max(f.At(row + u_k * u) - level, 0.0)) * std::cos(psi);
    }
    out.profile += 0.5 * chord * sum * kPi / kChordNodes * dv;
  }
  return out;
}

PatchPressure Fallback(double depth, double normal_force, double radius, double modulus, int rays) {
  PatchPressure p = HertzDisc(depth, normal_force, radius, modulus);
  p.rays = -rays;
  return p;
}

// One pass about centre c (overlap o_c there): the patch of depth d, where the overlap exceeds
// o_c - d / 2.
// The patch about centre c (overlap o_c there). A star of half-rays at half the overlap finds
// its extent, and second differences its curvature: the principal directions (u the flattest)
// and, given the tissue's modulus, the kind of contact and Hertz's depth d for the force
// (contact_patch.h). Then rows across the patch where the overlap exceeds o_c - d / 2.
bool Measure(Sampler& f, Eigen::Vector3d c, double o_c, const Eigen::Vector3d& t1,
             const Eigen::Vector3d& t2, double max_extent, double modulus, double normal_force,
             Integrals* out, double* d_patch, double* area_scale) {
  const double level0 = 0.5 * o_c;
  const double s0 = std::min(max_extent, std::sqrt(o_c * max_extent)) / 8;
  std::array<double, kStar> e{};
  std::array<Eigen::Vector3d, kStar> d;
  auto star = [&] {
    for (int k = 0; k < kStar; ++k) {
      const double a = k * 2 * kPi / kStar;
      d[k] = std::cos(a) * t1 + std::sin(a) * t2;
      e[k] = Extent(f, c, d[k], level0, s0, max_extent);
    }
  };
  star();
  // A centre far off the middle of the patch's longest chord (ODE's point at one end of a line
  // contact, a capsule's side on a face, where the overlap is as deep along the whole line):
  // the middle of that chord instead, so that the curvature there is the line's, not the
  // mean of the line's and its end cap's.
  int longest = 0;
  for (int k = 1; k < kStar / 2; ++k)
    if (e[k] + e[k + kStar / 2] > e[longest] + e[longest + kStar / 2]) longest = k;
  const double chord = e[longest] + e[longest + kStar / 2];
  const double off = 0.5 * (e[longest] - e[longest + kStar / 2]);
  if (chord > 0 && std::abs(off) > 0.2 * chord) {
    const Eigen::Vector3d middle = c + off * d[longest];
    if (f.At(middle) >= 0.9 * o_c) {
      c = middle;
      star();
    }
  }
  // (A patch that ends at its centre on one side, a face's rim, has extent 0 there.)
  double h = INFINITY, e_max = 0;
  for (const double e_k : e) {
    if (e_k > 0) h = std::min(h, 0.5 * e_k);
    e_max = std::max(e_max, e_k);
  }
  if (!std::isfinite(h)) return false;
  const double o_x = f.At(c + h * t1) + f.At(c - h * t1) - 2 * o_c;
  const double o_y = f.At(c + h * t2) + f.At(c - h * t2) - 2 * o_c;
  const Eigen::Vector3d diag = (t1 + t2).normalized();
  const double o_d = f.At(c + h * diag) + f.At(c - h * diag) - 2 * o_c;
  Eigen::Matrix2d curvature;  // -Hessian of the overlap in (t1, t2), 1/m
  const double o_xy = o_d - 0.5 * (o_x + o_y);
  curvature << -o_x, -o_xy, -o_xy, -o_y;
  curvature /= h * h;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(curvature);
  const Eigen::Vector2d flat = eig.eigenvectors().col(0);  // the smaller curvature
  Eigen::Vector3d u = (flat.x() * t1 + flat.y() * t2).normalized();
  Eigen::Vector3d v = u.cross(t1.cross(t2)).normalized();
  const double k_small = std::max(eig.eigenvalues()(0), 0.0);
  const double k_large = std::max(eig.eigenvalues()(1), 0.0);
  // The kind of contact: flat where the overlap varies by less than a tenth across the patch,
  // a line where one curvature is below a twentieth of the other, else a point.
  const bool is_flat = 0.5 * k_large * e_max * e_max < 0.1 * o_c;
  *d_patch = o_c;
  *area_scale = 1;
  if (modulus > 0 && !is_flat) {
    double d_hertz;
    const bool line = k_small < 0.05 * k_large;
    if (line) {
      // A line contact of length L: b^2 = 4 F R / (pi L E*) = R d (eq. 4.43 and above).
      const double length = Extent(f, c, u, level0, s0, max_extent) +
                            Extent(f, c, -u, level0, s0, max_extent);
      d_hertz = 4 * normal_force / (kPi * length * modulus);
    } else {
      // A point contact, equivalent radius sqrt(R' R''): F = 4/3 E* sqrt(R) d^1.5 (eq. 4.22).
      const double R = 1 / std::sqrt(k_small * k_large);
      d_hertz = std::pow(3 * normal_force / (4 * modulus * std::sqrt(R)), 2.0 / 3);
    }
    // Light touches need a Hertz depth beyond the overlap (the linear law is stiffer than
    // Hertz's at small depths): the shapes' gap says where they would touch, up to
    // kHertzDepthReach overlaps; lighter still, the patch measured there grows to Hertz's
    // depth as a quadric's does, its area as d for a point contact (a^2 = R d), as sqrt(d) for
    // a line (b^2 = R d, its length kept). So its pressure falls with the force, as Hertz's
    // (p ~ F^(1/3)), instead of staying at the pressure the reach's depth gives.
    if (std::isfinite(d_hertz) && d_hertz > 0) {
      *d_patch = std::min(d_hertz, kHertzDepthReach * o_c);
      if (d_hertz > *d_patch) *area_scale = line ? std::sqrt(d_hertz / *d_patch) : d_hertz / *d_patch;
    }
  }
  const double level = o_c - 0.5 * *d_patch;
  // The star's reach scaled to this depth (a curved patch grows as sqrt(d)).
  const double star_scale = is_flat ? 1.0 : std::sqrt(*d_patch / o_c);
  const double s1 = std::min(max_extent, std::sqrt(*d_patch * max_extent)) / 8;
  // The rows' span along v: the patch's extent along +-v, or the star's, the larger (a face
  // whose corners lie off the axes).
  double v_hi = Extent(f, c, v, level, s1, max_extent);
  double v_lo = Extent(f, c, -v, level, s1, max_extent);
  double reach = std::max(Extent(f, c, u, level, s1, max_extent),
                          Extent(f, c, -u, level, s1, max_extent));
  for (int k = 0; k < kStar; ++k) {
    v_hi = std::max(v_hi, star_scale * e[k] * d[k].dot(v));
    v_lo = std::max(v_lo, -star_scale * e[k] * d[k].dot(v));
    reach = std::max(reach, star_scale * e[k] * std::abs(d[k].dot(u)));
  }
  // A flat face's patch is a polygon at any angle to the rows (its chords kink where a corner
  // passes): twice the rows.
  const int rows = is_flat ? 2 * kRows : kRows;
  *out = IntegrateRows(f, c, u, v, v_lo, v_hi, std::min(1.25 * reach, max_extent), level, rows);
  // A long patch (a line contact) whose rows the curvature at the centre aligned only nearly
  // (at a cylinder's end, say): rows cut a strip at an angle short of its length, so once
  // more along the long axis of the region they found.
  Eigen::Vector3d centre = c;
  for (int pass = 0; pass < 3 && out->area > 0; ++pass) {
    const double turn = out->LongAxisAngle();
    if (!(std::abs(turn) > 2e-4)) break;
    // About the region's centroid, where the rows are best used.
    centre += (out->su * u + out->sv * v) / out->area;
    const Eigen::Vector3d u2 = std::cos(turn) * u + std::sin(turn) * v;
    v = u2.cross(t1.cross(t2)).normalized();
    u = u2;
    const double reach2 = std::max(Extent(f, centre, u, level, s1, max_extent),
                                   Extent(f, centre, -u, level, s1, max_extent));
    const double v2_hi = Extent(f, centre, v, level, s1, max_extent);
    const double v2_lo = Extent(f, centre, -v, level, s1, max_extent);
    *out = IntegrateRows(f, centre, u, v, v2_lo, v2_hi, std::min(1.25 * reach2, max_extent), level,
                         rows);
  }
  return out->area > 0 && out->profile > 0;
}

PatchPressure MeasurePatch(const OverlapAt& overlap, const Eigen::Vector3d& p_WC,
                           const Eigen::Vector3d& n_W, double depth, double normal_force,
                           double max_extent, double fallback_radius, double modulus);

}  // namespace

PatchPressure HertzDisc(double depth, double normal_force, double radius, double modulus) {
  PatchPressure p;
  const double R = std::max(radius, 1e-4);
  // a^2 = R d at the depth; for the force, a = (3 F R / 4 E*)^(1/3) (Johnson eq. 4.22).
  p.area = modulus > 0 && normal_force > 0 ? kPi * std::pow(3 * normal_force * R / (4 * modulus), 2.0 / 3)
                                           : kPi * std::max(depth, 1e-9) * R;
  p.area = std::max(p.area, 1e-12);
  p.mean_pressure = normal_force / p.area;
  p.peak_pressure = 1.5 * p.mean_pressure;
  p.overlap = depth;
  return p;
}

PatchPressure EstimatePatch(const OverlapAt& overlap, const Eigen::Vector3d& p_WC,
                            const Eigen::Vector3d& n_W, double depth, double normal_force,
                            double max_extent, double fallback_radius, double min_area,
                            double modulus) {
  PatchPressure p =
      MeasurePatch(overlap, p_WC, n_W, depth, normal_force, max_extent, fallback_radius, modulus);
  if (min_area > 0 && p.area < min_area) {
    p.area = min_area;
    p.mean_pressure = normal_force / min_area;
    p.peak_pressure = 1.5 * p.mean_pressure;
    p.floored = true;
  }
  return p;
}

namespace {

PatchPressure MeasurePatch(const OverlapAt& overlap, const Eigen::Vector3d& p_WC,
                           const Eigen::Vector3d& n_W, double depth, double normal_force,
                           double max_extent, double fallback_radius, double modulus) {
  Sampler f{overlap};
  f.p_max = p_WC;
  const Eigen::Vector3d n = n_W.normalized();
  const Eigen::Vector3d t1 =
      (std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  Eigen::Vector3d c = p_WC;
  double o_c = f.At(c);
  if (!(o_c >= 0.9 * depth)) {
    // The rays' overlap at ODE's point falls short of the pair's depth: the point lies off the
    // deepest part (a tilted face's centroid), or the rays see a shape that ODE does not (a
    // tissue box's rounded edge, where ODE has a sharp one). The deepest point by a pattern
    // search, and the rays' overlap shifted to the pair's depth there, so that the patch is the
    // one of the shapes the rays see, pressed as deep as the force law presses.
    // Steps from a tenth of the patch a sphere of the reach would have, halved down to a
    // micrometre.
    double step = std::min(max_extent / 8, std::sqrt(depth * max_extent));
    for (int i = 0; i < 40 && step > 1e-6; ++i) {
      const Eigen::Vector3d from = f.p_max;
      const double o_from = f.o_max;
      for (int k = 0; k < kStar; ++k) {
        const double a = k * 2 * kPi / kStar;
        f.At(from + step * (std::cos(a) * t1 + std::sin(a) * t2));
      }
      if (!(f.o_max > o_from)) step *= 0.5;
    }
    if (!std::isfinite(f.o_max)) return Fallback(depth, normal_force, fallback_radius, modulus, f.evaluations);
    // Shapes that the rays see apart (a rounded edge that recedes past ODE's sharp one): the
    // fallback's disc, not a patch of a shape moved into contact.
    if (!(f.o_max > 0)) return Fallback(depth, normal_force, fallback_radius, modulus, f.evaluations);
    c = f.p_max;
    f.shift = std::max(depth - f.o_max, 0.0);
    f.o_max += f.shift;
    o_c = f.o_max;
    if (!(o_c > 0)) return Fallback(depth, normal_force, fallback_radius, modulus, f.evaluations);
  }
  Integrals in;
  double d_patch = o_c, area_scale = 1;
  if (!Measure(f, c, o_c, t1, t2, max_extent, modulus, normal_force, &in, &d_patch, &area_scale))
    return Fallback(depth, normal_force, fallback_radius, modulus, f.evaluations);
  // A centre well off the deepest point (a tilted face, whose deepest corner is off the
  // points' centroid): once more about the deepest point sampled.
  if (f.o_max > 1.2 * o_c) {
    c = f.p_max;
    o_c = f.o_max;
    if (!Measure(f, c, o_c, t1, t2, max_extent, modulus, normal_force, &in, &d_patch, &area_scale))
      return Fallback(depth, normal_force, fallback_radius, modulus, f.evaluations);
  }
  PatchPressure p;
  p.area = in.area * area_scale;
  p.mean_pressure = normal_force / p.area;
  // p0 sqrt((o - level) / (o_max - level)) integrates to F; a scaled patch keeps the ratio of
  // its peak to its mean (Hertz's profile has the same shape at every depth).
  const double peak_measured =
      normal_force * std::sqrt(std::max(f.o_max, o_c) - (o_c - 0.5 * d_patch)) / in.profile;
  p.peak_pressure = std::max(peak_measured * in.area / p.area, p.mean_pressure);
  p.overlap = o_c;
  p.rays = f.evaluations;
  return p;
}

}  // namespace
}  // namespace clampsim::contact
