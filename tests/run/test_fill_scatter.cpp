// The simulated bed's scatter from fill to fill (plant::FillScatter, plant/rig_plant.hpp): the
// draws have the stated SDs over many seeds, τ/σ_n scatters as the model predicts through μ(I),
// a seed reproduces its fills, and the plant answers with the bed of the latest fill.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <vector>

#include "plant/bed_model.hpp"
#include "plant/rig_plant.hpp"
#include "profile/rig_profile.hpp"

using namespace rheo;

namespace {

struct MeanSd {
  double mean = 0, sd = 0;
};

MeanSd mean_sd(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

profile::RigProfile rig_profile() {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
}

constexpr int seeds = 500, fills_per_seed = 4;  // 2000 fills: the SD of an SD is 1.6 % of it

}  // namespace

TEST_CASE("plant: fill-to-fill scatter of packing, mu_s and bed height has the stated SDs over many seeds", "[plant]") {
  const plant::PowderModel nominal;  // 14 % moisture
  const plant::FillScatter scatter;
  REQUIRE(scatter.packing_sd == 0.015);
  REQUIRE(scatter.height_sd_mm == 0.03);
  std::vector<double> packing, mu_s, height;
  for (int seed = 1; seed <= seeds; ++seed)
    for (int k = 1; k <= fills_per_seed; ++k) {
      const auto f = plant::draw_fill(nominal, scatter, static_cast<std::uint64_t>(seed), k);
      packing.push_back(f.packing_deviation);
      mu_s.push_back(plant::static_friction(f.powder));
      height.push_back(f.powder.bed_height_mm);
    }
  const double se = 1.0 / std::sqrt(2.0 * static_cast<double>(packing.size()));  // relative SE of an SD
  const auto p = mean_sd(packing);
  CHECK(p.sd == Approx(0.015).epsilon(4 * se));
  CHECK(p.mean == Approx(0).margin(4 * 0.015 / std::sqrt(static_cast<double>(packing.size()))));
  const double mu_s0 = plant::static_friction(nominal);
  CHECK(mu_s0 == Approx(0.588));
  const auto m = mean_sd(mu_s);
  CHECK(m.sd == Approx(mu_s0 * 0.015).epsilon(4 * se));  // 0.0088: friction follows packing 1:1
  CHECK(m.mean == Approx(mu_s0).margin(0.001));
  const auto h = mean_sd(height);
  CHECK(h.sd == Approx(0.03).epsilon(4 * se));
  CHECK(h.mean == Approx(3.0).margin(0.003));
}

TEST_CASE("plant: tau/sigma_n scatters between fills by 1-3 % at low speed, as mu(I) predicts from the stated SDs",
          "[plant]") {
  const auto rig = rig_profile();
  const plant::PowderModel nominal;
  const plant::FillScatter scatter;
  const plant::SealFriction seal;
  for (const double rpm : {5.0, 300.0}) {
    INFO(rpm << " rpm");
    std::vector<double> ratio, sigma;
    for (int seed = 1; seed <= seeds; ++seed)
      for (int k = 1; k <= fills_per_seed; ++k) {
        const auto f = plant::draw_fill(nominal, scatter, static_cast<std::uint64_t>(seed), k);
        const auto t = plant::steady_truth(rig, f.powder, seal, rpm);
        ratio.push_back(t.ratio);
        sigma.push_back(t.sigma_Pa);
      }
    // The prediction, to first order: the sensitivities of μ(I) to ε and to δ, by central differences.
    const auto truth_with = [&](double eps, double dh) {
      plant::PowderModel b = nominal;
      b.mu_s_dry *= 1 + eps;
      b.mu_s_per_pct *= 1 + eps;
      b.bed_height_mm += dh;
      return plant::steady_truth(rig, b, seal, rpm).ratio;
    };
    const double d_eps = (truth_with(1e-4, 0) - truth_with(-1e-4, 0)) / 2e-4;
    const double d_h = (truth_with(0, 1e-4) - truth_with(0, -1e-4)) / 2e-4;
    const double predicted_sd = std::hypot(d_eps * scatter.packing_sd, d_h * scatter.height_sd_mm);
    const auto r = mean_sd(ratio);
    const double relative_sd = r.sd / r.mean;
    CHECK(r.sd == Approx(predicted_sd).epsilon(0.08));
    if (rpm == 5.0) {
      CHECK(relative_sd == Approx(0.0146).epsilon(0.08));  // the model's figure: 1.5 % at 5 rpm
    } else {
      CHECK(relative_sd == Approx(0.0061).epsilon(0.08));  // and 0.6 % at 300 rpm
    }
    CHECK(mean_sd(sigma).sd / mean_sd(sigma).mean < 0.001);  // σ_n is the plate's weight
  }
}

TEST_CASE("plant: a seed reproduces its fills, and another seed or the next fill differs", "[plant]") {
  const plant::PowderModel nominal;
  const plant::FillScatter scatter;
  const auto a = plant::draw_fill(nominal, scatter, 7, 2);
  const auto b = plant::draw_fill(nominal, scatter, 7, 2);
  CHECK(a.packing_deviation == b.packing_deviation);
  CHECK(a.powder.bed_height_mm == b.powder.bed_height_mm);
  CHECK(plant::static_friction(a.powder) == plant::static_friction(b.powder));
  CHECK(plant::draw_fill(nominal, scatter, 8, 2).packing_deviation != a.packing_deviation);
  CHECK(plant::draw_fill(nominal, scatter, 7, 3).packing_deviation != a.packing_deviation);
  SECTION("zero SDs give the nominal bed") {
    const auto f = plant::draw_fill(nominal, {0, 1.0, 0}, 7, 2);
    CHECK(plant::static_friction(f.powder) == plant::static_friction(nominal));
    CHECK(f.powder.bed_height_mm == nominal.bed_height_mm);
  }
}

TEST_CASE("plant: the rig plant answers with the latest fill's bed, and two plants with one seed fill alike",
          "[plant][rig]") {
  const auto rig = rig_profile();
  const plant::PowderModel nominal;
  const plant::SealFriction seal;
  plant::RigPlant one(rig, nominal, seal, {}, 11), two(rig, nominal, seal, {}, 11);
  CHECK(one.fill().number == 0);
  one.lower_plate();
  one.advance(200, 100);  // 50 time constants: at steady state
  CHECK(one.state().Ft_N == Approx(plant::steady_truth(rig, nominal, seal, 100).Ft_N).epsilon(1e-9));
  const auto first = one.new_fill();
  CHECK(first.number == 1);
  one.advance(400, 100);
  const auto truth = plant::steady_truth(rig, first.powder, seal, 100);
  CHECK(one.state().Ft_N == Approx(truth.Ft_N).epsilon(1e-9));
  CHECK(one.state().delta_mm == Approx(truth.bed_height_mm).epsilon(1e-9));
  CHECK(std::abs(truth.Ft_N - plant::steady_truth(rig, nominal, seal, 100).Ft_N) > 1e-4);
  CHECK(one.new_fill().number == 2);
  two.new_fill();
  CHECK(two.new_fill().packing_deviation == one.fill().packing_deviation);
}
