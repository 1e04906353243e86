// NMEA 0183 out (the contract's "NMEA 0183 out"): one epoch of the fused solution as sentences of
// talker IN (integrated navigation), in this order: GGA, RMC, HDT, VTG, GST, ZDA. Pure: no I/O.
//
//   GGA  quality 6 (estimated, dead reckoning) without a GNSS fix in the last 60 s, else 1; no
//        satellites or HDOP (empty: the fix is fused, not measured); altitude MSL; no geoid separation
//   RMC  status A (V without a valid fix), mode E dead reckoning / A GNSS-aided (N without a fix),
//        speed in knots, course over ground true, date; no magnetic variation
//   HDT  heading, true
//   VTG  course true, (no magnetic), speed in knots and km/h, mode as RMC
//   GST  sigma latitude/longitude/altitude, 1σ m; RMS and the error ellipse empty (not known)
//   ZDA  time and date, zone 00:00
// Latitude/longitude ddmm.mmmmm (2 cm), as the encoder (bridges/nmea/encoder.hpp) writes them; the
// position is /api/v1/position's (outputs/fix.hpp). Without a valid fix only GGA (quality 0), RMC (V)
// and ZDA, and only once the time is known; nothing at all without a time.
#pragma once

#include <string>
#include <vector>

#include "outputs/fix.hpp"

namespace plans::outputs {

inline constexpr const char* kNmeaTalker = "IN";

// Complete sentences with their checksums, without CR LF.
std::vector<std::string> nmea_sentences(const OutputFix& fix);

// $INHDT,hhh.hh,T*hh: heading true, degrees [0, 360) (rounded so that it never reads 360.00).
std::string encode_hdt(double heading_deg, const char* talker = kNmeaTalker);

// A direction in degrees [0, 360) as it will read to 0.01°: 359.996 becomes 0, not 360.00.
double direction_for_nmea(double deg);

}  // namespace plans::outputs
