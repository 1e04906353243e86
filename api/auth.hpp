// Who may write: the API token (docs/interfaces.md, "Who may write"). Reads are open on a loopback
// listen address; every write needs `Authorization: Bearer <token>`, and on any other address reads
// need it too. The token is the first line of a file ([api] token_file), compared in constant time.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace plans::api {

// The token: the first line of `file`, surrounding blanks removed. Throws std::runtime_error naming
// the file when it cannot be read or its first line is empty or shorter than 16 characters.
std::string read_token_file(const std::filesystem::path& file);

// Equal strings, in a time that depends only on their lengths (not on where they first differ).
bool constant_time_equal(std::string_view a, std::string_view b);

// True for a listen host that only this machine can reach: 127.0.0.0/8, ::1, "localhost".
bool is_loopback_host(std::string_view host);

struct AuthConfig {
  std::optional<std::string> token;  // none: writes are refused (403 saying so)
  bool reads_need_token = false;     // a listen address that is not loopback
};

// The refusal of a request, or nothing when it may go on: writes (anything but GET and HEAD) and,
// with reads_need_token, reads too. No Authorization header (or not "Bearer ..."): 401; a token
// that is not the one: 403; no token configured: 403 naming [api] token_file. The message goes
// into {"error"}.
struct Refusal {
  int status = 401;
  std::string message;
};
std::optional<Refusal> authorize(const AuthConfig& auth, std::string_view method,
                                 std::string_view authorization_header);

}  // namespace plans::api
