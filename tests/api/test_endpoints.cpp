// The seam for writes (api/endpoints.hpp): path patterns, dispatch (405, 413, ApiError, 500), JSON
// bodies (415, 400), strict Fields; and through a real ApiServer, the token the server asks for
// before an endpoint's handler runs.
#include "api/endpoints.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <stdexcept>

#include "api/server.hpp"
#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using Params = std::vector<std::pair<std::string, std::string>>;

Endpoint endpoint(std::string pattern, std::vector<std::string> methods = {"GET"}) {
  Endpoint e;
  e.pattern = std::move(pattern);
  for (const auto& m : methods) {
    e.methods[m] = [m](const ApiRequest& r) {
      Json j{{"method", m}, {"path", r.path}};
      for (const auto& [k, v] : r.path_params) j["params"][k] = v;
      return ApiReply{200, j};
    };
  }
  return e;
}

TEST(Endpoints, MatchFixedAndIdSegments) {
  Endpoints es;
  es.add(endpoint("/api/v1/waypoints"));
  es.add(endpoint("/api/v1/waypoints/{id}"));
  es.add(endpoint("/api/v1/a/{x}/b/{y}"));
  Params p;
  const Endpoint* e = es.match("/api/v1/waypoints", p);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->pattern, "/api/v1/waypoints");
  EXPECT_TRUE(p.empty());
  e = es.match("/api/v1/waypoints/42", p);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->pattern, "/api/v1/waypoints/{id}");
  EXPECT_EQ(p, (Params{{"id", "42"}}));
  ASSERT_TRUE(es.match("/api/v1/a/1/b/two", p));
  EXPECT_EQ(p, (Params{{"x", "1"}, {"y", "two"}}));
  EXPECT_FALSE(es.match("/api/v1/waypoints/", p));  // an empty segment is no id
  EXPECT_FALSE(es.match("/api/v1/waypoints/4/x", p));
  EXPECT_FALSE(es.match("/api/v1/waypoint", p));
  EXPECT_FALSE(es.match("/api/v1/a/1/c/2", p));
  EXPECT_THROW(es.add(endpoint("/api/v1/waypoints")), std::logic_error);
}

TEST(Endpoints, DispatchAnswers405WithAllowForAnotherMethod) {
  const Endpoint e = endpoint("/api/v1/route", {"GET", "PUT"});
  const ApiReply r = Endpoints::dispatch(e, ApiRequest("POST", "/api/v1/route"));
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(r.allow, "GET, HEAD, PUT");
  EXPECT_EQ(r.body["error"], "method POST is not allowed on /api/v1/route (use GET, HEAD, PUT)");
  EXPECT_EQ(Endpoints::dispatch(e, ApiRequest("HEAD", "/api/v1/route")).body["method"], "GET");
  EXPECT_EQ(Endpoints::dispatch(e, ApiRequest("PUT", "/api/v1/route")).body["method"], "PUT");
}

TEST(Endpoints, DispatchAnswers413PastMaxBody) {
  Endpoint e = endpoint("/api/v1/fix", {"POST"});
  e.max_body = 10;
  ApiRequest r("POST", "/api/v1/fix");
  r.body = std::string(10, 'x');
  EXPECT_EQ(Endpoints::dispatch(e, r).status, 200);
  r.body += "x";
  const ApiReply big = Endpoints::dispatch(e, r);
  EXPECT_EQ(big.status, 413);
  EXPECT_EQ(big.body["error"], "request body of 11 bytes is larger than the 10 bytes /api/v1/fix takes");
}

TEST(Endpoints, ApiErrorIsItsStatusAnotherExceptionA500) {
  Endpoint e;
  e.pattern = "/x";
  e.methods["POST"] = [](const ApiRequest& r) -> ApiReply {
    if (r.body == "409") throw ApiError(409, "a swing is already running");
    if (r.body == "400") bad_request("lat_deg: 91 is outside -90..90");
    throw std::runtime_error("disk full");
  };
  ApiRequest r("POST", "/x");
  r.body = "409";
  ApiReply a = Endpoints::dispatch(e, r);
  EXPECT_EQ(a.status, 409);
  EXPECT_EQ(a.body, Json({{"error", "a swing is already running"}}));
  r.body = "400";
  a = Endpoints::dispatch(e, r);
  EXPECT_EQ(a.status, 400);
  EXPECT_EQ(a.body["error"], "lat_deg: 91 is outside -90..90");
  r.body = "";
  a = Endpoints::dispatch(e, r);
  EXPECT_EQ(a.status, 500);
  EXPECT_EQ(a.body["error"], "internal error: disk full");
}

