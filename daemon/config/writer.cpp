// to_toml and config_keys: the schema walked to write a configuration out and to list its keys.
#include <cmath>
#include <stdexcept>

#include "daemon/config/config.hpp"
#include "daemon/config/decimal.hpp"
#include "daemon/config/schema.hpp"

namespace plans::config {

namespace {

using detail::IntRule;
using detail::Range;
using detail::TextCheck;
using detail::Unit;

std::string join(const std::vector<std::string>& path) {
  std::string s;
  for (const std::string& p : path) s += (s.empty() ? "" : ".") + p;
  return s;
}

class Writer final : public detail::Visitor {
 public:
  std::string take() { return std::move(out_); }

  void table(std::string_view key, const std::function<void()>& body) override {
    path_.emplace_back(key);
    out_ += (out_.empty() ? "[" : "\n[") + join(path_) + "]\n";
    body();
    path_.pop_back();
  }
  void optional_table(std::string_view key, bool& present,
                      const std::function<void()>& body) override {
    if (present) table(key, body);
  }
  void number(std::string_view key, double& value, const Range&, Unit unit, bool) override {
    line(key, detail::exact_decimal(value, value / unit.factor,
                                    [unit](double d) { return detail::to_struct(d, unit); }));
  }
  void integer(std::string_view key, long long& value, const IntRule& rule) override {
    line(key, detail::format_integer(value, rule.hex));
  }
  void boolean(std::string_view key, bool& value) override { line(key, value ? "true" : "false"); }
  void text(std::string_view key, std::string& value, std::string_view, const TextCheck&) override {
    line(key, detail::toml_string(value));
  }
  void choice(std::string_view key, int& index, std::span<const std::string_view> names) override {
    if (index < 0) {
      path_.emplace_back(key);
      const std::string where = join(path_);
      throw std::invalid_argument("to_toml: " + where +
                                  " holds a value that has no name in plansd.toml");
    }
    line(key, detail::toml_string(names[static_cast<std::size_t>(index)]));
  }
  void markov(std::string_view key, nav::Markov& value, std::string_view sigma_key,
              Unit unit) override {
    const std::string tau =
        detail::exact_decimal(value.tau_s, value.tau_s, [](double d) { return d; });
    const std::string sigma =
        detail::exact_decimal(value.variance, std::sqrt(value.variance) / unit.factor,
                              [unit](double d) { return detail::markov_variance(d, unit); });
    line(key, "{ tau_s = " + tau + ", " + std::string(sigma_key) + " = " + sigma + " }");
  }
  void check(bool, std::initializer_list<std::string_view>, std::string_view) override {}

 private:
  void line(std::string_view key, const std::string& value) {
    out_ += std::string(key) + " = " + value + "\n";
  }
  std::string out_;
  std::vector<std::string> path_;
};

class Lister final : public detail::Visitor {
 public:
  std::vector<std::string> take() { return std::move(keys_); }

  void table(std::string_view key, const std::function<void()>& body) override {
    path_.emplace_back(key);
    body();
    path_.pop_back();
  }
  void optional_table(std::string_view key, bool&, const std::function<void()>& body) override {
    table(key, body);
  }
  void number(std::string_view key, double&, const Range&, Unit, bool) override { add(key); }
  void integer(std::string_view key, long long&, const IntRule&) override { add(key); }
  void boolean(std::string_view key, bool&) override { add(key); }
  void text(std::string_view key, std::string&, std::string_view, const TextCheck&) override {
    add(key);
  }
  void choice(std::string_view key, int&, std::span<const std::string_view>) override { add(key); }
  void markov(std::string_view key, nav::Markov&, std::string_view sigma_key, Unit) override {
    add(std::string(key) + ".tau_s");
    add(std::string(key) + "." + std::string(sigma_key));
  }
  void check(bool, std::initializer_list<std::string_view>, std::string_view) override {}

 private:
  void add(std::string_view key) {
    path_.emplace_back(key);
    keys_.push_back(join(path_));
    path_.pop_back();
  }
  std::vector<std::string> path_;
  std::vector<std::string> keys_;
};

}  // namespace

std::string to_toml(const DaemonConfig& config) {
  DaemonConfig copy = config;  // the schema's walk takes its values by reference
  Writer writer;
  detail::walk(writer, copy);
  return writer.take();
}

std::vector<std::string> config_keys() {
  DaemonConfig c = default_config();
  Lister lister;
  detail::walk(lister, c);
  return lister.take();
}

}  // namespace plans::config
