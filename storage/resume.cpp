#include "storage/resume.hpp"

#include <cstdint>
#include <cstdio>

namespace plans::storage {

std::string_view name(ColdStartReason reason) {
  switch (reason) {
    case ColdStartReason::none: return "none";
    case ColdStartReason::no_snapshot: return "no_snapshot";
    case ColdStartReason::too_old: return "too_old";
    case ColdStartReason::from_the_future: return "from_the_future";
    case ColdStartReason::another_vehicle: return "another_vehicle";
    case ColdStartReason::another_configuration: return "another_configuration";
  }
  return "?";
}

std::string describe_duration(std::chrono::microseconds d) {
  using namespace std::chrono;
  if (d < microseconds(0)) return "-" + describe_duration(-d);
  const auto total_s = duration_cast<seconds>(d).count();
  const long long days = total_s / 86400, hours = total_s % 86400 / 3600, minutes = total_s % 3600 / 60,
                  secs = total_s % 60;
  char buf[64];
  if (days > 0) {
    std::snprintf(buf, sizeof buf, "%lld d %lld h", days, hours);
  } else if (hours > 0) {
    std::snprintf(buf, sizeof buf, "%lld h %lld min", hours, minutes);
  } else if (minutes > 0) {
    std::snprintf(buf, sizeof buf, "%lld min %lld s", minutes, secs);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f s", duration<double>(d).count());
  }
  return buf;
}

ResumeDecision decide(const std::optional<SnapshotRow>& snapshot, UtcTime now, std::chrono::microseconds max_age,
                      std::string_view vehicle_id, std::string_view config_fingerprint) {
  ResumeDecision d;
  auto cold = [&d](ColdStartReason why, const std::string& text) {
    d.why = why;
    d.message = "cold start: " + text;
    return d;
  };
  if (!snapshot) return cold(ColdStartReason::no_snapshot, "no saved state in the database");
  const SnapshotRow& s = *snapshot;
  const std::string taken = " (saved " + iso8601(s.time) + ")";
  if (s.vehicle_id != vehicle_id) {
    return cold(ColdStartReason::another_vehicle, "the saved state is from vehicle '" + s.vehicle_id +
                                                      "', this is '" + std::string(vehicle_id) + "'" + taken);
  }
  if (s.config_fingerprint != config_fingerprint) {
    return cold(ColdStartReason::another_configuration,
                "the saved state was made with configuration " + s.config_fingerprint + ", this is " +
                    std::string(config_fingerprint) + taken);
  }
  const std::chrono::microseconds age = now - s.time;
  if (age < std::chrono::microseconds(0)) {
    return cold(ColdStartReason::from_the_future, "the saved state is " + describe_duration(-age) +
                                                      " ahead of the clock (was the clock set back?)" + taken);
  }
  if (age > max_age) {
    return cold(ColdStartReason::too_old, "the saved state is " + describe_duration(age) + " old, older than " +
                                              describe_duration(max_age) + taken);
  }
  d.resume = true;
  d.state = s.state;
  d.gap = age;
  d.gap_s = std::chrono::duration<double>(age).count();
  d.message = "resuming from the state saved " + describe_duration(age) + " ago" + taken;
  return d;
}

std::string config_fingerprint(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;  // FNV prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace plans::storage
