#pragma once
// Line plots of logged signals (a CSV with a header row) to PNG through gnuplot's pngcairo
// terminal (Debian's gnuplot-nox). Plotting only reads the CSV: a run's data never depends on it.
#include <string>
#include <vector>

namespace clampsim::render {

struct PlotSpec {
  std::string csv;                 // input, header row of column names
  std::string file;                // output PNG
  std::string x = "t";             // x column
  std::vector<std::string> y;      // y columns, at least one
  std::string kind = "lines";      // "lines"; "timeline": one bar row per y column where it is
                                   // > 0 (danger per link, thesis Fig. 3.8); "bars": one
                                   // cluster per row, x the row label (timing tables, Fig. 3.5)
  std::string title, xlabel, ylabel;
  std::vector<double> hlines;      // horizontal lines, e.g. f_max
  int width = 800, height = 500;   // px
  void Validate() const;           // throws clampsim::Error naming the field
};

// Throws clampsim::Error if gnuplot is missing (naming gnuplot-nox), a column is not in the CSV,
// or gnuplot fails.
void Plot(const PlotSpec& spec);

std::vector<std::string> CsvHeader(const std::string& path);  // throws naming the file

}  // namespace clampsim::render
