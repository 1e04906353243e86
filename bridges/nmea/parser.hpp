// One NMEA 0183 line in, one decoded Sentence (or the reason there is none) out.
//
// What is accepted:
//  - a line starting with '$' (or '!', the encapsulation sentences such as AIS), optionally ending
//    in CR and/or LF, whose characters are printable ASCII;
//  - with a checksum "*hh" (hex, either case), which must match, or WITHOUT one: NMEA makes the
//    checksum optional for some sentences and gpsd accepts such lines, so we do too and say so in
//    ParseResult::checksum_present (a consumer that wants only checked data can insist on it);
//  - of the types GGA, RMC, VTG, GST, GSA, ZDA from any two-letter talker (GP, GN, GL, GA, GB, BD,
//    QZ, ...), and the proprietary $PPLTF and $PPLVH (sentences.hpp). Every other well-formed
//    sentence (GSV, TXT, $PGRME, !AIVDM, ...) is Status::unsupported: not an error, just nothing
//    we decode.
// A supported sentence must have the number of fields its NMEA version defines (GGA 14, RMC 11–13,
// VTG 8–9 or the 4-field NMEA 1.x form, GST 8, GSA 17–18, ZDA 6, PLTF 9, PLVH 4) and every
// non-empty field must be well formed and in range; otherwise it is Status::bad_syntax with a
// message naming the field, e.g. "GGA field 2 (latitude): '49x7.1' is not a number". Two quirks
// of real receivers are accepted on purpose (sentences.hpp): SiRF's 11-field RMC with the mode
// last, and SkyTraq's negative GST orientation. MTK's cold-start placeholder latitude 8960.0000
// (89°60') is not: it is malformed, and the sentence carries no fix anyway.
// parse() never throws and never reads outside `line`, whatever the bytes.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bridges/nmea/sentences.hpp"

namespace plans::nmea {

enum class Status {
  ok,            // `sentence` holds the decoded sentence
  unsupported,   // a well-formed sentence of a type we do not decode; `address` names it
  bad_checksum,  // "*hh" does not match the characters
  bad_syntax,    // not a sentence, or a field is malformed; `message` says which and why
};
std::string_view name(Status status);  // "ok", "unsupported", "bad checksum", "bad syntax"

struct ParseResult {
  Status status = Status::bad_syntax;
  std::optional<Sentence> sentence;  // set iff status == ok
  std::string address;               // "GPGGA", "PPLTF", "GPGSV", ... once the line got that far
  bool checksum_present = false;     // the line carried "*hh"
  std::string message;               // empty when ok; otherwise what went wrong, for a person

  bool ok() const { return status == Status::ok; }
};

ParseResult parse(std::string_view line);

}  // namespace plans::nmea
