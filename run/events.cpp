#include "run/events.hpp"

#include <array>
#include <utility>

namespace rheo::run {
namespace {

// The stored text of every kind, in enum order (checked by tests/run/test_events.cpp).
constexpr std::array<std::pair<EventKind, std::string_view>, 23> event_kind_names{{
    {EventKind::amplifier, "amplifier"},
    {EventKind::drive_enabled, "drive_enabled"},
    {EventKind::drive_stopped, "drive_stopped"},
    {EventKind::drive_inhibited, "drive_inhibited"},
    {EventKind::drive_fault, "drive_fault"},
    {EventKind::disk_space, "disk_space"},
    {EventKind::speed_set, "speed_set"},
    {EventKind::speed_not_reached, "speed_not_reached"},
    {EventKind::speed_estimate, "speed_estimate"},
    {EventKind::prompt, "prompt"},
    {EventKind::prompt_done, "prompt_done"},
    {EventKind::note, "note"},
    {EventKind::pause, "pause"},
    {EventKind::phase, "phase"},
    {EventKind::steady, "steady"},
    {EventKind::not_steady, "not_steady"},
    {EventKind::amplifier_warning, "amplifier_warning"},
    {EventKind::amplifier_resync, "amplifier_resync"},
    {EventKind::amplifier_reread, "amplifier_reread"},
    {EventKind::amplifier_link_lost, "amplifier_link_lost"},
    {EventKind::amplifier_link_restored, "amplifier_link_restored"},
    {EventKind::amplifier_gap, "amplifier_gap"},
    {EventKind::amplifier_overrun, "amplifier_overrun"},
}};
static_assert(event_kind_names.size() == static_cast<std::size_t>(last_event_kind) + 1,
              "a kind without its stored text");

constexpr std::array<std::pair<StatusPhase, std::string_view>, 7> status_phase_names{{
    {StatusPhase::idle, "idle"},
    {StatusPhase::work, "work"},
    {StatusPhase::tare, "tare"},
    {StatusPhase::prompt, "prompt"},
    {StatusPhase::pause, "pause"},
    {StatusPhase::done, "done"},
    {StatusPhase::stopped, "stopped"},
}};
static_assert(status_phase_names.size() == static_cast<std::size_t>(last_status_phase) + 1, "a phase without its text");

template <class Enum, std::size_t N>
std::string_view name_of(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [v, text] : names)
    if (v == value) return text;
  return "?";
}

template <class Enum, std::size_t N>
std::optional<Enum> value_of(const std::array<std::pair<Enum, std::string_view>, N>& names, std::string_view text) {
  for (const auto& [v, t] : names)
    if (t == text) return v;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(EventKind kind) { return name_of(event_kind_names, kind); }
std::optional<EventKind> event_kind_from_string(std::string_view text) { return value_of(event_kind_names, text); }
std::string_view to_string(StatusPhase phase) { return name_of(status_phase_names, phase); }
std::optional<StatusPhase> status_phase_from_string(std::string_view text) {
  return value_of(status_phase_names, text);
}

}  // namespace rheo::run
