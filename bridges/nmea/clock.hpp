// Full UTC times for sentences that carry only the time of day.
//
// GGA, GST, PLTF, PLVH (and RMC/ZDA with an empty date) say what time it is but not which day.
// DateTracker remembers the date of the latest RMC or ZDA that had one, and the time of day that
// went with it, and carries it forward across midnight: a time of day more than 12 h EARLIER than
// the last one seen means the next day (23:59:59 → 00:00:00), more than 12 h LATER means the
// previous day (a late sentence from before midnight that arrives after the first one from after
// it). Later dated sentences replace the date. Without any date yet, there is no full time.
//
// Times are seconds since 1970-01-01T00:00:00Z on the POSIX time scale (86 400 s a day, no leap
// seconds) as a double: about 0.2 µs resolution today, far finer than NMEA's 1–10 ms. A leap
// second 23:59:60.x maps to 00:00:00.x of the next day.
#pragma once

#include <optional>
#include <string>

#include "bridges/nmea/sentences.hpp"

namespace plans::nmea {

// Seconds since the epoch at `time_of_day_s` on `date` (UTC, POSIX scale).
double unix_time_s(const Date& date, double time_of_day_s);
// The UTC date of a POSIX time.
Date date_of(double unix_time_s);
// ISO 8601 UTC with `decimals` (0–9) digits of seconds: "2007-12-23T19:32:21.000Z". Rounds to
// the last digit (a carry into the next second, minute or day is handled).
std::string iso8601(double unix_time_s, int decimals = 3);

class DateTracker {
 public:
  // Learns from the sentence (RMC or ZDA with a date) and returns its full UTC time: nullopt when
  // it carries no time of day (VTG, GSA, empty time field) or no date is known yet.
  std::optional<double> update(const Sentence& sentence);
  // The full time of a time of day without learning anything from it.
  std::optional<double> resolve(double time_of_day_s) const;
  // The date of the latest time of day seen, once a dated sentence has been seen.
  std::optional<Date> date() const { return date_; }

 private:
  std::optional<Date> date_;
  double last_time_of_day_s_ = 0;
};

}  // namespace plans::nmea
