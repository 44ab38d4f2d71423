#include "render/renderer.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/error.h"
#include "common/format.h"
#include "render/label.h"

namespace clampsim::render {
namespace {

constexpr int kSupersample = 2;  // rendered at 2x per axis, then box-filtered

void Bounds(const SceneView& view, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(1e30);
  *hi = Eigen::Vector3d::Constant(-1e30);
  for (const DrawItem& it : view.items) {
    if (it.unbounded || it.on_top || it.rgba(3) < 1) continue;
    for (const Eigen::Vector3d& v : it.mesh->vertices) {
      const Eigen::Vector3d p = it.X_WM * v;
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
  }
  if (lo->x() > hi->x()) {  // nothing bounded: a unit cube at the origin
    *lo = Eigen::Vector3d::Constant(-0.5);
    *hi = Eigen::Vector3d::Constant(0.5);
  }
}

// Column-major 4x4 for glLoadMatrixd.
void LoadMatrix(const Eigen::Matrix4d& m) { glLoadMatrixd(m.data()); }

Eigen::Matrix4d LookAt(const Camera& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d s = f.cross(c.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(c.eye);
  m(1, 3) = -u.dot(c.eye);
  m(2, 3) = f.dot(c.eye);
  return m;
}

// Flat-shaded triangle soup of one mesh: positions and face normals, in the mesh frame.
struct Soup {
  std::vector<float> xyz, normal;
};

Soup MakeSoup(const geometry::TriangleMesh& m) {
  Soup s;
  s.xyz.reserve(m.triangles.size() * 9);
  s.normal.reserve(m.triangles.size() * 9);
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t(0)], &b = m.vertices[t(1)], &c = m.vertices[t(2)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      for (int k = 0; k < 3; ++k) {
        s.xyz.push_back(static_cast<float>((*p)(k)));
        s.normal.push_back(static_cast<float>(n(k)));
      }
    }
  }
  return s;
}

void DrawItems(const SceneView& view, const std::vector<const DrawItem*>& items) {
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  for (const DrawItem* it : items) {
    const Soup s = MakeSoup(*it->mesh);
    glColor4d(it->rgba(0), it->rgba(1), it->rgba(2), it->rgba(3));
    glPushMatrix();
    const Eigen::Matrix4d X = it->X_WM.matrix();
    glMultMatrixd(X.data());
    glVertexPointer(3, GL_FLOAT, 0, s.xyz.data());
    glNormalPointer(GL_FLOAT, 0, s.normal.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(s.xyz.size() / 3));
    glPopMatrix();
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  (void)view;
}

void CheckImageSize(int width, int height) {
  for (int s : {width, height})
    if (s < kMinImageSize || s > kMaxImageSize)
      throw Error("render: image size " + std::to_string(width) + "x" + std::to_string(height) +
                  " px outside [" + std::to_string(kMinImageSize) + ", " +
                  std::to_string(kMaxImageSize) + "]");
}

// Clears a W x H buffer and loads the camera's projection and view. Near and far planes come
// from the scene's extent seen from the eye, so depth stays precise.
void SetUpView(const SceneView& view, const Camera& camera, int W, int H) {
  glViewport(0, 0, W, H);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  Eigen::Vector3d lo, hi;
  Bounds(view, &lo, &hi);
  const double reach = (camera.eye - (lo + hi) / 2).norm() + (hi - lo).norm();
  const double z_far = std::max(4 * reach, 10.0), z_near = std::max(1e-3, z_far * 1e-4);
  const double top = z_near * std::tan(camera.fov_deg * M_PI / 360);
  const double right = top * W / H;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-right, right, -top, top, z_near, z_far);
  glMatrixMode(GL_MODELVIEW);
  LoadMatrix(LookAt(camera));
}

struct ContextDeleter {
  void operator()(osmesa_context* c) const { OSMesaDestroyContext(c); }
};

// An OSMesa context current on a W x H RGBA buffer of its own (the buffer moves with it).
struct Offscreen {
  std::unique_ptr<osmesa_context, ContextDeleter> context;
  std::vector<uint8_t> rgba;
};
Offscreen MakeOffscreen(int W, int H) {
  Offscreen off{std::unique_ptr<osmesa_context, ContextDeleter>(
                    OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr)),
                std::vector<uint8_t>(static_cast<size_t>(W) * H * 4)};
  if (!off.context) throw Error("render: OSMesa could not create a context");
  if (!OSMesaMakeCurrent(off.context.get(), off.rgba.data(), GL_UNSIGNED_BYTE, W, H))
    throw Error("render: OSMesa could not bind a " + std::to_string(W) + "x" +
                std::to_string(H) + " buffer");
  return off;
}

}  // namespace

