// The plansctl tests' one way to run the program as a user does: a separate process, its standard
// output and error captured, standard input from a file.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace plans::tools_test {

struct Result {
  int status = -1;  // the exit status; -1 if it did not exit normally
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs PLANSCTL with `args` (each single-quoted for sh), `env` ("NAME=value ..." or "") before it and
// standard input from `stdin_file`.
inline Result run_plansctl(const std::vector<std::string>& args, const std::string& env = "",
                           const std::string& stdin_file = "/dev/null") {
  static std::atomic<int> calls{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("plansctl-test-" + std::to_string(::getpid()) + "-" + std::to_string(calls++));
  std::filesystem::create_directories(dir);
  std::string cmd = env + " '" PLANSCTL "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + (dir / "out").string() + "' 2>'" + (dir / "err").string() + "' <'" + stdin_file + "'";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace plans::tools_test
