// System tests: plansd (and plans-sim) run as processes, as a user runs them, and talked to over
// the real HTTP API.
#pragma once

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace plans::system_test {

inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("plans-system-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A TCP port nobody listens on right now (bind to 0, read it back, close).
inline int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// Runs a program to completion, returning its exit status and what it wrote (stdout and stderr).
struct Result {
  int status = -1;
  std::string output;
};
inline Result run(const std::vector<std::string>& argv) {
  std::string cmd;
  for (const auto& a : argv) {
    std::string quoted;  // single-quoted for sh, with ' as '\''
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    cmd += "'" + quoted + "' ";
  }
  cmd += "2>&1";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// A running plansd: its stderr is collected; stop() signals it and waits.
class Plansd {
 public:
  Plansd(const std::string& program, const std::vector<std::string>& args,
         const std::vector<std::string>& extra_env = {}) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
    std::vector<std::string> all{program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_strings;
    for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
    for (const auto& e : extra_env) env_strings.push_back(e);
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, program.c_str(), &fa, nullptr, argv.data(), envp.data()) != 0) {
      throw std::runtime_error("cannot start " + program);
    }
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    err_ = fds[0];
    ::fcntl(err_, F_SETFL, O_NONBLOCK);
  }
  ~Plansd() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (err_ >= 0) ::close(err_);
  }
  Plansd(const Plansd&) = delete;
  Plansd& operator=(const Plansd&) = delete;

  // Reads stderr until it contains `needle` (true) or the timeout passes (false).
  bool wait_for(const std::string& needle, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (log_.find(needle) == std::string::npos) {
      if (std::chrono::steady_clock::now() > end) return false;
      pollfd p{err_, POLLIN, 0};
      ::poll(&p, 1, 100);
      read_available();
    }
    return true;
  }
  const std::string& log() {
    read_available();
    return log_;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // Signals and waits for the exit (status; -1 if killed by a signal or timed out).
  int stop(int sig = SIGTERM, std::chrono::seconds timeout = std::chrono::seconds(20)) {
    ::kill(pid_, sig);
    return wait_exit(timeout);
  }
  // Waits for it to exit by itself (status; -1 if killed by a signal or still running at the timeout).
  int wait_exit(std::chrono::seconds timeout = std::chrono::seconds(20)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int st = 0;
    while (::waitpid(pid_, &st, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) return -1;
      read_available();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    read_available();
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  pid_t pid() const { return pid_; }

 private:
  void read_available() {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(err_, buf, sizeof buf)) > 0) log_.append(buf, static_cast<std::size_t>(n));
  }
  pid_t pid_ = -1;
  int err_ = -1;
  std::string log_;
};

// Every exchange with the API, as one JSON line {"method", "path" (with the query), "status",
// "content_type", "body"} appended to the file $PLANS_API_LOG names, when it is set: ctest sets it
// for the system tests, and tests/openapi/validate_api_log.py checks every answer against the
// OpenAPI document (api/openapi.json). One write(2) with O_APPEND a line, so that the tests of one
// program running at once do not interleave their lines.
inline void log_exchange(const std::string& method, const std::string& path, int status,
                         const std::string& content_type, const std::string& body) {
  const char* file = std::getenv("PLANS_API_LOG");
  if (file == nullptr || *file == '\0' || status == 0) return;
  const nlohmann::json line{{"method", method}, {"path", path}, {"status", status},
                            {"content_type", content_type}, {"body", body}};
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const int fd = ::open(file, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(std::string("cannot append to PLANS_API_LOG ") + file);
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size())) throw std::runtime_error(std::string("short write to ") + file);
}

// GET a JSON document from the API (nullopt when it does not answer 200).
inline std::optional<nlohmann::json> get_json(int port, const std::string& path, int* status = nullptr) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(2, 0);
  c.set_read_timeout(5, 0);
  auto r = c.Get(path.c_str());
  if (r) log_exchange("GET", path, r->status, r->get_header_value("Content-Type"), r->body);
  if (status) *status = r ? r->status : 0;
  if (!r || r->status != 200) return std::nullopt;
  return nlohmann::json::parse(r->body);
}

// Polls until pred(json of path) holds or the timeout passes.
template <class Pred>
std::optional<nlohmann::json> wait_json(int port, const std::string& path, Pred pred,
                                        std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (auto j = get_json(port, path); j && pred(*j)) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return std::nullopt;
}

// One answer of the API, whatever its status: the status (0: no answer), its body and content type.
struct Reply {
  int status = 0;
  std::string body;
  std::string content_type;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

// Any request to the API, with a bearer token when `token` is not empty. `body` goes as
// application/json unless `content_type` says otherwise (none for GET and DELETE). Every system
// test that writes goes through here, so that what is sent and answered has one place.
inline Reply request(int port, const std::string& method, const std::string& path, const std::string& token = "",
                     const std::string& body = "", const std::string& content_type = "application/json") {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(2, 0);
  c.set_read_timeout(10, 0);
  httplib::Headers h;
  if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
  httplib::Result r = method == "GET"      ? c.Get(path, h)
                      : method == "DELETE" ? c.Delete(path, h)
                      : method == "PUT"    ? c.Put(path, h, body, content_type)
                                           : c.Post(path, h, body, content_type);
  if (!r) return {};
  log_exchange(method, path, r->status, r->get_header_value("Content-Type"), r->body);
  return {r->status, r->body, r->get_header_value("Content-Type")};
}
inline Reply post_json(int port, const std::string& path, const nlohmann::json& body, const std::string& token) {
  return request(port, "POST", path, token, body.dump());
}
inline Reply put_json(int port, const std::string& path, const nlohmann::json& body, const std::string& token) {
  return request(port, "PUT", path, token, body.dump());
}

// An API token file in `dir` (the first line is the token, as the package writes it); returns the
// token. Give plansd `[api] token_file = "<dir>/api-token"` and plansctl `--token-file` the same.
inline std::string write_token(const std::filesystem::path& dir) {
  const std::string token = "0123456789abcdef0123456789abcdef" + std::to_string(::getpid());
  std::ofstream(dir / "api-token") << token << "\n";
  return token;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

}  // namespace plans::system_test
