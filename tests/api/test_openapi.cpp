// The OpenAPI document built into the program: the source file's text, served by route() at
// /api/v1/openapi.json, and listing every path the API serves (its own and the exports).
#include "api/openapi.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "api/export_endpoints.hpp"
#include "api/routes.hpp"

namespace plans::api {
namespace {

std::string source_file() {
  std::ifstream in(std::string(PLANS_SOURCE_DIR) + "/api/openapi.json");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OpenApi, TheBuiltInDocumentIsTheSourceFile) {
  const std::string file = source_file();
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(openapi_document(), file);
  const Json doc = Json::parse(openapi_document());
  EXPECT_EQ(doc["openapi"].get<std::string>().substr(0, 4), "3.1.");
}

TEST(OpenApi, ServedAtApiV1OpenapiJson) {
  const bus::SnapshotPublisher publisher;  // nothing published: the document needs no solution
  const ApiReply r = route(ApiRequest("GET", "/api/v1/openapi.json"), publisher, nullptr);
  EXPECT_EQ(r.status, 200);
  ASSERT_TRUE(r.raw);
  EXPECT_EQ(*r.raw, openapi_document());
  EXPECT_EQ(r.content_type, "application/json");
  EXPECT_EQ(route(ApiRequest("POST", "/api/v1/openapi.json"), publisher, nullptr).status, 405);
}

TEST(OpenApi, EveryPathTheApiServesIsInIt) {
  const Json doc = Json::parse(openapi_document());
  std::vector<std::string> served = api_paths();
  for (const auto& e : track_export_endpoints(nullptr)) served.push_back(e.pattern);
  ASSERT_GE(served.size(), 11u);
  for (const auto& path : served) EXPECT_TRUE(doc["paths"].contains(path)) << path;
  // Their methods too: GET on each.
  for (const auto& path : served) EXPECT_TRUE(doc["paths"][path].contains("get")) << path;
}

TEST(OpenApi, WritesNeedTheBearerTokenReadsMayCarryIt) {
  const Json doc = Json::parse(openapi_document());
  ASSERT_EQ(doc["components"]["securitySchemes"]["bearer"]["scheme"], "bearer");
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (method == "parameters") continue;
      const Json& security = op.at("security");
      const bool write = method != "get";
      const auto has = [&](const Json& requirement) {
        return std::find(security.begin(), security.end(), requirement) != security.end();
      };
      EXPECT_EQ(has(Json::object()), !write) << method << " " << path;  // {}: no token needed
      EXPECT_TRUE(has(Json{{"bearer", Json::array()}})) << method << " " << path;
      EXPECT_TRUE(op["responses"].contains("401") && op["responses"].contains("403")) << method << " " << path;
      if (write && method != "delete") {
        EXPECT_TRUE(op.contains("requestBody")) << method << " " << path;
      }
    }
  }
}

}  // namespace
}  // namespace plans::api
