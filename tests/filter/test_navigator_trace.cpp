// A committed state trace of the navigator (PX4 EKF2's change indication): any numeric change of the
// filter shows as a failing comparison and, once regenerated, as a diff in review.
//
// State trace. tests/filter/data/navigator_trace.csv is one fixed run (DG mode, TRIO odometer, GNSS
// position + velocity every 30 s for 40 min, then GNSS lost and two delayed Transit fixes; 2 h):
// every 60 s (before that epoch's GNSS update) t, x1..x8, diag P and truth − solution north/east/
// heading. The test re-runs it and compares every value: |a − b| ≤ 1e-9·max(|a|, |b|) + 1e-9·(largest
// |value| of the column), loose enough for the last-bit differences another optimisation level could
// give (RelWithDebInfo and Sanitize agree exactly today), tight enough that any real change of a
// formula, constant or order of operations fails. To regenerate it after a deliberate change:
//   PLANS_WRITE_TRACE=$PWD/tests/filter/data/navigator_trace.csv
//     build/tests/filter_test_navigator_trace --gtest_filter='*Trace*'   (one command line)
// (the test then writes the file instead of comparing, and reports itself skipped); review the diff.
#include <gtest/gtest.h>

#include "tests/filter/monte_carlo.hpp"

namespace plans::nav::mc {
namespace {

// ---- the committed state trace ----------------------------------------------------------------

std::vector<std::string> trace_header() {
  std::vector<std::string> h{"t_s"};
  for (const auto n : state_names) h.emplace_back(n);
  for (const auto n : state_names) h.push_back("P_" + std::string(n));
  for (const char* n : {"truth_minus_solution_north_m", "truth_minus_solution_east_m",
                        "truth_minus_solution_heading_rad"}) {
    h.emplace_back(n);
  }
  return h;
}

std::vector<std::vector<double>> trace_run() {
  World w(8000, {}, GyroMode::directional, true);
  std::vector<std::vector<double>> rows;
  std::optional<Pass> pending;
  for (long i = 1; i <= std::lround(7200 / kDt); ++i) {
    w.step();
    if (i % 240 == 0) {
      const auto& x = w.d.nav.ekf().x();
      const auto& p = w.d.nav.ekf().P();
      const Error e = solution_error(w.d);
      std::vector<double> row{w.d.t};
      for (int k = 0; k < kStates; ++k) row.push_back(x(k));
      for (int k = 0; k < kStates; ++k) row.push_back(p(k, k));
      row.insert(row.end(), {e.north_m, e.east_m, e.heading_rad});
      rows.push_back(row);
    }
    if (i % 120 == 0 && w.d.t <= 2400) w.gnss(true, true);   // GNSS for 40 min, then lost
    if (i == std::lround(3600 / kDt) || i == std::lround(6300 / kDt)) pending = pass_now(w);
    if (pending && i == std::lround((pending->t_s + 480) / kDt)) {
      report(w, *pending);
      pending.reset();
    }
  }
  return rows;
}

std::filesystem::path committed_trace() {
  return std::filesystem::path(PLANS_SOURCE_DIR) / "tests" / "filter" / "data" / "navigator_trace.csv";
}

TEST(NavigatorTrace, MatchesTheCommittedTrace) {
  const auto rows = trace_run();
  const auto header = trace_header();
  if (const char* out = std::getenv("PLANS_WRITE_TRACE")) {
    std::ofstream f(out);
    for (std::size_t c = 0; c < header.size(); ++c) f << (c ? "," : "") << header[c];
    f << "\n";
    char buf[40];
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        std::snprintf(buf, sizeof buf, "%.17g", row[c]);
        f << (c ? "," : "") << buf;
      }
      f << "\n";
    }
    ASSERT_TRUE(f.good()) << out;
    GTEST_SKIP() << "wrote " << rows.size() << " rows to " << out << " instead of comparing";
  }
  std::ifstream f(committed_trace());
  ASSERT_TRUE(f) << committed_trace();
  std::string line;
  std::getline(f, line);
  std::string expected_header;
  for (std::size_t c = 0; c < header.size(); ++c) expected_header += (c ? "," : "") + header[c];
  ASSERT_EQ(line, expected_header);
  std::vector<std::vector<double>> committed;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::istringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(std::stod(cell));
    ASSERT_EQ(row.size(), header.size()) << "row " << committed.size() + 1;
    committed.push_back(row);
  }
  ASSERT_EQ(committed.size(), rows.size());
  std::vector<double> scale(header.size(), 0.0);
  for (const auto& row : committed) {
    for (std::size_t c = 0; c < row.size(); ++c) scale[c] = std::max(scale[c], std::abs(row[c]));
  }
  int mismatches = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      const double a = rows[r][c], b = committed[r][c];
      const double tolerance = 1e-9 * std::max(std::abs(a), std::abs(b)) + 1e-9 * scale[c];
      if (std::abs(a - b) > tolerance && ++mismatches <= 10) {
        ADD_FAILURE() << header[c] << " at t = " << committed[r][0] << " s: " << a << " now, " << b
                      << " committed (regenerate deliberately, see the header)";
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace plans::nav::mc
