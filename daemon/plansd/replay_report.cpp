#include "daemon/plansd/replay_report.hpp"

#include <cstdio>
#include <map>
#include <string>

namespace plans::plansd {

std::uint64_t log_replay_summary(const daemon::ReplayResult& r, const std::filesystem::path& dir,
                                 daemon::Logger& log) {
  for (const auto& bad : r.bad_lines) log.warning("refused " + bad);
  for (const auto& bad : r.rejected_lines) log.notice("rejected by the decoder: " + bad);
  std::uint64_t refused = 0;
  for (const auto& [log_name, f] : r.findings) {
    refused += f.refused_total();
    auto list = [&log_name = log_name](const char* what, const std::map<std::string, std::uint64_t>& by_reason, std::uint64_t total) {
      std::string line = log_name + ": " + std::to_string(total) + " line" + (total == 1 ? "" : "s") + " " + what + " (";
      bool first = true;
      for (const auto& [reason, count] : by_reason) {
        line += (first ? "" : ", ") + std::to_string(count) + " " + reason;
        first = false;
      }
      return line + ")";
    };
    if (f.refused_total() > 0) log.warning(list("refused", f.refused, f.refused_total()));
    if (f.rejected_total() > 0) log.notice(list("rejected by the decoder", f.rejected, f.rejected_total()));
  }
  char summary[320];
  std::snprintf(summary, sizeof summary,
                "replayed %s: %llu CAN frames, %llu NMEA lines read, %llu refused; %.0f s of session in %.2f s "
                "(%.0fx real time)",
                dir.string().c_str(), static_cast<unsigned long long>(r.can_lines),
                static_cast<unsigned long long>(r.nmea_lines), static_cast<unsigned long long>(refused), r.session_s,
                r.wall_s, r.wall_s > 0 ? r.session_s / r.wall_s : 0.0);
  log.notice(summary);
  return refused;
}

int replay_exit_status(std::uint64_t refused, bool lenient, daemon::Logger& log) {
  if (refused > 0 && !lenient) {
    log.err("plansd: " + std::to_string(refused) + " line" + (refused == 1 ? " was" : "s were") +
            " refused (listed above): exit status 1 (--lenient accepts them)");
    return 1;
  }
  return 0;
}

}  // namespace plans::plansd
