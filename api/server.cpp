#include "api/server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "api/http_server.hpp"
#include "api/json.hpp"
#include "api/routes.hpp"

namespace plans::api {

namespace {

constexpr const char* kJson = "application/json";

// The reason phrases of the errors cpp-httplib answers by itself (bad request line, body too
// large, ...), for the {"error"} body it would otherwise leave empty.
std::string reason(int status) {
  switch (status) {
    case 400: return "bad request (malformed or unsupported request line or headers)";
    case 413: return "request body too large (at most 64 KiB of JSON, 4 MiB for a GPX import)";
    case 414: return "request URI too long";
    case 416: return "requested range not satisfiable";
    case 500: return "internal server error";
    default: return "HTTP error " + std::to_string(status);
  }
}

void send(httplib::Response& res, const ApiReply& reply) {
  res.status = reply.status;
  if (!reply.allow.empty()) res.set_header("Allow", reply.allow);
  // Every answer is the state of one moment: a cache would only serve a stale position.
  res.set_header("Cache-Control", "no-store");
  if (reply.raw) {
    if (!reply.filename.empty()) {
      res.set_header("Content-Disposition", "attachment; filename=\"" + reply.filename + "\"");
    }
    res.set_content(*reply.raw, reply.content_type.empty() ? "application/octet-stream" : reply.content_type);
    return;
  }
  res.set_content(reply.body.dump(), kJson);
}

}  // namespace

void publish_fix(StreamHub& hub, const nav::FixReport& f, const std::optional<bus::UtcTime>& time) {
  if (!hub.empty()) hub.publish("fix", fix_json(f, time));
}

void publish_event(StreamHub& hub, const std::optional<bus::UtcTime>& time, std::string_view kind,
                   std::string_view detail) {
  if (!hub.empty()) hub.publish("event", event_json(time, kind, detail));
}

struct ApiServer::Impl {
  HttpServer http;
  const bus::SnapshotPublisher& publisher;
  const TrackSource* track;
  const RecordSource* records;
  std::unique_ptr<StreamHub> own_hub;
  StreamHub& hub;
  const int max_stream_clients;
  std::atomic<bool> listen_returned{false};
  std::array<std::atomic<std::uint64_t>, 600> responses{};  // by status code, for /metrics
  DaemonMetricsSource metrics_source;
  Endpoints endpoints;
  AuthConfig auth;

  std::string metrics() const {
    ApiCounters c;
    for (std::size_t i = 0; i < responses.size(); ++i) c.responses[i] = responses[i].load(std::memory_order_relaxed);
    const ConnectionCounters& k = http.counters();
    c.connections_accepted = static_cast<std::uint64_t>(k.accepted.load());
    c.connections_refused = static_cast<std::uint64_t>(k.refused.load());
    c.request_timeouts = static_cast<std::uint64_t>(k.timed_out.load());
    c.connections_open = k.open.load();
    c.stream_clients = hub.clients();
    c.stream_dropped = hub.dropped();
    const auto s = publisher.latest();
    return metrics_text(s.get(), c, metrics_source ? metrics_source() : DaemonMetrics{});
  }

  Impl(const ApiConfig& c, const bus::SnapshotPublisher& p, const TrackSource* t, const RecordSource* r,
       StreamHub* stream)
      : http(c.connections),
        publisher(p),
        track(t),
        records(r),
        own_hub(stream ? nullptr : std::make_unique<StreamHub>(c.max_stream_clients)),
        hub(stream ? *stream : *own_hub),
        max_stream_clients(c.max_stream_clients),
        auth(c.auth) {}

