#include "run/recorder.hpp"

#include <nlohmann/json.hpp>
#include <span>

#include "forcelog/columns.hpp"

namespace rheo::run {

using nlohmann::json;

Recorder::Recorder(store::Store& store, store::RunId run, const profile::RigProfile& rig) : store_(store), run_(run) {
  const double rate = rig.amplifier.sample_rate_hz;
  auto calibration = [](const profile::Channel& c) {
    return json{{"transducer", c.transducer},
                {"amplifier_channel", c.amplifier_channel},
                {"range_mV_per_V", c.range_mV_per_V},
                {"nominal_value", c.nominal_value},
                {"unit", c.unit},
                {"sensitivity_mV_per_V", c.sensitivity_mV_per_V},
                {"zero_mV_per_V", c.zero_mV_per_V},
                {"digits_full_scale", 25000}}
        .dump();
  };
  using store::SampleType;
  t_ = add("t_s", "s", SampleType::f64, rate, R"({"source":"amplifier sample clock: index / rate"})");
  Fn_ = add("Fn_N", "N", SampleType::f64, rate, calibration(rig.normal_force));
  Ft_ = add("Ft_N", "N", SampleType::f64, rate, calibration(rig.tangential_force));
  delta_ = add("delta_mm", "mm", SampleType::f64, rate, calibration(rig.bed_height));
  n_ = add(
      "n_rpm", "rpm", SampleType::f64, rate,
      R"({"source":"the setpoint while the drive holds it (speed_source: setpoint), the drive's estimate while it ramps"})");
  phase_ = add("phase", "", SampleType::text, rate, "{}");
  setpoint_ = add("setpoint_rpm", "rpm", SampleType::f64, rate, "{}");
  rep_ = add("rep", "", SampleType::i32, rate, "{}");
  Fn_raw_ = add("Fn_digits", "digits", SampleType::i32, rate, calibration(rig.normal_force));
  Ft_raw_ = add("Ft_digits", "digits", SampleType::i32, rate, calibration(rig.tangential_force));
  delta_raw_ = add("delta_digits", "digits", SampleType::i32, rate, calibration(rig.bed_height));
  drive_hz_ = add("drive_freq_hz", "Hz", SampleType::f64, rate, R"({"source":"drive C0050, latest poll"})");
  n_est_ = add(
      "n_est_rpm", "rpm", SampleType::f64, rate,
      R"json({"source":"host estimate (60 C0050 / p - slip from current) / i, latest poll (physics catalogue C11)"})json");
}

void Recorder::append(const RecordedRows& r) {
  if (r.t.empty()) return;
  phase_text_.clear();
  for (const auto p : r.phase) phase_text_.emplace_back(forcelog::to_string(p));
  store::Store::Transaction tx(store_);
  store_.append_block(t_, rows_, std::span<const double>(r.t));
  store_.append_block(Fn_, rows_, std::span<const double>(r.Fn));
  store_.append_block(Ft_, rows_, std::span<const double>(r.Ft));
  store_.append_block(delta_, rows_, std::span<const double>(r.delta));
  store_.append_block(n_, rows_, std::span<const double>(r.n));
  store_.append_block(phase_, rows_, std::span<const std::string>(phase_text_));
  store_.append_block(setpoint_, rows_, std::span<const double>(r.setpoint));
  store_.append_block(rep_, rows_, std::span<const std::int32_t>(r.rep));
  store_.append_block(Fn_raw_, rows_, std::span<const std::int32_t>(r.Fn_raw));
  store_.append_block(Ft_raw_, rows_, std::span<const std::int32_t>(r.Ft_raw));
  store_.append_block(delta_raw_, rows_, std::span<const std::int32_t>(r.delta_raw));
  store_.append_block(drive_hz_, rows_, std::span<const double>(r.drive_hz));
  store_.append_block(n_est_, rows_, std::span<const double>(r.n_est));
  tx.commit();
  rows_ += static_cast<std::int64_t>(r.t.size());
}

void Recorder::event(EventKind kind, const std::string& payload_json, std::int64_t row) {
  store_.add_event(
      run_, store::RunEvent{.sample_index = row, .kind = std::string(to_string(kind)), .payload_json = payload_json});
}

store::StreamId Recorder::add(const char* name, const char* unit, store::SampleType type, double rate,
                              std::string calibration) {
  return store_.add_stream(run_, store::StreamDescriptor{name, unit, type, rate, std::move(calibration)});
}

}  // namespace rheo::run
