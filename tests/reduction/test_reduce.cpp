// End to end: logs generated from a stated bed model (examples/synthetic_rheometer) are reduced,
// and the result must return the model's steady stresses, on both bundled rigs.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "examples/synthetic_rheometer.hpp"
#include "reduction/reduce.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {
profile::RigProfile rig(const std::string& id) {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles" / (id + ".toml"));
}

// Four speeds, dwells long enough for the rig's steady-state window to follow the settling.
examples::TestPlan short_plan(const profile::RigProfile& rig) {
  examples::TestPlan plan;
  plan.speeds_rpm = {10, 50, 150, 300};
  plan.work_dwell_s = 2 * rig.steady_state.window_s + 25;
  plan.tare_dwell_s = 2 * rig.steady_state.window_s + 15;
  plan.sample_rate_hz = 10;
  return plan;
}
}  // namespace

TEST_CASE("the reduction returns the model's steady stresses on every bundled rig") {
  for (const std::string id : {"opalinski-2016", "hypothetical-wide-cell"}) {
    INFO("rig " << id);
    const auto r = rig(id);
    examples::PowderModel powder;
    examples::SealFriction seal;
    const auto plan = short_plan(r);
    const auto log = examples::generate_log(r, powder, seal, plan, "semolina");
    const auto out = reduction::reduce_log(log, r);
    REQUIRE(out.points.size() == plan.speeds_rpm.size());
    for (const auto& p : out.points) {
      const auto truth = examples::steady_truth(r, powder, seal, p.setpoint_rpm);
      INFO("setpoint " << p.setpoint_rpm << " rpm");
      CHECK(p.tau_Pa.n == 3);
      CHECK(p.tau_Pa.mean == Approx(truth.tau_Pa).epsilon(0.01));
      CHECK(p.sigma_Pa.mean == Approx(truth.sigma_Pa).epsilon(0.002));
      CHECK(p.ratio.mean == Approx(truth.ratio).epsilon(0.01));
      CHECK(p.gamma_dot_per_s.mean == Approx(truth.gamma_dot_per_s).epsilon(0.005));
      CHECK(p.tare.Ft_N == Approx(truth.tare_Ft_N).margin(0.01));
      CHECK_FALSE(p.tare.interpolated);
      CHECK(p.equation == "Eq. 1");
      // The spread over repetitions comes from noise only; the CI must contain the truth.
      REQUIRE(p.tau_Pa.ci95_half);
      CHECK(std::abs(p.tau_Pa.mean - truth.tau_Pa) < *p.tau_Pa.ci95_half + 0.003 * truth.tau_Pa);
      CHECK(p.steady_s > 10.0);
      CHECK(p.steady_s < plan.work_dwell_s);
    }
    CHECK(out.warnings.empty());
  }
}

TEST_CASE("a load cell in tension is reduced with Eq. 2") {
  const auto r = rig("opalinski-2016");
  examples::PowderModel powder;
  powder.Fn_at_rest_N = -4.0;
  examples::SealFriction seal;
  const auto log = examples::generate_log(r, powder, seal, short_plan(r), "semolina");
  const auto out = reduction::reduce_log(log, r);
  for (const auto& p : out.points) {
    const auto truth = examples::steady_truth(r, powder, seal, p.setpoint_rpm);
    CHECK(p.equation == "Eq. 2");
    CHECK(p.sigma_Pa.mean == Approx(truth.sigma_Pa).epsilon(0.002));
    CHECK(p.sigma_Pa.mean < (r.geometry.plate_weight_N - 4.0) / reduction::annulus_area_m2(r.geometry));
  }
}

TEST_CASE("a setpoint without its own tare is interpolated, with a warning") {
  const auto r = rig("opalinski-2016");
  examples::PowderModel powder;
  examples::SealFriction seal;
  auto log = examples::generate_log(r, powder, seal, short_plan(r), "semolina");
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (log.phase[i] == forcelog::Phase::tare && log.setpoint_rpm[i] == 150) log.phase[i] = forcelog::Phase::idle;
  const auto out = reduction::reduce_log(log, r);
  const auto& p = out.points.at(2);
  REQUIRE(p.setpoint_rpm == 150);
  CHECK(p.tare.interpolated);
  CHECK(p.tare.lower_rpm == 50);
  CHECK(p.tare.upper_rpm == 300);
  // Seal friction is linear in speed in the model, so interpolation is exact up to noise.
  CHECK(p.tare.Ft_N == Approx(seal.Ft_N + seal.Ft_per_rpm_N * 150).margin(0.01));
  REQUIRE(out.warnings.size() == 1);
  CHECK_THAT(out.warnings[0], Contains("no tare at 150 rpm; interpolated between the tares at 50 and 300 rpm"));
}

