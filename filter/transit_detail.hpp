// Internal to the transit_*.cpp files: input validation shared by the pass reconstruction and the fix.
#pragma once

#include <string>

namespace plans::transit::detail {

// Throws std::invalid_argument "transit: FIELD = VALUE (expected EXPECTED)".
[[noreturn]] void bad(const std::string& field, double value, const std::string& expected);

}  // namespace plans::transit::detail
