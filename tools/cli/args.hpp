// Command-line options of the form --name VALUE, --name=VALUE and --flag, parsed strictly: an
// unknown option, a missing value, an option given twice or a malformed number is a UsageError whose
// message names the option and the value. Shared by plansctl and plans-sim (library plans_cli).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace plans::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Options {
 public:
  // valued: options that take a value ("lat" for --lat); flags: options that don't ("json").
  // Positional arguments are collected in order.
  Options(std::span<const std::string> args, const std::set<std::string>& valued,
          const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.contains(name); }
  bool has(const std::string& name) const { return values_.contains(name); }
  std::optional<std::string> value(const std::string& name) const;
  // The option as a finite number within [lo, hi]; UsageError naming it when it is missing ("--lat
  // is required"), not a number or outside the range.
  double number(const std::string& name, double lo, double hi) const;
  // The same, but nothing when the option is absent.
  std::optional<double> optional_number(const std::string& name, double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // UsageError "unexpected argument 'X'" naming the first positional argument beyond `count`.
  void max_positional(std::size_t count) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

// A strictly parsed finite double ("12.5", "-0", "1e3"; not "12abc", "", "nan", "inf").
std::optional<double> parse_number(const std::string& text);

}  // namespace plans::cli
