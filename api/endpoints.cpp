#include "api/endpoints.hpp"

#include <cmath>
#include <exception>
#include <sstream>

namespace plans::api {

namespace {

std::vector<std::string_view> segments(std::string_view path) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i <= path.size()) {
    const std::size_t j = path.find('/', i);
    const std::size_t end = j == std::string_view::npos ? path.size() : j;
    out.push_back(path.substr(i, end - i));
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return out;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string type_name(const Json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

}  // namespace

void bad_request(const std::string& message) { throw ApiError(400, message); }

void Endpoints::add(Endpoint endpoint) {
  for (const auto& e : list_) {
    if (e.pattern == endpoint.pattern) throw std::logic_error("endpoint " + endpoint.pattern + " added twice");
  }
  list_.push_back(std::move(endpoint));
}

const Endpoint* Endpoints::match(const std::string& path,
                                 std::vector<std::pair<std::string, std::string>>& path_params) const {
  const auto want = segments(path);
  for (const auto& e : list_) {
    const auto pat = segments(e.pattern);
    if (pat.size() != want.size()) continue;
    std::vector<std::pair<std::string, std::string>> found;
    bool ok = true;
    for (std::size_t i = 0; i < pat.size() && ok; ++i) {
      const auto p = pat[i];
      if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
        if (want[i].empty()) ok = false;
        else found.emplace_back(std::string(p.substr(1, p.size() - 2)), std::string(want[i]));
      } else {
        ok = p == want[i];
      }
    }
    if (ok) {
      path_params = std::move(found);
      return &e;
    }
  }
  return nullptr;
}

ApiReply Endpoints::dispatch(const Endpoint& endpoint, const ApiRequest& request) {
  const std::string method = request.method == "HEAD" ? "GET" : request.method;
  const auto it = endpoint.methods.find(method);
  if (it == endpoint.methods.end()) {
    std::string allow;
    for (const auto& [m, h] : endpoint.methods) {
      allow += (allow.empty() ? "" : ", ") + m;
      if (m == "GET") allow += ", HEAD";
    }
    ApiReply r{405, error_json("method " + request.method + " is not allowed on " + request.path +
                               " (use " + allow + ")"),
               allow};
    return r;
  }
  if (request.body.size() > endpoint.max_body) {
    return {413, error_json("request body of " + std::to_string(request.body.size()) +
                            " bytes is larger than the " + std::to_string(endpoint.max_body) +
                            " bytes " + request.path + " takes")};
  }
  try {
    return it->second(request);
  } catch (const ApiError& e) {
    return {e.status, error_json(e.what())};
  } catch (const std::exception& e) {
    return {500, error_json(std::string("internal error: ") + e.what())};
  }
}

Json json_body(const ApiRequest& request) {
  const std::string_view type = std::string_view(request.content_type).substr(0, request.content_type.find(';'));
  std::string lower;
  for (char c : type) {
    if (c != ' ' && c != '\t') lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (lower != "application/json") {
    throw ApiError(415, "the body must be JSON with Content-Type: application/json (got " +
                            (request.content_type.empty() ? std::string("none") : "'" + request.content_type + "'") + ")");
  }
  try {
    return Json::parse(request.body);
  } catch (const Json::parse_error& e) {
    throw ApiError(400, "the body is not valid JSON: byte " + std::to_string(e.byte) + ": " +
                            (request.body.empty() ? std::string("empty body") : std::string(e.what())));
  }
}

Fields::Fields(const Json& object, std::string where) : object_(object), where_(std::move(where)) {
  if (!object_.is_object()) {
    bad_request((where_.empty() ? std::string("the body") : where_) + " must be a JSON object, not " +
                type_name(object_));
  }
}

std::string Fields::name(std::string_view key) const {
  return where_.empty() ? std::string(key) : where_ + "." + std::string(key);
}

bool Fields::has(std::string_view key) const { return object_.contains(key); }

const Json* Fields::find(std::string_view key) {
  asked_.emplace(key);
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

std::optional<double> Fields::optional_number(std::string_view key, double min, double max) {
  const Json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_number()) bad_request(name(key) + " must be a number, not " + type_name(*v));
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < min || x > max) {
    bad_request(name(key) + ": " + number_text(x) + " is outside " + number_text(min) + ".." + number_text(max));
  }
  return x;
}

double Fields::number(std::string_view key, double min, double max) {
  const auto v = optional_number(key, min, max);
  if (!v) bad_request("missing " + name(key) + " (a number in " + number_text(min) + ".." + number_text(max) + ")");
  return *v;
}

std::optional<long long> Fields::optional_integer(std::string_view key, long long min, long long max) {
  const Json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_number_integer()) bad_request(name(key) + " must be an integer, not " + type_name(*v));
  const long long x = v->get<long long>();
  if (x < min || x > max) {
    bad_request(name(key) + ": " + std::to_string(x) + " is outside " + std::to_string(min) + ".." + std::to_string(max));
  }
  return x;
}

