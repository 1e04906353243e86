#include "api/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>

#include "filter/geodesy.hpp"

namespace plans::api {

namespace {

// One metric family: its HELP and TYPE lines, then samples.
class Writer {
 public:
  void family(std::string_view name, std::string_view type, std::string_view help) {
    out_ += "# HELP plans_";
    out_ += name;
    out_ += ' ';
    out_ += help;
    out_ += "\n# TYPE plans_";
    out_ += name;
    out_ += ' ';
    out_ += type;
    out_ += '\n';
  }
  // labels: already formatted, e.g. sensor="gyro" (no braces), or empty.
  void sample(std::string_view name, std::string_view labels, double value) {
    out_ += "plans_";
    out_ += name;
    if (!labels.empty()) {
      out_ += '{';
      out_ += labels;
      out_ += '}';
    }
    out_ += ' ';
    if (std::isnan(value)) {
      out_ += "NaN";
    } else if (std::isinf(value)) {
      out_ += value > 0 ? "+Inf" : "-Inf";
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", value);
      out_ += buf;
    }
    out_ += '\n';
  }
  void one(std::string_view name, std::string_view type, std::string_view help, double value) {
    family(name, type, help);
    sample(name, {}, value);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

std::string label(std::string_view key, std::string_view value) {
  return std::string(key) + "=\"" + std::string(value) + "\"";
}

void snapshot_metrics(Writer& w, const bus::Snapshot& s) {
  w.family("sensor_frames_total", "counter",
           "Frames (CAN sensors) or sentences (the NMEA receiver) received, good or bad.");
  for (int i = 0; i < bus::kSensorIds; ++i) {
    w.sample("sensor_frames_total", label("sensor", bus::name(static_cast<bus::SensorId>(i))),
             static_cast<double>(s.sensors[static_cast<std::size_t>(i)].frames));
  }
  w.family("sensor_errors_total", "counter",
           "Frames or sentences rejected: CRC, length, checksum, syntax, counter jumps.");
  for (int i = 0; i < bus::kSensorIds; ++i) {
    w.sample("sensor_errors_total", label("sensor", bus::name(static_cast<bus::SensorId>(i))),
             static_cast<double>(s.sensors[static_cast<std::size_t>(i)].errors));
  }
  w.family("sensor_rate_hertz", "gauge", "Good inputs per second over the last 10 s.");
  for (int i = 0; i < bus::kSensorIds; ++i) {
    w.sample("sensor_rate_hertz", label("sensor", bus::name(static_cast<bus::SensorId>(i))),
             s.sensors[static_cast<std::size_t>(i)].rate_hz);
  }
  w.family("fusion_accepted_total", "counter", "Measurements the filter fused, per measurement type.");
  for (int i = 0; i < nav::kFusionTypes; ++i) {
    w.sample("fusion_accepted_total", label("type", nav::name(static_cast<nav::Fusion>(i))),
             static_cast<double>(s.navigator.fusion[static_cast<std::size_t>(i)].accepted));
  }
  w.family("fusion_rejected_total", "counter", "Measurements the filter's gate rejected, per measurement type.");
  for (int i = 0; i < nav::kFusionTypes; ++i) {
    w.sample("fusion_rejected_total", label("type", nav::name(static_cast<nav::Fusion>(i))),
             static_cast<double>(s.navigator.fusion[static_cast<std::size_t>(i)].rejected));
  }
  w.one("solution_initialised", "gauge", "1 once the filter has a start position.", s.initialised ? 1 : 0);
  w.one("health_status", "gauge", "The /health status: 0 ok, 1 degraded, 2 fault.", static_cast<double>(s.health));
  w.family("position_sigma_meters", "gauge", "1-sigma position error the filter claims, per axis.");
  w.sample("position_sigma_meters", label("axis", "north"), s.solution.sigma_north_m);
  w.sample("position_sigma_meters", label("axis", "east"), s.solution.sigma_east_m);
  w.sample("position_sigma_meters", label("axis", "height"), s.solution.sigma_height_m);
  w.one("heading_sigma_degrees", "gauge", "1-sigma heading error the filter claims.",
        s.solution.sigma_heading_rad * 180.0 / geodesy::pi);
  if (s.last_fix_age_s) {
    w.one("last_fix_age_seconds", "gauge", "Since the last accepted position fix.", *s.last_fix_age_s);
  }
  w.one("bus_delivered_total", "counter", "Measurements the filter took from the bus.",
        static_cast<double>(s.bus.delivered));
  w.one("bus_overflow_total", "counter", "Measurements dropped because the bus queue was full.",
        static_cast<double>(s.bus.overflow));
  w.one("bus_reordered_total", "counter", "Measurements put back in time order by the reorder stage.",
        static_cast<double>(s.bus.reordered));
  w.one("bus_late_total", "counter", "Measurements rejected for arriving after the reorder window.",
        static_cast<double>(s.bus.late));
  // The outputs to other vehicle software, by output = gpsd_out, nmea_out (only those enabled).
  const std::pair<const char*, const bus::OutputHealth*> outputs[] = {{"gpsd_out", &s.links.gpsd_out},
                                                                      {"nmea_out", &s.links.nmea_out}};
  const auto each_output = [&](const char* name, const char* type, const char* help, auto value) {
    bool any = false;
    for (const auto& [output, o] : outputs) {
      if (o->state == "off") continue;
      if (!any) w.family(name, type, help);
      any = true;
      w.sample(name, label("output", output), static_cast<double>(value(*o)));
    }
  };
  each_output("output_clients", "gauge", "Clients connected to an output now.",
              [](const bus::OutputHealth& o) { return o.clients; });
  each_output("output_messages_total", "counter", "Objects or sentences an output queued to its clients.",
              [](const bus::OutputHealth& o) { return o.messages_sent; });
  each_output("output_dropped_total", "counter", "Output clients dropped for not reading.",
              [](const bus::OutputHealth& o) { return o.drops; });
}

}  // namespace

std::string metrics_text(const bus::Snapshot* snapshot, const ApiCounters& api, const DaemonMetrics& daemon) {
  Writer w;
  if (snapshot) {
    snapshot_metrics(w, *snapshot);
  } else {  // before the filter thread's first snapshot: no sensor has been counted yet
    w.one("solution_initialised", "gauge", "1 once the filter has a start position.", 0);
  }
  if (daemon.bus_queue) {
    w.one("bus_queue_depth", "gauge", "Measurements waiting in the bus queue for the filter.",
          static_cast<double>(daemon.bus_queue->depth));
    w.one("bus_queue_capacity", "gauge", "The bus queue's bound ([bus] queue_capacity).",
          static_cast<double>(daemon.bus_queue->capacity));
  }
  if (daemon.filter_steps) {
    w.family("filter_step_seconds", "summary", "Wall time the filter spent fusing one measurement.");
    w.sample("filter_step_seconds_count", {}, static_cast<double>(daemon.filter_steps->count));
    w.sample("filter_step_seconds_sum", {}, daemon.filter_steps->seconds_total);
    w.one("filter_step_max_seconds", "gauge", "The longest single filter step since start.",
          daemon.filter_steps->seconds_max);
  }
  if (daemon.storage) {
    w.one("storage_rows_written_total", "counter", "Rows committed to the database, all tables.",
          static_cast<double>(daemon.storage->rows_written));
    w.one("storage_rows_waiting", "gauge", "Rows queued for the database and not yet committed.",
          static_cast<double>(daemon.storage->rows_waiting));
    w.one("storage_rows_dropped_total", "counter", "Rows discarded because the storage buffer was full.",
          static_cast<double>(daemon.storage->rows_dropped));
    w.one("storage_ok", "gauge", "1 while the database can be written.", daemon.storage->ok ? 1 : 0);
  }
  w.family("api_requests_total", "counter", "HTTP requests answered, by status code.");
  for (std::size_t code = 100; code < api.responses.size(); ++code) {
    if (api.responses[code]) w.sample("api_requests_total", label("code", std::to_string(code)), static_cast<double>(api.responses[code]));
  }
  w.one("api_connections_open", "gauge", "API connections open now.", api.connections_open);
  w.one("api_connections_accepted_total", "counter", "API connections served.",
        static_cast<double>(api.connections_accepted));
  w.one("api_connections_refused_total", "counter", "API connections answered 503 at once: too many open.",
        static_cast<double>(api.connections_refused));
  w.one("api_request_timeouts_total", "counter", "API connections closed: a request not complete in time.",
        static_cast<double>(api.request_timeouts));
  w.one("api_stream_clients", "gauge", "Clients of /api/v1/stream now.", api.stream_clients);
  w.one("api_stream_dropped_total", "counter", "Stream clients dropped for falling behind.",
        static_cast<double>(api.stream_dropped));
  return w.take();
}

}  // namespace plans::api
