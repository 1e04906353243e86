// Parsing plansd.toml text (toml++) and checking it against the schema. Internal to daemon/config;
// parse_config is the public face.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "daemon/config/config.hpp"

namespace plans::config::detail {

struct ReadResult {
  DaemonConfig config;              // defaults where the text is silent or wrong
  std::vector<std::string> errors;  // "SOURCE:LINE:COLUMN: key: message", in file order
};

// A syntax error gives a single error (toml++ stops at the first); otherwise every error found.
ReadResult read_config(std::string_view toml_text, std::string_view source_name);

}  // namespace plans::config::detail
