#include "emulator/emulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rheo::emulator {

const std::vector<std::string>& candidate_parameters() {
  static const std::vector<std::string> names = {"mu", "mu-rol", "damping", "normal-stress-Pa"};
  return names;
}

namespace {

GaussianProcess make_process(const std::vector<std::vector<double>>& scaled, const std::vector<double>& y,
                             const std::vector<double>& se) {
  const auto n = static_cast<Eigen::Index>(scaled.size());
  const auto d = static_cast<Eigen::Index>(scaled.empty() ? 0 : scaled.front().size());
  Eigen::MatrixXd x(n, d);
  Eigen::VectorXd yv(n), var(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < d; ++k) x(i, k) = scaled[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
    yv[i] = y[static_cast<std::size_t>(i)];
    var[i] = se[static_cast<std::size_t>(i)] * se[static_cast<std::size_t>(i)];
  }
  return GaussianProcess(std::move(x), std::move(yv), std::move(var));
}

nlohmann::json hyper_json(const GaussianProcess& gp) {
  const auto& h = gp.hyperparameters();
  return {{"kernel", "matern52-ard"},
          {"signal_variance", h.signal_variance},
          {"length_scales", h.length_scales},
          {"nugget", h.nugget},
          {"nugget_sd", gp.nugget_sd()}};
}

double number(const nlohmann::json& j, const char* key, const std::string& where, const std::string& source) {
  if (!j.contains(key) || !j[key].is_number())
    throw std::runtime_error(fmt::format("{}: {}.{}: expected a number", source, where, key));
  return j[key].get<double>();
}

}  // namespace

std::vector<double> Emulator::raw_inputs(const TrainingPoint& p) const {
  std::vector<double> raw;
  for (const auto& in : inputs_) raw.push_back(p.inputs.at(in.name));
  return raw;
}

Emulator Emulator::train(const std::vector<TrainingPoint>& points, const std::vector<std::string>& free,
                         const std::map<std::string, double>& fixed, const FitOptions& options) {
  if (points.size() < 4)
    throw std::runtime_error(fmt::format("emulator: {} training points, expected at least 4", points.size()));
  Emulator e;
  e.free_ = free;
  e.fixed_ = fixed;
  e.training_ = points;
  std::vector<std::string> names = free;
  names.push_back(log_inertial_number);
  for (const auto& name : names) {
    InputRange r{name, 1e300, -1e300};
    for (const auto& p : points) {
      const auto it = p.inputs.find(name);
      if (it == p.inputs.end()) throw std::runtime_error("emulator: a training point lacks the input " + name);
      r.low = std::min(r.low, it->second);
      r.high = std::max(r.high, it->second);
    }
    e.inputs_.push_back(r);
  }
  std::vector<std::vector<double>> scaled;
  std::vector<double> ratio, ratio_se, phi, phi_se;
  for (const auto& p : points) {
    const auto raw = e.raw_inputs(p);
    std::vector<double> s(raw.size());
    e.scale(raw.data(), s.data());
    scaled.push_back(s);
    ratio.push_back(p.ratio);
    ratio_se.push_back(p.ratio_se);
    phi.push_back(p.solid_fraction);
    phi_se.push_back(p.solid_fraction_se);
  }
  e.ratio_ = make_process(scaled, ratio, ratio_se);
  e.ratio_.fit(options);
  e.solid_fraction_ = make_process(scaled, phi, phi_se);
  e.solid_fraction_.fit(options);
  return e;
}

void Emulator::scale(const double* raw, double* scaled) const {
  for (std::size_t k = 0; k < inputs_.size(); ++k) scaled[k] = inputs_[k].scale(raw[k]);
}

std::optional<std::size_t> Emulator::input_index(const std::string& name) const {
  for (std::size_t k = 0; k < inputs_.size(); ++k)
    if (inputs_[k].name == name) return k;
  return std::nullopt;
}

double Emulator::predict_ratio_mean(const double* raw) const {
  double s[16];
  scale(raw, s);
  return ratio_.predict_mean(s);
}

Prediction Emulator::predict_ratio(const double* raw) const {
  double s[16];
  scale(raw, s);
  return ratio_.predict(s);
}

Prediction Emulator::predict_solid_fraction(const double* raw) const {
  double s[16];
  scale(raw, s);
  return solid_fraction_.predict(s);
}

EmulatorPrediction Emulator::predict(const std::vector<double>& raw) const {
  if (raw.size() != inputs_.size())
    throw std::invalid_argument(fmt::format("emulator: {} inputs given, {} expected", raw.size(), inputs_.size()));
  return {predict_ratio(raw.data()), predict_solid_fraction(raw.data())};
}

