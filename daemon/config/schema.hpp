// The keys of plansd.toml, described once (walk) and visited three ways: the reader checks a parsed
// file and fills a DaemonConfig, the writer turns one into TOML, the lister names the keys. One
// description keeps the three from drifting apart. Internal to daemon/config.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/config/config.hpp"
#include "daemon/config/equality.hpp"

namespace plans::config::detail {

// How a number in the file becomes the struct's value: struct value = file value × factor.
struct Unit {
  double factor = 1.0;
};
inline constexpr Unit as_is{1.0};
inline constexpr Unit degrees{geodesy::deg};                    // deg → rad
inline constexpr Unit degrees_per_hour{geodesy::deg / 3600.0};  // deg/h → rad/s
// The one conversion the reader applies and the writer inverts.
inline double to_struct(double file_value, Unit unit) { return file_value * unit.factor; }
inline double markov_variance(double file_sigma, Unit unit) {
  const double sigma = to_struct(file_sigma, unit);
  return sigma * sigma;
}

// The allowed values of a number, in the file's unit. Non-finite numbers are never allowed.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  bool contains(double v) const;
  std::string describe() const;  // "a number > 0", "a number in [-90, 90]", …
};
Range positive();      // > 0
Range non_negative();  // >= 0
Range closed(double min, double max);
Range open(double min, double max);
Range left_open(double min, double max);  // (min, max]

// The allowed values of an integer: [min, max], or only those listed when the list is not empty.
struct IntRule {
  long long min = 0, max = 0;
  std::vector<long long> allowed;
  bool hex = false;  // written (and described) in hexadecimal
  bool contains(long long v) const;
  std::string describe() const;  // "an integer in [1, 3600]", "one of 4800, 9600, …"
};

// Decimal, or 0x… hexadecimal (non-negative values only) as TOML writes it.
std::string format_integer(long long v, bool hex);

// Checks a string: nullopt if it is fine, else what is wrong with it ("" if `expected` says it
// all).
using TextCheck = std::function<std::optional<std::string>(std::string_view)>;

class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void table(std::string_view key, const std::function<void()>& body) = 0;
  // A table that may be absent: present says whether it is (the reader sets it from the file).
  virtual void optional_table(std::string_view key, bool& present,
                              const std::function<void()>& body) = 0;
  // required: an error when the key is missing (only inside optional tables).
  virtual void number(std::string_view key, double& value, const Range& range, Unit unit,
                      bool required) = 0;
  virtual void integer(std::string_view key, long long& value, const IntRule& rule) = 0;
  virtual void boolean(std::string_view key, bool& value) = 0;
  // expected: what the string must be, for messages ("an absolute path or \"\" (no receiver)").
  virtual void text(std::string_view key, std::string& value, std::string_view expected,
                    const TextCheck& check) = 0;
  // index into names; −1 when the value has none (only a program can build such a value).
  virtual void choice(std::string_view key, int& index,
                      std::span<const std::string_view> names) = 0;
  // { tau_s = …, <sigma_key> = … } with the 1σ in the file's unit.
  virtual void markov(std::string_view key, nav::Markov& value, std::string_view sigma_key,
                      Unit unit) = 0;
  // A rule between keys of the current table: ok false is an error, reported at the last of keys
  // that the file sets.
  virtual void check(bool ok, std::initializer_list<std::string_view> keys,
                     std::string_view message) = 0;

  // Typed conveniences over the above.
  void number(std::string_view key, double& value, const Range& range, Unit unit = as_is) {
    number(key, value, range, unit, false);
  }
  template <class Int>
  void whole(std::string_view key, Int& value, const IntRule& rule) {
    auto v = static_cast<long long>(value);
    integer(key, v, rule);
    value = static_cast<Int>(v);
  }
  template <class T>
  struct Named {
    std::string_view name;
    T value;
  };
  template <class T, std::size_t N>
  void one_of(std::string_view key, T& value, const std::array<Named<T>, N>& options) {
    std::array<std::string_view, N> names{};
    int index = -1;
    for (std::size_t i = 0; i < N; ++i) {
      names[i] = options[i].name;
      if (index < 0 && same(options[i].value, value)) index = static_cast<int>(i);
    }
    choice(key, index, names);
    if (index >= 0) value = options[static_cast<std::size_t>(index)].value;
  }
};

// Every key, in the order of etc/plansd.toml (a table's plain keys before its sub-tables, as TOML
// needs when written out).
void walk(Visitor& v, DaemonConfig& c);

}  // namespace plans::config::detail
