// Exact comparison of the filter's configuration types, which do not define operator== themselves
// (filter/ is plain numerics; equality is only needed here, for round trips and named choices).
// Internal to daemon/config.
#pragma once

#include <optional>
#include <string>
#include <type_traits>

#include "filter/atmosphere.hpp"
#include "filter/geodesy.hpp"
#include "filter/navigator.hpp"

namespace plans::config::detail {

inline bool same(const std::string& a, const std::string& b) { return a == b; }
template <class E>
requires std::is_enum_v<E>
bool same(E a, E b) { return a == b; }
bool same(const geodesy::Ellipsoid& a, const geodesy::Ellipsoid& b);
bool same(const atmosphere::StandardAtmosphere& a, const atmosphere::StandardAtmosphere& b);
bool same(const geodesy::Position& a, const geodesy::Position& b);
bool same(const nav::Markov& a, const nav::Markov& b);
bool same(const nav::ProcessModel& a, const nav::ProcessModel& b);
bool same(const nav::DeadReckoningConfig& a, const nav::DeadReckoningConfig& b);
bool same(const nav::MagneticNoise& a, const nav::MagneticNoise& b);
bool same(const transit::TransitModel& a, const transit::TransitModel& b);
bool same(const std::optional<calibration::MagneticDeviation>& a,
          const std::optional<calibration::MagneticDeviation>& b);
// Every field, including those plansd.toml does not set.
bool same(const nav::NavigatorConfig& a, const nav::NavigatorConfig& b);

}  // namespace plans::config::detail
