// ISO 8601 / RFC 3339 timestamps as the API writes and reads them.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bus/snapshot.hpp"

namespace plans::api {

// UTC as "2026-01-02T03:04:05.678Z": `decimals` (0..6) digits of seconds, truncated (not
// rounded), so a time never appears in the next second, minute or day. Years 0000..9999.
std::string format_utc(bus::UtcTime t, int decimals = 3);

// Parses "YYYY-MM-DDTHH:MM:SS[.fraction](Z|±hh:mm|±hhmm)" (RFC 3339; 't'/'z' in either case, a
// space for 'T') or a bare date "YYYY-MM-DD" (midnight UTC). Fractions finer than 1 µs are
// truncated. A time without a zone is rejected: it would be read as someone's local time. A space
// in place of the '+' of an offset is accepted, because an unescaped '+' in a URL query arrives as
// a space. Returns nothing for anything else, including impossible dates (2026-02-30) and
// second 60.
std::optional<bus::UtcTime> parse_utc(std::string_view text);

}  // namespace plans::api