TEST_CASE("a work setpoint outside every tare is refused") {
  const auto r = rig("opalinski-2016");
  auto log = examples::generate_log(r, {}, {}, short_plan(r), "semolina");
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (log.phase[i] == forcelog::Phase::tare && log.setpoint_rpm[i] == 300) log.phase[i] = forcelog::Phase::idle;
  CHECK_THROWS_WITH(reduction::reduce_log(log, r), Contains("cannot correct the work segments at 300 rpm: no tare "
                                                            "brackets 300 rpm (tares recorded at: 10, 50, 150 rpm)"));
}

TEST_CASE("a work segment that never settles stops the reduction, or is left out on request") {
  const auto r = rig("opalinski-2016");
  auto log = examples::generate_log(r, {}, {}, short_plan(r), "semolina");
  log.source = "creep.csv";
  // Creep on the tangential cell during the second repetition at 50 rpm.
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (log.phase[i] == forcelog::Phase::work && log.setpoint_rpm[i] == 50 && log.rep[i] == 2)
      log.Ft_N[i] += 0.05 * log.t_s[i] - 0.05 * 300;
  CHECK_THROWS_WITH(reduction::reduce_log(log, r), Contains("1 segment(s) never reach steady state") &&
                                                       Contains("creep.csv: work segment at 50 rpm (rep 2") &&
                                                       Contains("Ft_N drifts"));
  reduction::ReduceOptions skip;
  skip.skip_unsteady = true;
  const auto out = reduction::reduce_log(log, r, skip);
  CHECK(out.points.at(1).tau_Pa.n == 2);
  REQUIRE_FALSE(out.warnings.empty());
  CHECK_THAT(out.warnings[0], Contains("left out, unsteady: creep.csv: work segment at 50 rpm (rep 2"));
}

TEST_CASE("moisture levels reduced together get a one-way ANOVA at every shared setpoint") {
  const auto r = rig("opalinski-2016");
  std::vector<forcelog::ForceLog> logs;
  for (double w : {10.0, 14.0, 18.0}) {
    examples::PowderModel powder;
    powder.moisture_pct = w;
    auto plan = short_plan(r);
    plan.seed = static_cast<std::uint64_t>(w);
    logs.push_back(examples::generate_log(r, powder, {}, plan, "semolina"));
  }
  const auto out = reduction::reduce_logs(logs, {r, r, r});
  REQUIRE(out.anova.size() == 4);
  for (const auto& row : out.anova) {
    REQUIRE(row.tau);
    CHECK(row.tau->groups == 3);
    CHECK(row.tau->observations == 9);
    // μ_s differs by 0.048 between levels; the noise on τ/σ is ~1e-3: the levels must separate.
    CHECK(row.ratio->p_value < 0.01);
  }
  for (const auto& lr : out.logs)
    for (const auto& p : lr.points) CHECK(p.anova_p_ratio.has_value());

  // Two logs of the same powder (only the noise differs) must not look different.
  examples::PowderModel powder;
  auto plan = short_plan(r);
  auto a = examples::generate_log(r, powder, {}, plan, "semolina");
  plan.seed = 99;
  auto b = examples::generate_log(r, powder, {}, plan, "semolina");
  const auto same = reduction::reduce_logs({a, b}, {r, r});
  int separated = 0;
  for (const auto& row : same.anova) {
    UNSCOPED_INFO("p(ratio) at " << row.setpoint_rpm << " rpm = " << row.ratio->p_value
                                 << ", p(tau) = " << row.tau->p_value);
    separated += row.ratio->p_value < 0.01;
  }
  CHECK(separated == 0);
}
