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

namespace {

// Counts a finding by reason and names the first few lines of each file and kind.
void note(std::map<std::string, std::uint64_t>& counts, std::vector<std::string>& named, std::size_t& named_here,
          const std::string& file, long line, const std::string& reason, const std::string& detail) {
  ++counts[reason];
  if (named_here++ < kNamedLines) {
    named.push_back(file + ":" + std::to_string(line) + ": " + reason + (detail.empty() ? "" : ": " + detail));
  }
}

std::string seconds_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

}  // namespace

// Reads one log's lines in order, keeping the next timestamped one at hand for the merge.
class SessionReader::Cursor {
 public:
  Cursor(const std::filesystem::path& path, bool can, ReplayResult& result)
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
      ++result_->findings[name_].lines;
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

SessionReader::SessionReader(const std::filesystem::path& dir, can::Layout layout,
                             std::chrono::microseconds reorder_window)
    : window_(reorder_window), can_in_(layout) {
  if (!std::filesystem::exists(dir / "can.log") && !std::filesystem::exists(dir / "nmea.log")) {
    throw std::runtime_error("replay: neither " + (dir / "can.log").string() + " nor " +
                             (dir / "nmea.log").string() + " exists");
  }
  can_ = std::make_unique<Cursor>(dir / "can.log", true, result_);
  nmea_ = std::make_unique<Cursor>(dir / "nmea.log", false, result_);
}

SessionReader::~SessionReader() = default;

std::optional<bus::BusTime> SessionReader::peek() {
  while (!pending_ && (can_->has() || nmea_->has())) {
    // The earlier line first; on a tie the CAN frame (the order candump and the merge both keep).
    Cursor& from = can_->has() && (!nmea_->has() || can_->time() <= nmea_->time()) ? *can_ : *nmea_;
    // The merge keeps time order, so only a line earlier than its own file's previous ones lands
    // before the latest accepted time; within the reorder window that is ordinary jitter.
    if (last_ && from.time() + window_ < *last_) {
      const auto item = from.take();
      // candump's timestamps are Unix time: shown as UTC, so a stray old line is recognisable.
      from.refuse(item.line, "timestamp goes back",
                  iso8601(bus::UtcTime(item.time.time_since_epoch())) + " is " +
                      seconds_text(bus::seconds(*last_) - bus::seconds(item.time)) +
                      " before the session's latest accepted line (" +
                      iso8601(bus::UtcTime(last_->time_since_epoch())) + ")");
      continue;
    }
    pending_ = &from;
  }
  if (!pending_) return std::nullopt;
  return pending_->time();
}

bool SessionReader::next(std::vector<bus::Measurement>& out) {
  if (!peek()) return false;
  Cursor& from = *pending_;
  pending_ = nullptr;
  const auto item = from.take();
  if (!first_) first_ = item.time;
  if (!last_ || item.time > *last_) last_ = item.time;
  const auto start = out.size();
  if (item.frame) {
    can_in_.frame(item.time, *item.frame, out);
  } else {
    nmea_in_.line(item.time, item.sentence, out);
  }
  for (auto m = out.begin() + static_cast<std::ptrdiff_t>(start); m != out.end(); ++m) {
    if (const auto* r = std::get_if<bus::Rejected>(&m->payload); r && !r->counter_only) {
      const auto colon = r->cause.find(':');
      from.reject(item.line, r->cause.substr(0, colon), colon == std::string::npos ? "" : r->cause.substr(colon + 2));
    }
  }
  return true;
}

const ReplayResult& SessionReader::result() {
  result_.can_stats = can_in_.stats();
  result_.nmea_counters = nmea_in_.counters();
  if (first_) result_.session_s = bus::seconds(*last_) - bus::seconds(*first_);
  return result_;
}

ReplayResult replay(const ReplayOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  SessionReader reader(o.dir, o.layout, o.reorder_window);
  FilterCore core(o.core, o.model, o.map, o.on_snapshot, o.on_track);
  if (o.on_state) core.set_state_sink(o.on_state);
  if (o.on_fix) core.set_fix_sink(o.on_fix);
  if (o.on_event) core.set_event_sink(o.on_event);
  if (o.on_step) core.set_step_sink(o.on_step);
  bus::Reorderer reorder(o.reorder_window);
  std::vector<bus::Measurement> decoded, due;
  std::uint64_t measurements = 0;
  auto deliver = [&](std::vector<bus::Measurement>& ms) {
    for (const auto& m : ms) {
      core.take(m);
      ++measurements;
      if (o.after_take) o.after_take(core);
    }
    ms.clear();
  };
  while (reader.next(decoded)) {
    for (auto& m : decoded) reorder.add(std::move(m));
    decoded.clear();
    reorder.release(due);
    core.set_bus_stats({measurements, 0, reorder.reordered(), reorder.late()});
    deliver(due);
  }
  reorder.flush(due);
  deliver(due);
  core.emit_state();
  ReplayResult result = reader.result();
  result.measurements = measurements;
  result.final_snapshot = core.snapshot();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace plans::daemon
