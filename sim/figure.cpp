#include "sim/figure.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace rheo::sim {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char ch : s) {
    if (ch == '\'')
      out += "''";
    else
      out += ch;
  }
  return out + "'";
}

// Writes `data` (gnuplot's inline datablocks) and `body` once per terminal and runs gnuplot.
std::vector<std::string> render(const std::string& path, const std::string& data, const std::string& body) {
  fs::path stem(path);
  stem.replace_extension();
  const std::vector<std::pair<std::string, std::string>> outputs = {
      {stem.string() + ".png", "set terminal pngcairo size 900,600 enhanced font 'Sans,11'"},
      {stem.string() + ".svg", "set terminal svg size 900,600 enhanced font 'Sans,11'"}};
  std::ostringstream script;
  script << data;
  for (const auto& [file, terminal] : outputs)
    script << terminal << "\nset output " << quoted(file) << "\n" << body << "\nunset output\n";
  const fs::path script_path = stem.string() + ".gp";
  {
    std::ofstream out(script_path);
    if (!out) throw std::runtime_error("cannot write the gnuplot script " + script_path.string());
    out << script.str();
  }
  const std::string command = "gnuplot " + quoted(script_path.string()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot start gnuplot");
  std::string messages;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) messages += buffer;
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("gnuplot failed on " + script_path.string() + ": " + messages);
  return {outputs[0].first, outputs[1].first, script_path.string()};
}

}  // namespace

std::vector<std::string> plot_simulated_curve(const std::string& path, const std::vector<RatePoint>& points,
                                              const std::string& title) {
  std::ostringstream data;
  data << "$sim << EOD\n";
  // Column 4: the point's blocked SE of tau/sigma (0 when unknown), drawn as error bars.
  for (const auto& p : points)
    data << p.gamma_dot_per_s << " " << p.ratio << " " << p.solid_fraction << " "
         << (std::isfinite(p.ratio_se) ? p.ratio_se : 0.0) << "\n";
  data << "EOD\n";
  std::ostringstream body;
  body << "set title " << quoted(title) << "\nset logscale x\nset xlabel 'shear rate {/Symbol g}'' (1/s)'\n"
       << "set ylabel '{/Symbol t}/{/Symbol s}'\nset y2label 'solid fraction'\nset ytics nomirror\nset y2tics\n"
       << "set key bottom right\nset grid\n"
       << "plot $sim using 1:2:4 with yerrorlines pt 7 lw 2 title 'DEM {/Symbol t}/{/Symbol s} ± SE', "
       << "$sim using 1:3 axes x1y2 with linespoints pt 6 dt 2 title 'DEM solid fraction'";
  return render(path, data.str(), body.str());
}

std::vector<std::string> plot_comparison(const std::string& path, const std::vector<MeasuredPoint>& measured,
                                         const std::vector<SimulatedPoint>& simulated, const Comparison& comparison) {
  std::map<std::string, std::vector<const MeasuredPoint*>> groups;
  for (const auto& m : measured) {
    char label[160];
    std::snprintf(label, sizeof label, "%s %.1f %% moisture", m.material.empty() ? "measured" : m.material.c_str(),
                  m.moisture_pct);
    groups[label].push_back(&m);
  }
  std::ostringstream data;
  int index = 0;
  for (const auto& [label, points] : groups) {
    data << "$m" << index++ << " << EOD\n";
    for (const auto* m : points) data << m->gamma_dot_per_s << " " << m->ratio << " " << m->ratio_sd << "\n";
    data << "EOD\n";
  }
  data << "$sim << EOD\n";
  for (const auto& s : simulated)
    data << s.gamma_dot_per_s << " " << s.ratio << " " << s.ratio_se.value_or(0.0) << "\n";
  data << "EOD\n";
  char title[200];
  std::snprintf(title, sizeof title, "measured vs DEM: R^2 = %.3f, RMSE = %.4f (%zu points)", comparison.r_squared,
                comparison.rmse, comparison.points.size());
  std::ostringstream body;
  body << "set title " << quoted(title) << "\nset logscale x\nset xlabel 'shear rate {/Symbol g}'' (1/s)'\n"
       << "set ylabel '{/Symbol t}/{/Symbol s}'\nset key bottom right\nset grid\nplot ";
  index = 0;
  for (const auto& [label, points] : groups) {
    body << "$m" << index << " using 1:2:3 with yerrorbars pt " << 5 + 2 * index << " title " << quoted(label) << ", ";
    ++index;
  }
  body << "$sim using 1:2:3 with yerrorlines lw 2 pt 7 title 'DEM (bars: SE where recorded)'";
  return render(path, data.str(), body.str());
}

}  // namespace rheo::sim
