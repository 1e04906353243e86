#include "storage/writer.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "storage/resume.hpp"
#include "storage/writer_session.hpp"

namespace plans::storage {
namespace {

using Clock = std::chrono::steady_clock;

template <typename T>
void prepend(std::deque<T>& to, std::deque<T>& from) {
  to.insert(to.begin(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  from.clear();
}

const WriterOptions& checked(const WriterOptions& o) {
  if (o.database.empty()) throw std::invalid_argument("storage writer: the database path is empty");
  if (o.buffer_rows < 1) throw std::invalid_argument("storage writer: buffer_rows must be at least 1");
  if (o.batch_rows < 1) throw std::invalid_argument("storage writer: batch_rows must be at least 1");
  if (o.sync_interval <= std::chrono::milliseconds(0)) {
    throw std::invalid_argument("storage writer: sync_interval must be > 0");
  }
  if (o.retry_initial <= std::chrono::milliseconds(0) || o.retry_max < o.retry_initial) {
    throw std::invalid_argument("storage writer: need 0 < retry_initial <= retry_max");
  }
  return o;
}

}  // namespace

Writer::Writer(WriterOptions options)
    : options_(checked(options)), max_size_bytes_(options_.max_size_bytes) {
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

Writer::~Writer() {
  flush(options_.shutdown_timeout);
  thread_.request_stop();
  thread_.join();
}

UtcTime Writer::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
}

void Writer::make_room() {
  while (buffer_.bounded_rows() > options_.buffer_rows) {
    if (!buffer_.steps.empty()) {  // the smoother's record goes first: the track is worth more
      buffer_.steps.pop_front();
    } else if (!buffer_.track.empty()) {
      buffer_.track.pop_front();
    } else if (!buffer_.fixes.empty()) {
      buffer_.fixes.pop_front();
    } else if (!buffer_.events.empty()) {
      buffer_.events.pop_front();
    } else {
      buffer_.calibration.pop_front();
    }
    ++status_.dropped_rows;
  }
}

void Writer::pushed() {
  make_room();
  // Wake the writer once when a batch is full; until it has taken it, more pushes need no wake-up.
  if (buffer_.bounded_rows() == options_.batch_rows) wake_.notify_one();
}

void Writer::push(TrackRow row) {
  std::lock_guard lock(mutex_);
  buffer_.track.push_back(std::move(row));
  pushed();
}

void Writer::push(SmootherStepRow row) {
  std::lock_guard lock(mutex_);
  buffer_.steps.push_back(std::move(row));
  pushed();
}

void Writer::push(SnapshotRow row) {
  check(row);
  std::lock_guard lock(mutex_);
  buffer_.snapshot = std::move(row);
}

void Writer::push(FixRow row) {
  std::lock_guard lock(mutex_);
  buffer_.fixes.push_back(std::move(row));
  pushed();
}

void Writer::push(EventRow row) {
  std::lock_guard lock(mutex_);
  buffer_.events.push_back(std::move(row));
  pushed();
}

void Writer::push(CalibrationRow row) {
  check(row);
  std::lock_guard lock(mutex_);
  buffer_.calibration.push_back(std::move(row));
  pushed();
}

WriterStatus Writer::status() const {
  std::lock_guard lock(mutex_);
  WriterStatus s = status_;
  s.pending_rows = buffer_.rows() + in_flight_;
  return s;
}

bool Writer::flush(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const auto drained = [this] { return buffer_.empty() && in_flight_ == 0; };
  if (drained()) return true;
  flush_requested_ = true;
  wake_.notify_all();
  return drained_.wait_for(lock, timeout, drained);
}

void Writer::set_max_size_bytes(std::uint64_t bytes) {
  std::lock_guard lock(mutex_);
  max_size_bytes_ = bytes;
}

RowBatch Writer::take() {
  RowBatch b;
  const auto n = static_cast<std::ptrdiff_t>(std::min(options_.batch_rows, buffer_.track.size()));
  b.track.assign(std::make_move_iterator(buffer_.track.begin()), std::make_move_iterator(buffer_.track.begin() + n));
  buffer_.track.erase(buffer_.track.begin(), buffer_.track.begin() + n);
  const auto m = static_cast<std::ptrdiff_t>(std::min(options_.batch_rows, buffer_.steps.size()));
  b.steps.assign(std::make_move_iterator(buffer_.steps.begin()), std::make_move_iterator(buffer_.steps.begin() + m));
  buffer_.steps.erase(buffer_.steps.begin(), buffer_.steps.begin() + m);
  b.fixes.swap(buffer_.fixes);
  b.events.swap(buffer_.events);
  b.calibration.swap(buffer_.calibration);
  b.snapshot.swap(buffer_.snapshot);
  in_flight_ = b.rows();
  return b;
}

void Writer::put_back(RowBatch&& batch) {
  // The batch is older than anything pushed meanwhile: it goes in front, and is the first to be
  // dropped if the buffer overflows.
  prepend(buffer_.track, batch.track);
  prepend(buffer_.fixes, batch.fixes);
  prepend(buffer_.steps, batch.steps);
  prepend(buffer_.events, batch.events);
  prepend(buffer_.calibration, batch.calibration);
  if (!buffer_.snapshot) buffer_.snapshot = std::move(batch.snapshot);  // else a newer one was pushed
  make_room();
}

void Writer::run(std::stop_token stop) {
  WriterSession session(options_);
  auto backoff = options_.retry_initial;
  auto next_attempt = Clock::now();  // the first cycle opens the file at once: problems show early
  std::uint64_t dropped_at_fault = 0;
  std::unique_lock lock(mutex_);
  const auto batch_ready = [this] {
    return status_.ok && (flush_requested_ || buffer_.bounded_rows() >= options_.batch_rows);
  };
  while (!stop.stop_requested()) {
    wake_.wait_until(lock, stop, next_attempt, batch_ready);
    if (stop.stop_requested()) break;
    const auto started = Clock::now();
    if (started < next_attempt && !batch_ready()) continue;  // woken early, nothing to do

    RowBatch batch = take();
    const std::uint64_t max_size = max_size_bytes_;
    lock.unlock();
    CommitResult result = session.commit(batch, max_size, now());
    lock.lock();

    in_flight_ = 0;
    const UtcTime utc = now();
    if (result.committed) {
      status_.rows_written += batch.rows() + result.extra_rows;
      if (!batch.empty() || result.extra_rows > 0) {
        ++status_.transactions;
        status_.last_commit = utc;
      }
    } else {
      put_back(std::move(batch));
    }
    if (!result.notice.empty()) status_.notice = result.notice;
    if (result.recreated) {
      ++status_.recreations;
      status_.last_fault = *result.recreated;
    }
    status_.pruned_rows += result.pruned_rows;
    if (options_.on_retention) {
      for (const auto& line : result.pruned) options_.on_retention(line);
    }

    if (result.fault) {
      if (status_.ok) {
        status_.fault_since = utc;
        dropped_at_fault = status_.dropped_rows;
      }
      status_.ok = false;
      status_.fault_kind = result.fault->kind;
      status_.fault = result.fault->reason;
      status_.fault_detail = result.fault->detail;
      status_.last_fault = result.fault->reason;
      next_attempt = started + backoff;
      backoff = std::min(backoff * 2, options_.retry_max);
    } else {
      if (!status_.ok) {
        // The outage goes into the database once it can be written again.
        ++status_.recoveries;
        const UtcTime since = status_.fault_since.value_or(utc);
        buffer_.events.push_back({since, EventKind::storage_fault, status_.fault_detail});
        buffer_.events.push_back(
            {utc, EventKind::storage_recovery,
             "writing again after " + describe_duration(utc - since) + " of '" + status_.fault + "'; " +
                 std::to_string(status_.dropped_rows - dropped_at_fault) + " rows dropped meanwhile"});
        make_room();
      }
      status_.ok = true;
      status_.fault_kind = FaultKind::none;
      status_.fault.clear();
      status_.fault_detail.clear();
      status_.fault_since.reset();
      backoff = options_.retry_initial;
      next_attempt = started + options_.sync_interval;
    }
    if (buffer_.empty()) {
      flush_requested_ = false;
      drained_.notify_all();
    }
  }
}

}  // namespace plans::storage
