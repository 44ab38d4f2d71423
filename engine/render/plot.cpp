#include "render/plot.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace clampsim::render {
namespace {

// gnuplot single-quoted string: '' stands for a quote.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

}  // namespace

void PlotSpec::Validate() const {
  if (csv.empty()) throw Error("plot: csv must name a CSV file");
  if (file.empty()) throw Error("plot: file must name the output PNG");
  if (y.empty()) throw Error("plot: y must list at least one column");
  if (kind != "lines" && kind != "timeline" && kind != "bars")
    throw Error("plot: kind = '" + kind + "': expected 'lines', 'timeline' or 'bars'");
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

void Plot(const PlotSpec& spec) {
  spec.Validate();
  if (!HaveGnuplot()) throw Error("plot: gnuplot not found: install Debian's gnuplot-nox");
  const std::vector<std::string> cols = CsvHeader(spec.csv);
  auto index = [&](const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i) + 1;
    throw Error("plot: no column '" + name + "' in '" + spec.csv + "'");
  };
  const int ix = index(spec.x);
  std::vector<int> iy;
  for (const std::string& y : spec.y) iy.push_back(index(y));

  std::ostringstream g;
  g << "set terminal pngcairo size " << spec.width << "," << spec.height
    << " enhanced font 'Sans,10'\n"
    << "set output " << Quote(spec.file) << "\n"
    << "set datafile separator ','\n"
    << "set grid\nset key inside right top noenhanced box opaque\n";
  if (!spec.title.empty()) g << "set title " << Quote(spec.title) << " noenhanced\n";
  g << "set xlabel " << Quote(spec.xlabel.empty() ? spec.x : spec.xlabel) << " noenhanced\n";
  if (!spec.ylabel.empty()) g << "set ylabel " << Quote(spec.ylabel) << " noenhanced\n";
  for (double h : spec.hlines)
    g << "set arrow from graph 0, first " << h << " to graph 1, first " << h
      << " nohead dashtype 2 linewidth 2 linecolor rgb '#c00000'\n";
  const std::string data = Quote(spec.csv);
  if (spec.kind == "lines") {
    g << "plot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << ix << ":" << iy[k]
        << " every ::1 with lines linewidth 2 title " << Quote(spec.y[k]);
    g << "\n";
  } else if (spec.kind == "timeline") {
    // One horizontal bar per y column, drawn where its value is > 0.
    g << "set ytics (";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << Quote(spec.y[k]) << " " << k + 1;
    g << ")\nset yrange [0.4:" << iy.size() + 0.6 << "]\nunset key\nplot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << ix << ":($" << iy[k] << " > 0 ? " << k + 1
        << " : NaN) every ::1 with lines linewidth 12";
    g << "\n";
  } else {  // bars
    g << "set style data histograms\nset style histogram cluster gap 1\n"
      << "set style fill solid 0.8 border -1\nset boxwidth 0.9\n"
      // Bars start at zero, so their lengths compare; the key sits outside the bars.
      << "set yrange [0:*]\nset key outside top center horizontal\n"
      << "set key autotitle columnhead\nplot ";
    for (size_t k = 0; k < iy.size(); ++k)
      g << (k ? ", " : "") << data << " using " << iy[k] << (k ? "" : ":xtic(" + std::to_string(ix) + ")")
        << " title " << Quote(spec.y[k]);
    g << "\n";
  }

  char script[] = "/tmp/clampsim_plot_XXXXXX";
  const int fd = mkstemp(script);
  if (fd < 0) throw Error("plot: cannot create a temporary gnuplot script");
  close(fd);
  {
    std::ofstream out(script);
    out << g.str();
  }
  const std::string cmd = std::string("gnuplot ") + script + " 2>" + script + ".err";
  const int rc = std::system(cmd.c_str());
  std::string err;
  {
    std::ifstream in(std::string(script) + ".err");
    std::getline(in, err, '\0');
  }
  std::remove(script);
  std::remove((std::string(script) + ".err").c_str());
  if (rc != 0) throw Error("plot: gnuplot failed writing '" + spec.file + "': " + err);
  std::ifstream check(spec.file, std::ios::binary);
  if (!check) throw Error("plot: gnuplot wrote no file '" + spec.file + "'");
}

}  // namespace clampsim::render
