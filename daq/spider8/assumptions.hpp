#pragma once
// Every SPIDER8 behaviour that the protocol reference marks [unverified] or lists as an open
// question (docs/reference/spider8-protocol.md §9), plus the facts that come only from one third-party
// driver rather than HBM's command help. The driver and the simulator both read them from here;
// a lab that learns better from its own device changes them here (or passes its own values).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rheo::daq::spider8 {

struct Assumptions {
  // §9.1 Overload in the data is undocumented: assume clipping at ±32767 digits plus EST? 10007.
  std::int16_t overload_clip_digits = 32767;
  // §9.2 OMB?n asking for more rows than are stored: assume only the stored rows come back.
  // The driver never asks for more than MSV? reported, so it does not depend on this.
  bool omb_returns_available_rows_only = true;
  // §9.3 Buffer size and overrun: assume a ring of 30000 rows per channel; on overflow MSV?
  // shows status 5 and EST? reports 10011.
  std::size_t ring_rows = 30000;
  int overrun_msv_status = 5;
  int overrun_error_code = 10011;
  // §9.4 Any command but EST? in the reset state: assume "?" with 10000 still pending.
  bool reset_state_refuses_other_commands = true;
  // §9.5 Power-on baud and parity: 9600 always works; assume the stored rate works too and the
  // stored parity applies.
  bool stored_baud_answers_after_power_on = true;
  // §9.6 The ICR "filter was moved" warning is 10021 or 10025: accept both; simulate 10021.
  std::vector<int> filter_moved_codes{10021, 10025};
  int simulated_filter_moved_code = 10021;
  // §9.7 Durations of TAR, settling after a range change and the BDR reset.
  unsigned tare_samples = 10;
  std::chrono::milliseconds settling{100};
  std::chrono::milliseconds bdr_reset{50};
  // §9.8 ACTn,6201 raised 10005 on one USB unit: enable channels with 6203 (measure + tare).
  int act_measure_mode = 6203;
  // §9.10 Trigger levels below -32768 are clamped.
  // BDR codes come from the itom driver [ITOM hbmSetBaud], not from HBM's tables.
  std::map<unsigned, int> bdr_codes{{600, 1404},   {1200, 1405},  {2400, 1406},  {4800, 1407}, {9600, 1408},
                                    {19200, 1410}, {38400, 1412}, {57600, 1414}, {76800, 1415}};
  // [ITOM] read at most 3000 values per OMB? (§5); MSV? counts at most 30000 rows (§7).
  std::size_t max_values_per_omb = 3000;
  // [ITOM] waited 60 ms after BDR before talking at the new rate (§7).
  std::chrono::milliseconds after_baud_switch{60};
  // [ITOM] saw "?", then 10001, then a clean reply after BDR: how many EST? to try (§1 step 3).
  unsigned est_attempts_after_baud_switch = 4;
};

// A rig profile's [amplifier.assumptions] overrides, by member name (times in ms, "bdr_code_76800"
// for one baud code). Throws rheo::InputError naming `profile_file` and the key for a name that is
// not an assumption or a value out of its range.
void apply_overrides(Assumptions& assumptions, const std::map<std::string, double>& overrides,
                     const std::string& profile_file);

}  // namespace rheo::daq::spider8