void Camera::Validate() const {
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite())
    throw Error("camera: eye, target and up must be finite");
  const Eigen::Vector3d f = target - eye;
  if (f.norm() < 1e-9) throw Error("camera: eye and target coincide");
  if (up.norm() < 1e-12) throw Error("camera: up must not be zero");
  if (f.normalized().cross(up.normalized()).norm() < 1e-6)
    throw Error("camera: up is parallel to the view direction (target - eye)");
  if (!(fov_deg > 1 && fov_deg < 170))
    throw Error("camera: fov must lie in (1, 170) degrees, got " + FormatExact(fov_deg));
}

std::vector<std::string> CameraNames() { return {"auto", "closeup", "front", "side", "top", "iso"}; }

namespace {

const Eigen::Vector3d kIsoDirection = Eigen::Vector3d(-0.5, -1, 0.7).normalized();

// The box's bounding sphere (at least min_radius) with a 30% margin in the vertical field of
// view, seen from the unit direction dir.
Camera Framing(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double fov_deg,
               const Eigen::Vector3d& dir, double min_radius) {
  Camera c;
  c.fov_deg = fov_deg;
  c.target = (lo + hi) / 2;
  const double r = std::max(0.5 * (hi - lo).norm(), min_radius);
  c.eye = c.target + 1.3 * r / std::sin(fov_deg * M_PI / 360) * dir;
  // Looking straight down or up: the image's up is +x, as the "top" camera's.
  if (std::abs(dir.z()) > 1 - 1e-9) c.up = Eigen::Vector3d::UnitX();
  return c;
}

// Directions to look from: 8 elevations (-15 to 90 degrees) by 16 azimuths, nearest the iso
// view first, so a scene whose contact the iso view sees keeps the iso view.
const std::vector<Eigen::Vector3d>& ViewDirections() {
  static const std::vector<Eigen::Vector3d> dirs = [] {
    std::vector<Eigen::Vector3d> d{kIsoDirection};
    for (int e = -1; e <= 6; ++e) {
      const double el = e * M_PI / 12;
      for (int a = 0; a < (e == 6 ? 1 : 16); ++a) {
        const double az = a * M_PI / 8;
        d.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      }
    }
    std::stable_sort(d.begin() + 1, d.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return a.dot(kIsoDirection) > b.dot(kIsoDirection);
    });
    return d;
  }();
  return dirs;
}

// How the contact shows from `eye`, by a ray from the eye to the contact point: 0 the ray
// meets nothing until the contact's neighbourhood (the patch and 2 cm around it), 1 it first
// meets one of the contact's two bodies, 2 something else hides the contact.
int Sight(const SceneView& view, const ViewContact& c, const Eigen::Vector3d& eye) {
  const Eigen::Vector3d to = c.p_W - eye;
  const double L = to.norm();
  if (!(L > 0)) return 2;
  const Eigen::Vector3d u = to / L;
  const ViewHit hit = CastViewRay(view, eye, u, L);
  const double near = std::max(0.02, 2 * std::sqrt(c.area / M_PI));
  if (hit.item < 0 || hit.t >= L - near) return 0;
  const std::string& owner = view.items[hit.item].owner;
  return owner == c.link || owner == c.part ? 1 : 2;
}

// The first direction of the best sight of the contact, from `target` at `distance`.
Eigen::Vector3d SeeingDirection(const SceneView& view, const ViewContact& c,
                                const Eigen::Vector3d& target, double distance) {
  Eigen::Vector3d best = kIsoDirection;
  int best_sight = 3;
  for (const Eigen::Vector3d& dir : ViewDirections()) {
    const int sight = Sight(view, c, target + distance * dir);
    if (sight < best_sight) {
      best_sight = sight;
      best = dir;
      if (sight == 0) break;
    }
  }
  return best;
}

}  // namespace

Camera FocusCamera(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double fov_deg) {
  return Framing(lo, hi, fov_deg, kIsoDirection, kMinFocusRadius);
}

Camera ContactCamera(const SceneView& view, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                     double fov_deg, double min_radius) {
  Camera c = Framing(lo, hi, fov_deg, kIsoDirection, min_radius);
  if (const ViewContact* contact = MainContact(view)) {
    const Eigen::Vector3d dir =
        SeeingDirection(view, *contact, c.target, (c.eye - c.target).norm());
    c = Framing(lo, hi, fov_deg, dir, min_radius);
  }
  return c;
}