  // GET /api/v1/stream: Server-Sent Events until the client goes, falls behind (its queue
  // overflows: dropped) or the server stops. Runs on the connection's own thread.
  void stream(httplib::Response& res) {
    auto sub = hub.subscribe();
    if (!sub) {
      send(res, {503, error_json("the live stream has " + std::to_string(max_stream_clients) +
                                 " clients, its limit ([api] max_stream_clients); try again later"), {}});
      return;
    }
    // The first frames at once: the health now and, once there is one, the position.
    if (const auto s = publisher.latest()) {
      sub->offer(sse_frame("health", health_json(*s)));
      if (s->initialised) sub->offer(sse_frame("position", position_json(*s)));
    }
    res.set_header("Cache-Control", "no-store");
    HttpServer& h = http;
    res.set_chunked_content_provider(
        "text/event-stream",
        [sub, &h, quiet_s = 0](std::size_t, httplib::DataSink& sink) mutable {
          if (h.stopping()) return false;
          auto frames = sub->take(std::chrono::seconds(1));
          if (!frames) return false;  // dropped for falling behind, or closed
          if (!frames->empty()) {
            quiet_s = 0;
          } else if (++quiet_s >= 15) {  // a comment now and then keeps proxies and NATs from timing out
            quiet_s = 0;
            frames->push_back(": keep-alive\n\n");
          }
          for (const auto& f : *frames) {
            if (!sink.write(f.data(), f.size())) return false;
          }
          return true;
        },
        [this, sub](bool) { hub.unsubscribe(sub); });
  }

  // The stream's periodic frames: position each second, health when its status or problems
  // change and every 10 s. Nothing is built while nobody listens.
  void tick(std::stop_token stop) {
    std::mutex m;
    std::condition_variable_any cv;
    std::string last_health;
    auto health_at = std::chrono::steady_clock::now();
    for (;;) {
      {
        std::unique_lock lock(m);
        if (cv.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; })) return;
        if (stop.stop_requested()) return;
      }
      const auto s = publisher.latest();
      if (hub.empty() || !s) {
        last_health.clear();
        continue;
      }
      if (s->initialised) hub.publish("position", position_json(*s));
      Json health = health_json(*s);
      std::string key = health["status"].dump() + health["problems"].dump();
      const auto now = std::chrono::steady_clock::now();
      if (key != last_health || now - health_at >= std::chrono::seconds(10)) {
        hub.publish("health", health);
        last_health = std::move(key);
        health_at = now;
      }
    }
  }

  // Sends the 401/403 when the request lacks the token it needs (api/auth.hpp).
  bool refused(const httplib::Request& req, httplib::Response& res) const {
    const auto refusal = authorize(auth, req.method, req.get_header_value("Authorization"));
    if (!refusal) return false;
    if (refusal->status == 401) res.set_header("WWW-Authenticate", "Bearer realm=\"plans\"");
    send(res, {refusal->status, error_json(refusal->message)});
    return true;
  }

  void respond(const httplib::Request& req, httplib::Response& res) const {
    ApiRequest request;
    request.method = req.method;
    request.path = req.path;
    request.params.assign(req.params.begin(), req.params.end());
    request.body = req.body;
    request.content_type = req.get_header_value("Content-Type");
    if (const Endpoint* e = endpoints.match(request.path, request.path_params)) {
      const bool takes = e->methods.contains(request.method == "HEAD" ? "GET" : request.method);
      if (takes && refused(req, res)) return;
      send(res, Endpoints::dispatch(*e, request));
      return;
    }
    if (request.body.size() > kMaxJsonBody) {
      send(res, {413, error_json("request body too large")});
      return;
    }
    send(res, route(request, publisher, track, records));
  }
};

