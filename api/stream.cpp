#include "api/stream.hpp"

#include <algorithm>

namespace plans::api {

std::string sse_frame(std::string_view event, const Json& data) {
  std::string f = "event: ";
  f += event;
  f += "\ndata: ";
  f += data.dump();  // compact: one line, newlines inside strings are escaped
  f += "\n\n";
  return f;
}

std::optional<std::vector<std::string>> StreamSubscriber::take(std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, wait, [this] { return !frames_.empty() || dropped_ || closed_; });
  if (dropped_ || closed_) return std::nullopt;
  std::vector<std::string> out(std::make_move_iterator(frames_.begin()), std::make_move_iterator(frames_.end()));
  frames_.clear();
  return out;
}

bool StreamSubscriber::offer(const std::string& frame) {
  {
    std::lock_guard lock(mutex_);
    if (dropped_ || closed_) return !dropped_;
    if (frames_.size() >= capacity_) {
      dropped_ = true;
      frames_.clear();
    } else {
      frames_.push_back(frame);
    }
  }
  cv_.notify_one();
  return !dropped();
}

void StreamSubscriber::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  cv_.notify_one();
}

bool StreamSubscriber::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::shared_ptr<StreamSubscriber> StreamHub::subscribe() {
  std::lock_guard lock(mutex_);
  if (static_cast<int>(subscribers_.size()) >= max_clients_) return nullptr;
  subscribers_.push_back(std::make_shared<StreamSubscriber>(queue_frames_));
  return subscribers_.back();
}

void StreamHub::unsubscribe(const std::shared_ptr<StreamSubscriber>& s) {
  std::lock_guard lock(mutex_);
  std::erase(subscribers_, s);
}

void StreamHub::publish(std::string_view event, const Json& data) {
  std::vector<std::shared_ptr<StreamSubscriber>> to;
  {
    std::lock_guard lock(mutex_);
    if (subscribers_.empty()) return;
    to = subscribers_;
  }
  const std::string frame = sse_frame(event, data);
  long long newly_dropped = 0;
  for (const auto& s : to) {
    if (!s->dropped() && !s->offer(frame)) ++newly_dropped;
  }
  if (newly_dropped) {
    std::lock_guard lock(mutex_);
    dropped_ += newly_dropped;
  }
}

void StreamHub::close_all() {
  std::lock_guard lock(mutex_);
  for (const auto& s : subscribers_) s->close();
}

int StreamHub::clients() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(subscribers_.size());
}

long long StreamHub::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace plans::api