int status_of(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const ApiError& e) {
    if (message) *message = e.what();
    return e.status;
  }
  return 0;
}

ApiRequest body(std::string text, std::string type = "application/json") {
  ApiRequest r("POST", "/x");
  r.body = std::move(text);
  r.content_type = std::move(type);
  return r;
}

TEST(JsonBody, ApplicationJsonOr415BadJson400) {
  EXPECT_EQ(json_body(body("{\"a\": 1}")), Json({{"a", 1}}));
  EXPECT_EQ(json_body(body("[1]", "Application/JSON; charset=utf-8")), Json::array({1}));
  std::string m;
  EXPECT_EQ(status_of([] { json_body(body("{}", "text/plain")); }, &m), 415);
  EXPECT_NE(m.find("Content-Type: application/json (got 'text/plain')"), std::string::npos) << m;
  EXPECT_EQ(status_of([] { json_body(body("{}", "")); }, &m), 415);
  EXPECT_NE(m.find("(got none)"), std::string::npos) << m;
  EXPECT_EQ(status_of([] { json_body(body("{\"a\": }")); }, &m), 400);
  EXPECT_NE(m.find("the body is not valid JSON: byte 7"), std::string::npos) << m;
  EXPECT_EQ(status_of([] { json_body(body("")); }, &m), 400);
  EXPECT_NE(m.find("empty body"), std::string::npos) << m;
}

// The 400 message of reading `key` from `object` with `read`.
std::string message_of(const Json& object, const std::function<void(Fields&)>& read, std::string where = "") {
  std::string m;
  const int status = status_of(
      [&] {
        Fields f(object, where);
        read(f);
      },
      &m);
  EXPECT_EQ(status, 400) << object.dump();
  return m;
}

TEST(Fields, EveryGetterNamesTheKeyInIts400) {
  const Json o = Json::parse(R"({"lat": 91, "n": 1.5, "s": 3, "long": "abcdef", "b": "yes", "c": "up",
                                  "obj": [], "arr": {}})");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.number("lat", -90, 90); }), "lat: 91 is outside -90..90");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.number("none", -90, 90); }), "missing none (a number in -90..90)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.optional_number("s", 5, 6); }), "s: 3 is outside 5..6");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.number("long", 0, 1); }), "long must be a number, not a string");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.integer("n", 0, 10); }), "n must be an integer, not a number");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.integer("s", 4, 10); }), "s: 3 is outside 4..10");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.integer("none", 0, 1); }), "missing none (an integer in 0..1)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.string("s"); }), "s must be a string, not a number");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.string("long", 3); }), "long is 6 bytes long, more than 3");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.string("none"); }), "missing none (a string)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.choice("c", {"start", "stop"}); }),
            "c: \"up\" is not one of \"start\", \"stop\"");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.choice("none", {"a", "b"}); }), "missing none (one of \"a\", \"b\")");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.boolean("b"); }), "b must be true or false, not a string");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.boolean("none"); }), "missing none (true or false)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.object("obj"); }), "obj must be an object, not an array");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.object("none"); }), "missing none (an object)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.array("arr"); }), "arr must be an array, not an object");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.array("none"); }), "missing none (an array)");
  EXPECT_EQ(message_of(o, [](Fields& f) { f.integer("s", 4, 10); }, "utm"), "utm.s: 3 is outside 4..10");
  EXPECT_EQ(message_of(Json::array(), [](Fields&) {}), "the body must be a JSON object, not an array");
  EXPECT_EQ(message_of(Json(3), [](Fields&) {}, "utm"), "utm must be a JSON object, not a number");
}

TEST(Fields, GoodValuesAndAbsentOptionals) {
  const Json o = Json::parse(R"({"lat": 65.5, "n": 3, "s": "x", "b": false, "nul": null, "obj": {"k": 1}})");
  Fields f(o);
  EXPECT_EQ(f.number("lat", -90, 90), 65.5);
  EXPECT_EQ(f.integer("n", 0, 3), 3);
  EXPECT_EQ(f.string("s"), "x");
  EXPECT_FALSE(f.boolean("b"));
  EXPECT_FALSE(f.optional_number("nul", 0, 1));  // null is absent
  EXPECT_FALSE(f.optional_string("none"));
  EXPECT_EQ(f.object("obj")["k"], 1);
  EXPECT_TRUE(f.has("obj"));
  EXPECT_NO_THROW(f.done());
}

