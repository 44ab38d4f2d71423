// Plots through gnuplot (installed by .ci/packages.txt): a PNG of the requested size per kind,
// and clear errors.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "render/plot.h"
#include "render/renderer.h"

namespace clampsim::render {
namespace {

namespace fs = std::filesystem;

// One file per test process: CTest runs the tests of this file in parallel.
std::string Csv() {
  const std::string path =
      (fs::temp_directory_path() / ("clampsim_plot_test_" + std::to_string(::getpid()) + ".csv")).string();
  std::ofstream out(path);
  out << "t,fc.norm,danger.link7,danger.hand\n";
  for (int i = 0; i <= 100; ++i)
    out << i * 0.01 << "," << 60 * std::sin(i * 0.05) << "," << (i > 30 && i < 60) << ","
        << (i > 50) << "\n";
  return path;
}

TEST(Plot, EachKindWritesAPngOfTheRequestedSize) {
  for (const std::string kind : {"lines", "timeline", "bars"}) {
    PlotSpec spec;
    spec.csv = Csv();
    spec.file = (fs::temp_directory_path() / ("clampsim_plot_" + kind + ".png")).string();
    std::remove(spec.file.c_str());
    spec.kind = kind;
    spec.y = kind == "lines" ? std::vector<std::string>{"fc.norm"}
                             : std::vector<std::string>{"danger.link7", "danger.hand"};
    spec.hlines = {{50, "f_max"}};
    spec.ylabel = "force (N)";
    spec.width = 640;
    spec.height = 400;
    Plot(spec);
    const Image img = ReadPng(spec.file);
    EXPECT_EQ(img.width, 640) << kind;
    EXPECT_EQ(img.height, 400) << kind;
  }
}

TEST(Plot, BadInputIsAClearError) {
  PlotSpec spec;
  spec.csv = Csv();
  spec.file = (fs::temp_directory_path() / "clampsim_plot_bad.png").string();
  spec.y = {"nope"};
  try {
    Plot(spec);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'nope'"), std::string::npos) << e.what();
  }
  spec.y = {"fc.norm"};
  spec.kind = "pie";
  EXPECT_THROW(Plot(spec), Error);
  spec.kind = "lines";
  spec.csv = "/nonexistent.csv";
  EXPECT_THROW(Plot(spec), Error);
  spec.csv = Csv();
  spec.file = "/nonexistent_dir/p.png";
  EXPECT_THROW(Plot(spec), Error);
}

// Tests that ranges, a second axis, labelled lines, log scales and subplots reach gnuplot, and
// that a stacked figure is one PNG of the requested size.
TEST(Plot, RangesSecondAxisLegendLogAndSubplots) {
  PlotSpec spec;
  spec.csv = Csv();
  spec.file = (fs::temp_directory_path() / "clampsim_plot_subplots.png").string();
  spec.xrange = {0.2, 0.6};
  PlotPanel force;
  force.y = {"fc.norm"};
  force.hlines = {{65, "f_max head"}, {130, "2 F_qs"}};
  force.yrange = {0, std::nan("")};
  PlotPanel flags;
  flags.y = {"danger.link7"};
  flags.y2 = {"danger.hand"};
  flags.y2range = {-0.1, 1.1};
  flags.weight = 0.5;
  PlotPanel logged;
  logged.y = {"fc.norm"};
  logged.logy = true;
  spec.subplots = {force, flags, logged};
  const std::string g = GnuplotScript(spec);
  for (const std::string part :
       {"set xrange [0.2:0.6]", "set yrange [0:*]", "title 'f_max head'", "title '2 F_qs'",
        "axes x1y2", "set y2range [-0.1:1.1]", "set logscale y", "set multiplot"})
    EXPECT_NE(g.find(part), std::string::npos) << part << "\n" << g;
  // The two lines differ in colour.
  EXPECT_NE(g.find("65 with lines dashtype 2 linewidth 2 linecolor rgb '#c00000'"), std::string::npos);
  EXPECT_NE(g.find("130 with lines dashtype 3 linewidth 2 linecolor rgb '#7030a0'"), std::string::npos);
  std::remove(spec.file.c_str());
  spec.width = 500;
  spec.height = 700;
  Plot(spec);
  const Image img = ReadPng(spec.file);
  EXPECT_EQ(img.width, 500);
  EXPECT_EQ(img.height, 700);
  EXPECT_FALSE(fs::exists(spec.file + ".tmp"));
}

TEST(Plot, BadRangesAreClearErrors) {
  EXPECT_EQ(ParseRange("0.4,0.6", "--xrange").lo, 0.4);
  EXPECT_TRUE(std::isnan(ParseRange(",5", "--xrange").lo));
  EXPECT_THROW(ParseRange("0.4", "--xrange"), Error);
  EXPECT_THROW(ParseRange("a,1", "--xrange"), Error);
  PlotSpec spec;
  spec.csv = Csv();
  spec.file = (fs::temp_directory_path() / "clampsim_plot_badrange.png").string();
  spec.y = {"fc.norm"};
  spec.xrange = {1, 0};
  EXPECT_THROW(spec.Validate(), Error);
  spec.xrange = NoRange();
  spec.logy = true;
  spec.yrange = {-1, 10};
  EXPECT_THROW(spec.Validate(), Error);
}

}  // namespace
}  // namespace clampsim::render

