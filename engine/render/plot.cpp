#include "render/plot.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "common/child_process.h"
#include "common/error.h"
#include "common/format.h"

namespace clampsim::render {
namespace {

// Every text that reaches gnuplot (titles, labels, legends, column names, file names) is one
// single-quoted string: there gnuplot substitutes nothing (no backquotes, no @macros, no
// backslash escapes) and '' stands for a quote. Only a line break could end the string and
// start a command, so control characters become spaces. Data never runs (README.md, "Trust").
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

// A file name as gnuplot reads it: absolute, because a name that starts with '<' (plot) or
// '|' (set output) would be a shell command.
std::string QuotePath(const std::string& path) {
  return Quote(std::filesystem::absolute(path).lexically_normal().string());
}

// gnuplot writes here (hidden, per process); renamed to the plot's name once it succeeded.
std::string TemporaryPlotPath(const std::string& file) {
  const std::filesystem::path p(file);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp-" + std::to_string(getpid()) +
                             ".png"))
      .string();
}

const char* const kLineColours[] = {"#c00000", "#7030a0", "#008000", "#e08000", "#404040"};

// Bar panels draw their horizontal lines as dashed arrows across the plot (no legend entry).
void HLineArrows(const PlotPanel& panel, std::ostream& g) {
  for (size_t k = 0; k < panel.hlines.size(); ++k)
    g << "set arrow from graph 0, first " << panel.hlines[k].value << " to graph 1, first "
      << panel.hlines[k].value << " nohead dashtype 2 linewidth 2 linecolor rgb '"
      << kLineColours[k % 5] << "'\n";
}

std::string RangeText(const Range& r) {
  std::ostringstream s;
  s.precision(10);
  s << "[";
  if (std::isfinite(r.lo)) s << r.lo; else s << "*";
  s << ":";
  if (std::isfinite(r.hi)) s << r.hi; else s << "*";
  s << "]";
  return s.str();
}

void CheckRange(const Range& r, bool log, const std::string& what) {
  if (std::isinf(r.lo) || std::isinf(r.hi))
    throw Error(what + ": the ends must be finite numbers (leave one open instead)");
  if (std::isfinite(r.lo) && std::isfinite(r.hi) && !(r.lo < r.hi))
    throw Error(what + ": [" + FormatExact(r.lo) + ", " + FormatExact(r.hi) +
                "] must have lo < hi");
  if (log && ((std::isfinite(r.lo) && !(r.lo > 0)) || (std::isfinite(r.hi) && !(r.hi > 0))))
    throw Error(what + ": a log scale needs a range above 0");
}

}  // namespace

bool Range::set() const { return std::isfinite(lo) || std::isfinite(hi); }
Range NoRange() { return {std::nan(""), std::nan("")}; }

Range ParseRange(const std::string& text, const std::string& what) {
  const size_t sep = text.find_first_of(",:");
  if (sep == std::string::npos)
    throw Error(what + " '" + text + "': expected lo,hi (an empty end is open)");
  auto end = [&](const std::string& part) {
    if (part.empty() || part == "*") return std::nan("");
    try {
      size_t used = 0;
      const double v = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v)) throw std::invalid_argument(part);
      return v;
    } catch (const std::exception&) {
      throw Error(what + " '" + text + "': '" + part + "' is not a number");
    }
  };
  return {end(text.substr(0, sep)), end(text.substr(sep + 1))};
}

void PlotPanel::Validate(const std::string& context) const {
  if (y.empty()) throw Error(context + ": y must list at least one column");
  if (kind != "lines" && kind != "timeline" && kind != "bars" && kind != "columns")
    throw Error(context + ": kind = '" + kind +
                "': expected 'lines', 'timeline', 'bars' or 'columns'");
  if (!y2.empty() && kind != "lines")
    throw Error(context + ": y2 (a second axis) needs kind = 'lines'");
  for (const HLine& h : hlines)
    if (!std::isfinite(h.value))
      throw Error(context + ": hline '" + h.label + "' must be a finite number");
  CheckRange(yrange, logy, context + " yrange");
  CheckRange(y2range, false, context + " y2range");
  if (!(weight > 0) || !std::isfinite(weight))
    throw Error(context + ": weight must be a positive number");
}

