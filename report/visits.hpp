#pragma once
// The visits (reduction/visits.hpp) as the outside world reads them: one flat object per visit
// (`rheo reduce --visits FILE.json`, and the row stored with each visit) and the same columns as
// CSV (`--visits FILE.csv`). Units are in the names; what is undefined (no tare recorded before
// the window, an extra channel a log does not have) is null in JSON and empty in CSV.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "reduction/visits.hpp"

namespace rheo::report {

nlohmann::ordered_json visit_json(const reduction::Visit& visit, const std::vector<std::string>& extra_channels);
// An array, one object per visit; every object has the extra channels of every log (null where absent).
nlohmann::ordered_json visits_json(const reduction::VisitTable& table);
void write_visits_csv(const reduction::VisitTable& table, std::ostream& out);

// The extra channels of the table, in order of first appearance.
std::vector<std::string> extra_channels(const reduction::VisitTable& table);

}  // namespace rheo::report
