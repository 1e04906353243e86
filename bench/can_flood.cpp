// can_flood: floods a CAN interface with valid PLANS sensor traffic at a given frame rate, for the
// saturated-bus measurement (bench/can_load_in_uml.sh). The frames are those of a vehicle driving a
// slalom (tests/socketcan/plans_traffic.hpp: the contract's layout, CRC-8, rolling counters, all six
// IDs, the magnetic field of the chosen place), encoded by bridges/can's codec.
//
// Unlike cangen, which writes one frame per system call (inside User-Mode Linux, where a system
// call is slow, that tops out near 1 200 frames/s), it sends batches with sendmmsg(), paced by
// CLOCK_MONOTONIC: every --interval-ms it sends the frames that have fallen due since the last
// batch, so the average rate is exact and a late wake-up only makes the next batch larger. After a
// stall (a whole UML guest stops while the host does its I/O) it catches up at no more than twice
// the rate, a batch at a time with a pause between: a bus cannot deliver a backlog at once either,
// and a burst of hundreds of frames would only measure the receiver's socket buffer.
//
// Prints what it achieved: frames sent, seconds, frames/s, sendmmsg batches, ENOBUFS answers
// (a real controller's transmit queue full; the batch is retried after a short pause).
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bridges/io/unique_fd.hpp"
#include "bridges/socketcan/can_socket.hpp"
#include "geodata/geodata.hpp"
#include "tests/socketcan/plans_traffic.hpp"

namespace {

using namespace plans;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxBatch = 64;  // frames per sendmmsg() at most: 8 ms of a saturated bus

const char* const kUsage = R"(usage: can_flood [options]
Sends valid PLANS sensor frames (all six IDs, a vehicle driving a slalom) on a CAN interface at a
given rate, in sendmmsg() batches paced by CLOCK_MONOTONIC, and prints what it achieved.

  --interface NAME   CAN interface (default vcan0)
  --rate FPS         frames per second, all IDs together, (0, 20000] (default 8000: a saturated
                     1 Mbit/s bus)
  --duration S       how long to send, seconds, > 0 (default 10)
  --interval-ms MS   time between batches, ms, [0.1, 100] (default 1)
  --base-id ID       the layout's base ID, 0x0-0x7FA, hex (0x...) or decimal (default 0x300)
  --speed-kmh V      the vehicle's speed, km/h, [0, 216] (default 36)
  --lat DEG --lon DEG  where it drives, for the magnetic field (default 65, -100)
  --model NAME       magnetic model for the field (wmm2025, wmm2020, igrf14; default wmm2025), or
                     "none" for a fixed field typical of 65 N 100 W
  --json             print the result as one JSON object instead of a sentence
  -h, --help         this text

Exit status: 0 when it sent for the whole duration (or until SIGINT/SIGTERM), 1 when the interface
could not be used, 2 for a bad option.
)";

struct Options {
  std::string interface = "vcan0";
  double rate_fps = 8000.0;
  double duration_s = 10.0;
  double interval_ms = 1.0;
  std::uint32_t base_id = can::Layout::kDefaultBaseId;
  double speed_kmh = 36.0;
  double lat_deg = 65.0, lon_deg = -100.0;
  std::string model = "wmm2025";
  bool json = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(std::string_view option, const std::string& text, double low, double high, bool low_open,
              const char* unit) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const bool in_range = (low_open ? v > low : v >= low) && v <= high;
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v) || !in_range) {
    char range[96];
    std::snprintf(range, sizeof range, "%c%g, %g]", low_open ? '(' : '[', low, high);
    throw UsageError(std::string(option) + " '" + text + "': expected " + unit + " in " + range);
  }
  return v;
}