void PlotSpec::Validate() const {
  if (csv.empty()) throw Error("plot: csv must name a CSV file");
  if (file.empty()) throw Error("plot: file must name the output PNG");
  if (subplots.empty()) {
    PlotPanel::Validate("plot");
  } else {
    for (size_t i = 0; i < subplots.size(); ++i)
      subplots[i].Validate("plot subplot " + std::to_string(i + 1));
  }
  CheckRange(xrange, logx, "plot xrange");
  if (width < 16 || width > 8192 || height < 16 || height > 8192)
    throw Error("plot: size " + std::to_string(width) + "x" + std::to_string(height) +
                " px outside [16, 8192]");
}

std::vector<std::string> CsvHeader(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("plot: cannot read CSV '" + path + "'");
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cols;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  if (cols.empty()) throw Error("plot: CSV '" + path + "' has no header row");
  return cols;
}

namespace {

// A CSV line's fields: commas outside double quotes separate them; "" inside is a quote.
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// One panel's commands and its plot line; `ix` and `index` look columns up.
// `stacked`: one of several subplots; `bottom`: the lowest, which alone labels the x axis.
void WritePanel(const PlotSpec& spec, const PlotPanel& panel, int ix,
                const std::function<int(const std::string&)>& index, bool stacked, bool bottom,
                std::ostream& g) {
  const std::string data = QuotePath(spec.csv);
  // The shared x range; bars and columns place their own x.
  if ((panel.kind == "lines" || panel.kind == "timeline") && spec.xrange.set())
    g << "set xrange " << RangeText(spec.xrange) << "\n";
  else
    g << "set autoscale x\n";
  if (!panel.title.empty()) g << "set title " << Quote(panel.title) << " noenhanced\n";
  if (!panel.ylabel.empty()) g << "set ylabel " << Quote(panel.ylabel) << " noenhanced\n";
  if (panel.logy) g << "set logscale y\n";
  if (panel.yrange.set()) g << "set yrange " << RangeText(panel.yrange) << "\n";
  if (!panel.y2.empty()) {
    g << "set ytics nomirror\nset y2tics\n";
    if (!panel.y2label.empty()) g << "set y2label " << Quote(panel.y2label) << " noenhanced\n";
    if (panel.y2range.set()) g << "set y2range " << RangeText(panel.y2range) << "\n";
  }
  std::vector<int> iy, iy2;
  for (const std::string& y : panel.y) iy.push_back(index(y));
  for (const std::string& y : panel.y2) iy2.push_back(index(y));
  auto hline_title = [](const HLine& h) {
    if (!h.label.empty()) return h.label;
    std::ostringstream s;
    s << "y = " << h.value;
    return s.str();
  };
  if (panel.kind == "lines") {
    g << "plot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << ix << ":" << iy[k]
        << " every ::1 with lines linewidth 2 title " << Quote(panel.y[k]);
    for (size_t k = 0; k < iy2.size(); ++k)
      g << ", " << data << " using " << ix << ":" << iy2[k]
        << " every ::1 axes x1y2 with steps linewidth 2 dashtype 3 title "
        << Quote(panel.y2[k] + " (right)");
    // Each horizontal line is a constant function: its own colour and dash, in the legend.
    for (size_t k = 0; k < panel.hlines.size(); ++k)
      g << ", " << panel.hlines[k].value << " with lines dashtype " << 2 + k % 3
        << " linewidth 2 linecolor rgb '" << kLineColours[k % 5] << "' title "
        << Quote(hline_title(panel.hlines[k]));
    g << "\n";
  } else if (panel.kind == "timeline") {
    // One horizontal bar per y column, drawn where its value is > 0.
    g << "set ytics (";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << Quote(panel.y[k]) << " " << k + 1;
    g << ") noenhanced\nset yrange [0.4:" << iy.size() + 0.6 << "]\nunset key\nplot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << ix << ":($" << iy[k] << " > 0 ? " << k + 1
        << " : NaN) every ::1 with lines linewidth 12";
    g << "\n";
  } else if (panel.kind == "columns") {
    // One bar per y column, its value in the first data row: a one-row table as bars.
    g << "set style fill solid 0.8 border -1\nset boxwidth 0.7\nunset key\nset xtics (";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << Quote(panel.y[k]) << " " << k + 1;
    g << ") rotate by 30 right noenhanced\nset xrange [0.4:" << iy.size() + 0.6 << "]\n"
      << (panel.yrange.set() || panel.logy ? "" : "set yrange [0:*]\n");
    HLineArrows(panel, g);
    g << "plot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using (" << k + 1 << "):" << iy[k]
        << " every ::1::1 with boxes linecolor " << k + 1;
    g << "\n";
  } else {  // bars
    g << "set style data histograms\nset style histogram cluster gap 1\n"
      << "set style fill solid 0.8 border -1\nset boxwidth 0.9\n"
      // Bars start at zero, so their lengths compare; the key sits outside the bars.
      << (panel.yrange.set() || panel.logy ? "" : "set yrange [0:*]\n")
      // Stacked panels keep their keys in the right margin, apart from each other.
      << (stacked ? "set key outside right top vertical noenhanced\n"
                  : "set key outside top center horizontal noenhanced\n")
      << "set key autotitle columnhead\nset xtics rotate by 30 right noenhanced\n";
    HLineArrows(panel, g);
    g << "plot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << iy[k]
        << (k || !bottom ? "" : ":xtic(" + std::to_string(ix) + ")") << " title "
        << Quote(panel.y[k]);
    g << "\n";
  }
  // What one panel set must not leak into the next.
  g << "unset title\nunset ylabel\nunset y2label\nunset logscale y\nunset y2tics\n"
    << "set ytics mirror\nset autoscale y\nset autoscale y2\nunset arrow\n"
    << "set style data lines\nset style fill empty\nset xtics norotate\n"
    << "set key inside right top noenhanced box opaque\n";
}

}  // namespace

std::vector<std::vector<std::string>> CsvRows(const std::string& path, size_t columns) {
  std::ifstream in(path);
  if (!in) throw Error("plot: cannot read CSV '" + path + "'");
  std::string line;
  std::getline(in, line);  // the header
  std::vector<std::vector<std::string>> rows;
  for (size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    rows.push_back(SplitCsvLine(line));
    // A ragged table would be drawn with its columns shifted: refused, naming the line.
    if (rows.back().size() != columns)
      throw Error("plot: CSV '" + path + "' line " + std::to_string(number) + " has " +
                  std::to_string(rows.back().size()) + " fields for the header's " +
                  std::to_string(columns) + " columns");
  }
  return rows;
}

namespace {

bool ParseNumber(const std::string& text, double* v) {
  if (text.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*v);
}

}  // namespace

GroupedCurves GroupCurves(const PlotSpec& spec) {
  if (spec.y.size() != 1 || !spec.y2.empty() || !spec.subplots.empty())
    throw Error("plot --group: give exactly one --y column, and no --y2 or --subplot");
  const std::vector<std::string> cols = CsvHeader(spec.csv);
  auto index = [&](const std::string& name, const char* what) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return i;
    std::string known;
    for (const std::string& c : cols) known += (known.empty() ? "" : ", ") + c;
    throw Error(std::string("plot ") + what + ": no column '" + name + "' in '" + spec.csv +
                "' (columns: " + known + ")");
  };
  const size_t ix = index(spec.x, "--x"), iy = index(spec.y[0], "--y"),
               ig = index(spec.group, "--group");
  std::map<std::string, std::vector<std::pair<double, double>>> groups;
  GroupedCurves out;
  for (const std::vector<std::string>& row : CsvRows(spec.csv, cols.size())) {
    double x = 0, y = 0;
    if (!ParseNumber(row[ix], &x) || !ParseNumber(row[iy], &y)) {
      ++out.left_out;
      continue;
    }
    groups[row[ig]].emplace_back(x, y);
  }
  if (groups.empty())
    throw Error("plot --group: no row of '" + spec.csv + "' has numbers in both '" + spec.x +
                "' and '" + spec.y[0] + "'");
  // Numeric group values in numeric order, else in text order.
  std::vector<std::string> names;
  for (const auto& [name, points] : groups) names.push_back(name);
  bool numeric = true;
  double ignored = 0;
  for (const std::string& n : names) numeric = numeric && ParseNumber(n, &ignored);
  if (numeric)
    std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
      return std::strtod(a.c_str(), nullptr) < std::strtod(b.c_str(), nullptr);
    });
  for (const std::string& n : names) {
    std::vector<std::pair<double, double>>& points = groups[n];
    std::sort(points.begin(), points.end());
    out.curves.emplace_back(n, points);
  }
  return out;
}