bool CloseupBounds(const SceneView& view, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  const ViewContact* main = MainContact(view);
  if (!main) return false;
  // The patch (its radius, at least 1 cm), and the robot links of the contacts on the same
  // body part within 5 cm of it.
  const double r = std::max(0.01, std::sqrt(main->area / M_PI));
  *lo = main->p_W - Eigen::Vector3d::Constant(r);
  *hi = main->p_W + Eigen::Vector3d::Constant(r);
  for (const ViewContact& c : view.contacts) {
    if (c.part != main->part || (c.p_W - main->p_W).norm() > 0.05) continue;
    for (const DrawItem& it : view.items) {
      if (it.owner != c.link || it.unbounded) continue;
      for (const Eigen::Vector3d& v : it.mesh->vertices) {
        const Eigen::Vector3d p = it.X_WM * v;
        *lo = lo->cwiseMin(p);
        *hi = hi->cwiseMax(p);
      }
    }
  }
  return true;
}

Camera NamedCamera(const std::string& name, const SceneView& view, double fov_deg) {
  Eigen::Vector3d lo, hi;
  Bounds(view, &lo, &hi);
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double radius = std::max(0.5 * (hi - lo).norm(), 0.05);
  Camera c;
  c.fov_deg = fov_deg;
  c.target = centre;
  Eigen::Vector3d dir;
  if (name == "closeup") {
    Eigen::Vector3d c_lo, c_hi;
    if (!CloseupBounds(view, &c_lo, &c_hi)) return NamedCamera("auto", view, fov_deg);
    return ContactCamera(view, c_lo, c_hi, fov_deg, kMinCloseupRadius);
  }
  if (name == "auto") {
    // The end-effector, the body parts, the human and the contacts; without any of them (a
    // scene with no robot, body part or human) the iso view.
    Eigen::Vector3d f_lo, f_hi;
    if (!FocusBounds(view, &f_lo, &f_hi)) return NamedCamera("iso", view, fov_deg);
    return ContactCamera(view, f_lo, f_hi, fov_deg, kMinFocusRadius);
  }
  if (name == "front") {
    dir = Eigen::Vector3d::UnitX();
  } else if (name == "side") {
    dir = -Eigen::Vector3d::UnitY();
  } else if (name == "top") {
    dir = Eigen::Vector3d::UnitZ();
    c.up = Eigen::Vector3d::UnitX();
  } else if (name == "iso") {
    dir = kIsoDirection;
  } else {
    std::string known;
    for (const std::string& k : CameraNames()) known += (known.empty() ? "" : ", ") + k;
    throw Error("camera: unknown camera '" + name + "' (known: " + known + ")");
  }
  // The bounding sphere fits the vertical field of view (the narrower one for landscape).
  const double d = 1.05 * radius / std::sin(fov_deg * M_PI / 360);
  c.eye = centre + d * dir;
  return c;
}