std::uint32_t base_id(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(text.c_str(), &end, 0);
  if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno != 0 ||
      v > can::Layout::kMaxBaseId)
    throw UsageError("--base-id '" + text + "': expected an 11-bit base ID in 0x0-0x7FA (base+5 must fit)");
  return static_cast<std::uint32_t>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (a == "--json") {
      o.json = true;
      continue;
    }
    constexpr std::array<std::string_view, 9> kWithValue{"--interface", "--rate",  "--duration",
                                                       "--interval-ms", "--base-id", "--speed-kmh",
                                                       "--lat",       "--lon",   "--model"};
    if (std::find(kWithValue.begin(), kWithValue.end(), a) == kWithValue.end())
      throw UsageError("unknown option '" + std::string(a) + "' (see --help)");
    if (i + 1 >= argc) throw UsageError(std::string(a) + ": expected a value after it (see --help)");
    const std::string v = argv[++i];
    if (a == "--interface") {
      try {
        socketcan::check_interface_name(v);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--interface: ") + e.what());
      }
      o.interface = v;
    } else if (a == "--rate") {
      o.rate_fps = number(a, v, 0.0, socketcan::testing::kMaxFramesPerS, true, "frames per second");
    } else if (a == "--duration") {
      o.duration_s = number(a, v, 0.0, 86400.0, true, "seconds");
    } else if (a == "--interval-ms") {
      o.interval_ms = number(a, v, 0.1, 100.0, false, "milliseconds");
    } else if (a == "--base-id") {
      o.base_id = base_id(v);
    } else if (a == "--speed-kmh") {
      o.speed_kmh = number(a, v, 0.0, 216.0, false, "km/h");
    } else if (a == "--lat") {
      o.lat_deg = number(a, v, -90.0, 90.0, false, "degrees");
    } else if (a == "--lon") {
      o.lon_deg = number(a, v, -180.0, 180.0, false, "degrees");
    } else {  // --model
      o.model = v;
    }
  }
  return o;
}

double decimal_year_now() {
  const auto now = std::chrono::system_clock::now();
  const auto days = std::chrono::floor<std::chrono::days>(now);
  const std::chrono::year_month_day ymd{days};
  const std::chrono::sys_days start{ymd.year() / 1 / 1};
  const std::chrono::sys_days next{(ymd.year() + std::chrono::years{1}) / 1 / 1};
  return static_cast<int>(ymd.year()) + std::chrono::duration<double>(now - start) / (next - start);
}

// The main field at the place, from the model (or the typical default for "none").
socketcan::testing::FieldNed field(const Options& o, double height_m) {
  if (o.model == "none") return {};
  const geomag::MagneticModel model = geodata::load_magnetic_model(o.model);
  const geomag::MagneticElements e = model.evaluate(o.lat_deg, o.lon_deg, height_m / 1000.0, decimal_year_now());
  return {e.x_nt, e.y_nt, e.z_nt};
}

// A raw CAN socket that only sends: its receive filter is empty, so nothing queues up on it.
io::UniqueFd open_sender(const std::string& interface) {
  using socketcan::SocketError;
  using socketcan::SocketStep;
  io::UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  if (!fd) throw SocketError(SocketStep::create, errno, interface);
  if (::setsockopt(fd.get(), SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) != 0)
    throw SocketError(SocketStep::configure, errno, interface);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  if (addr.can_ifindex == 0) throw SocketError(SocketStep::find_interface, errno, interface);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    throw SocketError(SocketStep::bind, errno, interface);
  return fd;
}

can_frame to_kernel(const can::RawFrame& f) {
  can_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
  k.len = f.len;
  std::copy(f.data.begin(), f.data.end(), k.data);
  return k;
}

struct Result {
  std::uint64_t frames = 0, batches = 0, enobufs = 0;
  std::array<std::uint64_t, can::kMessageCount> frames_by_message{};
  std::size_t max_batch = 0;
  double seconds = 0.0;
  bool interrupted = false;
};

// Sleeps until `deadline` unless SIGINT or SIGTERM arrives first (they are blocked and taken here
// synchronously, so no handler and no global flag are needed); false on a signal.
bool sleep_until(Clock::time_point deadline, const sigset_t& signals) {
  for (;;) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return true;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    const timespec timeout{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    const int sig = ::sigtimedwait(&signals, nullptr, &timeout);
    if (sig > 0) return false;
    if (sig < 0 && errno != EAGAIN && errno != EINTR) throw std::system_error(errno, std::generic_category(), "sigtimedwait");
  }
}

