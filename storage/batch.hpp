// Rows waiting for the writer thread: the Writer's buffer and the batch one transaction commits.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>

#include "storage/rows.hpp"

namespace plans::storage {

struct RowBatch {
  std::deque<TrackRow> track;           // oldest first, as everywhere here
  std::deque<FixRow> fixes;
  std::deque<EventRow> events;
  std::deque<CalibrationRow> calibration;
  std::deque<SmootherStepRow> steps;    // the smoother's record
  std::optional<SnapshotRow> snapshot;  // only the newest: a snapshot supersedes the ones before

  // The rows that count against the buffer's bound (the one snapshot does not).
  std::size_t bounded_rows() const {
    return track.size() + fixes.size() + events.size() + calibration.size() + steps.size();
  }
  std::size_t rows() const { return bounded_rows() + (snapshot ? 1 : 0); }
  bool empty() const { return rows() == 0; }
};

}  // namespace plans::storage