nlohmann::json Emulator::to_json() const {
  nlohmann::json j;
  j["format"] = "rheo-emulator/1";
  j["kind"] = "gaussian-process";
  j["outputs"] = {"ratio", "solid_fraction"};
  j["provenance"] = provenance;
  j["free_parameters"] = free_;
  j["fixed_parameters"] = fixed_;
  j["particle_d_mm"] = particle_d_mm;
  j["particle_density_kg_m3"] = particle_density_kg_m3;
  j["normal_stress_Pa"] = normal_stress_Pa;
  j["inputs"] = nlohmann::json::array();
  for (const auto& in : inputs_) j["inputs"].push_back({{"name", in.name}, {"low", in.low}, {"high", in.high}});
  j["ratio"] = hyper_json(ratio_);
  j["solid_fraction"] = hyper_json(solid_fraction_);
  // The training points, as columns: the processes are conditioned on them again when read.
  nlohmann::json t;
  for (const auto& in : inputs_) {
    std::vector<double> col;
    for (const auto& p : training_) col.push_back(p.inputs.at(in.name));
    t[in.name] = col;
  }
  auto column = [&](auto field) {
    std::vector<double> col;
    for (const auto& p : training_) col.push_back(field(p));
    return col;
  };
  t["ratio"] = column([](const TrainingPoint& p) { return p.ratio; });
  t["ratio_se"] = column([](const TrainingPoint& p) { return p.ratio_se; });
  t["solid_fraction"] = column([](const TrainingPoint& p) { return p.solid_fraction; });
  t["solid_fraction_se"] = column([](const TrainingPoint& p) { return p.solid_fraction_se; });
  std::vector<std::int64_t> runs;
  std::vector<std::uint64_t> seeds;
  for (const auto& p : training_) {
    runs.push_back(p.run);
    seeds.push_back(p.seed);
  }
  t["run"] = runs;
  t["seed"] = seeds;
  j["training"] = t;
  return j;
}

Emulator Emulator::from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != "rheo-emulator/1")
    throw std::runtime_error(
        fmt::format("{}: not an emulator (expected \"format\": \"rheo-emulator/1\", from rheo "
                    "emulator build)",
                    source));
  Emulator e;
  e.provenance = j.value("provenance", nlohmann::json::object());
  e.free_ = j.at("free_parameters").get<std::vector<std::string>>();
  e.fixed_ = j.value("fixed_parameters", std::map<std::string, double>{});
  e.particle_d_mm = number(j, "particle_d_mm", "", source);
  e.particle_density_kg_m3 = number(j, "particle_density_kg_m3", "", source);
  e.normal_stress_Pa = j.value("normal_stress_Pa", 0.0);
  for (const auto& in : j.at("inputs"))
    e.inputs_.push_back(
        {in.at("name").get<std::string>(), number(in, "low", "inputs", source), number(in, "high", "inputs", source)});
  const auto& t = j.at("training");
  const std::size_t n = t.at("ratio").size();
  auto column = [&](const std::string& name) {
    if (!t.contains(name) || !t[name].is_array() || t[name].size() != n)
      throw std::runtime_error(fmt::format("{}: training.{}: expected an array of {} numbers", source, name, n));
    return t[name].get<std::vector<double>>();
  };
  std::vector<std::vector<double>> raw_columns;
  for (const auto& in : e.inputs_) raw_columns.push_back(column(in.name));
  const auto ratio = column("ratio"), ratio_se = column("ratio_se"), phi = column("solid_fraction"),
             phi_se = column("solid_fraction_se");
  const auto runs = t.value("run", std::vector<std::int64_t>(n, 0));
  const auto seeds = t.value("seed", std::vector<std::uint64_t>(n, 0));
  std::vector<std::vector<double>> scaled;
  for (std::size_t i = 0; i < n; ++i) {
    TrainingPoint p;
    std::vector<double> raw;
    for (std::size_t k = 0; k < e.inputs_.size(); ++k) {
      p.inputs[e.inputs_[k].name] = raw_columns[k][i];
      raw.push_back(raw_columns[k][i]);
    }
    p.ratio = ratio[i];
    p.ratio_se = ratio_se[i];
    p.solid_fraction = phi[i];
    p.solid_fraction_se = phi_se[i];
    p.run = i < runs.size() ? runs[i] : 0;
    p.seed = i < seeds.size() ? seeds[i] : 0;
    e.training_.push_back(p);
    std::vector<double> s(raw.size());
    e.scale(raw.data(), s.data());
    scaled.push_back(s);
  }
  auto hyper = [&](const char* key) {
    const auto& h = j.at(key);
    Hyperparameters out;
    out.signal_variance = number(h, "signal_variance", key, source);
    out.length_scales = h.at("length_scales").get<std::vector<double>>();
    out.nugget = number(h, "nugget", key, source);
    return out;
  };
  e.ratio_ = make_process(scaled, ratio, ratio_se);
  e.ratio_.set_hyperparameters(hyper("ratio"));
  e.solid_fraction_ = make_process(scaled, phi, phi_se);
  e.solid_fraction_.set_hyperparameters(hyper("solid_fraction"));
  return e;
}

}  // namespace rheo::emulator
