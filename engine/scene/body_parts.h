#pragma once
// The body-part database (ISO/TS 15066 regions and the thesis' configuration items) and
// collaborative zones (thesis 2.1.1, 2.2.2): boxes that may hold body parts, resolved to the
// sizes and force limit the clamping monitor assumes in the worst case.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/zone_limits.h"
#include "contact/collision_world.h"

namespace clampsim::scene {

// An ISO/TS 15066:2016 Annex A body region.
struct IsoRegion {
  std::string name;
  double F_qs = 0;   // quasi-static (clamping) force limit, N
  double k_eff = 0;  // effective spring constant, N/m
  double m_eff = 0;  // effective mass, kg
  std::string source;
};

// A configuration item: a body part as the clamping monitor sees it (thesis Table 3.3), with a
// geometry model sized within [size_min, size_max] for simulation.
struct BodyPartItem {
  std::string name;
  double size_min = 0, size_max = 0;  // m: no dimension smaller / larger
  double f_max = 0;                   // N, the force limit the thesis attaches
  std::string region;                 // IsoRegion name: stiffness and effective mass
  contact::Shape shape;               // geometry model, in the part's own frame
  std::string source;
};

class BodyPartDatabase {
 public:
  BodyPartDatabase() = default;
  BodyPartDatabase(std::string source, std::vector<IsoRegion> regions,
                   std::vector<BodyPartItem> items);  // validates; throws naming the entry
  const BodyPartItem& item(const std::string& name) const;    // throws listing known items
  const IsoRegion& region(const std::string& name) const;
  const std::vector<BodyPartItem>& items() const { return items_; }
  const std::vector<IsoRegion>& regions() const { return regions_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<IsoRegion> regions_;
  std::vector<BodyPartItem> items_;
};

struct Zone {
  std::string name;
  Eigen::Isometry3d X_WZ = Eigen::Isometry3d::Identity();  // box centre and orientation
  Eigen::Vector3d size = Eigen::Vector3d::Zero();           // full side lengths, m
  std::vector<std::string> items;
  bool Contains(const Eigen::Vector3d& p_W) const;
};

// What a zone makes the monitor assume: its items combined by CombineZoneLimits.
using ZoneLimits = clampsim::ZoneLimits;

ZoneLimits ResolveZone(const Zone& zone, const BodyPartDatabase& db);  // throws if no items
// Limits at a point: every zone containing it, combined the same way (stacked zones); empty
// items list (no zone) gives f_max = 0 and sizes 0.
ZoneLimits ResolveAt(const std::vector<Zone>& zones, const BodyPartDatabase& db,
                     const Eigen::Vector3d& p_W, std::vector<std::string>* zone_names = nullptr);

}  // namespace clampsim::scene
