// The API token as a user meets it off loopback: plansd on 0.0.0.0 refuses to start without a
// token file, saying which address and which setting; with one, reads need the token too.
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;

std::string config(const fs::path& dir, int port, const std::string& token_file) {
  return "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"0.0.0.0:" + std::to_string(port) +
         "\"\ntoken_file = \"" + token_file + "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n";
}

TEST(PlansdAuth, OffLoopbackWithoutATokenFileItRefusesToStart) {
  const fs::path dir = temp_dir("auth-refuse");
  const int port = free_port();
  const std::string missing = (dir / "api-token").string();
  write_file(dir / "plansd.toml", config(dir, port, missing));
  const Result r = run({PLANSD, "--config", (dir / "plansd.toml").string()});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("0.0.0.0:" + std::to_string(port)), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("token_file"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  // And with token_file = "" the same.
  write_file(dir / "plansd.toml", config(dir, port, ""));
  const Result empty = run({PLANSD, "--config", (dir / "plansd.toml").string()});
  EXPECT_EQ(empty.status, 1) << empty.output;
  EXPECT_NE(empty.output.find("[api] token_file is \"\""), std::string::npos) << empty.output;
  fs::remove_all(dir);
}

TEST(PlansdAuth, OffLoopbackReadsNeedTheToken) {
  const fs::path dir = temp_dir("auth-reads");
  const int port = free_port();
  const std::string token = write_token(dir);
  write_file(dir / "plansd.toml", config(dir, port, (dir / "api-token").string()));
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  for (const char* path : {"/api/v1/position", "/api/v1/health", "/api/v1/track", "/metrics"}) {
    const Reply none = request(port, "GET", path);
    EXPECT_EQ(none.status, 401) << path << ": " << none.body;
    EXPECT_NE(none.body.find("Authorization: Bearer"), std::string::npos) << none.body;
    EXPECT_EQ(request(port, "GET", path, "wrong-wrong-wrong-wrong").status, 403) << path;
  }
  // With it: the daemon answers as on loopback (no inputs: no position yet, but health).
  const Reply position = request(port, "GET", "/api/v1/position", token);
  EXPECT_EQ(position.status, 503) << position.body;
  EXPECT_NE(position.body.find("no solution yet"), std::string::npos) << position.body;
  Reply health;
  for (int i = 0; i < 100 && health.status != 200; ++i) {  // the first snapshot comes within a round
    health = request(port, "GET", "/api/v1/health", token);
    if (health.status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(health.status, 200) << health.body;
  EXPECT_TRUE(health.json().contains("status"));
  EXPECT_EQ(request(port, "GET", "/api/v1/track", token).status, 200);
  EXPECT_EQ(d.stop(), 0) << d.log();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
