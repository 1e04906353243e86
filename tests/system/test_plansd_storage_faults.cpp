// plansd when its database cannot be written, as a user meets it: a pty receiver feeds fixes at the
// real pace while the disk fills up (a small tmpfs, and separately a file-size limit), the file turns
// read-only (immutable), or the file is deleted. The daemon must keep navigating, say so in
// /api/v1/health, keep the rows it could not write, and recover by itself when the disk does, with
// the rows of the outage in the database afterwards.
#include <linux/fs.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <sys/mount.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

#include "bridges/nmea/encoder.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

constexpr double kStartLatDeg = 74.7, kLonDeg = -95.0;
constexpr double kNorthMps = 10.0;  // the receiver's vehicle drives north at this speed

// ZDA + GGA for the system clock's now (the track is keyed by the receiver's UTC, which the test
// compares with its own clock), the vehicle `elapsed_s` into its drive north.
std::string fix_cycle(std::chrono::system_clock::time_point now, double elapsed_s) {
  const auto day = std::chrono::floor<std::chrono::days>(now);
  const std::chrono::year_month_day ymd{day};
  const double tod = std::chrono::duration<double>(now - day).count();
  nmea::Zda z;
  z.time_of_day_s = tod;
  z.date = {static_cast<int>(ymd.year()), static_cast<int>(static_cast<unsigned>(ymd.month())),
            static_cast<int>(static_cast<unsigned>(ymd.day()))};
  nmea::Gga g;
  g.time_of_day_s = tod, g.lat_deg = kStartLatDeg + kNorthMps * elapsed_s / 111.2e3, g.lon_deg = kLonDeg;
  g.fix_quality = 1, g.satellites = 9, g.hdop = 1.0, g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
  return nmea::encode(z) + "\r\n" + nmea::encode(g) + "\r\n";
}

// A pseudo-terminal whose slave end plansd opens as its receiver; a thread writes a fix cycle into
// the master four times a second, on the system clock, until destroyed.
class Receiver {
 public:
  Receiver() {
    char name[256];
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    ::fcntl(master_, F_SETFD, FD_CLOEXEC);
    ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
    ::fcntl(master_, F_SETFL, O_NONBLOCK);
    device_ = name;
    thread_ = std::jthread([this](std::stop_token stop) {
      const auto start = std::chrono::system_clock::now();
      auto next = std::chrono::steady_clock::now();
      while (!stop.stop_requested()) {
        const auto now = std::chrono::system_clock::now();
        const auto c = fix_cycle(now, std::chrono::duration<double>(now - start).count());
        (void)!::write(master_, c.data(), c.size());
        char drain[4096];
        while (::read(master_, drain, sizeof drain) > 0) {
        }
        next += 250ms;
        std::this_thread::sleep_until(next);
      }
    });
  }
  ~Receiver() {
    thread_.request_stop();
    thread_.join();
    ::close(master_);
    ::close(slave_);
  }
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;
  const std::string& device() const { return device_; }

 private:
  int master_ = -1, slave_ = -1;
  std::string device_;
  std::jthread thread_;  // last: stopped before the descriptors close
};

// sqlite3 on the database, read-only (a missing file is an error, never created); output trimmed.
std::string sql(const fs::path& db, const std::string& q) {
  auto r = run({"sqlite3", "-readonly", db.string(), q});
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}
// A single integer from sqlite3, or -1 when it gives none (no file yet, an error).
long long sql_int(const fs::path& db, const std::string& q) {
  const std::string out = sql(db, q);
  try {
    std::size_t used = 0;
    const long long v = std::stoll(out, &used);
    return used == out.size() ? v : -1;
  } catch (const std::exception&) {
    return -1;
  }
}

long long utc_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Health's storage problem line ("storage: disk full (12 rows waiting, 0 dropped)"), or "".
std::string storage_problem(const json& health) {
  for (const auto& p : health["problems"]) {
    const std::string s = p.get<std::string>();
    if (s.rfind("storage: ", 0) == 0) return s;
  }
  return "";
}
// The rows-waiting count of that line, or -1 without one.
long long rows_waiting(const json& health) {
  const std::string s = storage_problem(health);
  const auto open = s.rfind('(');
  return open == std::string::npos ? -1 : std::stoll(s.substr(open + 1));
}

