#pragma once
// Placing the person so that a named segment rests on an environment part (sim:human's
// `rest`): the person is lowered (or raised) along the world's z, or one joint coordinate is
// turned, until the segment touches the part's top from above; segments beyond it that then
// reach into the environment are lifted at their own joints; and then nothing else of the
// person may overlap the environment. The search runs on the person's start pose in a collision
// world of its own (ODE, the shapes the contact model collides), before any body exists.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "contact/contact_model.h"
#include "human/human.h"

namespace clampsim::sim {

// "Rests": the segment overlaps the part by more than 0 and at most this, m. Small against
// the 1 mm start-overlap tolerance and the tissue's millimetres of compression under a press,
// so the run starts with (almost) no force on the resting segment. Assumption.
constexpr double kRestDepth = 1e-4;

struct RestRequest {
  std::string segment;  // a segment ("forearm_r": all its geometries) or one geometry's name
  std::string on;       // an environment part
  std::string joint;    // empty: move the person vertically; else the coordinate to turn
};

struct Placement {
  RestRequest request;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the person's floor point, after
  double moved = 0;   // m the person moved along z, or rad the coordinate turned
  double depth = 0;   // m, the resting overlap (0 < depth <= kRestDepth)
  std::string touching;  // the geometry that rests on the part
  std::map<std::string, double> joints;  // every coordinate's rest angle, rad (anatomical)
  // Coordinates beyond the resting segment turned so that what lies beyond it (a hand beyond
  // a forearm) touches the part by at most kRestDepth instead of reaching into it.
  std::vector<std::string> posed;
};

struct HumanSpec;

// Moves spec->X_WH (or the coordinate's rest angle in spec->model) as `request` asks and
// returns where it went. Throws clampsim::Error naming the segment, the part or the joint when
// they do not exist, when the segment cannot reach the part's top that way (it passes beside
// it, or the joint's range ends first), and, listing every pair, when another geometry then
// overlaps the environment by more than spec->overlap_tolerance.
Placement PlaceHuman(HumanSpec* spec, const RestRequest& request,
                     const std::vector<contact::EnvironmentPart>& parts);

// What to change when the human geometry `geometry` overlaps something at the start: for a
// limb or the head, the coordinates of its joint and of its parent's (a posture change); for
// the trunk, the person's position.
std::string OverlapRemedy(const human::HumanModel& model, const std::string& geometry);

// The shape the collision world takes for a human segment geometry: a generated mesh written
// (once, named by its content) under mesh_dir.
contact::Shape SegmentGeometryShape(const human::SegmentGeometry& g, const std::string& mesh_dir);

}  // namespace clampsim::sim
