#pragma once
// Figures drawn by gnuplot (Debian gnuplot-nox): a figure of one or more panels of x-y series
// with optional error bars, written as PNG (pngcairo) and SVG side by side.
#include <filesystem>
#include <string>
#include <vector>

namespace rheo::report {

struct Series {
  std::string title;
  std::vector<double> x, y;
  std::vector<double> y_error;        // empty: no error bars
  std::string style = "linespoints";  // "linespoints", "lines", "points"
};

struct Panel {
  std::string title;
  std::string x_label, y_label;
  bool log_x = false;
  std::vector<Series> series;
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;  // laid out in one row
  int panel_width_px = 520;
  int height_px = 440;
};

struct FigureFiles {
  std::filesystem::path png, svg;
};

// `stem` is the path without extension (an extension given is replaced). Throws
// std::runtime_error with gnuplot's own message when it fails or is not installed.
FigureFiles draw_figure(const Figure& figure, const std::filesystem::path& stem);

// The gnuplot script for a figure, for one terminal ("pngcairo" or "svg") and output file.
std::string gnuplot_script(const Figure& figure, const std::string& terminal, const std::filesystem::path& output);

}  // namespace rheo::report