namespace {

// --group: one curve per value of the group column, from a data file of blocks (gnuplot's
// `index`), each sorted by x.
std::string GroupedScript(const PlotSpec& spec, const std::string& data) {
  const GroupedCurves grouped = GroupCurves(spec);
  std::ofstream out(data);
  for (const auto& [name, points] : grouped.curves) {
    for (const auto& [x, y] : points) out << FormatExact(x) << "," << FormatExact(y) << "\n";
    out << "\n\n";
  }
  if (!out) throw Error("plot --group: cannot write the grouped data '" + data + "'");
  std::ostringstream g;
  g << "set terminal pngcairo size " << spec.width << "," << spec.height
    << " enhanced font 'Sans,10'\n"
    << "set output " << QuotePath(TemporaryPlotPath(spec.file)) << "\n"
    << "set datafile separator ','\nset grid\nset key inside right top noenhanced box opaque\n";
  if (spec.logx) g << "set logscale x\n";
  if (spec.logy) g << "set logscale y\n";
  if (spec.xrange.set()) g << "set xrange " << RangeText(spec.xrange) << "\n";
  if (spec.yrange.set()) g << "set yrange " << RangeText(spec.yrange) << "\n";
  if (!spec.title.empty()) g << "set title " << Quote(spec.title) << " noenhanced\n";
  g << "set xlabel " << Quote(spec.xlabel.empty() ? spec.x : spec.xlabel) << " noenhanced\n"
    << "set ylabel " << Quote(spec.ylabel.empty() ? spec.y[0] : spec.ylabel) << " noenhanced\n";
  g << "plot ";
  for (size_t k = 0; k < grouped.curves.size(); ++k)
    g << (k ? ", " : "") << QuotePath(data) << " index " << k << " using 1:2 with "
      << (spec.markers ? "linespoints pointtype 7 pointsize 1.2" : "lines") << " linewidth 2"
      << " title " << Quote(spec.group + " = " + grouped.curves[k].first);
  for (size_t k = 0; k < spec.hlines.size(); ++k)
    g << ", " << spec.hlines[k].value << " with lines dashtype 2 linewidth 2 linecolor rgb '"
      << kLineColours[k % 5] << "' title "
      << Quote(spec.hlines[k].label.empty() ? "y = " + FormatExact(spec.hlines[k].value)
                                            : spec.hlines[k].label);
  g << "\nunset output\n";
  if (grouped.left_out > 0)
    std::fprintf(stderr, "clampsim plot: %zu rows without numbers in '%s' and '%s' left out\n",
                 grouped.left_out, spec.x.c_str(), spec.y[0].c_str());
  return g.str();
}

}  // namespace

