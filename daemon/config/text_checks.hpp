// Checks of the string-valued keys (schema's TextCheck): nullopt when the text is acceptable, else
// what is wrong with it. Internal to daemon/config.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace plans::config::detail {

// A Linux network interface name as the kernel accepts it (dev_valid_name): 1–15 bytes, not "." or
// "..", no '/', ':' or whitespace.
std::optional<std::string> check_interface_name(std::string_view name);
// "" (no receiver) or an absolute path.
std::optional<std::string> check_device_path(std::string_view path);
std::optional<std::string> check_not_empty(std::string_view text);
// What parse_listen_address would say.
std::optional<std::string> check_listen_address(std::string_view text);

}  // namespace plans::config::detail
