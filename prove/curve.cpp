#include "prove/curve.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.hpp"

namespace rheo::prove {
namespace {

// Linear in log γ̇ between the neighbouring points, flat beyond the ends.
template <class Get>
double interpolate(const std::vector<CurvePoint>& points, double gamma_dot, Get get) {
  if (points.size() == 1 || gamma_dot <= points.front().gamma_dot_per_s) return get(points.front());
  if (gamma_dot >= points.back().gamma_dot_per_s) return get(points.back());
  const auto hi = std::lower_bound(points.begin(), points.end(), gamma_dot,
                                   [](const CurvePoint& p, double g) { return p.gamma_dot_per_s < g; });
  const auto lo = hi - 1;
  const double w = (std::log(gamma_dot) - std::log(lo->gamma_dot_per_s)) /
                   (std::log(hi->gamma_dot_per_s) - std::log(lo->gamma_dot_per_s));
  return get(*lo) + w * (get(*hi) - get(*lo));
}

double number(const nlohmann::json& p, const char* name, const std::string& source, std::size_t k) {
  if (!p.contains(name) || !p[name].is_number() || !std::isfinite(p[name].get<double>()))
    throw InputError(InputLocation{source, 0, "points[" + std::to_string(k) + "]." + name}, "expected a finite number");
  return p[name].get<double>();
}

}  // namespace

double BedCurve::ratio_at(double gamma_dot_per_s) const {
  return interpolate(points, gamma_dot_per_s, [](const CurvePoint& p) { return p.ratio; });
}

double BedCurve::solid_fraction_at(double gamma_dot_per_s) const {
  if (points.front().solid_fraction <= 0) return 1;
  return interpolate(points, gamma_dot_per_s, [](const CurvePoint& p) { return p.solid_fraction; });
}

BedCurve bed_curve_from_json(const nlohmann::json& j, const std::string& source) {
  const nlohmann::json* array = nullptr;
  if (j.is_array())
    array = &j;
  else if (j.is_object() && j.contains("points") && j["points"].is_array())
    array = &j["points"];
  if (!array || array->empty())
    throw InputError(InputLocation{source, 0, "points"}, "expected a non-empty array of points or an object with one");
  BedCurve curve;
  curve.source = source;
  std::vector<double> sigmas;
  bool all_have_phi = true;
  for (std::size_t k = 0; k < array->size(); ++k) {
    const auto& p = (*array)[k];
    CurvePoint c{number(p, "gamma_dot_per_s", source, k), number(p, "ratio", source, k), 0};
    if (!(c.gamma_dot_per_s > 0))
      throw InputError(InputLocation{source, 0, "points[" + std::to_string(k) + "].gamma_dot_per_s"},
                       "expected a positive shear rate");
    if (p.contains("solid_fraction") && p["solid_fraction"].is_number())
      c.solid_fraction = p["solid_fraction"].get<double>();
    else
      all_have_phi = false;
    if (p.contains("sigma_Pa") && p["sigma_Pa"].is_number()) sigmas.push_back(p["sigma_Pa"].get<double>());
    curve.points.push_back(c);
  }
  if (!all_have_phi)
    for (auto& p : curve.points) p.solid_fraction = 0;
  std::sort(curve.points.begin(), curve.points.end(),
            [](const CurvePoint& a, const CurvePoint& b) { return a.gamma_dot_per_s < b.gamma_dot_per_s; });
  if (!sigmas.empty()) {
    std::sort(sigmas.begin(), sigmas.end());
    curve.sigma_Pa = sigmas[sigmas.size() / 2];
  } else if (j.is_object() && j.contains("parameters") && j["parameters"].contains("cell") &&
             j["parameters"]["cell"].contains("normal-stress-Pa")) {
    curve.sigma_Pa = j["parameters"]["cell"]["normal-stress-Pa"].get<double>();
  } else if (j.is_object() && j.contains("sigma_Pa") && j["sigma_Pa"].is_number()) {
    curve.sigma_Pa = j["sigma_Pa"].get<double>();
  }
  if (!(curve.sigma_Pa > 0))
    throw InputError(
        InputLocation{source, 0, "sigma_Pa"},
        "the curve names no positive normal stress (points' sigma_Pa, parameters.cell.normal-stress-Pa or sigma_Pa)");
  return curve;
}

BedCurve read_bed_curve(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(InputLocation{file.string(), 0, ""}, "cannot open the curve file");
  try {
    return bed_curve_from_json(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(InputLocation{file.string(), 0, ""}, std::string("not JSON: ") + e.what());
  }
}

}  // namespace rheo::prove
