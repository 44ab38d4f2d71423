#include "geometry/panda_meshes.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <system_error>

#include "common/error.h"

namespace clampsim::geometry {
namespace {

using Kind = PandaShape::Kind;
using V = Eigen::Vector3d;

// Where the neighbouring joints sit in each link frame (from the URDF joint origins):
//   link1: joint 2 at the origin, its axis along y.
//   link2: joint 2 axis along z; joint 3 at (0, -0.316, 0), so the upper arm runs along -y.
//   link3: joint 3 axis along z (the upper arm, pointing away from the shoulder);
//          joint 4 at (0.0825, 0, 0), its axis along -y.
//   link4: joint 4 axis along z; joint 5 at (-0.0825, 0.384, 0), its axis along +y, so the
//          forearm runs along +y at x = -0.0825.
//   link5: joint 5 axis along z (the forearm); joint 6 at the origin, its axis along -y;
//          the elbow (joint 4) is at (0.0825, 0, -0.384).
//   link6: joint 6 axis along z; joint 7 at (0.088, 0, 0), its axis along -y.
//   link7: joint 7 axis along z; the flange face at (0, 0, 0.107).
// Each link covers the straight segment from its origin to the next joint's origin, alone or
// together with the rotationally symmetric shape of its neighbour, so no pose opens a gap.
// Built on first use so that other static initialisers can already call PandaShapes().
std::vector<PandaShape> BuildShapes() {
  return {
      // link0: base drum standing on the floor, the neck that carries joint 1, and the cable
      // connector at the back.
      {0, Kind::kRoundedCylinder, V(0, 0, 0), V(0, 0, 0.14), 0.095, 0.02},
      {0, Kind::kCapsule, V(0, 0, 0.14), V(0, 0, 0.21), 0.065, 0},
      {0, Kind::kCapsule, V(-0.06, 0, 0.055), V(-0.125, 0, 0.055), 0.045, 0},

      // link1: the body hanging from the shoulder down into the base neck, and the shoulder
      // housing across it along joint 2.
      {1, Kind::kCapsule, V(0, 0, -0.19), V(0, 0, 0), 0.06, 0},
      {1, Kind::kCapsule, V(0, -0.04, 0), V(0, 0.04, 0), 0.06, 0},

      // link2: the housing turning about joint 2 and the lower half of the upper arm.
      {2, Kind::kCapsule, V(0, 0, -0.04), V(0, 0, 0.04), 0.06, 0},
      {2, Kind::kCapsule, V(0, 0, 0), V(0, -0.17, 0), 0.06, 0},

      // link3: the upper half of the upper arm and the offset reaching forward to the elbow axis.
      // The offset starts 1.5 cm in so its end cap is not the same sphere as the arm's top cap:
      // coincident vertices of two shells would be joined when the STL is read back.
      {3, Kind::kCapsule, V(0, 0, -0.16), V(0, 0, 0), 0.06, 0},
      {3, Kind::kCapsule, V(0.015, 0, 0), V(0.0825, 0, 0), 0.06, 0},

      // link4: the elbow housing about joint 4 and the bend back onto the forearm axis.
      {4, Kind::kCapsule, V(0, 0, -0.045), V(0, 0, 0.045), 0.06, 0},
      {4, Kind::kCapsule, V(0, 0, 0), V(-0.0825, 0.2, 0), 0.06, 0},

      // link5: the slimmer forearm from near the elbow up to the wrist, and the rib along its side.
      {5, Kind::kCapsule, V(0, 0, -0.27), V(0, 0, 0), 0.055, 0},
      {5, Kind::kCapsule, V(0, 0.07, -0.2), V(0, 0.07, -0.07), 0.03, 0},

      // link6: the wrist housing about joint 6, the arm out to joint 7, and joint 7's drive.
      {6, Kind::kCapsule, V(0, 0, -0.035), V(0, 0, 0.035), 0.05, 0},
      {6, Kind::kCapsule, V(0, 0, 0), V(0.088, 0, 0), 0.05, 0},
      {6, Kind::kCapsule, V(0.088, 0, 0), V(0.088, 0.035, 0), 0.045, 0},

      // link7: the body turning about joint 7 and the tool flange disc ending at the flange face.
      {7, Kind::kRoundedCylinder, V(0, 0, -0.02), V(0, 0, 0.09), 0.05, 0.01},
      {7, Kind::kRoundedCylinder, V(0, 0, 0.08), V(0, 0, 0.107), 0.035, 0.003},
  };
}

void RequireLink(int link) {
  if (link < 0 || link >= kPandaLinkCount) {
    throw Error("panda link index must be in 0.." + std::to_string(kPandaLinkCount - 1) +
                ", got " + std::to_string(link));
  }
}

}  // namespace

const std::vector<PandaShape>& PandaShapes() {
  static const std::vector<PandaShape> shapes = BuildShapes();
  return shapes;
}

std::string PandaMeshFileName(int link) {
  RequireLink(link);
  return "panda_link" + std::to_string(link) + ".stl";
}

TriangleMesh MakePandaLinkMesh(int link) {
  RequireLink(link);
  TriangleMesh mesh;
  for (const PandaShape& shape : PandaShapes()) {
    if (shape.link != link) continue;
    if (shape.kind == Kind::kCapsule) {
      Append(&mesh, MakeCapsule(shape.p0, shape.p1, shape.radius, kPandaSegmentsAround,
                                kPandaRingsPerCap));
    } else {
      Append(&mesh, MakeRoundedCylinder(shape.p0, shape.p1, shape.radius, shape.edge_radius,
                                        kPandaSegmentsAround, kPandaRingsPerEdge));
    }
  }
  // Snapping makes the committed files reproducible even if sin/cos differ in the last bit
  // between builds; 1 um is far below the shapes' detail and far above float resolution.
  for (Eigen::Vector3d& v : mesh.vertices) {
    for (int i = 0; i < 3; ++i) v[i] = std::round(v[i] * 1e6) / 1e6;
  }
  return mesh;
}

std::string PandaPrimitivesFileName(int link) {
  RequireLink(link);
  return "panda_link" + std::to_string(link) + ".primitives";
}

namespace {

void WritePrimitives(int link, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "# Collision primitives of " << PandaMeshFileName(link)
        << " (link frame, metres), written by `clampsim make-meshes`\n"
        << "# capsule x0 y0 z0 x1 y1 z1 radius | cylinder x0 y0 z0 x1 y1 z1 radius edge_radius\n";
    char line[256];
    for (const PandaShape& s : PandaShapes()) {
      if (s.link != link) continue;
      // %.9g keeps the table's decimals exactly as written.
      std::snprintf(line, sizeof(line), "%s %.9g %.9g %.9g %.9g %.9g %.9g %.9g",
                    s.kind == Kind::kCapsule ? "capsule" : "cylinder", s.p0.x(), s.p0.y(),
                    s.p0.z(), s.p1.x(), s.p1.y(), s.p1.z(), s.radius);
      out << line;
      if (s.kind != Kind::kCapsule) {  // the rims' edge radius, as the mesh rounds them
        std::snprintf(line, sizeof(line), " %.9g", s.edge_radius);
        out << line;
      }
      out << "\n";
    }
    if (!out) throw Error("cannot write collision primitives file '" + tmp + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

}  // namespace

std::vector<std::string> WritePandaMeshes(const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw Error("cannot create mesh directory '" + out_dir + "': " + ec.message());
  std::vector<std::string> paths;
  for (int link = 0; link < kPandaLinkCount; ++link) {
    const std::string path = (std::filesystem::path(out_dir) / PandaMeshFileName(link)).string();
    const TriangleMesh mesh = MakePandaLinkMesh(link);
    WriteStl(mesh, path, "panda_link" + std::to_string(link));
    // STL keeps no connectivity: readers join vertices by position, so shells that share a
    // vertex by accident would come back non-manifold. Check the file as consumers will see it.
    const MeshCheck written = CheckMesh(LoadMesh(path));
    if (!written.outward() || written.shells != CheckMesh(mesh).shells) {
      throw Error("generated mesh '" + path + "' is not a set of closed outward shells: " +
                  Describe(written));
    }
    WritePrimitives(link, (std::filesystem::path(out_dir) / PandaPrimitivesFileName(link)).string());
    paths.push_back(path);
  }
  return paths;
}

}  // namespace clampsim::geometry
