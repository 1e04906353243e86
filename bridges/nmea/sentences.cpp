#include "bridges/nmea/sentences.hpp"

namespace plans::nmea {

namespace {

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

}  // namespace

std::string_view type_name(const Payload& payload) {
  return std::visit(Overload{[](const Gga&) { return std::string_view("GGA"); },
                             [](const Rmc&) { return std::string_view("RMC"); },
                             [](const Vtg&) { return std::string_view("VTG"); },
                             [](const Gst&) { return std::string_view("GST"); },
                             [](const Gsa&) { return std::string_view("GSA"); },
                             [](const Zda&) { return std::string_view("ZDA"); },
                             [](const Pltf&) { return std::string_view("PLTF"); },
                             [](const Plvh&) { return std::string_view("PLVH"); }},
                    payload);
}

std::optional<double> time_of_day_s(const Payload& payload) {
  return std::visit(Overload{[](const Vtg&) { return std::optional<double>(); },
                             [](const Gsa&) { return std::optional<double>(); },
                             [](const Pltf& p) { return std::optional<double>(p.time_of_day_s); },
                             [](const Plvh& p) { return std::optional<double>(p.time_of_day_s); },
                             [](const auto& s) { return s.time_of_day_s; }},
                    payload);
}

}  // namespace plans::nmea