TEST(Fields, DoneListsTheUnknownKeysAndWhatWasExpected) {
  const Json o = Json::parse(R"({"name": "a", "lat_deg": 1, "latitude": 2, "x": 3})");
  std::string m = message_of(o, [](Fields& f) {
    f.string("name");
    f.number("lat_deg", -90, 90);
    f.optional_number("lon_deg", -180, 180);
    f.done();
  });
  EXPECT_EQ(m, "unknown key 'latitude', 'x' (expected lat_deg, lon_deg, name)");
  m = message_of(Json::parse(R"({"zone": 35, "band": "W"})"), [](Fields& f) {
    f.integer("zone", 1, 60);
    f.done();
  }, "utm");
  EXPECT_EQ(m, "unknown key 'band' in utm (expected zone)");
}

// Through a real server: the token before the handler.
class ServerAuth : public ::testing::Test {
 protected:
  static constexpr const char* kToken = "0123456789abcdef0123456789abcdef";
  void start(AuthConfig auth) {
    ApiConfig c{"127.0.0.1", 0};
    c.auth = std::move(auth);
    server = std::make_unique<ApiServer>(c, publisher, &track);
    Endpoint e = endpoint("/api/v1/test", {"GET", "POST"});
    server->add(std::move(e));
    server->start();
    publisher.publish(std::make_shared<const bus::Snapshot>(test::sample_snapshot(65, 25)));
  }
  httplib::Result send(const std::string& method, const std::string& path, const std::string& token) {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(5);
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    if (method == "GET") return c.Get(path, h);
    return c.Post(path, h, "{}", "application/json");
  }
  static AuthConfig auth(bool reads) {
    AuthConfig a;
    a.token = kToken;
    a.reads_need_token = reads;
    return a;
  }
  bus::SnapshotPublisher publisher;
  test::MemoryTrack track{test::sample_track(3)};
  std::unique_ptr<ApiServer> server;
};

TEST_F(ServerAuth, AWriteWithoutTheToken401WrongOne403RightOne200) {
  start(auth(false));
  auto r = send("POST", "/api/v1/test", "");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"plans\"");
  EXPECT_TRUE(Json::parse(r->body).contains("error")) << r->body;
  r = send("POST", "/api/v1/test", "not-the-token-not-the-token");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(Json::parse(r->body)["error"], "the bearer token is not this plansd's API token");
  r = send("POST", "/api/v1/test", kToken);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(Json::parse(r->body)["method"], "POST");
  // Reads stay open on loopback, the endpoint's and route()'s.
  EXPECT_EQ(send("GET", "/api/v1/test", "")->status, 200);
  EXPECT_EQ(send("GET", "/api/v1/position", "")->status, 200);
  // A write to a read-only path is its 405, to an unknown one a 404: not a 401.
  EXPECT_EQ(send("POST", "/api/v1/position", "")->status, 405);
  EXPECT_EQ(send("POST", "/api/v1/nothing", "")->status, 404);
}

TEST_F(ServerAuth, NoTokenConfiguredEveryWriteIs403) {
  start(AuthConfig{});
  const auto r = send("POST", "/api/v1/test", kToken);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(Json::parse(r->body)["error"].get<std::string>().find("no API token"), std::string::npos);
}

TEST_F(ServerAuth, OffLoopbackReadsNeedTheTokenStreamAndMetricsToo) {
  start(auth(true));
  for (const char* path : {"/api/v1/position", "/api/v1/track", "/api/v1/test", "/metrics", "/api/v1/stream"}) {
    auto r = send("GET", path, "");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"plans\"") << path;
    r = send("GET", path, "wrong-wrong-wrong-wrong");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
  }
  for (const char* path : {"/api/v1/position", "/api/v1/track", "/api/v1/test", "/metrics"}) {
    const auto r = send("GET", path, kToken);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
  }
  // The stream with the token: its first frame arrives (read until then, then stop).
  httplib::Client c("127.0.0.1", server->port());
  c.set_read_timeout(5);
  std::string got;
  const auto r = c.Get("/api/v1/stream", httplib::Headers{{"Authorization", std::string("Bearer ") + kToken}},
                       [&](const char* data, std::size_t n) {
                         got.append(data, n);
                         return got.find("\n\n") == std::string::npos;
                       });
  EXPECT_EQ(got.rfind("event: health\n", 0), 0u) << got;
}

}  // namespace
}  // namespace plans::api