Image Render(const SceneView& view, const Camera& camera, int width, int height) {
  camera.Validate();
  CheckImageSize(width, height);
  const int W = width * kSupersample, H = height * kSupersample;
  const Offscreen off = MakeOffscreen(W, H);
  const std::vector<uint8_t>& buffer = off.rgba;

  glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
  SetUpView(view, camera, W, H);

  // Lights fixed in the world (so a view's shading depends on the camera only through the
  // eye): a key light from above, behind-right of a robot facing +x, and a weaker fill from the opposite side.
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  const GLfloat key_dir[] = {-0.4f, -0.6f, 1.0f, 0.0f}, fill_dir[] = {0.6f, 0.5f, 0.2f, 0.0f};
  const GLfloat key[] = {0.75f, 0.75f, 0.72f, 1}, fill[] = {0.30f, 0.32f, 0.36f, 1};
  const GLfloat ambient[] = {0.22f, 0.22f, 0.24f, 1}, spec[] = {0.25f, 0.25f, 0.25f, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, key_dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  // Two-sided: meshes with inconsistent winding still shade.
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat mat_spec[] = {0.3f, 0.3f, 0.3f, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_spec);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24);
  glEnable(GL_NORMALIZE);

  // Opaque solids, then translucent ones without depth writes, then overlays on top.
  std::vector<const DrawItem*> opaque, translucent, on_top;
  for (const DrawItem& it : view.items) {
    if (!(it.rgba(3) > 0)) continue;  // framed only (contact points without the overlay)
    (it.on_top ? on_top : it.rgba(3) < 1 ? translucent : opaque).push_back(&it);
  }
  DrawItems(view, opaque);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  // Pushed back a little, so a ghost robot that coincides with the robot does not z-fight.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 4.0f);
  DrawItems(view, translucent);
  glDisable(GL_POLYGON_OFFSET_FILL);
  // Force arrows again where a solid hides them (depth greater than what is drawn), faint.
  std::vector<DrawItem> ghosts;
  for (const DrawItem* it : opaque)
    if (it->ghost_hidden) {
      ghosts.push_back(*it);
      ghosts.back().rgba(3) = 0.5;
    }
  if (!ghosts.empty()) {
    std::vector<const DrawItem*> ghost_ptrs;
    for (const DrawItem& g : ghosts) ghost_ptrs.push_back(&g);
    glDepthFunc(GL_GREATER);
    DrawItems(view, ghost_ptrs);
    glDepthFunc(GL_LEQUAL);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glClear(GL_DEPTH_BUFFER_BIT);
  DrawItems(view, on_top);
  glFinish();

  // Box filter down to the requested size; GL's rows run bottom-up.
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<size_t>(width) * height * 3);
  constexpr int n = kSupersample * kSupersample;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int k = 0; k < 3; ++k) {
        int sum = 0;
        for (int dy = 0; dy < kSupersample; ++dy)
          for (int dx = 0; dx < kSupersample; ++dx) {
            const int sy = (height - 1 - y) * kSupersample + dy, sx = x * kSupersample + dx;
            sum += buffer[(static_cast<size_t>(sy) * W + sx) * 4 + k];
          }
        img.rgb[(static_cast<size_t>(y) * width + x) * 3 + k] =
            static_cast<uint8_t>((sum + n / 2) / n);
      }
    }
  }
  if (!view.label.empty()) {
    const int scale = std::max(1, height / 240);  // 7 px glyphs up to 240 px high, then larger
    DrawLabel(view.label, 2 * scale, 2 * scale, scale, &img);
  }
  return img;
}

Eigen::Vector2d ProjectToPixel(const Camera& c, int width, int height, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d right = f.cross(c.up).normalized(), up = right.cross(f);
  const Eigen::Vector3d d = p_W - c.eye;
  const double t = std::tan(c.fov_deg * M_PI / 360) * d.dot(f);
  const double x = d.dot(right) / (t * width / height), y = d.dot(up) / t;
  return {(x + 1) / 2 * width, (1 - y) / 2 * height};
}

std::vector<int> RenderItemIds(const SceneView& view, const Camera& camera, int width, int height) {
  camera.Validate();
  CheckImageSize(width, height);
  const Offscreen off = MakeOffscreen(width, height);
  const std::vector<uint8_t>& buffer = off.rgba;
  glClearColor(0, 0, 0, 1);
  SetUpView(view, camera, width, height);
  glDisable(GL_LIGHTING);
  glDisable(GL_DITHER);
  std::vector<DrawItem> solids;  // each opaque solid in its own colour: its index + 1
  std::vector<int> index;
  for (size_t i = 0; i < view.items.size(); ++i) {
    const DrawItem& it = view.items[i];
    if (it.owner.empty() || it.on_top || !(it.rgba(3) >= 1)) continue;
    const int id = static_cast<int>(i) + 1;
    solids.push_back(it);
    solids.back().rgba = Eigen::Vector4d((id & 255) / 255.0, ((id >> 8) & 255) / 255.0,
                                         ((id >> 16) & 255) / 255.0, 1);
  }
  std::vector<const DrawItem*> ptrs;
  for (const DrawItem& d : solids) ptrs.push_back(&d);
  DrawItems(view, ptrs);
  glFinish();
  std::vector<int> ids(static_cast<size_t>(width) * height, -1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint8_t* p = &buffer[(static_cast<size_t>(height - 1 - y) * width + x) * 4];
      ids[static_cast<size_t>(y) * width + x] = (p[0] | (p[1] << 8) | (p[2] << 16)) - 1;
    }
  return ids;
}

}  // namespace clampsim::render

// Mesa's OSMesa keeps a few hundred bytes per context after OSMesaDestroyContext (Mesa
// 22.3); LeakSanitizer builds (-DCLAMPSIM_SANITIZE=ON) would otherwise fail every program that
// renders. Only leaks allocated inside libOSMesa are ignored.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
