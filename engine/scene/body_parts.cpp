#include "scene/body_parts.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace clampsim::scene {
namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw Error(message);
}

}  // namespace

BodyPartDatabase::BodyPartDatabase(std::string source, std::vector<IsoRegion> regions,
                                   std::vector<BodyPartItem> items)
    : source_(std::move(source)), regions_(std::move(regions)), items_(std::move(items)) {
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
