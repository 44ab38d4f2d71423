// Plots through gnuplot (installed by .ci/packages.txt): a PNG of the requested size per kind,
// and clear errors.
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

std::string Csv() {
  const std::string path = (fs::temp_directory_path() / "clampsim_plot_test.csv").string();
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
    spec.hlines = {50};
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

}  // namespace
}  // namespace clampsim::render
