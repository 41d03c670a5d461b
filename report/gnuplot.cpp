#include "report/gnuplot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rheo::report {
namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string gnuplot_script(const Figure& figure, const std::string& terminal, const std::filesystem::path& output) {
  std::ostringstream s;
  const int width = figure.panel_width_px * static_cast<int>(std::max<std::size_t>(1, figure.panels.size()));
  s << fmt::format("set terminal {} size {},{} {}\n", terminal, width, figure.height_px,
                   terminal == "svg" ? "dynamic enhanced font 'Sans,11'" : "enhanced font 'Sans,10'");
  s << "set output " << quoted(output.string()) << "\nset encoding utf8\n";
  // Data first, as named blocks, so the plot commands stay readable.
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    for (std::size_t k = 0; k < figure.panels[p].series.size(); ++k) {
      const Series& ser = figure.panels[p].series[k];
      s << fmt::format("$p{}s{} << EOD\n", p, k);
      for (std::size_t i = 0; i < ser.x.size(); ++i) {
        if (!std::isfinite(ser.x[i]) || !std::isfinite(ser.y[i])) continue;
        s << fmt::format("{} {}", ser.x[i], ser.y[i]);
        if (!ser.y_error.empty()) s << fmt::format(" {}", std::isfinite(ser.y_error[i]) ? ser.y_error[i] : 0.0);
        s << "\n";
      }
      s << "EOD\n";
    }
  }
  s << "set grid lc rgb '#dddddd'\nset key top left box opaque\nset border lw 1.2\nset pointsize 1.1\n";
  s << fmt::format("set multiplot layout 1,{} title {}\n", std::max<std::size_t>(1, figure.panels.size()),
                   quoted(figure.title));
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    s << "set title " << quoted(panel.title) << "\nset xlabel " << quoted(panel.x_label) << "\nset ylabel "
      << quoted(panel.y_label) << "\n";
    s << (panel.log_x ? "set logscale x\n" : "unset logscale x\n");
    if (panel.series.empty()) {
      s << "set label 1 'no data' at graph 0.5,0.5 center\nplot NaN notitle\nunset label 1\n";
      continue;
    }
    s << "plot ";
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& ser = panel.series[k];
      const std::string style =
          ser.y_error.empty() ? ser.style : (ser.style == "points" ? "yerrorbars" : "yerrorlines");
      s << fmt::format("{}$p{}s{} using 1:2{} with {} lw 1.5 lc {} pt {} title {}", k ? ", \\\n     " : "", p, k,
                       ser.y_error.empty() ? "" : ":3", style, k + 1, 5 + 2 * static_cast<int>(k % 4),
                       quoted(ser.title));
    }
    s << "\n";
  }
  s << "unset multiplot\nset output\n";
  return s.str();
}

FigureFiles draw_figure(const Figure& figure, const std::filesystem::path& stem_in) {
  std::filesystem::path stem = stem_in;
  stem.replace_extension();
  if (stem.has_parent_path()) std::filesystem::create_directories(stem.parent_path());
  FigureFiles files{std::filesystem::path(stem.string() + ".png"), std::filesystem::path(stem.string() + ".svg")};
  const char* env = std::getenv("RHEO_GNUPLOT");
  const std::string gnuplot = env && *env ? env : "gnuplot";
  for (const auto& [terminal, output] : {std::pair<std::string, std::filesystem::path>{"pngcairo", files.png},
                                         std::pair<std::string, std::filesystem::path>{"svg", files.svg}}) {
    const auto script_path = std::filesystem::path(output.string() + ".gp");
    const auto error_path = std::filesystem::path(output.string() + ".log");
    {
      std::ofstream script(script_path);
      script << gnuplot_script(figure, terminal, output);
      if (!script) throw std::runtime_error("cannot write " + script_path.string());
    }
    const std::string command =
        fmt::format("{} {} > {} 2>&1", gnuplot, quoted(script_path.string()), quoted(error_path.string()));
    const int status = std::system(command.c_str());
    const std::string messages = read_all(error_path);
    if (status != 0 || !std::filesystem::exists(output) || std::filesystem::file_size(output) == 0) {
      throw std::runtime_error(fmt::format("gnuplot failed drawing {} (exit status {}; is gnuplot-nox installed?): {}",
                                           output.string(), WIFEXITED(status) ? WEXITSTATUS(status) : -1, messages));
    }
    std::filesystem::remove(script_path);
    std::filesystem::remove(error_path);
  }
  return files;
}

}  // namespace rheo::report
