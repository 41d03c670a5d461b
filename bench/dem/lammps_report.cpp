// Reads back LAMMPS runs of the strip written by `rheo simulate --lammps` (bottom-wall forces,
// gap, snapshots), measures it with the same code as our engine (velocity profile, shear band,
// solid fraction, I), and sets it beside our run of the identical strip (`rheo simulate --json`):
// tau/sigma and solid fraction per rate, the 5 % criterion, and mu(I) beside da Cruz et al. 2005.
// Given several (folder, json) pairs (one per seed), it also prints the mean over the seeds of
// each engine and applies the criterion to the means.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sim/measurement.hpp"

using namespace rheo::sim;

namespace {

// One rate of one seed, both engines.
struct RateRow {
  double rate = 0, ours_ratio = 0, lammps_ratio = 0, ours_phi = 0, lammps_phi = 0, ours_i = 0, lammps_i = 0;
};

struct LammpsPoint {
  double rate = 0, tau_Pa = 0, sigma_Pa = 0, ratio = 0, gap_m = 0, wall_velocity = 0;
  double solid_fraction = 0, inertial_number = 0, band_mm = 0;
};

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

// fix ave/time output: comment lines, then one "step value..." line per block; the mean of the
// blocks (all of equal length) is the mean over the recorded run.
std::vector<double> mean_row(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (did LAMMPS run to the end?)");
  std::string line;
  std::vector<double> sum;
  double rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::vector<double> values;
    double v;
    while (row >> v) values.push_back(v);
    if (sum.empty()) sum.assign(values.size(), 0.0);
    if (values.size() != sum.size()) continue;
    for (std::size_t k = 0; k < values.size(); ++k) sum[k] += values[k];
    rows += 1;
  }
  for (double& v : sum) v /= rows;
  return sum;
}

// Snapshots of `dump custom id x y vx vy radius` as Particles of the flowing grains.
template <typename Visit>
void each_snapshot(const std::string& path, Visit&& visit) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0) continue;
    std::size_t n = 0;
    in >> n;
    std::getline(in, line);
    while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
    }
    Particles p;
    for (std::size_t k = 0; k < n; ++k) {
      double id, x, y, vx, vy, r;
      in >> id >> x >> y >> vx >> vy >> r;
      const auto i = p.add(x, y, r, 1, 1, Role::flow);
      p.vx_m_s[i] = vx;
      p.vy_m_s[i] = vy;
    }
    visit(p);
  }
}

// da Cruz et al. (2005), PRE 72:021309, 2D disks, mu_p = 0.4: mu(I) = mu_min + b I with
// mu_min ~ 0.25 and b ~ 1.1, phi(I) = phi_max - a I with phi_max ~ 0.81, a ~ 0.31 (their Eqs.
// 19-20 and section V, as summarised in docs/reference/physics-catalogue.md B6; approximate).
double da_cruz_mu(double inertial_number) { return 0.25 + 1.1 * inertial_number; }
double da_cruz_phi(double inertial_number) { return 0.81 - 0.31 * inertial_number; }

void print_header() {
  std::cout << fmt::format(
      "{:>8} | {:>9} {:>9} {:>7} | {:>8} {:>8} {:>7} | {:>8} {:>8} {:>8} | {:>7} {:>7} {:>7} | {}\n", "rate",
      "ours t/s", "LAMMPS", "diff%", "ours phi", "LAMMPS", "diff%", "I ours", "I LAMMPS", "daCruz mu", "mu ours",
      "mu LMP", "daCruz", "within");
}