Result flood(int fd, const Options& o, socketcan::testing::PlansTraffic& traffic, const sigset_t& signals) {
  std::array<can_frame, kMaxBatch> frames{};
  std::array<can::MessageKind, kMaxBatch> kinds{};
  std::array<iovec, kMaxBatch> iovs{};
  std::array<mmsghdr, kMaxBatch> messages{};
  for (std::size_t i = 0; i < kMaxBatch; ++i) {
    iovs[i] = {&frames[i], sizeof frames[i]};
    messages[i].msg_hdr.msg_iov = &iovs[i];
    messages[i].msg_hdr.msg_iovlen = 1;
  }
  const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(o.interval_ms));
  const auto backoff = std::chrono::microseconds(200);  // after ENOBUFS: a few frames' time on a 1 Mbit/s bus

  Result r;
  socketcan::testing::TimedFrame pending = traffic.next();
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  while (pending.t_s < o.duration_s) {
    // Everything due by now, up to a batch.
    const Clock::time_point formed = Clock::now();
    const double elapsed_s = std::chrono::duration<double>(formed - start).count();
    // While catching up, twice the rate over the time since the last batch at most.
    const std::size_t cap = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::ceil(2.0 * o.rate_fps * std::chrono::duration<double>(formed - last).count())),
        1, kMaxBatch);
    last = formed;
    std::size_t n = 0;
    while (n < cap && pending.t_s <= elapsed_s && pending.t_s < o.duration_s) {
      kinds[n] = pending.kind;
      frames[n++] = to_kernel(pending.frame);
      pending = traffic.next();
    }
    std::size_t sent = 0;
    while (sent < n) {
      const int k = ::sendmmsg(fd, &messages[sent], static_cast<unsigned>(n - sent), 0);
      if (k > 0) {
        sent += static_cast<std::size_t>(k);
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k == 0 || errno != ENOBUFS)
        throw std::system_error(k == 0 ? EIO : errno, std::generic_category(), "sendmmsg on " + o.interface);
      ++r.enobufs;
      if (!sleep_until(Clock::now() + backoff, signals)) {
        r.interrupted = true;
        break;
      }
    }
    r.frames += sent;
    for (std::size_t i = 0; i < sent; ++i) ++r.frames_by_message[static_cast<std::size_t>(kinds[i])];
    if (n > 0) ++r.batches;
    r.max_batch = std::max(r.max_batch, n);
    if (r.interrupted) break;
    // The next batch one interval after this one, or when the next frame falls due if that is
    // later (behind schedule, that is at once after the interval).
    const Clock::time_point next_due =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pending.t_s));
    const Clock::time_point wake = std::max(formed + interval, next_due);
    if (!sleep_until(wake, signals)) {
      r.interrupted = true;
      break;
    }
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

void print(const Options& o, const Result& r) {
  const double fps = r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0;
  const double mean_batch = r.batches > 0 ? static_cast<double>(r.frames) / static_cast<double>(r.batches) : 0.0;
  const auto& counts = r.frames_by_message;
  if (o.json) {
    std::printf("{\"interface\":\"%s\",\"requested_frames_per_s\":%.1f,\"frames_sent\":%llu,\"seconds\":%.3f,"
                "\"frames_per_s\":%.1f,\"batches\":%llu,\"mean_batch\":%.2f,\"max_batch\":%zu,\"enobufs\":%llu,"
                "\"interrupted\":%s,\"frames_by_message\":{",
                o.interface.c_str(), o.rate_fps, static_cast<unsigned long long>(r.frames), r.seconds, fps,
                static_cast<unsigned long long>(r.batches), mean_batch, r.max_batch,
                static_cast<unsigned long long>(r.enobufs), r.interrupted ? "true" : "false");
    for (std::size_t k = 0; k < can::kMessageCount; ++k)
      std::printf("%s\"%s\":%llu", k ? "," : "", std::string(can::to_string(static_cast<can::MessageKind>(k))).c_str(),
                  static_cast<unsigned long long>(counts[k]));
    std::printf("}}\n");
    return;
  }
  std::printf("can_flood: %s: sent %llu frames in %.3f s = %.1f frames/s (requested %.1f)%s\n", o.interface.c_str(),
              static_cast<unsigned long long>(r.frames), r.seconds, fps, o.rate_fps,
              r.interrupted ? ", interrupted" : "");
  std::printf("can_flood: %llu sendmmsg batches (mean %.1f, max %zu frames), ENOBUFS %llu\n",
              static_cast<unsigned long long>(r.batches), mean_batch, r.max_batch,
              static_cast<unsigned long long>(r.enobufs));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "can_flood: %s\n", e.what());
    return 2;
  }
  try {
    socketcan::testing::TrafficConfig c;
    c.frames_per_s = o.rate_fps;
    c.base_id = o.base_id;
    c.speed_mps = o.speed_kmh / 3.6;
    c.field = field(o, c.height_m);
    socketcan::testing::PlansTraffic traffic(c);
    const io::UniqueFd fd = open_sender(o.interface);

    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    sigprocmask(SIG_BLOCK, &signals, nullptr);
    const Result r = flood(fd.get(), o, traffic, signals);
    print(o, r);
    return 0;
  } catch (const geodata::DataError& e) {
    std::fprintf(stderr, "can_flood: %s (set PLANS_DATA_DIR, or pass --model none for a typical field)\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_flood: %s\n", e.what());
    return 1;
  }
}
