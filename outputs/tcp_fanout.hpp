// A TCP server that sends the same few lines a second to many clients and never waits for one:
// one thread polls the listening socket and every client (non-blocking), each client has a bounded
// queue of bytes not yet written, and a client whose queue would overflow (it stopped reading) is
// dropped, its connection closed. What a client sends is read in bounded slices and cut into lines
// of bounded length (a line also ends at the ';' that ends a gpsd request), so an idle client, a
// slow one or one sending junk costs the others nothing. The same pattern as the API's live stream
// (api/stream.hpp), on plain sockets.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "bus/snapshot.hpp"

namespace plans::outputs {

struct FanoutLimits {
  int max_clients = 32;                    // at once; one more is accepted and closed at once
  std::size_t max_queue_bytes = 64 * 1024; // unwritten bytes a client may have; past it it is dropped
  std::size_t max_line_bytes = 1024;       // a longer request line is discarded (to its end)
  std::size_t read_slice_bytes = 16 * 1024;  // read from one client per round, so a flood cannot hog
  int send_buffer_bytes = 32 * 1024;       // SO_SNDBUF of a client: a stopped reader shows soon
  std::chrono::milliseconds tick{20};      // how often on_tick runs
};

using ClientId = std::uint64_t;

// What a protocol does with its clients; every call is on the fanout's thread.
class FanoutHandler {
 public:
  virtual ~FanoutHandler() = default;
  virtual void on_connect(ClientId id) = 0;
  virtual void on_line(ClientId id, std::string_view line) = 0;  // without its CR LF
  virtual void on_close(ClientId id) = 0;
  virtual void on_tick(std::chrono::steady_clock::time_point now) = 0;
};

class TcpFanout {
 public:
  // Binds and listens on host:port (port 0: any free one) at once; throws std::runtime_error naming
  // the output and the address when it cannot. Nothing runs until start().
  TcpFanout(std::string name, const std::string& host, std::uint16_t port, FanoutLimits limits,
            FanoutHandler& handler);
  ~TcpFanout();
  TcpFanout(const TcpFanout&) = delete;
  TcpFanout& operator=(const TcpFanout&) = delete;

  void start();
  void stop();  // closes every client; idempotent
  std::uint16_t port() const { return port_; }

  // On the fanout's thread (from the handler): queues data for a client, `messages` of them (for the
  // count); a client whose queue would pass the bound is dropped instead.
  void send(ClientId id, std::string_view data, int messages = 1);
  void for_each_client(const std::function<void(ClientId)>& f) const;

  // Any thread: the link as /api/v1/health shows it.
  bus::OutputHealth health() const;

 private:
  struct Client {
    int fd = -1;
    std::string out;           // bytes not yet written, from out_offset
    std::size_t out_offset = 0;
    std::string in;            // an incomplete line
    bool discarding = false;   // inside an over-long line
    int braces = 0;            // '{' minus '}' in `in` (a gpsd request's JSON argument)
    bool close = false;        // dropped or gone: closed after this round
  };
  void run(std::stop_token stop);
  void accept_clients();
  void read_client(ClientId id, Client& c);
  void write_client(Client& c);
  void close_client(ClientId id, Client& c);

  const std::string name_;
  const FanoutLimits limits_;
  FanoutHandler& handler_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::map<ClientId, Client> clients_;
  ClientId next_id_ = 1;
  std::atomic<std::uint64_t> connections_{0}, messages_{0}, drops_{0}, refused_{0};
  std::atomic<int> client_count_{0};
  std::atomic<bool> running_{false};
  std::jthread thread_;
};

}  // namespace plans::outputs
