#include "daemon/config/config.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "daemon/config/equality.hpp"
#include "daemon/config/reader.hpp"

namespace plans::config {

namespace {
std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += (s.empty() ? "" : "\n") + l;
  return s;
}
}  // namespace

ConfigError::ConfigError(std::vector<std::string> errors)
    : std::runtime_error(joined(errors)), errors_(std::move(errors)) {}

std::string_view name(LogLevel level) {
  switch (level) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::notice:
      return "notice";
    case LogLevel::warning:
      return "warning";
    case LogLevel::err:
      return "err";
  }
  return "?";
}

bool operator==(const FilterConfig& a, const FilterConfig& b) {
  const bool same_start =
      a.start.has_value() == b.start.has_value() && (!a.start || detail::same(*a.start, *b.start));
  return detail::same(a.navigator, b.navigator) && a.magnetic_model == b.magnetic_model &&
         same_start && a.late_fix.checkpoint_interval_s == b.late_fix.checkpoint_interval_s;
}

DaemonConfig default_config() { return DaemonConfig{}; }

DaemonConfig parse_config(std::string_view toml_text, std::string_view source_name) {
  detail::ReadResult r = detail::read_config(toml_text, source_name);
  if (!r.errors.empty()) throw ConfigError(std::move(r.errors));
  return std::move(r.config);
}

DaemonConfig load_config(const std::filesystem::path& file) {
  const auto fail = [&](const std::string& why) {
    throw ConfigError({file.string() + ": cannot read the configuration: " + why});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail("it is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(std::strerror(errno));
  return parse_config(text.str(), file.string());
}

}  // namespace plans::config
