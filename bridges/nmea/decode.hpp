// The decoders of the supported sentence types, field by field (see parser.hpp for the rules).
#pragma once

#include <optional>
#include <string_view>

#include "bridges/nmea/fields.hpp"
#include "bridges/nmea/sentences.hpp"

namespace plans::nmea::detail {

// The sentence type of an address: "GGA" for "GPGGA", "PLTF" for "PPLTF"; nullopt when the
// address is not one we decode.
std::optional<std::string_view> supported_type(std::string_view address);

// Decodes the fields of `type` (a value supported_type returned). Throws FieldError.
Payload decode(std::string_view type, const Fields& fields);

}  // namespace plans::nmea::detail
