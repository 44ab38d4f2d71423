#pragma once
// Collision detection through ODE (double precision, Debian's libode): geoms in groups (robot
// links, environment parts, body parts), poses set from outside (the Simbody bodies), and for
// two groups the touching geom pairs as contact patches. ODE only finds geometry here; forces
// come from the contact law.
//
// One patch per touching geom pair, however many points ODE reports (a flat box face on a
// plane gives four, a mesh dozens): the depth is the deepest point's, the point and the normal
// are the depth-weighted means of the points and their normals, and the area estimate is the area of the
// convex hull of the points in the contact plane (0 when fewer than three points span it). So
// the force of a pair does not depend on how many points ODE happens to report.
//
// Geoms added with the same compound id act as one body: their points against a geom of the
// other group form one patch, as if they were one mesh (a robot link's capsules touching a wall
// where two of them meet give one force, not two). ODE 0.16 as Debian builds it (no libccd) has
// no cylinder-cylinder or capsule-cylinder collider: for those pairs the cylinder or capsule
// collides as a fine triangle mesh of itself instead.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace clampsim::contact {

// The broad phase's default margin, m (CollisionWorld::SetBroadPhaseMargin).
constexpr double kDefaultBroadPhaseMargin = 0.01;

enum class ShapeType { kBox, kSphere, kCapsule, kCylinder, kPlane, kMesh };

struct Shape {
  ShapeType type = ShapeType::kBox;
  // Box: full side lengths; sphere: (r); capsule and cylinder: (r, length) along the geom's z.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_path;  // kMesh: any file assimp reads (STL, OBJ, DAE ...)
  // kMesh: 0 for a closed solid; > 0 makes an open surface a shell of this thickness, m
  // (geometry::ThickenShell).
  double shell_thickness = 0;
  // kBox: > 0 rounds its edges and corners at this radius (the box shrunk by it, swept by a
  // sphere of it), for ODE's colliders and the rays alike: ODE sees three slabs and twelve
  // edge capsules, whose points form one patch. At most half the smallest side.
  // kCylinder: > 0 is the radius of the rounded rims the cylinder stands for (a robot link's
  // rounded drum, robot_description.h CollisionPrimitive), at most the radius and half the
  // length: the rays (CastRay, so the contact patch and its pressure) and curvature_radius see
  // the rims rounded, ODE collides the flat cylinder around them (its rim stands out by at
  // most 0.41 of the edge radius, so the force's depth there is up to that much deeper; the
  // patch is then taken at the pair's depth, contact_patch.h). The pressure of a rim contact
  // so rests on the rim the link has, not on the primitive's sharp edge.
  double edge_radius = 0;
  // Planes fill z < 0 of their frame: the frame's z axis is the outward normal.
  static Shape Box(double lx, double ly, double lz, double edge_radius = 0);
  static Shape Sphere(double r);
  static Shape Capsule(double r, double length);
  static Shape Cylinder(double r, double length, double edge_radius = 0);
  static Shape Plane();
  static Shape Mesh(const std::string& path, double shell_thickness = 0);
};

struct ContactPatch {
  int geom_a = -1, geom_b = -1;   // a from the first group, b from the second
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();   // depth-weighted centroid of the points, W
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();   // unit normal pointing from b into a
  double depth = 0;               // m, > 0 when touching
  int num_points = 0;             // ODE points combined into this patch
  double area = 0;                // m^2, convex hull of the points (0: not spanned)
};

class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Adds a geom to a group at pose X_WG; returns its id. compound >= 0 joins it to the
  // compound of that id (see above; ids are the caller's, unique per body). Throws
  // clampsim::Error naming the shape for non-positive sizes, and the file for a missing,
  // unreadable or empty mesh.
  int Add(const Shape& shape, int group, const Eigen::Isometry3d& X_WG, int compound = -1);
  void SetPose(int geom, const Eigen::Isometry3d& X_WG);  // planes cannot move
  int num_geoms() const;
  int group(int geom) const;

  // All touching pairs between two groups (a pair may be excluded by the filter), in the order
  // of (geom_a, geom_b); geom_a of a compound's patch is its geom with the deepest point.
  std::vector<ContactPatch> Collide(int group_a, int group_b) const;
  // The same, appended to *out; allocates nothing once its buffers have grown to the scene.
  void Collide(int group_a, int group_b, std::vector<ContactPatch>* out) const;
  // Excludes a pair of geoms from Collide (e.g. adjacent robot links).
  void ExcludePair(int geom_a, int geom_b);

  // The distance along the unit direction `dir` from `origin` at which the ray first meets
  // the geom's surface (at its last pose), within `length` m; NaN when it does not.
  double CastRay(int geom, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                 double length) const;
  // The overlap of a touching pair along its normal n_W (from b into a) at a point p_W: how far
  // b's surface, seen from a's side, lies beyond a's, as two rays along the normal measure it
  // (NaN where either ray misses its geom). For contact_patch.h's EstimatePatch.
  double Overlap(int geom_a, int geom_b, const Eigen::Vector3d& n_W, const Eigen::Vector3d& p_W) const;
  // The geom's smallest radius of curvature where it is round, m: a sphere's, capsule's or
  // cylinder's radius, a box's rounded edges (Shape::edge_radius), a mesh's smallest
  // (geometry::SmallestCurvatureRadius); infinity for a sharp box or a plane.
  double curvature_radius(int geom) const;
  bool is_mesh(int geom) const;
  bool is_sharp_box(int geom) const;  // a box without rounded edges
  // The smaller of the two geoms' sizes (twice the farthest point from the geom's origin; a
  // plane has none), m: how far a patch of theirs can reach.
  double PairReach(int geom_a, int geom_b) const;

  // The broad phase. With a margin > 0, Collide tests only candidate pairs: those whose ODE
  // boxes, grown by the margin, overlapped at the poses they were found at. They are found
  // again when any geom has moved (translation plus rotation times the shape's radius) by more
  // than half the margin since, so a pair left out is always more than the margin apart and
  // Collide returns exactly what ODE's spaces find. Poses are handed to ODE only for the geoms
  // of candidate pairs. A candidate reaches ODE's colliders when its ODE boxes overlap at the
  // current poses and so do the oriented boxes that hold the two shapes (a box, a capsule's or
  // cylinder's box, a mesh's box in its frame; a plane always passes). Margin 0: every evaluation collides the groups' spaces
  // (dSpaceCollide2), every pose handed to ODE as it is set. Throws Error unless finite >= 0.
  void SetBroadPhaseMargin(double margin);
  double broad_phase_margin() const;
  struct Stats {
    long long broad_phase_builds = 0;   // times the candidates were found
    long long narrow_phase_pairs = 0;   // geom pairs passed to ODE's colliders
    long long poses_handed = 0;         // geom poses handed to ODE
    long long shape_box_culls = 0;      // pairs whose ODE boxes overlapped, their shape boxes not
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clampsim::contact
