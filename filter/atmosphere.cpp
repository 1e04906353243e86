#include "filter/atmosphere.hpp"

#include <cmath>
#include <string>

namespace plans::atmosphere {
namespace {

std::string fmt(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

double troposphere_pressure_pa(const StandardAtmosphere& atm, double height_m) {
  return atm.p0_pa * std::pow(1.0 + atm.a_per_m * height_m, atm.b);
}

}  // namespace

double StandardAtmosphere::pressure_pa(double height_m) const {
  if (!(height_m >= min_height_m && height_m <= max_height_m)) {
    throw OutOfRange("standard height " + fmt(height_m) + " m is outside the troposphere model's " +
                     fmt(min_height_m) + " to " + fmt(max_height_m) + " m");
  }
  return troposphere_pressure_pa(*this, height_m);
}

double StandardAtmosphere::height_m(double pressure_pa) const {
  if (!(pressure_pa > 0.0) || !std::isfinite(pressure_pa)) {
    throw OutOfRange("static pressure " + fmt(pressure_pa) + " Pa is not a positive number");
  }
  const double y = (std::pow(pressure_pa / p0_pa, 1.0 / b) - 1.0) / a_per_m;
  if (!(y >= min_height_m && y <= max_height_m)) {
    throw OutOfRange("static pressure " + fmt(pressure_pa) + " Pa gives standard height " + fmt(y) +
                     " m, outside the troposphere model's " + fmt(min_height_m) + " to " +
                     fmt(max_height_m) + " m (" + fmt(std::round(troposphere_pressure_pa(*this, max_height_m))) +
                     " to " + fmt(std::round(troposphere_pressure_pa(*this, min_height_m))) + " Pa)");
  }
  return y;
}

}  // namespace plans::atmosphere
