#include "daemon/config/text_checks.hpp"

#include <stdexcept>

#include "daemon/config/config.hpp"

namespace plans::config::detail {

std::optional<std::string> check_interface_name(std::string_view name) {
  constexpr std::size_t max_length = 15;  // IFNAMSIZ − 1 for the terminating NUL
  if (name.empty()) return "empty";
  if (name.size() > max_length) {
    return std::to_string(name.size()) + " characters, at most " + std::to_string(max_length);
  }
  if (name == "." || name == "..") return "not a name";
  for (const char ch : name) {
    if (ch == '/' || ch == ':' || ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' ||
        ch == '\v' || ch == '\f') {
      return ch == '/' || ch == ':' ? std::string("contains '") + ch + "'"
                                    : std::string("contains whitespace");
    }
  }
  return std::nullopt;
}

std::optional<std::string> check_device_path(std::string_view path) {
  if (path.empty() || path.front() == '/') return std::nullopt;
  return "not an absolute path";
}

std::optional<std::string> check_not_empty(std::string_view text) {
  if (text.empty()) return std::string{};
  return std::nullopt;
}

std::optional<std::string> check_listen_address(std::string_view text) {
  try {
    parse_listen_address(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return std::nullopt;
}

}  // namespace plans::config::detail
