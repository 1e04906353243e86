// Writing sentences: for the daemon's aiding output ($PPLVH) and the simulator's session recorder
// (every type). The result is a complete sentence with its checksum, "$GPGGA,...*hh", WITHOUT the
// CR LF: a serial writer appends "\r\n", the session recorder "\n" after its timestamp prefix.
//
// Resolution of the fields written (parse(encode(x)) gives x back to within half of it):
//   time hhmmss.ss (10 ms); GGA/RMC latitude/longitude ddmm.mmmmm (1e-5 minute, 2 cm), PLTF
//   ddmm.mmmm (the contract's 1e-4 minute, 19 cm); altitude, geoid separation, PLVH height 0.01 m;
//   speeds 0.001 kn and 0.001 km/h (VTG) or 0.001 m/s (PLVH velocities); track and course 0.01°;
//   magnetic variation 0.1°; DOPs 0.01; GST sigmas and RMS 0.001 m, orientation 0.1°; DGPS age
//   0.1 s; PLTF maximum elevation 0.1°, sigma 0.1 m.
// An empty std::optional becomes an empty field. A time of day that rounds up to 24:00:00.00 is
// written as 00:00:00.00 of the next day (RMC/ZDA advance their date too).
// Values a sentence cannot carry (non-finite, out of range, a talker that is not two upper-case
// letters, more than 12 GSA satellites, an RMC year outside 1980–2079) throw std::invalid_argument
// naming the sentence, the field and the value.
#pragma once

#include <string>
#include <string_view>

#include "bridges/nmea/sentences.hpp"

namespace plans::nmea {

std::string encode(const Gga& gga, std::string_view talker = "GP");
std::string encode(const Rmc& rmc, std::string_view talker = "GP");
std::string encode(const Vtg& vtg, std::string_view talker = "GP");
std::string encode(const Gst& gst, std::string_view talker = "GP");
std::string encode(const Gsa& gsa, std::string_view talker = "GP");
std::string encode(const Zda& zda, std::string_view talker = "GP");
std::string encode(const Pltf& pltf);  // $PPLTF
std::string encode(const Plvh& plvh);  // $PPLVH
// With the sentence's talker (ignored for PLTF/PLVH, which are always "$P...").
std::string encode(const Sentence& sentence);

}  // namespace plans::nmea
