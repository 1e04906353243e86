#include "bridges/can/counter.hpp"

namespace plans::can {
namespace {

void add(CounterTotals& totals, const CounterCheck& check) {
  switch (check.status) {
    case CounterStatus::ok: ++totals.ok; break;
    case CounterStatus::repeated: ++totals.repeated; break;
    case CounterStatus::skipped:
      ++totals.skipped;
      totals.frames_missed += check.missed;
      break;
  }
}

}  // namespace

CounterCheck CounterChecker::check(std::uint32_t id, std::uint8_t counter) {
  const auto value = static_cast<std::uint8_t>(counter & 0x0FU);
  PerId& entry = ids_[id];
  CounterCheck result;
  if (entry.has_last) {
    const auto step = static_cast<std::uint8_t>((value - entry.last) & 0x0FU);
    if (step == 0) {
      result.status = CounterStatus::repeated;
    } else if (step != 1) {
      result.status = CounterStatus::skipped;
      result.missed = static_cast<std::uint8_t>(step - 1);
    }
  }
  entry.has_last = true;
  entry.last = value;
  add(entry.totals, result);
  add(totals_, result);
  return result;
}

void CounterChecker::reset() {
  for (auto& [id, entry] : ids_) entry.has_last = false;
}

void CounterChecker::reset(std::uint32_t id) {
  const auto it = ids_.find(id);
  if (it != ids_.end()) it->second.has_last = false;
}

CounterTotals CounterChecker::totals(std::uint32_t id) const {
  const auto it = ids_.find(id);
  return it == ids_.end() ? CounterTotals{} : it->second.totals;
}

}  // namespace plans::can