// Prints one row; true when tau/sigma and the solid fraction agree within the tolerance.
bool print_row(const RateRow& r, double tolerance, const std::string& extra = "") {
  const double dr = (r.ours_ratio - r.lammps_ratio) / r.lammps_ratio;
  const double dphi = (r.ours_phi - r.lammps_phi) / r.lammps_phi;
  const bool within = std::abs(dr) <= tolerance && std::abs(dphi) <= tolerance;
  std::cout << fmt::format(
      "{:>8.4g} | {:>9.4f} {:>9.4f} {:>+7.2f} | {:>8.4f} {:>8.4f} {:>+7.2f} | {:>8.4f} {:>8.4f} {:>8.4f} | "
      "{:>7.4f} {:>7.4f} {:>7.4f} | {}{}\n",
      r.rate, r.ours_ratio, r.lammps_ratio, 100 * dr, r.ours_phi, r.lammps_phi, 100 * dphi, r.ours_i, r.lammps_i,
      da_cruz_mu(r.ours_i), r.ours_ratio, r.lammps_ratio, da_cruz_mu(r.lammps_i), within ? "yes" : "NO", extra);
  return within;
}

// Measures the LAMMPS run in `folder` and pairs it with our run in `ours_path`, rate by rate.
std::vector<RateRow> compare_seed(const std::string& folder, const std::string& ours_path) {
  const auto meta = read_json(folder + "/strip.json");
  const auto ours = read_json(ours_path);
  const double length = meta["strip_length_m"], thickness = meta["thickness_m"], d = meta["diameter_mean_m"];
  const double bottom = meta["bottom_line_m"], wall_d = meta["wall_diameter_m"], rho = meta["density_kg_m3"];
  const auto rates = meta["rates"].get<std::vector<double>>();
  std::vector<double> wall_velocity(rates.size(), 0);
  {
    std::ifstream log(folder + "/log.lammps");
    std::string line;
    const std::regex pattern(R"(^rheo wall velocity (\d+) ([-+0-9.eE]+))");
    std::smatch m;
    while (std::getline(log, line))
      if (std::regex_search(line, m, pattern)) wall_velocity[std::stoul(m[1])] = std::stod(m[2]);
  }
  const auto& points = ours["points"];
  if (points.size() != rates.size()) throw std::runtime_error(ours_path + ": a different number of rates");
  std::vector<RateRow> rows;
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < rates.size(); ++k) {
    const auto row = mean_row(folder + "/result_rate_" + std::to_string(k) + ".txt");
    if (row.size() < 4) throw std::runtime_error("short result row for rate " + std::to_string(k));
    LammpsPoint l;
    l.rate = rates[k];
    l.tau_Pa = -row[1] / (length * thickness);
    l.sigma_Pa = -row[2] / (length * thickness);
    l.ratio = l.tau_Pa / l.sigma_Pa;
    l.gap_m = row[3];
    l.wall_velocity = wall_velocity[k] > 0 ? wall_velocity[k] : rates[k] * l.gap_m;
    const double lid = bottom + l.gap_m + wall_d;
    const int layers = std::max(1, static_cast<int>(std::floor((lid - bottom) / d)));
    VelocityProfile profile(bottom, d, layers);
    double phi = 0, snapshots = 0;
    each_snapshot(folder + "/dump_rate_" + std::to_string(k) + ".txt", [&](const Particles& p) {
      profile.add_snapshot(p);
      phi += solid_fraction(p, length, bottom + 3 * d, lid - 3 * d);
      snapshots += 1;
    });
    l.solid_fraction = snapshots > 0 ? phi / snapshots : 0;
    const ShearBand band = shear_band(profile.heights_m(), profile.velocities_m_s(), l.wall_velocity, d);
    l.band_mm = band.width_m * 1e3;
    l.inertial_number = band.bulk_shear_rate_per_s * d / std::sqrt(l.sigma_Pa / rho);
    const auto& o = points[k];
    RateRow r;
    r.rate = l.rate;
    r.ours_ratio = o["bottom_tau_Pa"].get<double>() / o["bottom_sigma_Pa"].get<double>();
    r.lammps_ratio = l.ratio;
    r.ours_phi = o["solid_fraction"];
    r.lammps_phi = l.solid_fraction;
    r.ours_i = o["inertial_number"];
    r.lammps_i = l.inertial_number;
    rows.push_back(r);
    out.push_back({{"gamma_dot_per_s", l.rate},
                   {"ours_ratio", r.ours_ratio},
                   {"lammps_ratio", l.ratio},
                   {"ours_solid_fraction", r.ours_phi},
                   {"lammps_solid_fraction", l.solid_fraction},
                   {"ours_inertial_number", r.ours_i},
                   {"lammps_inertial_number", l.inertial_number},
                   {"da_cruz_mu_at_ours_I", da_cruz_mu(r.ours_i)},
                   {"da_cruz_phi_at_ours_I", da_cruz_phi(r.ours_i)},
                   {"lammps_band_width_mm", l.band_mm},
                   {"lammps_sigma_Pa", l.sigma_Pa}});
  }
  std::ofstream(folder + "/comparison.json") << out.dump(2) << "\n";
  return rows;
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0;
  for (const double x : v) mean += x / static_cast<double>(v.size());
  double ss = 0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"LAMMPS beside rheo on the identical strip"};
  std::vector<std::string> runs;
  double tolerance = 0.05;
  app.add_option("RUNS", runs,
                 "LAMMPS_FOLDER OURS_JSON, repeated once per seed: the folder written by rheo simulate --lammps "
                 "(after lmp -in in.shear) and rheo simulate --json of the same configuration")
      ->required();
  app.add_option("--tolerance", tolerance, "relative agreement asked for tau/sigma and the solid fraction");
  CLI11_PARSE(app, argc, argv);
  try {
    if (runs.size() % 2 != 0) throw std::runtime_error("expected pairs of LAMMPS_FOLDER OURS_JSON");
    std::vector<std::vector<RateRow>> seeds;
    bool all_within = true;
    for (std::size_t s = 0; s < runs.size(); s += 2) {
      if (runs.size() > 2) std::cout << runs[s] << ":\n";
      seeds.push_back(compare_seed(runs[s], runs[s + 1]));
      print_header();
      for (const auto& r : seeds.back()) all_within = print_row(r, tolerance) && all_within;
      if (seeds.back().size() != seeds.front().size()) throw std::runtime_error("the seeds have different rates");
    }
    if (seeds.size() > 1) {
      // The criterion on the means over the seeds; each engine's seed-to-seed sd of tau/sigma beside.
      std::cout << "mean over " << seeds.size() << " seeds (sd of tau/sigma over the seeds: ours, LAMMPS):\n";
      print_header();
      all_within = true;
      const auto count = static_cast<double>(seeds.size());
      for (std::size_t k = 0; k < seeds.front().size(); ++k) {
        RateRow mean;
        std::vector<double> ours_ratio, lammps_ratio;
        for (const auto& seed : seeds) {
          const RateRow& r = seed[k];
          mean.rate = r.rate;
          mean.ours_ratio += r.ours_ratio / count;
          mean.lammps_ratio += r.lammps_ratio / count;
          mean.ours_phi += r.ours_phi / count;
          mean.lammps_phi += r.lammps_phi / count;
          mean.ours_i += r.ours_i / count;
          mean.lammps_i += r.lammps_i / count;
          ours_ratio.push_back(r.ours_ratio);
          lammps_ratio.push_back(r.lammps_ratio);
        }
        all_within = print_row(mean, tolerance,
                               fmt::format(" (sd {:.4f}, {:.4f})", sample_sd(ours_ratio), sample_sd(lammps_ratio))) &&
                     all_within;
      }
    }
    std::cout << (all_within ? "every rate within " : "NOT every rate within ") << tolerance * 100
              << " % (tau/sigma on the bottom wall, bulk solid fraction" << (seeds.size() > 1 ? ", seed means" : "")
              << ")\n";
    return all_within ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "dem_lammps_report: error: " << e.what() << "\n";
    return 1;
  }
}
