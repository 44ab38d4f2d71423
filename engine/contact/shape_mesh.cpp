#include "contact/shape_mesh.h"

#include <algorithm>

#include "common/error.h"

namespace clampsim::contact {

geometry::TriangleMesh MakeShapeMesh(const Shape& s, int segments, double plane_size) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const int rings = std::max(2, segments / 4);
  switch (s.type) {
    case ShapeType::kBox:
      return geometry::MakeBox(s.size);
    case ShapeType::kSphere:
      return geometry::MakeCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.size.x(),
                                   segments, rings);
    case ShapeType::kCapsule:  // length: the cylinder between the caps (ODE's convention)
      return geometry::MakeCapsule(-z * s.size.y() / 2, z * s.size.y() / 2, s.size.x(), segments,
                                   rings);
    case ShapeType::kCylinder:
      return geometry::MakeRoundedCylinder(-z * s.size.y() / 2, z * s.size.y() / 2, s.size.x(), 0,
                                           segments, 1);
    case ShapeType::kPlane: {
      if (!(plane_size > 0))
        throw Error("a plane is infinite and has no surface mesh; use a box instead");
      geometry::TriangleMesh m = geometry::MakeBox(Eigen::Vector3d(plane_size, plane_size, 0.01));
      for (auto& v : m.vertices) v.z() -= 0.005;
      return m;
    }
    case ShapeType::kMesh:
      if (s.shell_thickness > 0)
        return geometry::ThickenShell(geometry::LoadMesh(s.mesh_path), s.shell_thickness);
      return geometry::LoadMesh(s.mesh_path);
  }
  throw Error("unknown shape type");
}

}  // namespace clampsim::contact
