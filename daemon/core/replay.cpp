#include "daemon/core/replay.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "bridges/can/candump_log.hpp"
#include "bus/queue.hpp"

namespace plans::daemon {

std::optional<NmeaLogLine> parse_nmea_log_line(std::string_view line) {
  if (line.size() < 4 || line.front() != '(') return std::nullopt;
  const auto close = line.find(')');
  if (close == std::string_view::npos) return std::nullopt;
  const auto stamp = line.substr(1, close - 1);
  const auto dot = stamp.find('.');
  if (dot == std::string_view::npos || stamp.size() - dot - 1 != 6) return std::nullopt;
  std::int64_t sec = 0, micro = 0;
  const auto a = std::from_chars(stamp.data(), stamp.data() + dot, sec);
  const auto b = std::from_chars(stamp.data() + dot + 1, stamp.data() + stamp.size(), micro);
  if (a.ec != std::errc{} || a.ptr != stamp.data() + dot || b.ec != std::errc{} ||
      b.ptr != stamp.data() + stamp.size() || sec < 0) {
    return std::nullopt;
  }
  auto rest = line.substr(close + 1);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  while (!rest.empty() && (rest.back() == '\r' || rest.back() == '\n')) rest.remove_suffix(1);
  if (rest.empty()) return std::nullopt;
  return NmeaLogLine{bus::BusTime(std::chrono::microseconds(sec * 1000000 + micro)), std::string(rest)};
}

std::string format_nmea_log_line(std::chrono::microseconds since_epoch, std::string_view sentence) {
  const auto us = since_epoch.count();
  char prefix[40];
  std::snprintf(prefix, sizeof prefix, "(%010lld.%06lld) ", static_cast<long long>(us / 1000000),
                static_cast<long long>(us % 1000000));
  return prefix + std::string(sentence);
}

std::uint64_t LogFindings::refused_total() const {
  std::uint64_t n = 0;
  for (const auto& [reason, count] : refused) n += count;
  return n;
}

std::uint64_t LogFindings::rejected_total() const {
  std::uint64_t n = 0;
  for (const auto& [reason, count] : rejected) n += count;
  return n;
}

namespace {

// Counts a finding by reason and names the first few lines of each file and kind.
void note(std::map<std::string, std::uint64_t>& counts, std::vector<std::string>& named, std::size_t& named_here,
          const std::string& file, long line, const std::string& reason, const std::string& detail) {
  ++counts[reason];
  if (named_here++ < kNamedLines) {
    named.push_back(file + ":" + std::to_string(line) + ": " + reason + (detail.empty() ? "" : ": " + detail));
  }
}

// Reads one log's lines in order, keeping the next timestamped one at hand for the merge.
class LogCursor {
 public:
  LogCursor(const std::filesystem::path& path, bool can, ReplayResult& result)
      : in_(path), name_(path.filename().string()), can_(can), result_(&result) {
    advance();
  }
  bool has() const { return next_.has_value(); }
  bus::BusTime time() const { return next_->time; }
  struct Item {
    bus::BusTime time;
    std::optional<can::RawFrame> frame;
    std::string sentence;
    long line = 0;
  };
  Item take() {
    Item i = std::move(*next_);
    next_.reset();
    advance();
    return i;
  }
  const std::string& name() const { return name_; }
  void refuse(long line, const std::string& reason, const std::string& detail) {
    note(result_->findings[name_].refused, result_->bad_lines, refused_named_, name_, line, reason, detail);
  }
  void reject(long line, const std::string& reason, const std::string& detail) {
    note(result_->findings[name_].rejected, result_->rejected_lines, rejected_named_, name_, line, reason, detail);
  }

