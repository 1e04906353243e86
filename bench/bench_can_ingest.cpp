// Per-frame cost of plansd's CAN path (issue 5: a saturated 1 Mbit/s bus is ~8 000 frames/s), stage
// by stage, on the valid traffic of bench/can_flood (tests/socketcan/plans_traffic.hpp):
//  - Datagram: what CanSocket does in user space with one received datagram (control messages,
//    frame decode, receive time on the monotonic clock);
//  - Ingest: CanIngest::frame (CRC, decode, counters, stats) into bus measurements;
//  - Filter: the filter thread's share (queue, reorder stage, FilterCore with the WMM and the map);
//  - FramePath: all of it, as live.cpp wires it, single-threaded;
//  - VcanReceive/single and /batch: the kernel round trip on vcan0 of one recvmsg() per frame
//    against one recvmmsg() per 64 (needs vcan: run inside User-Mode Linux,
//    `tests/uml/run-in-uml -- build/bench/bench_can_ingest --benchmark_filter=Vcan`; skipped elsewhere).
// Each reports ns per frame (items_per_second is frames/s of one core).
#include <benchmark/benchmark.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <array>
#include <chrono>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "bridges/io/unique_fd.hpp"
#include "bridges/socketcan/can_socket.hpp"
#include "bridges/socketcan/frame_decode.hpp"
#include "bus/queue.hpp"
#include "daemon/core/filter_core.hpp"
#include "daemon/core/ingest.hpp"
#include "geodata/geodata.hpp"
#include "tests/socketcan/plans_traffic.hpp"

namespace {

using namespace plans;
using socketcan::testing::PlansTraffic;
using socketcan::testing::TimedFrame;

constexpr std::size_t kFrames = 80'000;  // 10 s of a saturated bus

const std::vector<TimedFrame>& traffic() {
  static const std::vector<TimedFrame> frames = [] {
    PlansTraffic t;
    std::vector<TimedFrame> v;
    v.reserve(kFrames);
    for (std::size_t i = 0; i < kFrames; ++i) v.push_back(t.next());
    return v;
  }();
  return frames;
}

bus::BusTime bus_time_at(double t_s) { return bus::bus_time(1000.0 + t_s); }

// One datagram as the kernel leaves it after recvmsg(): the frame, a software timestamp and the
// drop counter.
struct Datagram {
  can_frame frame{};
  alignas(cmsghdr) std::array<unsigned char, socketcan::kControlBufferBytes> control{};
  std::size_t control_bytes = 0;

  // The header recvmsg() would have left, pointing at this datagram's control buffer (made on
  // demand: a Datagram moves when its vector grows).
  msghdr msg() const {
    msghdr m{};
    m.msg_control = const_cast<unsigned char*>(control.data());
    m.msg_controllen = control_bytes;
    return m;
  }