// plansd with the pty receiver, no CAN, its API on a free port and the database at `db`.
struct Daemon {
  Daemon(const fs::path& dir, const fs::path& db) : port(free_port()) {
    write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + receiver.device() +
                                        "\"\naiding = false\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                        "\"\n[storage]\ndatabase = \"" + db.string() + "\"\n");
    plansd.emplace(PLANSD, std::vector<std::string>{"--config", (dir / "plansd.toml").string()});
  }
  Receiver receiver;
  int port;
  std::optional<Plansd> plansd;  // after the receiver: killed before the pty closes
};

// The daemon navigating and writing: a position, health's storage "ok", and track rows in the file.
// Returns the health status it reports while all is well.
std::string wait_until_writing(Daemon& d, const fs::path& db) {
  EXPECT_TRUE(d.plansd->wait_for("plansd started")) << d.plansd->log();
  const auto pos = wait_json(d.port, "/api/v1/position", [](const json& j) { return j["lat_deg"].is_number(); });
  EXPECT_TRUE(pos) << d.plansd->log();
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (sql_int(db, "SELECT count(*) FROM track") < 3 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_GE(sql_int(db, "SELECT count(*) FROM track"), 3) << d.plansd->log();
  const auto h = get_json(d.port, "/api/v1/health");
  if (!h) {
    ADD_FAILURE() << "no health";
    return "";
  }
  EXPECT_EQ((*h)["storage"], "ok") << h->dump();
  EXPECT_EQ(rows_waiting(*h), -1) << h->dump();
  std::printf("health while writing: %s %s\n", (*h)["status"].dump().c_str(), (*h)["problems"].dump().c_str());
  return (*h)["status"].get<std::string>();
}

// What a storage fault looks like from outside while it lasts: health names it (status, problem
// line, storage), navigation goes on (the position follows the receiver), rows pile up in memory
// and none reach the file. Returns the health document when the fault was first seen.
// `healthy`: the status while all was well; a storage fault makes it at least "degraded".
json expect_fault_reported_and_navigation_going_on(Daemon& d, const fs::path& db, const std::string& fault,
                                                   const std::string& healthy) {
  const auto seen = wait_json(d.port, "/api/v1/health", [](const json& j) { return j["storage"] != "ok"; }, 20s);
  if (!seen) {
    ADD_FAILURE() << "health never reported a storage fault: " << d.plansd->log();
    return {};
  }
  const json h = *seen;
  EXPECT_EQ(h["storage"], fault) << h.dump();
  EXPECT_EQ(h["status"], healthy == "ok" ? "degraded" : healthy) << h.dump();
  EXPECT_EQ(storage_problem(h).rfind("storage: " + fault + " (", 0), 0u) << h["problems"].dump();
  EXPECT_GE(rows_waiting(h), 0) << h["problems"].dump();
  const auto p1 = get_json(d.port, "/api/v1/position");
  const long long rows1 = sql_int(db, "SELECT count(*) FROM track");
  std::this_thread::sleep_for(3s);
  const auto p2 = get_json(d.port, "/api/v1/position");
  const auto h2 = get_json(d.port, "/api/v1/health");
  EXPECT_TRUE(p1 && p2 && h2);
  if (p1 && p2 && h2) {
    // Navigation goes on: a newer solution, further north, as the receiver drives.
    EXPECT_GT((*p2)["time"].get<std::string>(), (*p1)["time"].get<std::string>());
    EXPECT_GT((*p2)["lat_deg"].get<double>(), (*p1)["lat_deg"].get<double>());
    EXPECT_EQ((*h2)["storage"], fault) << "the fault passed by itself: " << h2->dump();
    // Three seconds of track rows are waiting in memory, on top of those waiting before.
    EXPECT_GE(rows_waiting(*h2), rows_waiting(h) + 2) << h["problems"].dump() << " then " << (*h2)["problems"].dump();
    EXPECT_NE(storage_problem(*h2).find(" rows waiting, 0 dropped)"), std::string::npos) << (*h2)["problems"];
  }
  EXPECT_EQ(sql_int(db, "SELECT count(*) FROM track"), rows1) << "rows reached a file that cannot take them";
  return h;
}

// After the disk takes rows again: health back as before, the rows of the outage and those after it
// in the file without a gap, the outage in the events table, and a clean stop.
void expect_recovery(Daemon& d, const fs::path& db, const std::string& fault, const std::string& healthy_status) {
  const auto h = wait_json(d.port, "/api/v1/health", [](const json& j) { return j["storage"] == "ok"; }, 25s);
  ASSERT_TRUE(h) << "storage did not recover: " << d.plansd->log();
  // Rows from a second after the recovery was seen were pushed after the writer's events about it.
  const long long recovered_after_us = utc_now_us() + 1'000'000;
  EXPECT_EQ((*h)["status"], healthy_status) << h->dump();
  EXPECT_EQ(rows_waiting(*h), -1) << h->dump();
  // Rows keep coming after the recovery.
  const auto end = std::chrono::steady_clock::now() + 10s;
  const std::string after = "SELECT count(*) FROM track WHERE time_us > " + std::to_string(recovered_after_us);
  while (sql_int(db, after) < 2 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(200ms);
  EXPECT_GE(sql_int(db, after), 2);
  // Nothing of the outage was lost: one row a second all along (the buffer never overflowed).
  const auto gap = sql_int(db, "SELECT coalesce(max(d), 0) FROM (SELECT time_us - lag(time_us) OVER (ORDER BY time_us) "
                               "AS d FROM track)");
  EXPECT_GT(gap, 0);
  EXPECT_LE(gap, 2'100'000) << "a gap in the track: rows kept during the fault (over 3 s) were lost";
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'storage_recovery' AND detail LIKE '%''" + fault +
                        "''; 0 rows dropped meanwhile'"),
            "1")
      << sql(db, "SELECT kind, detail FROM events");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'storage_fault'"), "1")
      << sql(db, "SELECT kind, detail FROM events");
  EXPECT_EQ(d.plansd->stop(), 0) << d.plansd->log();
  EXPECT_EQ(d.plansd->log().find("not everything could be written"), std::string::npos) << d.plansd->log();
  EXPECT_EQ(sql(db, "PRAGMA integrity_check"), "ok");
}

