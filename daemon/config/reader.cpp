#include "daemon/config/reader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "daemon/config/decimal.hpp"
#include "daemon/config/schema.hpp"
#include "daemon/config/suggest.hpp"

namespace plans::config::detail {

namespace {

// How the user wrote a value, for "got …".
std::string found(const toml::node& n, bool hex = false) {
  switch (n.type()) {
    case toml::node_type::string:
      return toml_string(n.as_string()->get());
    case toml::node_type::integer:
      return format_integer(n.as_integer()->get(), hex);
    case toml::node_type::floating_point:
      return shortest(n.as_floating_point()->get());
    case toml::node_type::boolean:
      return n.as_boolean()->get() ? "true" : "false";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::string list(std::span<const std::string_view> names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += "\"" + std::string(names[i]) + "\"";
  }
  return s;
}

class Reader final : public Visitor {
 public:
  Reader(const toml::table& root, std::string_view source) : source_(source) {
    frames_.push_back({&root, "", {}, root.source().begin});
  }

  // Reports the root's unknown tables; returns every error in file order.
  std::vector<std::string> finish() {
    close(frames_.back());
    frames_.pop_back();
    std::stable_sort(errors_.begin(), errors_.end(), [](const Error& a, const Error& b) {
      // Errors without a position (line 0) last.
      const auto key = [](const Error& e) { return std::tuple(e.line == 0, e.line, e.column); };
      return key(a) < key(b);
    });
    std::vector<std::string> out;
    for (Error& e : errors_) out.push_back(std::move(e.text));
    return out;
  }

  void table(std::string_view key, const std::function<void()>& body) override {
    bool present = false;
    optional_table(key, present, body);
  }

  void optional_table(std::string_view key, bool& present,
                      const std::function<void()>& body) override {
    present = false;
    const auto f = lookup(key);
    if (!f) return;
    const toml::table* t = f->node->as_table();
    if (t == nullptr) {
      error(f->where, key, "expected a table, got " + found(*f->node));
      return;
    }
    present = true;
    enter(key, *t, body);
  }

  void number(std::string_view key, double& value, const Range& range, Unit unit,
              bool required) override {
    const auto f = lookup(key);
    if (!f) {
      if (required) error(frames_.back().where, key, "missing; expected " + range.describe());
      return;
    }
    const std::optional<double> v = as_number(*f->node);
    if (!v || !range.contains(*v)) {
      error(f->where, key, "expected " + range.describe() + ", got " + found(*f->node));
      return;
    }
    value = to_struct(*v, unit);
  }

  void integer(std::string_view key, long long& value, const IntRule& rule) override {
    const auto f = lookup(key);
    if (!f) return;
    const auto* i = f->node->as_integer();
    if (i == nullptr || !rule.contains(i->get())) {
      error(f->where, key, "expected " + rule.describe() + ", got " + found(*f->node, rule.hex));
      return;
    }
    value = i->get();
  }

  void boolean(std::string_view key, bool& value) override {
    const auto f = lookup(key);
    if (!f) return;
    const auto* b = f->node->as_boolean();
    if (b == nullptr) {
      error(f->where, key, "expected true or false, got " + found(*f->node));
      return;
    }
    value = b->get();
  }

  void text(std::string_view key, std::string& value, std::string_view expected,
            const TextCheck& check) override {
    const auto f = lookup(key);
    if (!f) return;
    const auto* s = f->node->as_string();
    if (s == nullptr) {
      error(f->where, key,
            "expected a string: " + std::string(expected) + ", got " + found(*f->node));
      return;
    }
    if (check) {
      if (const auto problem = check(s->get())) {
        error(f->where, key,
              "expected " + std::string(expected) + ", got " + found(*f->node) +
                  (problem->empty() ? "" : " (" + *problem + ")"));
        return;
      }
    }
    value = s->get();
  }

  void choice(std::string_view key, int& index, std::span<const std::string_view> names) override {
    const auto f = lookup(key);
    if (!f) return;
    if (const auto* s = f->node->as_string()) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == s->get()) {
          index = static_cast<int>(i);
          return;
        }
      }
    }
    std::string message = "expected " + list(names) + ", got " + found(*f->node);
    if (const auto* s = f->node->as_string()) {
      if (const auto near = closest(s->get(), names))
        message += "; did you mean '" + std::string(*near) + "'?";
    }
    error(f->where, key, message);
  }