std::string GnuplotScript(const PlotSpec& spec) {
  spec.Validate();
  const std::vector<std::string> cols = CsvHeader(spec.csv);
  const std::function<int(const std::string&)> index = [&](const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i) + 1;
    std::string known;
    for (const std::string& c : cols) known += (known.empty() ? "" : ", ") + c;
    throw Error("plot: no column '" + name + "' in '" + spec.csv + "' (columns: " + known + ")");
  };
  std::vector<PlotPanel> panels = spec.subplots;
  if (panels.empty()) panels.push_back(spec);
  // Column bars have no x column: one bar per y column.
  bool uses_x = false;
  for (const PlotPanel& p : panels) uses_x = uses_x || p.kind != "columns";
  const int ix = uses_x ? index(spec.x) : 0;

  std::ostringstream g;
  g << "set terminal pngcairo size " << spec.width << "," << spec.height
    << " enhanced font 'Sans,10'\n"
    << "set output " << QuotePath(TemporaryPlotPath(spec.file)) << "\n"
    << "set datafile separator ','\n"
    << "set grid\nset key inside right top noenhanced box opaque\n";
  if (spec.logx) g << "set logscale x\n";
  const std::string xlabel = Quote(spec.xlabel.empty() ? (uses_x ? spec.x : "") : spec.xlabel);
  if (panels.size() == 1) {
    if (!spec.title.empty()) panels.front().title = spec.title;
    g << "set xlabel " << xlabel << " noenhanced\n";
    WritePanel(spec, panels.front(), ix, index, false, true, g);
  } else {
    // Stacked panels on one x axis: fixed left and right margins so the axes line up, the
    // x labels only under the bottom panel, heights by weight.
    double total = 0;
    for (const PlotPanel& p : panels) total += p.weight;
    const double top = spec.title.empty() ? 0.97 : 0.92, bottom = 0.10;
    g << "set multiplot" << (spec.title.empty() ? "" : " title " + Quote(spec.title) + " noenhanced")
      << "\nset lmargin at screen 0.10\nset rmargin at screen 0.88\n";
    double y = top;
    for (size_t i = 0; i < panels.size(); ++i) {
      const double h = (top - bottom) * panels[i].weight / total;
      const bool last = i + 1 == panels.size();
      g << "set tmargin at screen " << y << "\nset bmargin at screen " << y - h + 0.01 << "\n";
      if (last) {
        g << "set format x\nset xlabel " << xlabel << " noenhanced\n";
      } else {
        g << "set format x ''\nunset xlabel\n";
      }
      WritePanel(spec, panels[i], ix, index, true, last, g);
      y -= h;
    }
    g << "unset multiplot\n";
  }
  g << "unset output\n";
  return g.str();
}