// A tmpfs mounted for the test, unmounted (lazily, whatever still holds it) at the end.
class Tmpfs {
 public:
  Tmpfs(const fs::path& at, std::uint64_t size_bytes) : at_(at) {
    fs::create_directories(at);
    const std::string opts = "size=" + std::to_string(size_bytes) + ",mode=0755";
    if (::mount("plans-test", at.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, opts.c_str()) != 0) {
      error_ = std::strerror(errno);
    }
  }
  ~Tmpfs() {
    if (error_.empty()) ::umount2(at_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  const std::string& error() const { return error_; }

 private:
  fs::path at_;
  std::string error_;
};

// Writes `path` until the filesystem is full; the bytes written.
std::uint64_t fill(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return 0;
  std::uint64_t total = 0;
  for (const std::size_t chunk : {std::size_t{65536}, std::size_t{4096}, std::size_t{1}}) {
    const std::string bytes(chunk, 'x');
    ssize_t n;
    while ((n = ::write(fd, bytes.data(), chunk)) > 0) total += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  return total;
}

TEST(PlansdStorageFaults, DiskFullKeepsNavigatingReportsItAndRecoversWhenThereIsRoomAgain) {
  const auto dir = temp_dir("sfault-full");
  {
    const Tmpfs disk(dir / "disk", 4 * 1024 * 1024);
    if (!disk.error().empty()) {
      fs::remove_all(dir);
      GTEST_SKIP() << "cannot mount a tmpfs for the full disk (" << disk.error() << "); "
                   << "FileSizeLimit covers disk full without it";
    }
    const auto db = dir / "disk" / "plans.db";
    Daemon d(dir, db);
    const std::string healthy = wait_until_writing(d, db);
    ASSERT_FALSE(HasFailure());

    const std::uint64_t filled = fill(dir / "disk" / "filler");
    EXPECT_GT(filled, 1'000'000u);
    expect_fault_reported_and_navigation_going_on(d, db, "disk full", healthy);
    // Room again: the filler goes, as an operator would clear the disk.
    fs::remove(dir / "disk" / "filler");
    expect_recovery(d, db, "disk full", healthy);
  }
  fs::remove_all(dir);
}

TEST(PlansdStorageFaults, AFileSizeLimitIsADiskFullThatPassesWhenTheLimitIsRaised) {
  // RLIMIT_FSIZE on the running daemon (prlimit(2), as `prlimit --pid` does): every write that would
  // grow a file fails with EFBIG. plansd ignores SIGXFSZ, so this is a storage fault, not a death.
  const auto dir = temp_dir("sfault-fsize");
  const auto db = dir / "plans.db";
  {
    Daemon d(dir, db);
    const std::string healthy = wait_until_writing(d, db);
    ASSERT_FALSE(HasFailure());

    rlimit unlimited{};
    ASSERT_EQ(::prlimit(d.plansd->pid(), RLIMIT_FSIZE, nullptr, &unlimited), 0) << std::strerror(errno);
    const rlimit low{1, unlimited.rlim_max};  // no file may grow past its first byte
    ASSERT_EQ(::prlimit(d.plansd->pid(), RLIMIT_FSIZE, &low, nullptr), 0) << std::strerror(errno);
    expect_fault_reported_and_navigation_going_on(d, db, "disk full: file size limit reached", healthy);
    EXPECT_EQ(::kill(d.plansd->pid(), 0), 0) << "plansd died of the file size limit: " << d.plansd->log();
    ASSERT_EQ(::prlimit(d.plansd->pid(), RLIMIT_FSIZE, &unlimited, nullptr), 0) << std::strerror(errno);
    expect_recovery(d, db, "disk full: file size limit reached", healthy);
  }
  fs::remove_all(dir);
}

// The immutable flag (chattr +i) on the database and its WAL: unlike a file mode, which is checked
// only when a file is opened (and not at all for root), it refuses writes through descriptors that
// are already open, so the running daemon meets a read-only file for real. Cleared at the end
// whatever happens, or the temporary directory could not be removed.
class Immutable {
 public:
  explicit Immutable(std::vector<fs::path> files) : files_(std::move(files)) {
    for (const auto& f : files_) {
      if (!set(f, true)) {
        error_ = f.string() + ": " + std::strerror(errno);
        break;
      }
    }
  }
  ~Immutable() { clear(); }
  Immutable(const Immutable&) = delete;
  Immutable& operator=(const Immutable&) = delete;
  void clear() {
    for (const auto& f : files_) set(f, false);
  }
  const std::string& error() const { return error_; }

 private:
  static bool set(const fs::path& f, bool on) {
    const int fd = ::open(f.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    int flags = 0;
    bool ok = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
    if (ok) {
      flags = on ? flags | FS_IMMUTABLE_FL : flags & ~FS_IMMUTABLE_FL;
      ok = ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
    }
    const int err = errno;
    ::close(fd);
    errno = err;
    return ok;
  }
  std::vector<fs::path> files_;
  std::string error_;
};

TEST(PlansdStorageFaults, AReadOnlyDatabaseKeepsNavigatingReportsItAndRecoversWhenWritable) {
  const auto dir = temp_dir("sfault-ro");
  const auto db = dir / "plans.db";
  {
    Daemon d(dir, db);
    const std::string healthy = wait_until_writing(d, db);
    ASSERT_FALSE(HasFailure());

    Immutable ro({db, db.string() + "-wal"});
    if (!ro.error().empty()) {
      ro.clear();
      d.plansd->stop();
      fs::remove_all(dir);
      GTEST_SKIP() << "cannot make the database immutable (FS_IOC_SETFLAGS on " << ro.error() << ")";
    }
    expect_fault_reported_and_navigation_going_on(d, db, "read-only", healthy);
    ro.clear();
    expect_recovery(d, db, "read-only", healthy);
  }
  fs::remove_all(dir);
}

// Read-only before plansd starts: it starts anyway, cold (it cannot open the file for writing),
// navigates, reports the fault, and stores again once the file is writable.
TEST(PlansdStorageFaults, ADatabaseReadOnlyAtStartIsAFaultNotAFailureToStart) {
  const auto dir = temp_dir("sfault-ro-start");
  const auto db = dir / "plans.db";
  {
    Daemon first(dir, db);
    wait_until_writing(first, db);
    ASSERT_EQ(first.plansd->stop(), 0);
  }
  ASSERT_FALSE(HasFailure());
  const long long rows_before = sql_int(db, "SELECT count(*) FROM track");
  {
    Immutable ro({db});
    if (!ro.error().empty()) {
      ro.clear();
      fs::remove_all(dir);
      GTEST_SKIP() << "cannot make the database immutable (FS_IOC_SETFLAGS on " << ro.error() << ")";
    }
    Daemon d(dir, db);
    ASSERT_TRUE(d.plansd->wait_for("plansd started")) << d.plansd->log();
    EXPECT_NE(d.plansd->log().find("<3>storage: "), std::string::npos) << d.plansd->log();
    EXPECT_NE(d.plansd->log().find("navigating without it until it can be written"), std::string::npos)
        << d.plansd->log();
    const auto pos = wait_json(d.port, "/api/v1/position", [](const json& j) { return j["lat_deg"].is_number(); });
    EXPECT_TRUE(pos) << d.plansd->log();
    const auto h = wait_json(d.port, "/api/v1/health", [](const json& j) { return j["storage"] == "read-only"; }, 20s);
    ASSERT_TRUE(h) << d.plansd->log() << get_json(d.port, "/api/v1/health")->dump();
    EXPECT_GE(rows_waiting(*h), 0) << h->dump();
    EXPECT_EQ(sql_int(db, "SELECT count(*) FROM track"), rows_before);
    ro.clear();
    ASSERT_TRUE(wait_json(d.port, "/api/v1/health", [](const json& j) { return j["storage"] == "ok"; }, 25s))
        << d.plansd->log();
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (sql_int(db, "SELECT count(*) FROM track") < rows_before + 3 && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(200ms);
    }
    EXPECT_GE(sql_int(db, "SELECT count(*) FROM track"), rows_before + 3);
    EXPECT_EQ(d.plansd->stop(), 0) << d.plansd->log();
    EXPECT_EQ(sql(db, "PRAGMA integrity_check"), "ok");
  }
  fs::remove_all(dir);
}

TEST(PlansdStorageFaults, ADeletedDatabaseIsRecreatedAndTheTrackGoesOnInTheNewFile) {
  const auto dir = temp_dir("sfault-rm");
  const auto db = dir / "plans.db";
  {
    Daemon d(dir, db);
    const std::string healthy = wait_until_writing(d, db);
    ASSERT_FALSE(HasFailure());
    const std::string old_created = sql(db, "SELECT value FROM meta WHERE key = 'created_utc'");

    const auto p1 = get_json(d.port, "/api/v1/position");
    const long long old_last_us = sql_int(db, "SELECT max(time_us) FROM track");
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix);  // rm plans.db*

    // A fresh file appears at the path, and the track goes on in it.
    const auto end = std::chrono::steady_clock::now() + 15s;
    while (sql_int(db, "SELECT count(*) FROM track") < 3 && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(200ms);
    }
    ASSERT_GE(sql_int(db, "SELECT count(*) FROM track"), 3) << d.plansd->log();
    // (Not the inode: once the old file is closed, the filesystem may give the new one its number.)
    EXPECT_NE(sql(db, "SELECT value FROM meta WHERE key = 'created_utc'"), old_created);
    // The new file holds what the old one had not committed when it went (what it had went with
    // it), and the rows since, one a second.
    EXPECT_GT(sql_int(db, "SELECT min(time_us) FROM track"), old_last_us);
    EXPECT_LE(sql_int(db, "SELECT coalesce(max(d), 0) FROM (SELECT time_us - lag(time_us) OVER (ORDER BY time_us) "
                          "AS d FROM track)"),
              2'100'000);
    // The writer says what happened, in the new file; it repairs the removal at its next commit,
    // and plansd says so in its log and, for a minute, in health's problems.
    EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'storage_fault' AND detail LIKE "
                      "'database file removed: " + db.string() + " changed while open; opened it anew%'"),
              "1")
        << sql(db, "SELECT kind, detail FROM events");
    EXPECT_TRUE(d.plansd->wait_for("<4>storage: database file removed: " + db.string() + "; a new database file was started")) << d.plansd->log();
    const auto h = get_json(d.port, "/api/v1/health");
    ASSERT_TRUE(h);
    EXPECT_EQ((*h)["storage"], "ok") << h->dump();
    EXPECT_EQ((*h)["status"], healthy == "ok" ? "degraded" : healthy) << h->dump();
    EXPECT_NE(h->dump().find("a new database file was started"), std::string::npos) << h->dump();
    // Navigation went on through it, and the API's track reads the new file.
    const auto p2 = get_json(d.port, "/api/v1/position");
    ASSERT_TRUE(p1 && p2);
    EXPECT_GT((*p2)["time"].get<std::string>(), (*p1)["time"].get<std::string>());
    EXPECT_GT((*p2)["lat_deg"].get<double>(), (*p1)["lat_deg"].get<double>());
    const auto track = get_json(d.port, "/api/v1/track");
    ASSERT_TRUE(track);
    EXPECT_GE((*track)["count"].get<long long>(), 3);
    EXPECT_LE((*track)["count"].get<long long>(), sql_int(db, "SELECT count(*) FROM track"));

    EXPECT_EQ(d.plansd->stop(), 0) << d.plansd->log();
    EXPECT_EQ(d.plansd->log().find("not everything could be written"), std::string::npos) << d.plansd->log();
    EXPECT_EQ(sql(db, "PRAGMA integrity_check"), "ok");
    EXPECT_GE(sql_int(db, "SELECT count(*) FROM snapshots"), 1) << "no final state in the new file";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
