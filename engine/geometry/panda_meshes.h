#pragma once
// Simplified Franka Panda link meshes, built from capsules and rounded cylinders that follow the
// arm's silhouette to about 1 cm. Each link's shapes are given in that link's own frame (the
// frame of the joint that moves it, as in the URDF), so a mesh is placed by the link's pose.
//
// A link mesh is the union of a few closed, outward shells that are NOT merged: shells of one
// link may overlap (e.g. a joint housing crossing the link body), and neighbouring links overlap
// a little at their joints. Each shell on its own is watertight with outward normals; consumers
// that need a single surface (surface sampling, inside tests) must treat overlaps accordingly,
// e.g. by discarding samples that lie inside another shell of the same link.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace clampsim::geometry {

constexpr int kPandaLinkCount = 8;  // panda_link0 (base) to panda_link7 (flange link)

// Resolution of every shell: 24 sides keep the chord error below 1 mm at the 0.1 m radius of the
// base, and 15 degree latitude steps keep the caps as fine as the sides.
constexpr int kPandaSegmentsAround = 24;
constexpr int kPandaRingsPerCap = 6;
constexpr int kPandaRingsPerEdge = 3;

// One primitive of a link: a capsule around p0-p1 (reaching `radius` past both ends), or a
// cylinder with flat faces at p0 and p1 whose rims are rounded by edge_radius.
struct PandaShape {
  enum class Kind { kCapsule, kRoundedCylinder };
  int link;
  Kind kind;
  Eigen::Vector3d p0;
  Eigen::Vector3d p1;
  double radius;
  double edge_radius;  // rounded cylinders only
};

// The whole table, ordered by link; in each link's own frame, metres.
const std::vector<PandaShape>& PandaShapes();

// The mesh of one link (0..7), every vertex rounded to a 1 micrometre grid so the written files
// do not depend on the last bits of the trigonometry. Throws clampsim::Error for a bad index.
TriangleMesh MakePandaLinkMesh(int link);

// File name of a link's mesh, "panda_link<N>.stl", and of its collision primitives sidecar,
// "panda_link<N>.primitives" (robot_description.h reads it): every capsule as itself, every
// rounded cylinder as the flat cylinder around it (its rim stands out by 0.41 edge_radius at
// most), so contact can use ODE's analytic colliders on the same shapes.
std::string PandaMeshFileName(int link);
std::string PandaPrimitivesFileName(int link);

// Writes panda_link0.stl ... panda_link7.stl (binary STL) and their .primitives sidecars into
// out_dir, creating it if needed, and returns the mesh paths in link order. Each file is read back and checked; throws
// clampsim::Error if a file cannot be written or does not read back as closed outward shells.
std::vector<std::string> WritePandaMeshes(const std::string& out_dir);

}  // namespace clampsim::geometry