ApiServer::ApiServer(const ApiConfig& config, const bus::SnapshotPublisher& publisher,
                     const TrackSource* track, const RecordSource* records, StreamHub* stream)
    : config_(config), impl_(std::make_unique<Impl>(config, publisher, track, records, stream)) {
  Impl& impl = *impl_;
  impl.http.Get("/api/v1/stream", [&impl](const httplib::Request&, httplib::Response& res) { impl.stream(res); });
  impl.http.Get("/metrics", [&impl](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(impl.metrics(), "text/plain; version=0.0.4; charset=utf-8");
  });
  impl.http.set_logger([&impl](const httplib::Request&, const httplib::Response& res) {
    if (res.status >= 100 && res.status < 600) {
      impl.responses[static_cast<std::size_t>(res.status)].fetch_add(1, std::memory_order_relaxed);
    }
  });
  // Every request is authorized first (api/auth.hpp): writes need the token, and reads too off
  // loopback; the stream and /metrics included.
  // Off loopback that is every request, before anything else; on loopback only the writes an
  // endpoint takes (respond()), so that a write to an unknown path is still a 404 and one to a
  // read-only path a 405.
  impl.http.set_pre_routing_handler([&impl](const httplib::Request& req, httplib::Response& res) {
    if (!impl.auth.reads_need_token || !impl.refused(req, res)) return httplib::Server::HandlerResponse::Unhandled;
    return httplib::Server::HandlerResponse::Handled;
  });
  // Every request goes to the added endpoints, then route(), which answers 404 for paths it does
  // not serve and 405 for methods a path does not take.
  const auto respond = [&impl](const httplib::Request& req, httplib::Response& res) { impl.respond(req, res); };
  impl.http.Get(".*", respond);
  impl.http.Post(".*", respond);
  impl.http.Put(".*", respond);
  impl.http.Delete(".*", respond);
  impl.http.Patch(".*", respond);
  // Called for every answer >= 400, ours included (those already have a body). cpp-httplib's own
  // ones arrive empty: a 404 means a method without a handler (POST, PUT, …), which route() turns
  // into 405 on a known path; anything else gets its reason as JSON.
  using Handled = httplib::Server::HandlerResponse;
  impl.http.set_error_handler(httplib::Server::HandlerWithResponse(
      [&impl](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return Handled::Unhandled;
        if (res.status == 404) {
          impl.respond(req, res);
        } else {
          // httplib's own errors (a request it could not parse, a body too large to read) leave
          // the connection at an unknown place in the byte stream: answer, then close it.
          HttpServer::close_after_this_request();
          res.set_header("Connection", "close");
          send(res, {res.status, error_json(reason(res.status)), {}});
        }
        return Handled::Handled;
      }));
  impl.http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown exception";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        send(res, {500, error_json("internal error: " + what), {}});
      });
  // cpp-httplib's default sets SO_REUSEPORT, which lets a second plansd bind the same port and
  // silently receive half of the requests. SO_REUSEADDR alone still allows a quick restart while
  // old connections sit in TIME_WAIT, and makes a busy port an error.
  impl.http.set_socket_options([](int sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // The largest body an endpoint takes (a GPX import); each endpoint's own limit is checked after.
  impl.http.set_payload_max_length(kMaxUploadBody);
}

ApiServer::~ApiServer() { stop(); }

void ApiServer::start() {
  if (started_) throw std::logic_error("ApiServer::start called twice");
  if (config_.port < 0 || config_.port > 65535) {
    throw std::invalid_argument("api port " + std::to_string(config_.port) +
                                " is outside 0..65535 (0 = any free port)");
  }
  started_ = true;
  errno = 0;
  HttpServer& http = impl_->http;
  const int bound = config_.port == 0 ? http.bind_to_any_port(config_.host)
                    : http.bind_to_port(config_.host, config_.port) ? config_.port
                                                                    : -1;
  if (bound <= 0) {
    // errno is only meaningful when bind() itself failed; a name that did not resolve leaves
    // whatever getaddrinfo's file lookups set.
    const int err = errno;
    const bool bind_error = err == EADDRINUSE || err == EACCES || err == EADDRNOTAVAIL;
    throw std::runtime_error("api: cannot listen on " + config_.host + ":" +
                             std::to_string(config_.port) + ": " +
                             (bind_error ? std::strerror(err)
                                         : "not an address of this machine, or unresolvable"));
  }
  port_ = bound;
  http.widen_backlog();
  Impl& impl = *impl_;
  thread_ = std::jthread([&impl] {
    impl.http.listen_after_bind();
    impl.listen_returned = true;
  });
  // httplib's stop() only acts once the listening loop runs; wait for it, so that a stop() right
  // after start() cannot be lost (and leave the thread listening forever).
  while (!impl.http.is_running() && !impl.listen_returned) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ticker_ = std::jthread([&impl](std::stop_token stop) { impl.tick(stop); });
}

StreamHub& ApiServer::stream() { return impl_->hub; }

void ApiServer::set_metrics_source(DaemonMetricsSource source) {
  if (started_) throw std::logic_error("ApiServer::set_metrics_source after start");
  impl_->metrics_source = std::move(source);
}

void ApiServer::add(Endpoint endpoint) {
  if (started_) throw std::logic_error("ApiServer::add after start");
  impl_->endpoints.add(std::move(endpoint));
}

void ApiServer::stop() {
  if (!thread_.joinable()) return;
  ticker_ = {};  // requests stop and joins
  impl_->http.begin_stop();
  impl_->hub.close_all();
  impl_->http.stop();
  thread_.join();
}

}  // namespace plans::api
