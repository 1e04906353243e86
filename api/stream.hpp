// The live stream (GET /api/v1/stream, Server-Sent Events) without HTTP: who is subscribed, each
// subscriber's bounded queue of frames, and publishing that never waits for a subscriber. A
// subscriber whose queue is full when a frame comes is dropped (its connection is then closed),
// so a slow client costs the publisher (the filter thread, for events and fixes) one short lock
// and a copy per frame, never a wait.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/json.hpp"

namespace plans::api {

// One SSE frame: "event: NAME\ndata: JSON\n\n" (the JSON on one line).
std::string sse_frame(std::string_view event, const Json& data);

class StreamSubscriber {
 public:
  explicit StreamSubscriber(std::size_t capacity) : capacity_(capacity) {}
  // The frames queued since the last call, waiting up to `wait` for one; nullopt once the
  // subscriber was dropped (queue overflow) or closed.
  std::optional<std::vector<std::string>> take(std::chrono::milliseconds wait);
  // Queues a frame; false (and the subscriber is dropped) when the queue was full.
  bool offer(const std::string& frame);
  void close();
  bool dropped() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::string> frames_;
  bool dropped_ = false, closed_ = false;
};

class StreamHub {
 public:
  // At most max_clients subscribers at once, each with a queue of queue_frames frames.
  explicit StreamHub(int max_clients, std::size_t queue_frames = 256)
      : max_clients_(max_clients), queue_frames_(queue_frames) {}
  // A new subscriber, or null when max_clients are subscribed.
  std::shared_ptr<StreamSubscriber> subscribe();
  void unsubscribe(const std::shared_ptr<StreamSubscriber>& s);
  // To every subscriber, now; drops those that cannot take it.
  void publish(std::string_view event, const Json& data);
  // Closes every subscriber (the server is stopping).
  void close_all();
  int clients() const;
  long long dropped() const;  // subscribers dropped for not keeping up, since start
  bool empty() const { return clients() == 0; }

 private:
  const int max_clients_;
  const std::size_t queue_frames_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<StreamSubscriber>> subscribers_;
  long long dropped_ = 0;
};

}  // namespace plans::api
