#include "tools/cli/args.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace plans::cli {

std::optional<double> parse_number(const std::string& text) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') {
    ++first;  // from_chars takes no leading '+' …
    if (first != last && *first == '-') return std::nullopt;  // … and "+-1" is no number
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc{} || ptr != last || first == last || !std::isfinite(v)) return std::nullopt;
  return v;
}

Options::Options(std::span<const std::string> args, const std::set<std::string>& valued,
                 const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 3 || a.rfind("--", 0) != 0) {
      // A lone "-" is a positional (standard input); "-5" may be a negative value only after an option.
      if (a != "-" && a.size() > 1 && a[0] == '-' && !parse_number(a)) {
        throw UsageError("unknown option '" + a + "'");
      }
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name.resize(eq);
    }
    if (flags.contains(name)) {
      if (inline_value) throw UsageError("option --" + name + " takes no value");
      flags_.insert(name);
    } else if (valued.contains(name)) {
      if (!inline_value && i + 1 >= args.size()) {
        throw UsageError("option --" + name + " needs a value");
      }
      if (values_.contains(name)) throw UsageError("option --" + name + " given twice");
      values_[name] = inline_value ? *inline_value : args[++i];
    } else {
      throw UsageError("unknown option '--" + name + "'");
    }
  }
}

std::optional<std::string> Options::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> Options::optional_number(const std::string& name, double lo, double hi) const {
  const auto text = value(name);
  if (!text) return std::nullopt;
  const auto v = parse_number(*text);
  if (!v) throw UsageError("--" + name + ": '" + *text + "' is not a number");
  if (*v < lo || *v > hi) {
    std::ostringstream msg;
    msg << "--" << name << ": " << *text << " is outside [" << lo << ", " << hi << "]";
    throw UsageError(msg.str());
  }
  return v;
}

void Options::max_positional(std::size_t count) const {
  if (positional_.size() > count) throw UsageError("unexpected argument '" + positional_[count] + "'");
}

double Options::number(const std::string& name, double lo, double hi) const {
  const auto v = optional_number(name, lo, hi);
  if (!v) throw UsageError("--" + name + " is required");
  return *v;
}

}  // namespace plans::cli
