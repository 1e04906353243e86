// Numbers and strings as TOML text, written so that reading them back gives the same bits.
// Internal to daemon/config.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace plans::config::detail {

// The shortest decimal that reads back as v, always as a TOML float ("6000.0", "1e+20", "nan").
std::string shortest(double v);

// The shortest decimal d near guess for which convert(d) == target exactly (a value held in radians
// written in degrees: the file's 0.2 must read back as the struct's 0.2·deg to the last bit). When
// no decimal near guess converts exactly, the shortest form of guess.
std::string exact_decimal(double target, double guess,
                          const std::function<double(double)>& convert);

// A TOML basic string: quoted, with \", \\ and control characters escaped.
std::string toml_string(std::string_view s);

}  // namespace plans::config::detail
