#include "scene/body_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace clampsim::scene {
namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw Error(message);
}

}  // namespace

BodyPartDatabase::BodyPartDatabase(std::string source, std::vector<IsoRegion> regions,
                                   std::vector<BodyPartItem> items,
                                   std::vector<IsoBodyArea> areas)
    : source_(std::move(source)),
      regions_(std::move(regions)),
      items_(std::move(items)),
      areas_(std::move(areas)) {
  for (const IsoRegion& r : regions_) {
    const std::string where = source_ + ": region '" + r.name + "'";
    Require(r.F_qs > 0 && std::isfinite(r.F_qs), where + ": F_qs must be a positive force in N");
    Require(r.k_eff > 0 && std::isfinite(r.k_eff), where + ": k_eff must be positive, in N/m");
    Require(r.m_eff > 0 && std::isfinite(r.m_eff), where + ": m_eff must be positive, in kg");
  }
  for (const BodyPartItem& i : items_) {
    const std::string where = source_ + ": item '" + i.name + "'";
    Require(i.size_min > 0 && i.size_max >= i.size_min,
            where + ": needs 0 < size_min <= size_max");
    Require(i.f_max > 0 && std::isfinite(i.f_max), where + ": f_max must be a positive force");
    region(i.region);  // must exist
  }
  for (size_t k = 0; k < areas_.size(); ++k) {
    IsoBodyArea& a = areas_[k];
    const std::string where = source_ + ": area '" + a.id + "'";
    Require(!a.id.empty(), source_ + ": areas[" + std::to_string(k + 1) + "] has no id");
    for (size_t j = 0; j < k; ++j)
      Require(areas_[j].id != a.id, where + ": id given twice");
    Require(a.k_eff >= 0 && std::isfinite(a.k_eff), where + ": k_eff must be finite and >= 0 N/m");
    if (a.k_eff == 0) a.k_eff = region(a.region).k_eff;
    if (a.table_a2) {
      Require(a.number > 0, where + ": number must be Table A.2's positive number");
      Require(a.note.empty(), where + ": a note belongs to an area not in Table A.2 (table_a2 = false)");
    } else {
      Require(a.number == 0, where + ": an area not in Table A.2 (table_a2 = false) has no number");
      Require(!a.note.empty(), where + ": an area not in Table A.2 (table_a2 = false) needs a note "
                                       "saying where its limits come from");
    }
    region(a.region);  // must exist
    Require(a.p_qs > 0 && std::isfinite(a.p_qs),
            where + ": p_qs must be a positive, finite pressure in N/m^2");
    Require(a.p_transient >= 0 && std::isfinite(a.p_transient),
            where + ": p_transient must be a finite pressure >= 0 in N/m^2 (0: no transient contact)");
  }
  for (const BodyPartItem& i : items_) {
    const std::string where = source_ + ": item '" + i.name + "'";
    for (const std::string& id : AreaMap(i).areas) {
      const IsoBodyArea& a = area(id);
      Require(a.region == i.region, where + ": area '" + id + "' is in region '" + a.region +
                                        "', not the item's region '" + i.region + "'");
    }
  }
}

const IsoBodyArea& BodyPartDatabase::area(const std::string& id) const {
  for (const IsoBodyArea& a : areas_)
    if (a.id == id) return a;
  std::string known;
  for (const IsoBodyArea& a : areas_) known += (known.empty() ? "" : ", ") + a.id;
  throw Error(source_ + ": unknown ISO/TS 15066 body area '" + id + "' (valid: " +
              (known.empty() ? "none in this database" : known) + ")");
}

ItemAreaMap AreaMap(const BodyPartItem& item) {
  static const char* const kFaces[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const std::string where = "body-part item '" + item.name + "'";
  ItemAreaMap map;
  if (item.area.empty()) {  // an item of a database without body areas
    Require(item.face_areas.empty(), where + ": face_areas need an area (the item's default)");
    return map;
  }
  map.areas.push_back(item.area);
  if (item.face_areas.empty()) return map;
  Require(item.shape.type == contact::ShapeType::kBox,
          where + ": face_areas need a box geometry model");
  map.by_face = true;
  map.half_size = item.shape.size / 2;
  for (const auto& [face, id] : item.face_areas) {
    const int f = static_cast<int>(std::find(std::begin(kFaces), std::end(kFaces), face) -
                                   std::begin(kFaces));
    Require(f < 6, where + ": face_areas: unknown face '" + face +
                       "' (valid: +x, -x, +y, -y, +z, -z)");
    Require(!id.empty(), where + ": face_areas['" + face + "'] names no area");
    auto it = std::find(map.areas.begin(), map.areas.end(), id);
    if (it == map.areas.end()) it = map.areas.insert(map.areas.end(), id);
    map.face[f] = static_cast<int>(it - map.areas.begin());
  }
  return map;
}

int ItemAreaMap::At(const Eigen::Vector3d& p_G) const {
  if (!by_face) return 0;
  int best = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double distance = half_size(axis) - std::abs(p_G(axis));  // < 0 outside the box
    if (distance < nearest) {
      nearest = distance;
      best = 2 * axis + (p_G(axis) < 0 ? 1 : 0);
    }
  }
  return face[best];
}

const BodyPartItem& BodyPartDatabase::item(const std::string& name) const {
  for (const BodyPartItem& i : items_)
    if (i.name == name) return i;
  std::string known;
  for (const BodyPartItem& i : items_) known += (known.empty() ? "" : ", ") + i.name;
  throw Error("unknown body-part item '" + name + "' (known: " + known + ")");
}

const IsoRegion& BodyPartDatabase::region(const std::string& name) const {
  for (const IsoRegion& r : regions_)
    if (r.name == name) return r;
  throw Error(source_ + ": unknown ISO/TS 15066 region '" + name + "'");
}

bool Zone::Contains(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_Z = X_WZ.inverse() * p_W;
  return (p_Z.cwiseAbs().array() <= 0.5 * size.array()).all();
}

ZoneLimits ResolveZone(const Zone& zone, const BodyPartDatabase& db) {
  if (zone.items.empty()) throw Error("zone '" + zone.name + "' holds no body-part items");
  ZoneLimits limits;
  for (const std::string& name : zone.items) {
    const BodyPartItem& item = db.item(name);
    limits = CombineZoneLimits(limits, {item.size_min, item.size_max, item.f_max});
  }
  return limits;
}

ZoneLimits ResolveAt(const std::vector<Zone>& zones, const BodyPartDatabase& db,
                     const Eigen::Vector3d& p_W, std::vector<std::string>* zone_names) {
  Zone all;
  for (const Zone& z : zones) {
    if (!z.Contains(p_W)) continue;
    all.items.insert(all.items.end(), z.items.begin(), z.items.end());
    if (zone_names) zone_names->push_back(z.name);
  }
  if (all.items.empty()) return ZoneLimits{};
  return ResolveZone(all, db);
}

}  // namespace clampsim::scene
