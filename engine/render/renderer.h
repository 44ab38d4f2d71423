#pragma once
// Off-screen rendering of a SceneView through OSMesa (Mesa's software rasterizer: no X
// server, no GPU) with fixed-function OpenGL: two directional lights, per-face normals,
// 2x2 supersampling reduced by a box filter (anti-aliasing that stays deterministic), and a
// fixed PNG encoding, so rendering the same view twice gives the same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/scene_view.h"

namespace clampsim::render {

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(2, -2, 1.5);
  Eigen::Vector3d target = Eigen::Vector3d(0, 0, 0.4);
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_deg = 35;  // vertical field of view
  void Validate() const;  // throws clampsim::Error: eye == target, up along the view, bad fov
};

// Named cameras framing every bounded item of the view: "front" (from +x), "side" (from -y),
// "top" (from +z, image up = +x), "iso" (from (-0.5, -1, 0.7): over the robot's right
// shoulder, so a wall in front of the robot does not hide it). "auto" frames the focus items
// only (end-effector, body parts, the human, contacts; FocusBounds) with a 30% margin, so a
// contact fills the frame rather than a few pixels of a whole wall; it looks from the iso
// direction, or, with a contact, from the first of 113 directions (nearest the iso view
// first) whose line of sight reaches the contact (MainContact) unhidden, by ray casts against
// the view's solids (CastViewRay). "closeup" frames the main contact's patch and the robot
// links touching its body part there (CloseupBounds), from the same kind of direction; "auto"
// without a contact.
Camera NamedCamera(const std::string& name, const SceneView& view, double fov_deg = 35);
// The "auto" framing of the box [lo, hi] from the iso direction (e.g. the union of a video's
// frames' focus boxes).
Camera FocusCamera(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double fov_deg = 35);
// The framing of [lo, hi] (its bounding sphere, at least min_radius, with a 30% margin) from
// the direction that best sees the view's main contact: the first direction whose ray from the
// eye reaches the contact's neighbourhood (the patch and 2 cm) unhidden, else the first whose
// ray meets one of the contact's two bodies first, else the iso direction.
Camera ContactCamera(const SceneView& view, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                     double fov_deg, double min_radius);
constexpr double kMinCloseupRadius = 0.05;  // m: a patch and the link end touching it
// The main contact's patch and the robot links of the contacts on its body part within 5 cm;
// false without a contact.
bool CloseupBounds(const SceneView& view, Eigen::Vector3d* lo, Eigen::Vector3d* hi);
std::vector<std::string> CameraNames();

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major from the top row, 3 bytes a pixel
};

constexpr int kMinImageSize = 16;
constexpr int kMaxImageSize = 4096;

// Throws clampsim::Error for a bad camera or a size outside [16, 4096] px.
Image Render(const SceneView& view, const Camera& camera, int width, int height);

// The pixel (column, row; from the top-left corner) that p_W projects to in an image of
// width x height px of the camera (Render's projection).
Eigen::Vector2d ProjectToPixel(const Camera& camera, int width, int height, const Eigen::Vector3d& p_W);
// Which solid each pixel shows (row-major from the top row): the index into view.items of the
// nearest opaque item with an owner, as OpenGL's depth test finds it, or -1. For picking and
// for tests of what a camera shows; no supersampling.
std::vector<int> RenderItemIds(const SceneView& view, const Camera& camera, int width, int height);

void WritePng(const Image& image, const std::string& path);  // throws naming the path
Image ReadPng(const std::string& path);                        // RGB; throws naming the path

}  // namespace clampsim::render
