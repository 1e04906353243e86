// docs/accuracy.md's generated part: the report's table beside PLANS today, per scenario, and the
// report-style figures (RMS error over the runs against time, with the filter's 95 % bound).
#pragma once

#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"

namespace plans::sim {

struct ScenarioResult {
  Scenario scenario;
  MonteCarloOptions options;
  MonteCarloResult result;
};

inline constexpr const char* kAccuracyBegin = "<!-- plans-sim accuracy: begin (generated, do not edit) -->";
inline constexpr const char* kAccuracyEnd = "<!-- plans-sim accuracy: end -->";

// The generated section (between the markers, inclusive) for these results; figures are referred to
// as figures_dir/<scenario>-position.svg and -heading.svg.
std::string accuracy_section(const std::vector<ScenarioResult>& results, const std::string& figures_dir,
                             const std::string& command);
// The document with its generated section replaced (or appended when it has none).
std::string replace_section(const std::string& document, const std::string& section);
// The two figures of one scenario.
std::string position_svg(const ScenarioResult& r);
std::string heading_svg(const ScenarioResult& r);

}  // namespace plans::sim
