#pragma once
// The body-part database (ISO/TS 15066 regions and the thesis' configuration items) and
// collaborative zones (thesis 2.1.1, 2.2.2): boxes that may hold body parts, resolved to the
// sizes and force limit the clamping monitor assumes in the worst case.
#include <array>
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

// An ISO/TS 15066:2016 Table A.2 body area: a specific area of a region, with its pain-onset
// pressure limits.
struct IsoBodyArea {
  std::string id;      // snake_case, e.g. "palm_d"
  int number = 0;      // Table A.2's number, 1..29; 0 for an area not in the table
  std::string name;    // as the table names it, e.g. "palm (dominant side)"
  std::string region;  // IsoRegion name
  double p_qs = 0;          // quasi-static pressure limit, N/m^2
  double p_transient = 0;   // transient pressure limit, N/m^2; 0: no transient contact allowed
  bool dominant_side_specific = false;  // Table A.2 gives the dominant / non-dominant side apart
  // Tissue stiffness, N/m: its region's k_eff unless the database cites a per-area figure (the
  // database fills it in; contact faces get 2 k_eff, see sim::BodyPartSpec).
  double k_eff = 0;
  std::string source;
  // An area Table A.2 does not have (the foot): its limits are assumed, and `note` says from
  // what (the ISO report shows it with the area).
  bool table_a2 = true;
  std::string note;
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
  // Body areas on the geometry model: `area` everywhere, except on the box faces listed in
  // `face_areas` (face "+x", "-x", "+y", "-y", "+z" or "-z", area id).
  std::string area;
  std::vector<std::pair<std::string, std::string>> face_areas;
};

// The body areas of an item's geometry model and which one a surface point is in.
struct ItemAreaMap {
  // Entry 0 the item's `area`, then its faces' other areas; empty for an item without `area`.
  std::vector<std::string> areas;
  std::array<int, 6> face{};       // box face +x, -x, +y, -y, +z, -z -> index in areas
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // the box's half sides (faces only)
  bool by_face = false;
  // The area at p_G (geometry frame): the face whose plane is nearest the point (the
  // farthest outside it, for a point outside the box); entry 0 without faces. Allocates
  // nothing (called in the force path).
  int At(const Eigen::Vector3d& p_G) const;
};
ItemAreaMap AreaMap(const BodyPartItem& item);  // throws naming the item on a bad face

class BodyPartDatabase {
 public:
  BodyPartDatabase() = default;
  BodyPartDatabase(std::string source, std::vector<IsoRegion> regions,
                   std::vector<BodyPartItem> items,
                   std::vector<IsoBodyArea> areas = {});  // validates; throws naming the entry
  const BodyPartItem& item(const std::string& name) const;    // throws listing known items
  const IsoRegion& region(const std::string& name) const;
  const IsoBodyArea& area(const std::string& id) const;      // throws listing the valid ids
  const std::vector<BodyPartItem>& items() const { return items_; }
  const std::vector<IsoRegion>& regions() const { return regions_; }
  const std::vector<IsoBodyArea>& areas() const { return areas_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<IsoRegion> regions_;
  std::vector<BodyPartItem> items_;
  std::vector<IsoBodyArea> areas_;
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
