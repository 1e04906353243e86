#include "sim/cli/common.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace plans::sim::cli {

using plans::cli::UsageError;

Scenario scenario_option(const plans::cli::Options& opt) {
  const auto name = opt.value("scenario");
  if (!name) throw UsageError("--scenario is required");
  if (auto s = find_scenario(*name)) return *s;
  std::string known;
  for (const auto& s : all_scenarios()) known += (known.empty() ? "" : ", ") + s.name;
  throw UsageError("--scenario: unknown scenario '" + *name + "' (known: " + known + ")");
}

double integer_option(const plans::cli::Options& opt, const std::string& name, double lo, double hi,
                      double fallback) {
  if (!opt.has(name)) return fallback;
  const double v = opt.number(name, lo, hi);
  if (v != std::floor(v)) throw UsageError("--" + name + ": expected a whole number, got '" + *opt.value(name) + "'");
  return v;
}

nlohmann::ordered_json scenario_json(const Scenario& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["summary"] = s.summary;
  j["gyro_mode"] = s.mode == nav::GyroMode::directional ? "directional" : "gyrocompass";
  j["start"] = {{"lat_deg", s.lat_deg}, {"lon_deg", s.lon_deg}, {"heading_deg", s.heading_deg}};
  j["speed_profile"] = s.profile == SpeedProfile::periodic ? "periodic" : "constant";
  j["speed_mps"] = s.speed_mps;
  j["epoch"] = s.decimal_year;
  j["magnetic_model"] = s.magnetic_model;
  j["transit"] = s.transit;
  if (s.gnss) {
    j["gnss"] = {{"period_s", s.gnss->period_s}, {"available_s", s.gnss->available_s},
                 {"interval_s", s.gnss->interval_s}};
  } else {
    j["gnss"] = nullptr;
  }
  if (s.report) {
    const auto& r = *s.report;
    j["report"] = {{"plans_position_m", r.plans_position_m}, {"fix_position_m", r.fix_position_m},
                   {"dr_position_m", r.dr_position_m}, {"plans_heading_deg", r.plans_heading_deg},
                   {"gyro_heading_deg", r.gyro_heading_deg}, {"flux_heading_deg", r.flux_heading_deg}};
  } else {
    j["report"] = nullptr;
  }
  return j;
}

nlohmann::ordered_json summary_json(const Scenario& s, const MonteCarloOptions& mc, const MonteCarloResult& r) {
  const auto& m = r.summary;
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["runs"] = mc.runs;
  j["hours"] = mc.hours;
  j["seed"] = mc.seed;
  j["rms"] = {{"plans_position_m", m.plans_position_m}, {"fix_position_m", m.fix_position_m},
              {"dr_position_m", m.dr_position_m}, {"plans_heading_deg", m.plans_heading_deg},
              {"gyro_heading_deg", m.gyro_heading_deg}, {"flux_heading_deg", m.flux_heading_deg},
              {"smoothed_position_m", m.smoothed_position_m}, {"smoothed_heading_deg", m.smoothed_heading_deg}};
  j["containment95"] = m.containment95;
  j["nees"] = m.nees;
  j["fix_interval_min"] = m.fix_interval_min;
  j["wall_s"] = r.wall_s;
  j["samples"] = m.samples;
  j["smoothed"] = {{"containment95", m.smoothed_containment95}, {"nees", m.smoothed_nees},
                   {"samples", m.smoothed_samples}, {"larger_than_filter", m.smoothed_larger}};
  if (s.report) j["report"] = scenario_json(s)["report"];
  return j;
}

void print_summary_table(std::ostream& out, const Scenario& s, const MonteCarloOptions& mc,
                         const MonteCarloResult& r) {
  const auto& m = r.summary;
  out << s.name << ": " << mc.runs << " runs x " << mc.hours << " h, seed " << mc.seed << ", "
      << std::fixed << std::setprecision(1) << r.wall_s << " s wall\n";
  out << std::left << std::setw(22) << "RMS" << std::right << std::setw(12) << "PLANS";
  if (s.report) out << std::setw(12) << "report";
  out << "\n";
  auto row = [&](const char* name, double v, double rep, int digits) {
    out << std::left << std::setw(22) << name << std::right << std::setw(12) << std::setprecision(digits) << v;
    if (s.report && rep > 0) out << std::setw(12) << rep;  // the report has no smoothed figures
    out << "\n";
  };
  const ReportFigures rep = s.report.value_or(ReportFigures{});
  row("position, m", m.plans_position_m, rep.plans_position_m, 0);
  row("fix position, m", m.fix_position_m, rep.fix_position_m, 0);
  row("DR position, m", m.dr_position_m, rep.dr_position_m, 0);
  row("heading, deg", m.plans_heading_deg, rep.plans_heading_deg, 2);
  row("gyro heading, deg", m.gyro_heading_deg, rep.gyro_heading_deg, 2);
  row("flux heading, deg", m.flux_heading_deg, rep.flux_heading_deg, 2);
  row("smoothed position, m", m.smoothed_position_m, 0, 0);
  row("smoothed heading, deg", m.smoothed_heading_deg, 0, 2);
  out << std::setprecision(3) << "containment95 " << m.containment95 << ", mean NEES " << m.nees
      << ", mean fix interval " << std::setprecision(1) << m.fix_interval_min << " min\n";
}

void write_series_csv(const std::string& path, const std::vector<SeriesPoint>& series) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  f << "t_s,plans_position_m,position_bound95_m,fix_position_m,dr_position_m,plans_heading_deg,"
       "heading_bound95_deg,gyro_heading_deg,flux_heading_deg,smoothed_position_m,smoothed_heading_deg\n";
  f << std::setprecision(6);
  for (const auto& p : series) {
    f << p.t_s << ',' << p.plans_position_m << ',' << p.position_bound95_m << ',' << p.fix_position_m << ','
      << p.dr_position_m << ',' << p.plans_heading_deg << ',' << p.heading_bound95_deg << ','
      << p.gyro_heading_deg << ',' << p.flux_heading_deg << ',' << p.smoothed_position_m << ','
      << p.smoothed_heading_deg << '\n';
  }
  if (!f) throw std::runtime_error("cannot write '" + path + "': write failed");
}

}  // namespace plans::sim::cli
