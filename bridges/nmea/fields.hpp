// Reading the comma-separated fields of one sentence, strictly: a field is either empty (the
// value is absent) or well formed, and a malformed field is a FieldError whose message names the
// sentence, the field number (1 = the first field after the address, as NMEA numbers them), what
// the field holds and what was expected:
//   GGA field 2 (latitude): '49x7.1' is not a number
// Used by the decoders; FieldError never leaves parse().
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bridges/nmea/sentences.hpp"

namespace plans::nmea::detail {

class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A strict NMEA decimal: optional sign, digits, optional '.' and digits; at least one digit; no
// exponent, spaces or hex. "12.5", "-0.3", "+7", "12.", ".5" are numbers; "1e3", "12a", "" are not.
std::optional<double> parse_decimal(std::string_view text);
// Unsigned decimal integer, digits only ("007" is 7).
std::optional<long> parse_unsigned(std::string_view text);

class Fields {
 public:
  // `type` names the sentence in messages ("GGA"); `fields` are the data fields after the address
  // (fields[0] is field 1).
  Fields(std::string_view type, std::vector<std::string_view> fields);

  std::size_t count() const { return fields_.size(); }
  // Field i (1-based) as sent; "" beyond the last field.
  std::string_view raw(std::size_t i) const;
  bool empty(std::size_t i) const { return raw(i).empty(); }

  // A number within [lo, hi], or nullopt if the field is empty.
  std::optional<double> number(std::size_t i, std::string_view what, double lo, double hi) const;
  std::optional<int> integer(std::size_t i, std::string_view what, int lo, int hi) const;
  // One character out of `allowed` ("AV"), or nullopt if empty.
  std::optional<char> letter(std::size_t i, std::string_view what, std::string_view allowed) const;
  // A unit field that must be `unit` or empty ("M" after an altitude).
  void unit(std::size_t i, std::string_view what, char unit) const;
  // hhmmss or hhmmss.s...: UTC seconds of day; hh 00–23, mm 00–59, ss 00–59 (60 only at 23:59,
  // a leap second).
  std::optional<double> time_of_day(std::size_t i, std::string_view what) const;
  // ddmm.mmmm in field i and N/S in field i+1 (latitude), dddmm.mmmm and E/W (longitude).
  // Degrees +north / +east. Empty value: nullopt (whatever the hemisphere field holds, as long as
  // it is empty or a valid letter).
  std::optional<double> latitude(std::size_t i) const;
  std::optional<double> longitude(std::size_t i) const;
  // ddmmyy, the year read as 1980–2079.
  std::optional<Date> ddmmyy(std::size_t i, std::string_view what) const;

  // The message for field i: "<TYPE> field <i> (<what>): <problem>".
  [[noreturn]] void fail(std::size_t i, std::string_view what, const std::string& problem) const;
  // The field must not be empty: returns the value or fails with "empty, expected <expected>".
  template <class T>
  T required(const std::optional<T>& v, std::size_t i, std::string_view what,
             std::string_view expected) const {
    if (!v) fail(i, what, "empty, expected " + std::string(expected));
    return *v;
  }

 private:
  std::optional<double> angle(std::size_t i, std::string_view what, std::string_view hemispheres,
                              int max_deg) const;
  std::string quoted(std::size_t i) const;

  std::string type_;
  std::vector<std::string_view> fields_;
};

}  // namespace plans::nmea::detail
