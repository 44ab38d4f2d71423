#pragma once
// Plots of logged signals (a CSV with a header row) to PNG through gnuplot's pngcairo
// terminal (Debian's gnuplot-nox). Plotting only reads the CSV: a run's data never depends on it.
// A plot is one panel, or `subplots`: panels stacked top to bottom that share the x axis, as
// the thesis' Figs. 3.37 and 3.40 (force with f_max above, the 0/1 signals below).
#include <string>
#include <vector>

namespace clampsim::render {

// A horizontal line with its legend entry, e.g. {65, "f_max head"}; an empty label shows the
// value ("y = 65").
struct HLine {
  double value = 0;
  std::string label;
};

// An axis range; an open end (NaN) lets gnuplot choose it.
struct Range {
  double lo, hi;
  bool set() const;
};
Range NoRange();

struct PlotPanel {
  std::vector<std::string> y;      // y columns, at least one
  std::vector<std::string> y2;     // columns on a second axis on the right (e.g. 0/1 flags)
  std::string kind = "lines";      // "lines"; "timeline": one bar row per y column where it is
                                   // > 0 (danger per link, thesis Fig. 3.8); "bars": one
                                   // cluster per row, x the row label (timing tables, Fig. 3.5);
                                   // "columns": one bar per y column, its value in the first
                                   // data row (a one-row table, Figs. 3.2, 3.3)
  std::string title, ylabel, y2label;
  std::vector<HLine> hlines;       // on the y axis, each its own colour and legend entry
  Range yrange = NoRange(), y2range = NoRange();
  bool logy = false;
  double weight = 1;               // share of the figure's height among subplots
  void Validate(const std::string& context) const;  // throws clampsim::Error naming the field
};

struct PlotSpec : PlotPanel {
  std::string csv;                 // input, header row of column names
  std::string file;                // output PNG
  std::string x = "t";             // x column
  std::string xlabel;              // default: the x column
  Range xrange = NoRange();
  bool logx = false;
  std::vector<PlotPanel> subplots; // not empty: these panels, and the spec's own y is unused
  // A column whose values split the rows into one curve each (a sweep's results.csv: peak
  // force against speed, one curve per body part), sorted by x; needs one y column and no
  // subplots. Rows whose x or y is empty or not a number (a failed run) are left out.
  std::string group;
  bool markers = false;            // a marker at every point (lines otherwise)
  int width = 800, height = 500;   // px
  void Validate() const;           // throws clampsim::Error naming the field
};

// The gnuplot script for a spec (columns checked against the CSV's header): for tests.
std::string GnuplotScript(const PlotSpec& spec);

// Throws clampsim::Error if gnuplot is missing (naming gnuplot-nox), a column is not in the CSV,
// or gnuplot fails. Writes to a temporary name and renames.
void Plot(const PlotSpec& spec);

std::vector<std::string> CsvHeader(const std::string& path);  // throws naming the file

// The rows of a CSV after its header, fields split at commas outside double quotes ("" is a
// quote inside them); throws naming the file and line of a row of another width.
std::vector<std::vector<std::string>> CsvRows(const std::string& path, size_t columns);

// What `group` draws: one (group value, points sorted by x) per value, numeric values in
// numeric order; `left_out` counts the rows without numbers in x and y.
struct GroupedCurves {
  std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> curves;
  size_t left_out = 0;
};
GroupedCurves GroupCurves(const PlotSpec& spec);

// "0.4,0.6" or "0.4:0.6" -> a range (an empty end is open); throws naming `what`.
Range ParseRange(const std::string& text, const std::string& what);

}  // namespace clampsim::render
