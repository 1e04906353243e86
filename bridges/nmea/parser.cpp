#include "bridges/nmea/parser.hpp"

#include <cstdio>
#include <vector>

#include "bridges/nmea/checksum.hpp"
#include "bridges/nmea/decode.hpp"
#include "bridges/nmea/fields.hpp"

namespace plans::nmea {

namespace {

ParseResult failure(Status status, std::string message, ParseResult r = {}) {
  r.status = status;
  r.message = std::move(message);
  return r;
}

std::string hex2(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02X", v & 0xFFu);
  return buf;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto pos = s.find(sep);
    out.push_back(s.substr(0, pos));
    if (pos == std::string_view::npos) return out;
    s.remove_prefix(pos + 1);
  }
}

// Up to `n` characters of `s` for a message, non-printable bytes shown as '?'.
std::string excerpt(std::string_view s, std::size_t n) {
  std::string out(s.substr(0, n));
  for (char& c : out) {
    if (c < 0x20 || c > 0x7E) c = '?';
  }
  return s.size() > n ? out + "..." : out;
}

bool address_char(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

}  // namespace

std::string_view name(Status status) {
  switch (status) {
    case Status::ok: return "ok";
    case Status::unsupported: return "unsupported";
    case Status::bad_checksum: return "bad checksum";
    case Status::bad_syntax: return "bad syntax";
  }
  return "?";
}

ParseResult parse(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.empty()) return failure(Status::bad_syntax, "empty line");
  const char start = line[0];
  if (start != '$' && start != '!') {
    return failure(Status::bad_syntax, "not a sentence: expected '$' or '!' at the start");
  }

  ParseResult r;
  std::string_view body = line.substr(1);
  if (const auto star = body.find('*'); star != std::string_view::npos) {
    r.checksum_present = true;
    const std::string_view sent = body.substr(star + 1);
    body = body.substr(0, star);
    const auto expected = parse_hex_byte(sent);
    if (!expected) {
      return failure(Status::bad_syntax,
                     "checksum: expected two hex digits after '*', got '" + excerpt(sent, 8) + "'",
                     std::move(r));
    }
    const std::uint8_t computed = checksum(body);
    if (computed != *expected) {
      return failure(Status::bad_checksum,
                     "checksum: the line says *" + hex2(*expected) + ", its characters give *" +
                         hex2(computed),
                     std::move(r));
    }
  }
  for (std::size_t i = 0; i < body.size(); ++i) {
    const auto c = static_cast<unsigned char>(body[i]);
    if (c < 0x20 || c > 0x7E || c == '$' || c == '!') {
      return failure(Status::bad_syntax,
                     "character " + std::to_string(i + 2) + " (0x" + hex2(c) +
                         ") is not allowed inside a sentence",
                     std::move(r));
    }
  }

  auto fields = split(body, ',');
  const std::string_view address = fields.front();
  // After "$P" a manufacturer may send anything (NMEA leaves the format to them): only the
  // standard sentences must have a clean address.
  const bool proprietary = start == '$' && !address.empty() && address[0] == 'P';
  bool address_ok = !address.empty() && (proprietary || address.size() <= 16);
  for (char c : address) address_ok = address_ok && (proprietary || address_char(c));
  if (!address_ok) {
    return failure(Status::bad_syntax,
                   "address '" + std::string(address.substr(0, 16)) +
                       "' is not upper-case letters and digits (expected e.g. GPGGA)",
                   std::move(r));
  }
  r.address = address.substr(0, 16);
  const auto type = start == '$' ? detail::supported_type(address) : std::nullopt;
  if (!type) {
    std::string message = "unsupported sentence " + r.address;  // before r is moved from
    return failure(Status::unsupported, std::move(message), std::move(r));
  }

  fields.erase(fields.begin());
  try {
    const detail::Fields f(*type, std::move(fields));
    Sentence s;
    s.talker = *type == "PLTF" || *type == "PLVH" ? std::string("P") : r.address.substr(0, 2);
    s.payload = detail::decode(*type, f);
    r.sentence = std::move(s);
    r.status = Status::ok;
    return r;
  } catch (const detail::FieldError& e) {
    return failure(Status::bad_syntax, e.what(), std::move(r));
  }
}

}  // namespace plans::nmea