long long Fields::integer(std::string_view key, long long min, long long max) {
  const auto v = optional_integer(key, min, max);
  if (!v) bad_request("missing " + name(key) + " (an integer in " + std::to_string(min) + ".." + std::to_string(max) + ")");
  return *v;
}

std::optional<std::string> Fields::optional_string(std::string_view key, std::size_t max_length) {
  const Json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) bad_request(name(key) + " must be a string, not " + type_name(*v));
  std::string s = v->get<std::string>();
  if (s.size() > max_length) {
    bad_request(name(key) + " is " + std::to_string(s.size()) + " bytes long, more than " + std::to_string(max_length));
  }
  return s;
}

std::string Fields::string(std::string_view key, std::size_t max_length) {
  auto v = optional_string(key, max_length);
  if (!v) bad_request("missing " + name(key) + " (a string)");
  return std::move(*v);
}

std::optional<std::string> Fields::optional_choice(std::string_view key, const std::vector<std::string>& choices) {
  auto v = optional_string(key);
  if (!v) return std::nullopt;
  for (const auto& c : choices) {
    if (*v == c) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  bad_request(name(key) + ": \"" + *v + "\" is not one of " + list);
}

std::string Fields::choice(std::string_view key, const std::vector<std::string>& choices) {
  auto v = optional_choice(key, choices);
  if (!v) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    bad_request("missing " + name(key) + " (one of " + list + ")");
  }
  return std::move(*v);
}

std::optional<bool> Fields::optional_boolean(std::string_view key) {
  const Json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) bad_request(name(key) + " must be true or false, not " + type_name(*v));
  return v->get<bool>();
}

bool Fields::boolean(std::string_view key) {
  const auto v = optional_boolean(key);
  if (!v) bad_request("missing " + name(key) + " (true or false)");
  return *v;
}

const Json* Fields::optional_object(std::string_view key) {
  const Json* v = find(key);
  if (v && !v->is_object()) bad_request(name(key) + " must be an object, not " + type_name(*v));
  return v;
}

const Json& Fields::object(std::string_view key) {
  const Json* v = optional_object(key);
  if (!v) bad_request("missing " + name(key) + " (an object)");
  return *v;
}

const Json* Fields::optional_array(std::string_view key) {
  const Json* v = find(key);
  if (v && !v->is_array()) bad_request(name(key) + " must be an array, not " + type_name(*v));
  return v;
}

const Json& Fields::array(std::string_view key) {
  const Json* v = optional_array(key);
  if (!v) bad_request("missing " + name(key) + " (an array)");
  return *v;
}

void Fields::done() const {
  std::string unknown;
  for (const auto& [k, v] : object_.items()) {
    if (!asked_.contains(k)) unknown += (unknown.empty() ? "'" : ", '") + k + "'";
  }
  if (unknown.empty()) return;
  std::string expected;
  for (const auto& k : asked_) expected += (expected.empty() ? "" : ", ") + k;
  bad_request("unknown key " + unknown + (where_.empty() ? "" : " in " + where_) + " (expected " +
              expected + ")");
}

}  // namespace plans::api