void Plot(const PlotSpec& spec) {
  spec.Validate();
  char data_name[] = "/tmp/clampsim_plot_data_XXXXXX";
  std::string data;
  if (!spec.group.empty()) {
    const int data_fd = mkstemp(data_name);
    if (data_fd < 0) throw Error("plot: cannot create a temporary data file");
    close(data_fd);
    data = data_name;
  }
  struct RemoveData {
    std::string path;
    ~RemoveData() {
      if (!path.empty()) std::remove(path.c_str());
    }
  } remove_data{data};
  const std::string text = spec.group.empty() ? GnuplotScript(spec) : GroupedScript(spec, data);
  if (spec.group.empty()) CsvRows(spec.csv, CsvHeader(spec.csv).size());  // not ragged
  if (!ProgramOnPath("gnuplot")) throw Error("plot: gnuplot not found: install Debian's gnuplot-nox");
  char script[] = "/tmp/clampsim_plot_XXXXXX";
  const int fd = mkstemp(script);
  if (fd < 0) throw Error("plot: cannot create a temporary gnuplot script");
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  const std::string tmp = TemporaryPlotPath(spec.file);
  std::string failure = written ? "" : "cannot write the gnuplot script " + std::string(script);
  if (failure.empty()) {
    // The script as a file argument, not through a shell: nothing in a name is parsed.
    ChildProcess gnuplot({"gnuplot", script}, false, "plot '" + spec.file + "'");
    failure = gnuplot.Wait();
  }
  std::remove(script);
  if (failure.empty() && !std::ifstream(tmp, std::ios::binary))
    failure = "gnuplot wrote no file";
  if (!failure.empty()) {
    std::remove(tmp.c_str());  // a partial image never takes the final name
    throw Error("plot: '" + spec.file + "' not written: " + failure);
  }
  CommitTemporary(tmp, spec.file, "plot");
}

}  // namespace clampsim::render