namespace clampsim::render {
namespace {

// What a hostile text tries: a line break that would start a command, quotes, a backslash, a
// system() call, backquotes (command substitution), an @macro and a ';'.
std::string Hostile(const std::string& marker, const std::string& tag) {
  return tag + " one\nsystem(\"touch " + marker + "\")\r'q' \"dq\" \\ `touch " + marker +
         "` @x ; set output '" + marker + "'";
}

// Tests that no text given to gnuplot runs: every field (title, axis labels, legends, line
// labels, subplot titles, column names, file names) holds a hostile string, nothing it names
// is created, the PNG is written, and the text reaches the picture (read back through gnuplot's
// text terminal) with its line breaks as spaces.
TEST(Plot, HostileTextsArePlottedAsTextAndNeverRun) {
  const fs::path dir = fs::temp_directory_path() /
                       ("clampsim plot 'quote' `tick` ;" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string marker = (dir / "ran").string();
  // A column name with a line break cannot be in a CSV header; the rest of the hostile text can.
  const std::string column = "f 'q' `touch " + marker + "` ; system(\"touch " + marker + "\") @x";
  const std::string csv = (dir / "<data ;'`.csv").string();
  {
    std::ofstream out(csv);
    out << "t," << column << "\n0,1\n1,2\n2,1.5\n";
  }
  PlotSpec spec;
  spec.csv = csv;
  spec.file = (dir / "|plot '`.png").string();
  spec.x = "t";
  spec.title = Hostile(marker, "TITLE");
  spec.xlabel = Hostile(marker, "XLABEL");
  PlotPanel a;
  a.y = {column};
  a.ylabel = Hostile(marker, "YLABEL");
  a.title = Hostile(marker, "PANEL");
  a.hlines = {{1.5, Hostile(marker, "HLINE")}};
  PlotPanel b = a;
  b.kind = "timeline";
  b.y2label = Hostile(marker, "Y2LABEL");
  spec.subplots = {a, b};
  Plot(spec);
  EXPECT_FALSE(fs::exists(marker)) << "a text ran as a command";
  EXPECT_TRUE(fs::exists(spec.file));
  // The same script on gnuplot's text terminal: the texts are there, as text.
  std::string script = GnuplotScript(spec);
  const size_t end = script.find('\n', script.find("set output"));
  const fs::path plain = fs::temp_directory_path() / ("clampsim_plot_text_" + std::to_string(::getpid()));
  fs::create_directories(plain);
  script = "set terminal dumb size 400,80\nset output '" + (plain / "text.txt").string() + "'\n" +
           script.substr(end + 1);
  std::ofstream(plain / "text.gp") << script;
  ASSERT_EQ(std::system(("gnuplot " + (plain / "text.gp").string() + " 2>/dev/null").c_str()), 0);
  std::ifstream in(plain / "text.txt");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("TITLE one system(\"touch"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("'q' \"dq\""), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("@x ;"), std::string::npos) << text.str();
  EXPECT_FALSE(fs::exists(marker)) << "a text ran as a command";
  fs::remove_all(dir);
  fs::remove_all(plain);
}

// Tests that a ragged CSV (a row with more or fewer fields than the header) is refused,
// naming the line, instead of being drawn with shifted columns.
TEST(Plot, RaggedCsvIsRefusedNamingTheLine) {
  const std::string csv = (fs::temp_directory_path() /
                           ("clampsim_ragged_" + std::to_string(::getpid()) + ".csv")).string();
  std::ofstream(csv) << "t,a,b\n0,1,2\n1,2\n2,3,4\n";
  PlotSpec spec;
  spec.csv = csv;
  spec.file = csv + ".png";
  spec.y = {"a"};
  try {
    Plot(spec);
    ADD_FAILURE() << "a ragged CSV was plotted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3 has 2 fields for the header's 3 columns"),
              std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(spec.file));
  std::remove(csv.c_str());
}

}  // namespace
}  // namespace clampsim::render

namespace clampsim::render {
namespace {

// Tests --group on a sweep's results.csv: one curve per value of the group column (numeric
// values in numeric order), each sorted by x, a failed run's empty result left out, quoted
// messages with commas read as one field; the plot is written; a bad --group is a named error.
TEST(Plot, GroupDrawsOneCurvePerValueOfAColumn) {
  const std::string csv = (fs::temp_directory_path() /
                           ("clampsim_group_" + std::to_string(::getpid()) + ".csv")).string();
  std::ofstream(csv) << "id,status,message,speed,f_max,peak\n"
                        "0001,ok,\"a, \"\"b\"\"\",0.3,10,190\n"
                        "0002,ok,,0.1,10,100\n"
                        "0003,failed,diverged,0.2,10,\n"
                        "0004,ok,,0.2,2,90\n"
                        "0005,ok,,0.1,2,80\n";
  PlotSpec spec;
  spec.csv = csv;
  spec.file = csv + ".png";
  spec.x = "speed";
  spec.y = {"peak"};
  spec.group = "f_max";
  spec.markers = true;
  const GroupedCurves g = GroupCurves(spec);
  ASSERT_EQ(g.curves.size(), 2u);
  EXPECT_EQ(g.curves[0].first, "2");  // numeric order, not text order ("10" < "2")
  EXPECT_EQ(g.curves[1].first, "10");
  using Points = std::vector<std::pair<double, double>>;
  EXPECT_EQ(g.curves[0].second, (Points{{0.1, 80}, {0.2, 90}}));
  EXPECT_EQ(g.curves[1].second, (Points{{0.1, 100}, {0.3, 190}}));
  EXPECT_EQ(g.left_out, 1u);
  Plot(spec);
  EXPECT_TRUE(fs::exists(spec.file));
  spec.group = "body";
  EXPECT_THROW(
      {
        try {
          Plot(spec);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("plot --group: no column 'body'"),
                    std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  spec.group = "f_max";
  spec.y = {"peak", "speed"};
  EXPECT_THROW(Plot(spec), Error);
  std::remove(csv.c_str());
  std::remove(spec.file.c_str());
}

}  // namespace
}  // namespace clampsim::render
