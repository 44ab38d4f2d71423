#pragma once
// Poisson-disc surface sampling of triangle meshes (thesis Sec. 2.2.3, after [CCS12]): uniformly
// spread points with a minimum spacing, each with the outward normal of its triangle.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace clampsim::clamp {

// A surface point S of a mesh M, in the mesh's frame M.
struct SurfaceSample {
  Eigen::Vector3d p_MS = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_M = Eigen::Vector3d::UnitZ();  // unit outward normal of the triangle
};

// Dart throwing: a seeded stream of area-weighted random surface points, each kept only when no
// kept point lies within `radius` (m). Deterministic for a given mesh, radius and seed.
//
// A mesh may be a union of several overlapping shells (the Panda links): a point of one shell
// that lies inside another closed shell of the same mesh (winding number >= 0.5) is not on the
// union's surface and is discarded. Open shells are sampled too, but they never discard points
// of other shells, since they have no inside.
//
// Throws clampsim::Error naming `context` if the mesh has no area, or if radius is not positive
// or larger than the mesh's bounding-box diagonal.
std::vector<SurfaceSample> SamplePoissonDisc(const geometry::TriangleMesh& mesh, double radius,
                                             std::uint64_t seed, const std::string& context);

// The mesh split into its shells: triangles joined through shared vertices.
std::vector<geometry::TriangleMesh> SplitShells(const geometry::TriangleMesh& mesh);

}  // namespace clampsim::clamp