  explicit Datagram(const can::RawFrame& f) {
    frame.can_id = f.id;
    frame.len = f.len;
    std::memcpy(frame.data, f.data.data(), 8);
    scm_timestamping ts{};
    ts.ts[0] = {1'733'000'000, 250'000'000};
    std::size_t used = 0;
    auto add = [&](int type, const void* value, std::size_t len) {
      cmsghdr h{};
      h.cmsg_level = SOL_SOCKET;
      h.cmsg_type = type;
      h.cmsg_len = CMSG_LEN(len);
      std::memcpy(control.data() + used, &h, sizeof h);
      std::memcpy(control.data() + used + CMSG_LEN(0), value, len);
      used += CMSG_SPACE(len);
    };
    add(SO_TIMESTAMPING_OLD, &ts, sizeof ts);
    const std::uint32_t drops = 3;
    add(SO_RXQ_OVFL, &drops, sizeof drops);
    control_bytes = used;
  }
};

// What CanSocket::take does with a datagram, in user space.
socketcan::ReceivedFrame datagram_to_frame(const Datagram& d, const socketcan::ClockReading& now,
                                           socketcan::MonotonicClock::time_point& last) {
  const socketcan::Ancillary a = socketcan::parse_ancillary(d.msg());
  const auto decoded = socketcan::decode_frame(
      std::span<const std::byte>(reinterpret_cast<const std::byte*>(&d.frame), sizeof d.frame), 0);
  last = socketcan::monotonic_receive_time(a.kernel_time, now, last);
  return {std::get<can::RawFrame>(decoded), a.kernel_time, last, a.drops_total.value_or(0)};
}

void BM_Datagram(benchmark::State& state) {
  std::vector<Datagram> datagrams;
  for (std::size_t i = 0; i < 1024; ++i) datagrams.emplace_back(traffic()[i].frame);
  const socketcan::ClockReading now{socketcan::RealtimePoint(std::chrono::seconds(1'733'000'001)),
                                    socketcan::MonotonicClock::time_point(std::chrono::seconds(500))};
  auto last = socketcan::MonotonicClock::time_point(std::chrono::seconds(499));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(datagram_to_frame(datagrams[i], now, last));
    i = (i + 1) % datagrams.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Datagram);

void BM_Ingest(benchmark::State& state) {
  daemon::CanIngest ingest;
  std::vector<bus::Measurement> out;
  std::size_t i = 0;
  for (auto _ : state) {
    const TimedFrame& f = traffic()[i];
    ingest.frame(bus_time_at(f.t_s), f.frame, out);
    benchmark::DoNotOptimize(out.data());
    out.clear();
    i = (i + 1) % kFrames;
    if (i == 0) ingest.reset_counters();  // the traffic starts again: not a counter jump
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["errors"] = static_cast<double>(ingest.stats()[can::MessageKind::odometer].errors());
}
BENCHMARK(BM_Ingest);

// The filter thread's data: WMM, the coarse global map, the start at 65° N 100° W.
struct FilterSetup {
  geomag::MagneticModel model = geodata::load_magnetic_model("wmm2025");
  terrain::ElevationMap map = geodata::load_default_elevation_map();
  daemon::CoreConfig config() const {
    daemon::CoreConfig c;
    c.start = geodesy::Position{65.0 * geodesy::deg, -100.0 * geodesy::deg, 150.0};
    return c;
  }
};
const FilterSetup& filter_setup() {
  static const FilterSetup s;
  return s;
}

// The traffic's measurements once, then through the filter thread's steps as FilterThread::run does
// them (queue, reorder stage, FilterCore), `batch` frames per round. Over the 10 s of traffic; each
// pass starts a fresh filter so time never runs backwards.
void run_filter(benchmark::State& state, bool with_socket_and_ingest) {
  const auto& setup = filter_setup();
  std::vector<Datagram> datagrams;
  if (with_socket_and_ingest)
    for (const TimedFrame& f : traffic()) datagrams.emplace_back(f.frame);
  std::vector<std::vector<bus::Measurement>> measured(kFrames);
  {
    daemon::CanIngest ingest;
    for (std::size_t i = 0; i < kFrames; ++i) ingest.frame(bus_time_at(traffic()[i].t_s), traffic()[i].frame, measured[i]);
  }
  constexpr std::size_t kBatch = 64;  // frames per filter-thread round (one recvmmsg's worth)
  const auto window = std::chrono::microseconds(500'000);
  std::unique_ptr<daemon::FilterCore> core;
  std::unique_ptr<bus::Reorderer> reorder;
  bus::MeasurementQueue queue(4096);
  daemon::CanIngest ingest;
  std::vector<bus::Measurement> scratch, in, due;
  auto last = socketcan::MonotonicClock::time_point{};
  std::size_t i = kFrames;
  std::uint64_t frames = 0;
  for (auto _ : state) {
    if (i == kFrames) {
      state.PauseTiming();
      core = std::make_unique<daemon::FilterCore>(setup.config(), &setup.model, &setup.map);
      reorder = std::make_unique<bus::Reorderer>(window);
      ingest = daemon::CanIngest{};
      i = 0;
      state.ResumeTiming();
    }
    const std::size_t end = std::min(i + kBatch, kFrames);
    frames += end - i;
    for (; i < end; ++i) {
      if (with_socket_and_ingest) {
        const double t = traffic()[i].t_s;
        const socketcan::ClockReading now{socketcan::RealtimePoint(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                              std::chrono::duration<double>(1'733'000'000.0 + t))),
                                          socketcan::MonotonicClock::time_point(std::chrono::seconds(1000))};
        const socketcan::ReceivedFrame f = datagram_to_frame(datagrams[i], now, last);
        ingest.frame(bus_time_at(t), f.frame, scratch);
        for (auto& m : scratch) queue.push(std::move(m));
        scratch.clear();
      } else {
        for (const auto& m : measured[i]) queue.push(m);
      }
    }
    queue.pop_all(in, std::chrono::milliseconds(0));
    for (auto& m : in) reorder->add(std::move(m));
    in.clear();
    reorder->release(due);
    const bus::BusTime horizon = bus_time_at(traffic()[i - 1].t_s) - window;
    reorder->release_until(horizon, due);
    for (const auto& m : due) core->take(m);
    due.clear();
    core->advance(horizon);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  if (core && core->navigator()) {
    const auto snap = core->snapshot();
    state.counters["speed_mps"] = snap->solution.speed_mps;
    state.counters["odometer_hz"] = snap->sensors[0].rate_hz;
  }
}
// Per round of 64 frames: divide the time by 64 (items_per_second is per frame).
void BM_Filter(benchmark::State& state) { run_filter(state, false); }
BENCHMARK(BM_Filter)->Unit(benchmark::kMicrosecond);
void BM_FramePath(benchmark::State& state) { run_filter(state, true); }
BENCHMARK(BM_FramePath)->Unit(benchmark::kMicrosecond);

// --- The kernel round trip, where vcan exists ---------------------------------------------------

std::optional<io::UniqueFd> vcan_sender() {
  const unsigned index = ::if_nametoindex("vcan0");
  if (index == 0) return std::nullopt;
  io::UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  if (!fd) return std::nullopt;
  ::setsockopt(fd.get(), SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return std::nullopt;
  return fd;
}

// Per iteration: 64 frames sent with one sendmmsg() (not timed), then received and decoded by
// CanSocket, one receive() per frame (the old path) or receive_batch() (the new one).
void BM_VcanReceive(benchmark::State& state, bool batch) {
  auto tx = vcan_sender();
  if (!tx) {
    state.SkipWithError("needs vcan0: run it inside tests/uml/run-in-uml");
    return;
  }
  socketcan::SocketConfig config{"vcan0", {{0x300}, {0x301}, {0x302}, {0x303}, {0x304}, {0x305}}, 0};
  socketcan::CanSocket rx(config);
  constexpr std::size_t kBatch = socketcan::kReceiveBatchFrames;
  std::array<can_frame, kBatch> frames{};
  std::array<iovec, kBatch> iovs{};
  std::array<mmsghdr, kBatch> messages{};
  std::size_t next = 0, received = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < kBatch; ++k) {
      const can::RawFrame& f = traffic()[next].frame;
      next = (next + 1) % kFrames;
      frames[k].can_id = f.id;
      frames[k].len = f.len;
      std::memcpy(frames[k].data, f.data.data(), 8);
      iovs[k] = {&frames[k], sizeof frames[k]};
      messages[k] = {};
      messages[k].msg_hdr.msg_iov = &iovs[k];
      messages[k].msg_hdr.msg_iovlen = 1;
    }
    if (::sendmmsg(tx->get(), messages.data(), kBatch, 0) != static_cast<int>(kBatch)) {
      state.SkipWithError("sendmmsg on vcan0 failed");
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (batch) {
      for (;;) {
        const auto got = rx.receive_batch();
        received += got.size();
        if (got.size() < socketcan::kReceiveBatchFrames) break;
      }
    } else {
      while (!std::holds_alternative<socketcan::NothingQueued>(rx.receive())) ++received;
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(received));
  state.counters["frames_per_iteration"] =
      static_cast<double>(received) / static_cast<double>(std::max<std::int64_t>(state.iterations(), 1));
  state.counters["drops"] = rx.drops_total();
}
BENCHMARK_CAPTURE(BM_VcanReceive, single, false)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_VcanReceive, batch, true)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
