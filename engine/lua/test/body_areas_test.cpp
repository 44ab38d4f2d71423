// The ISO/TS 15066 Table A.2 body areas of bodyparts/database.lua against the table (typed
// here from shared/reference/human_limits.md, checked against its reproductions cited in the
// database), the items' default areas and face areas, and the loader's errors.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <lua.hpp>

#include "common/error.h"
#include "lua/scene_files.h"

namespace clampsim::lua {
namespace {

namespace fs = std::filesystem;

const std::string kDatabase = std::string(CLAMPSIM_SOURCE_DIR) + "/bodyparts/database.lua";

scene::BodyPartDatabase Load(const std::string& path) {
  lua_State* L = luaL_newstate();
  luaL_openlibs(L);
  try {
    scene::BodyPartDatabase db = LoadBodyPartDatabase(L, path);
    lua_close(L);
    return db;
  } catch (...) {
    lua_close(L);
    throw;
  }
}

struct Row {
  int number;
  const char* id;
  const char* region;
  double p_qs;  // N/cm^2
  bool transient;
  bool sided;
};

// ISO/TS 15066:2016 Table A.2, in its order.
const Row kTableA2[] = {
    {1, "middle_of_forehead", "skull_and_forehead", 130, false, false},
    {2, "temple", "skull_and_forehead", 110, false, false},
    {3, "masticatory_muscle", "face", 110, false, false},
    {4, "neck_muscle", "neck", 140, true, false},
    {5, "seventh_neck_muscle", "neck", 210, true, false},
    {6, "shoulder_joint", "back_and_shoulders", 160, true, false},
    {7, "fifth_lumbar_vertebra", "back_and_shoulders", 210, true, false},
    {8, "sternum", "chest", 120, true, false},
    {9, "pectoral_muscle", "chest", 170, true, false},
    {10, "abdominal_muscle", "abdomen", 140, true, false},
    {11, "pelvic_bone", "pelvis", 210, true, false},
    {12, "deltoid_muscle", "upper_arms_and_elbows", 190, true, false},
    {13, "humerus", "upper_arms_and_elbows", 220, true, false},
    {14, "radial_bone", "lower_arms_and_wrists", 190, true, false},
    {15, "forearm_muscle", "lower_arms_and_wrists", 180, true, false},
    {16, "arm_nerve", "lower_arms_and_wrists", 180, true, false},
    {17, "forefinger_pad_d", "hands_and_fingers", 300, true, true},
    {18, "forefinger_pad_nd", "hands_and_fingers", 270, true, true},
    {19, "forefinger_end_joint_d", "hands_and_fingers", 280, true, true},
    {20, "forefinger_end_joint_nd", "hands_and_fingers", 220, true, true},
    {21, "thenar_eminence", "hands_and_fingers", 200, true, false},
    {22, "palm_d", "hands_and_fingers", 260, true, true},
    {23, "palm_nd", "hands_and_fingers", 260, true, true},
    {24, "back_of_hand_d", "hands_and_fingers", 200, true, true},
    {25, "back_of_hand_nd", "hands_and_fingers", 190, true, true},
    {26, "thigh_muscle", "thighs_and_knees", 250, true, false},
    {27, "kneecap", "thighs_and_knees", 220, true, false},
    {28, "middle_of_shin", "lower_legs", 220, true, false},
    {29, "calf_muscle", "lower_legs", 210, true, false},
};

// Tests that the database holds the 29 areas of Table A.2 in order, each exactly: number,
// region, p_qs, transient limit 2 p_qs (0 on the skull, forehead and face), sidedness, and
// its region's k_eff as tissue stiffness.
TEST(BodyAreasTest, DatabaseHoldsTableA2) {
  const scene::BodyPartDatabase db = Load(kDatabase);
  ASSERT_GE(db.areas().size(), 29u);
  for (size_t i = 0; i < 29; ++i) {
    const Row& row = kTableA2[i];
    const scene::IsoBodyArea& a = db.areas()[i];
    EXPECT_EQ(a.id, row.id) << i;
    EXPECT_TRUE(a.table_a2) << row.id;
    EXPECT_TRUE(a.note.empty()) << row.id;
    EXPECT_EQ(a.number, row.number) << row.id;
    EXPECT_EQ(a.region, row.region) << row.id;
    EXPECT_DOUBLE_EQ(a.p_qs, row.p_qs * 1e4) << row.id;  // N/cm^2 -> N/m^2
    EXPECT_DOUBLE_EQ(a.p_transient, row.transient ? 2 * row.p_qs * 1e4 : 0.0) << row.id;
    EXPECT_EQ(a.dominant_side_specific, row.sided) << row.id;
    EXPECT_DOUBLE_EQ(a.k_eff, db.region(row.region).k_eff) << row.id;
    EXPECT_FALSE(a.source.empty()) << row.id;
    EXPECT_EQ(&db.area(row.id), &a);
  }
}

// Tests that the one area beyond Table A.2 is the foot: marked as outside the table, without a
// number, with a note, and with the limits assumed from the lower legs (F_qs of the region, the
// calf muscle's p_qs, the lower of the region's two, and 2 p_qs transient).
TEST(BodyAreasTest, FootIsOutsideTableA2WithAssumedLimits) {
  const scene::BodyPartDatabase db = Load(kDatabase);
  ASSERT_EQ(db.areas().size(), 30u);
  const scene::IsoBodyArea& foot = db.areas()[29];
  EXPECT_EQ(foot.id, "foot");
  EXPECT_FALSE(foot.table_a2);
  EXPECT_EQ(foot.number, 0);
  EXPECT_EQ(foot.region, "lower_legs");
  EXPECT_DOUBLE_EQ(foot.p_qs, 210e4);
  EXPECT_DOUBLE_EQ(foot.p_transient, 2 * 210e4);
  EXPECT_DOUBLE_EQ(foot.p_qs, std::min(db.area("middle_of_shin").p_qs, db.area("calf_muscle").p_qs));
  EXPECT_DOUBLE_EQ(foot.k_eff, db.region("lower_legs").k_eff);
  EXPECT_NE(foot.note.find("not in ISO/TS 15066 Table A.2"), std::string::npos) << foot.note;
  EXPECT_NE(foot.source.find("assumption"), std::string::npos) << foot.source;
}

// Tests the items' areas: each shipped item has a default area in its own region, and the
// hand's +z face is the palm, its -z face the back of the hand, its edges the palm.
TEST(BodyAreasTest, ItemsHaveTheirAreas) {
  const scene::BodyPartDatabase db = Load(kDatabase);
  const std::pair<const char*, const char*> defaults[] = {
      {"m_hand", "palm_d"},          {"m_head", "masticatory_muscle"},
      {"m_abdominal_region", "abdominal_muscle"}, {"m_above_legs", "sternum"},
      {"m_legs", "middle_of_shin"}};
  for (const auto& [item, area] : defaults) {
    const scene::BodyPartItem& i = db.item(item);
    const scene::ItemAreaMap map = scene::AreaMap(i);
    EXPECT_EQ(map.areas.front(), area) << item;
    EXPECT_EQ(db.area(area).region, i.region) << item;
  }
  const scene::ItemAreaMap hand = scene::AreaMap(db.item("m_hand"));
  ASSERT_EQ(hand.areas, (std::vector<std::string>{"palm_d", "back_of_hand_d"}));
  // The 11 x 8.5 x 3 cm box: points just inside each face.
  EXPECT_EQ(hand.At({0.01, 0.02, 0.0149}), 0);
  EXPECT_EQ(hand.At({0.01, 0.02, -0.0149}), 1);
  EXPECT_EQ(hand.At({0.054, 0.0, 0.0}), 0);
  EXPECT_EQ(hand.At({0.0, -0.042, 0.001}), 0);
  // Near the edge between the -z face and the +x end: the nearer plane wins (1 mm from -z,
  // 4 mm from +x), and a point just outside -z is on -z.
  EXPECT_EQ(hand.At({0.051, 0.0, -0.014}), 1);
  EXPECT_EQ(hand.At({0.051, 0.0, -0.0155}), 1);
}

// Tests that bad areas in a database file are errors naming the field and the area.
TEST(BodyAreasTest, BadAreasAreNamed) {
  std::ifstream in(kDatabase);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path dir = fs::temp_directory_path() / "clampsim_body_areas_test";
  fs::create_directories(dir);
  auto error = [&](const std::string& from, const std::string& to) -> std::string {
    std::string edited = text;
    const size_t at = edited.find(from);
    if (at == std::string::npos) return "the case edits nothing: " + from;
    edited.replace(at, from.size(), to);
    const std::string path = (dir / "db.lua").string();
    std::ofstream(path) << edited;
    try {
      Load(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("area = \"palm_d\"", "area = \"palm\"")
                .find("unknown ISO/TS 15066 body area 'palm' (valid: middle_of_forehead, temple,"),
            std::string::npos);
  EXPECT_NE(error("\"palm_d\",                  \"palm D\",                     "
                  "\"hands_and_fingers\",  260",
                  "\"palm_d\",                  \"palm D\",                     "
                  "\"hands_and_fingers\",  -260")
                .find("areas[22]: field 'p_qs' = -2600000 must be a finite number > 0"),
            std::string::npos);
  EXPECT_NE(error("\"palm_d\",                  \"palm D\",                     "
                  "\"hands_and_fingers\",  260",
                  "\"palm_d\",                  \"palm D\",                     "
                  "\"hands_and_fingers\",  0/0")
                .find("field 'p_qs' = nan"),
            std::string::npos);
  EXPECT_NE(error("area = \"sternum\"", "area = \"palm_d\"")
                .find("item 'm_above_legs': area 'palm_d' is in region 'hands_and_fingers', not the "
                      "item's region 'chest'"),
            std::string::npos);
  // An area outside Table A.2: no number, and a note saying where its limits come from.
  EXPECT_NE(error("p_transient = 2 * 210e4, table_a2 = false,",
                  "p_transient = 2 * 210e4, table_a2 = false, number = 30,")
                .find("areas[30]: an area not in Table A.2 (table_a2 = false) has no number"),
            std::string::npos);
  EXPECT_NE(error("note = \"not in ISO", "nothing = \"not in ISO")
                .find("unknown field 'nothing'"),
            std::string::npos);
  EXPECT_NE(error("[\"-z\"] = \"back_of_hand_d\"", "[\"-w\"] = \"back_of_hand_d\"")
                .find("face_areas: unknown field '-w'"),
            std::string::npos);
  fs::remove_all(dir);
  // The database itself: an area outside the table needs its note, one in it has none.
  const scene::BodyPartDatabase db = Load(kDatabase);
  auto construct = [&db](const scene::IsoBodyArea& a) -> std::string {
    try {
      scene::BodyPartDatabase("db", db.regions(), {}, {a});
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  scene::IsoBodyArea foot = db.area("foot");
  foot.note.clear();
  EXPECT_NE(construct(foot).find("area 'foot': an area not in Table A.2 (table_a2 = false) needs a note"),
            std::string::npos)
      << construct(foot);
  scene::IsoBodyArea palm = db.area("palm_d");
  palm.note = "assumed";
  EXPECT_NE(construct(palm).find("area 'palm_d': a note belongs to an area not in Table A.2"),
            std::string::npos)
      << construct(palm);
}

}  // namespace
}  // namespace clampsim::lua
