#pragma once
// The comparison of thesis Figs. 3.18-3.19: a mesh simplified to an FCL-ready face budget by
// vertex clustering, and a sampled two-sided Hausdorff distance between two meshes.
#include <vector>

#include <Eigen/Core>

#include "clamp/surface_sampling.h"
#include "geometry/mesh.h"

namespace clampsim::clamp {

// Vertex clustering on a cubic grid: vertices in one cell merge into their mean, triangles
// that collapse are dropped. The cell size is bisected for the finest grid that keeps at most
// max_faces triangles (a mesh already within budget comes back unchanged). Deterministic.
// Throws clampsim::Error if the mesh is empty or max_faces < 4.
geometry::TriangleMesh SimplifyMesh(const geometry::TriangleMesh& mesh, int max_faces);

// Distance from a point to the nearest triangle of a mesh, m (brute force).
double DistanceToMesh(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p);

struct HausdorffEstimate {
  double a_to_b_mean = 0.0, a_to_b_max = 0.0;  // from points of A to mesh B
  double b_to_a_max = 0.0;
  double max() const { return a_to_b_max > b_to_a_max ? a_to_b_max : b_to_a_max; }
};

// Two-sided Hausdorff distance estimated on surface points of each mesh (points_a on A,
// points_b on B); exact up to the sampling spacing.
HausdorffEstimate EstimateHausdorff(const geometry::TriangleMesh& a,
                                    const std::vector<SurfaceSample>& points_a,
                                    const geometry::TriangleMesh& b,
                                    const std::vector<SurfaceSample>& points_b);

}  // namespace clampsim::clamp
