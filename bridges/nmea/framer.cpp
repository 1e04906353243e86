#include "bridges/nmea/framer.hpp"

#include "bridges/nmea/checksum.hpp"

namespace plans::nmea {

namespace {

bool printable(char c) { return c >= 0x20 && c <= 0x7E; }
bool terminator(char c) { return c == '\r' || c == '\n'; }
bool start_char(char c) { return c == '$' || c == '!'; }

// "...*hh" at the end: a sentence that is complete but for its CR LF.
bool ends_with_checksum(std::string_view line) {
  return line.size() >= 4 && line[line.size() - 3] == '*' &&
         parse_hex_byte(line.substr(line.size() - 2)).has_value();
}

}  // namespace

Framer::Framer(std::size_t max_line_length) : max_line_length_(max_line_length) {
  line_.reserve(max_line_length_ + 1);
}

void Framer::count(const ParseResult& r) {
  switch (r.status) {
    case Status::ok: ++counters_.sentences; break;
    case Status::unsupported: ++counters_.unsupported; break;
    case Status::bad_checksum: ++counters_.bad_checksum; break;
    case Status::bad_syntax: ++counters_.syntax_errors; break;
  }
}

void Framer::complete(std::vector<FramedLine>& out) {
  FramedLine f{std::move(line_), {}};
  f.result = parse(f.text);
  count(f.result);
  out.push_back(std::move(f));
  line_.clear();
  state_ = State::between;
}

std::vector<FramedLine> Framer::feed(std::string_view bytes) {
  std::vector<FramedLine> out;
  for (const char c : bytes) {
    switch (state_) {
      case State::between:
        if (start_char(c)) {
          line_.assign(1, c);
          state_ = State::in_line;
        } else if (!terminator(c)) {
          ++counters_.garbage_bytes;
        }
        break;
      case State::in_line:
        if (terminator(c)) {
          complete(out);
        } else if (start_char(c)) {
          // A receiver that dropped the CR LF after a checksum lost nothing else; one that cut
          // the sentence short did.
          if (ends_with_checksum(line_)) {
            complete(out);
          } else {
            FramedLine f{std::move(line_), {}};
            f.result.status = Status::bad_syntax;
            f.result.message = "sentence interrupted by '" + std::string(1, c) + "' after " +
                               std::to_string(f.text.size()) + " characters, without its end";
            count(f.result);
            out.push_back(std::move(f));
          }
          line_.assign(1, c);
          state_ = State::in_line;
        } else if (!printable(c)) {
          counters_.garbage_bytes += line_.size() + 1;
          line_.clear();
          state_ = State::between;
        } else if (line_.size() >= max_line_length_) {
          ++counters_.overlong;
          line_.clear();
          state_ = State::overlong;
        } else {
          line_ += c;
        }
        break;
      case State::overlong:
        if (start_char(c)) {
          line_.assign(1, c);
          state_ = State::in_line;
        } else if (terminator(c)) {
          state_ = State::between;
        } else if (!printable(c)) {
          ++counters_.garbage_bytes;
          state_ = State::between;
        }
        break;
    }
  }
  return out;
}

std::vector<FramedLine> Framer::finish() {
  std::vector<FramedLine> out;
  if (state_ == State::in_line) complete(out);
  line_.clear();
  state_ = State::between;
  return out;
}

}  // namespace plans::nmea
