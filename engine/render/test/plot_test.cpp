// Plots through gnuplot (installed by .ci/packages.txt): a PNG of the requested size per kind,
// and clear errors.
#include <unistd.h>

#include <cmath>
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
