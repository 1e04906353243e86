#include "daemon/core/ingest.hpp"

#include <cmath>
#include <string>
#include <type_traits>

#include "bridges/nmea/parser.hpp"
#include "filter/overloaded.hpp"

namespace plans::daemon {

namespace {

using geodesy::deg;

bus::SensorId sensor(can::MessageKind k) {
  switch (k) {
    case can::MessageKind::odometer: return bus::SensorId::odometer;
    case can::MessageKind::gyro: return bus::SensorId::gyro;
    case can::MessageKind::fluxvalve: return bus::SensorId::fluxvalve;
    case can::MessageKind::mag3: return bus::SensorId::mag3;
    case can::MessageKind::attitude: return bus::SensorId::attitude;
    case can::MessageKind::baro: return bus::SensorId::baro;
  }
  return bus::SensorId::odometer;
}

nav::GyroMode mode(can::GyroMode m) {
  switch (m) {
    case can::GyroMode::off: return nav::GyroMode::off;
    case can::GyroMode::settling: return nav::GyroMode::settling;
    case can::GyroMode::gyrocompass: return nav::GyroMode::gyrocompass;
    case can::GyroMode::directional: return nav::GyroMode::directional;
  }
  return nav::GyroMode::off;
}

bus::Payload sample(const can::Message& m) {
  return std::visit(
      Overloaded{
          [](const can::Odometer& o) -> bus::Payload {
            return bus::OdometerSample{{o.pulse_count, o.sensor_time_ms, o.reverse, o.fault}};
          },
          [](const can::Gyro& g) -> bus::Payload {
            return bus::GyroSample{g.heading_deg * deg, mode(g.mode), g.settled, g.fault};
          },
          [](const can::Fluxvalve& f) -> bus::Payload { return bus::MagneticHeadingSample{f.heading_deg() * deg, f.fault}; },
          [](const can::Mag3& b) -> bus::Payload { return bus::MagneticFieldSample{b.bx_nt, b.by_nt, b.bz_nt, b.fault}; },
          [](const can::Attitude& a) -> bus::Payload {
            return bus::AttitudeSample{a.pitch_deg * deg, a.roll_deg * deg, a.fault};
          },
          [](const can::Baro& b) -> bus::Payload { return bus::BaroSample{b.pressure_pa, b.temperature_c, b.fault}; },
      },
      m);
}

bus::UtcTime utc_from_unix(double s) {
  return bus::UtcTime(std::chrono::microseconds(static_cast<std::int64_t>(std::llround(s * 1e6))));
}

}  // namespace

void CanIngest::frame(bus::BusTime t, const can::RawFrame& f, std::vector<bus::Measurement>& out) {
  const auto r = can::decode(layout_, f);
  stats_.record(r);
  if (!r.ok()) {
    if (r.kind()) out.push_back({t, bus::Rejected{sensor(*r.kind()), r.rejection().message, false}});
    return;
  }
  const auto kind = can::kind_of(r.message());
  const auto check = counters_.check(f.id, can::counter_of(r.message()));
  stats_.record(kind, check);
  out.push_back({t, sample(r.message())});
  if (check.status != can::CounterStatus::ok) {
    out.push_back({t, bus::Rejected{sensor(kind),
                                    check.status == can::CounterStatus::repeated
                                        ? "rolling counter repeated"
                                        : "rolling counter skipped " + std::to_string(check.missed) + " frames",
                                    true}});
  }
}

void NmeaIngest::bytes(bus::BusTime t, std::string_view chunk, std::vector<bus::Measurement>& out,
                       std::vector<std::string>* lines) {
  for (auto& l : framer_.feed(chunk)) {
    sentence(t, l.result, out);
    if (lines) lines->push_back(std::move(l.text));
  }
}

void NmeaIngest::line(bus::BusTime t, std::string_view text, std::vector<bus::Measurement>& out) {
  std::string with_end(text);
  with_end += "\r\n";
  bytes(t, with_end, out);
}

void NmeaIngest::utc(bus::BusTime t, std::optional<double> unix_s, std::vector<bus::Measurement>& out) {
  if (unix_s) out.push_back({t, bus::UtcTick{utc_from_unix(*unix_s)}});
}

void NmeaIngest::sentence(bus::BusTime t, const nmea::ParseResult& r, std::vector<bus::Measurement>& out) {
  if (r.status == nmea::Status::unsupported) return;  // GSV, TXT, …: not ours, not an error
  if (!r.ok()) {
    out.push_back({t, bus::Rejected{bus::SensorId::receiver, std::string(nmea::name(r.status)) + ": " + r.message, false}});
    return;
  }
  const auto& s = *r.sentence;
  const auto when = dates_.update(s);  // full UTC of a dated sentence (RMC, ZDA), else nullopt
  const std::size_t first = out.size();
  struct FrameMarker {  // one sentence, one frame: whatever it produced after the first is not
    std::vector<bus::Measurement>& out;
    std::size_t first;
    ~FrameMarker() {
      for (std::size_t i = first + 1; i < out.size(); ++i) out[i].counts_as_frame = false;
    }
  } marker{out, first};
  std::visit(
      Overloaded{
          [&](const nmea::Zda&) { utc(t, when, out); },
          [&](const nmea::Rmc& m) {
            utc(t, when, out);
            if (m.valid.value_or(false) && m.speed_mps) {
              last_rmc_ = t;
              const double track = m.track_deg.value_or(0.0) * deg;
              out.push_back({t, bus::GnssVelocity{*m.speed_mps * std::cos(track), *m.speed_mps * std::sin(track)}});
            }
          },
          [&](const nmea::Vtg& m) {
            // RMC carries the same velocity: VTG only for receivers that send no RMC.
            if (last_rmc_ && t - *last_rmc_ < std::chrono::seconds(5)) return;
            if (!m.speed_mps) return;
            const double track = m.track_deg.value_or(0.0) * deg;
            out.push_back({t, bus::GnssVelocity{*m.speed_mps * std::cos(track), *m.speed_mps * std::sin(track)}});
          },
          [&](const nmea::Gst& m) { gst_ = m; },
          [&](const nmea::Gsa& m) {
            if (m.hdop && m.vdop) gsa_ = Dop{*m.hdop, *m.vdop, 0.0};
          },
          [&](const nmea::Gga& m) {
            if (m.time_of_day_s) utc(t, dates_.resolve(*m.time_of_day_s), out);
            if (!m.fix_quality || *m.fix_quality == 0 || *m.fix_quality == 6 || !m.lat_deg || !m.lon_deg) return;
            bus::GnssPosition g;
            g.lat_rad = *m.lat_deg * deg;
            g.lon_rad = *m.lon_deg * deg;
            g.height_msl_m = m.alt_msl_m;
            g.hdop = m.hdop.value_or(gsa_ ? gsa_->hdop : 2.0);
            g.vdop = gsa_ ? gsa_->vdop : 1.5 * g.hdop;
            // GST of the same epoch (most receivers send it just before or after GGA).
            if (gst_ && gst_->sigma_lat_m && gst_->sigma_lon_m && gst_->time_of_day_s &&
                std::abs(*gst_->time_of_day_s - m.time_of_day_s.value_or(-1e9)) < 1.5) {
              g.sigma = nav::Navigator::GnssSigma{*gst_->sigma_lat_m, *gst_->sigma_lon_m,
                                                  gst_->sigma_alt_m.value_or(1.5 * *gst_->sigma_lat_m)};
            }
            out.push_back({t, g});
          },
          [&](const nmea::Pltf& m) {
            const auto tca = dates_.resolve(m.time_of_day_s);
            if (!tca) {
              out.push_back({t, bus::Rejected{bus::SensorId::receiver, "$PPLTF before any date (RMC or ZDA)", false}});
              return;
            }
            bus::TransitFix f;
            f.closest_approach = utc_from_unix(*tca);
            f.lat_rad = m.lat_deg * deg;
            f.lon_rad = m.lon_deg * deg;
            f.max_elevation_rad = m.max_elevation_deg * deg;
            f.direction = m.direction == nmea::PassDirection::northbound ? transit::Direction::northbound
                                                                          : transit::Direction::southbound;
            f.side = m.side == nmea::SubpointSide::east ? transit::Side::east : transit::Side::west;
            f.static_sigma_m = m.sigma_m;
            out.push_back({t, f});
          },
          [&](const nmea::Plvh&) {},  // our own aiding, echoed: nothing to fuse
      },
      s.payload);
}

}  // namespace plans::daemon