  void markov(std::string_view key, nav::Markov& value, std::string_view sigma_key,
              Unit unit) override {
    double sigma = std::numeric_limits<double>::quiet_NaN();  // stays NaN unless the file sets it
    table(key, [&] {
      number("tau_s", value.tau_s, positive(), as_is, false);
      number(sigma_key, sigma, non_negative(), as_is, false);
    });
    if (!std::isnan(sigma)) value.variance = markov_variance(sigma, unit);
  }

  void check(bool ok, std::initializer_list<std::string_view> keys,
             std::string_view message) override {
    if (ok) return;
    std::optional<std::pair<std::string, toml::source_position>> last;
    for (const std::string_view k : keys) {
      const std::string d = dotted(k);
      if (failed_.count(d) != 0)
        return;  // already reported: the value is the default, not the user's
      const auto it = seen_.find(d);
      if (it != seen_.end() && (!last || std::tie(it->second.line, it->second.column) >
                                             std::tie(last->second.line, last->second.column))) {
        last = *it;
      }
    }
    if (last) {
      add(last->second, last->first, std::string(message));
    } else {
      add(frames_.back().where, dotted(*keys.begin()), std::string(message));
    }
  }

 private:
  struct Frame {
    const toml::table* table;
    std::string path;
    std::vector<std::string_view> known;
    toml::source_position where;
  };
  struct Found {
    const toml::node* node;
    toml::source_position where;
  };
  struct Error {
    std::uint32_t line, column;
    std::string text;
  };

  std::string dotted(std::string_view key) const {
    const std::string& path = frames_.back().path;
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  std::optional<Found> lookup(std::string_view key) {
    Frame& frame = frames_.back();
    frame.known.push_back(key);
    const auto it = frame.table->find(key);
    if (it == frame.table->end()) return std::nullopt;
    const toml::source_position where = it->first.source().begin;
    seen_[dotted(key)] = where;
    return Found{&it->second, where};
  }

  void enter(std::string_view key, const toml::table& t, const std::function<void()>& body) {
    frames_.push_back({&t, dotted(key), {}, t.source().begin});
    body();
    close(frames_.back());
    frames_.pop_back();
  }

  // Every key the schema did not ask for is an error.
  void close(const Frame& frame) {
    for (const auto& [k, node] : *frame.table) {
      if (std::find(frame.known.begin(), frame.known.end(), k.str()) != frame.known.end()) continue;
      const std::string d =
          frame.path.empty() ? std::string(k.str()) : frame.path + "." + std::string(k.str());
      std::string message = node.is_table() ? "unknown table" : "unknown key";
      if (const auto near = closest(k.str(), frame.known)) {
        message += "; did you mean '" + std::string(*near) + "'?";
      } else if (!frame.known.empty()) {
        message += "; expected one of:";
        for (const std::string_view known : frame.known) message += " " + std::string(known);
      }
      add(k.source().begin, d, message);
    }
  }

  void error(toml::source_position where, std::string_view key, std::string message) {
    failed_.insert(dotted(key));
    add(where, dotted(key), std::move(message));
  }

  void add(toml::source_position where, const std::string& key, std::string message) {
    std::string text = source_;
    if (where.line != 0)
      text += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
    text += ": " + key + ": " + message;
    errors_.push_back({where.line, where.column, std::move(text)});
  }

  std::string source_;
  std::vector<Frame> frames_;
  std::vector<Error> errors_;
  std::map<std::string, toml::source_position> seen_;  // dotted key → where the file sets it
  std::set<std::string> failed_;                       // dotted keys already reported
};

}  // namespace

ReadResult read_config(std::string_view toml_text, std::string_view source_name) {
  ReadResult result;
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const toml::source_position where = e.source().begin;
    std::string text = std::string(source_name);
    if (where.line != 0)
      text += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
    text += ": TOML syntax error: " + std::string(e.description());
    result.errors.push_back(std::move(text));
    return result;
  }
  Reader reader(root, source_name);
  walk(reader, result.config);
  result.errors = reader.finish();
  return result;
}

}  // namespace plans::config::detail