 private:
  void advance() {
    std::string line;
    while (!next_ && std::getline(in_, line)) {
      ++number_;
      if (line.empty() || line.front() != '(') continue;  // blank or comment lines, as canplayer
      if (can_) {
        ++result_->can_lines;
        const auto r = can::parse_candump_line(line);
        if (!r.ok()) {
          refuse(number_, "unreadable candump line", r.error());
          continue;
        }
        next_ = Item{bus::BusTime(r.record().time.time_since_epoch()), r.record().frame, {}, number_};
      } else {
        ++result_->nmea_lines;
        auto r = parse_nmea_log_line(line);
        if (!r) {
          refuse(number_, "no (seconds.microseconds) prefix", "");
          continue;
        }
        next_ = Item{r->time, std::nullopt, std::move(r->sentence), number_};
      }
    }
  }
  std::ifstream in_;
  std::string name_;
  bool can_;
  ReplayResult* result_;
  std::optional<Item> next_;
  long number_ = 0;
  std::size_t refused_named_ = 0, rejected_named_ = 0;
};

std::string seconds_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

}  // namespace

ReplayResult replay(const ReplayOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  ReplayResult result;
  LogCursor can_log(o.dir / "can.log", true, result);
  LogCursor nmea_log(o.dir / "nmea.log", false, result);
  if (!std::filesystem::exists(o.dir / "can.log") && !std::filesystem::exists(o.dir / "nmea.log")) {
    throw std::runtime_error("replay: neither " + (o.dir / "can.log").string() + " nor " +
                             (o.dir / "nmea.log").string() + " exists");
  }
  FilterCore core(o.core, o.model, o.map, o.on_snapshot, o.on_track);
  if (o.on_state) core.set_state_sink(o.on_state);
  if (o.on_fix) core.set_fix_sink(o.on_fix);
  if (o.on_event) core.set_event_sink(o.on_event);
  if (o.on_step) core.set_step_sink(o.on_step);
  CanIngest can_in(o.layout);
  NmeaIngest nmea_in;
  bus::Reorderer reorder(o.reorder_window);
  std::vector<bus::Measurement> decoded, due;
  std::optional<bus::BusTime> first, last;
  auto deliver = [&](std::vector<bus::Measurement>& ms) {
    for (const auto& m : ms) {
      core.take(m);
      ++result.measurements;
      if (o.after_take) o.after_take(core);
    }
    ms.clear();
  };
  while (can_log.has() || nmea_log.has()) {
    // The earlier line first; on a tie the CAN frame (the order candump and the merge both keep).
    const bool take_can = can_log.has() && (!nmea_log.has() || can_log.time() <= nmea_log.time());
    LogCursor& from = take_can ? can_log : nmea_log;
    auto item = from.take();
    // The merge keeps time order, so only a line earlier than its own file's previous ones lands
    // before the latest accepted time; within the reorder window that is ordinary jitter.
    if (last && item.time + o.reorder_window < *last) {
      // candump's timestamps are Unix time: shown as UTC, so a stray old line is recognisable.
      from.refuse(item.line, "timestamp goes back",
                  iso8601(bus::UtcTime(item.time.time_since_epoch())) + " is " +
                      seconds_text(bus::seconds(*last) - bus::seconds(item.time)) +
                      " before the session's latest accepted line (" +
                      iso8601(bus::UtcTime(last->time_since_epoch())) + ")");
      continue;
    }
    if (!first) first = item.time;
    if (!last || item.time > *last) last = item.time;
    if (item.frame) {
      can_in.frame(item.time, *item.frame, decoded);
    } else {
      nmea_in.line(item.time, item.sentence, decoded);
    }
    for (const auto& m : decoded) {
      if (const auto* r = std::get_if<bus::Rejected>(&m.payload); r && !r->counter_only) {
        const auto colon = r->cause.find(':');
        from.reject(item.line, r->cause.substr(0, colon), colon == std::string::npos ? "" : r->cause.substr(colon + 2));
      }
    }
    for (auto& m : decoded) reorder.add(std::move(m));
    decoded.clear();
    reorder.release(due);
    core.set_bus_stats({result.measurements, 0, reorder.reordered(), reorder.late()});
    deliver(due);
  }
  reorder.flush(due);
  deliver(due);
  core.emit_state();
  result.final_snapshot = core.snapshot();
  result.can_stats = can_in.stats();
  result.nmea_counters = nmea_in.counters();
  if (first) result.session_s = bus::seconds(*last) - bus::seconds(*first);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace plans::daemon
