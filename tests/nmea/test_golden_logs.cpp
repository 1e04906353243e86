// Golden logs: every gpsd 3.22 regression log replayed through our framer and parser, compared
// with what gpsd decoded from it (X.log.chk).
//
// How the .chk maps to sentences: gpsd was run with NMEA pass-through, so the .chk holds every
// sentence gpsd accepted, echoed in order, each followed by the reports (TPV, SKY, GST) it
// triggered. A report carries gpsd's running state for the cycle, i.e. the latest value of each
// quantity. The driver therefore walks the .chk and our framed lines side by side (matched by
// text), keeps the latest value of each quantity from the sentences WE decoded, and at each
// report compares every value the report prints with ours, to within half a unit of its last
// printed digit.
//
// Differences that are gpsd's interpretation rather than the sentence's content are counted as
// named exceptions below, each with the reason, and the count of each is asserted so that a
// change in either side is noticed. Everything else must agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/framer.hpp"
#include "tests/nmea/gpsd_chk.hpp"

namespace plans::nmea {
namespace {

namespace fs = std::filesystem;
using testing::Report;

const fs::path kCorpus = fs::path(PLANS_TEST_DATA_DIR) / "nmea" / "gpsd-3.22";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

struct Framed {
  std::vector<FramedLine> lines;
  FramerCounters counters;
};

// Our framed lines. The log is fed as it is, in chunks of random size (seeded) to exercise the
// framer too, '#' comment lines included: gpsd's lexer, too, picks up sentences quoted inside
// them (quectelLC79D.log), so skipping comments would put the two out of step.
Framed frame(const std::string& log) {
  Framer framer;
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<std::size_t> chunk(1, 200);
  Framed out;
  for (std::size_t pos = 0; pos < log.size();) {
    const std::size_t n = std::min(chunk(rng), log.size() - pos);
    for (auto& l : framer.feed(std::string_view(log).substr(pos, n))) out.lines.push_back(std::move(l));
    pos += n;
  }
  for (auto& l : framer.finish()) out.lines.push_back(std::move(l));
  out.counters = framer.counters();
  return out;
}

// ---------------------------------------------------------------------------------------------
// The named exceptions: every systematic difference between gpsd's reports and our decoding.
// `expected` is how often each occurs in the 47 logs; the test asserts it exactly.
struct Exception {
  const char* name;
  int expected;
  const char* why;
};
const Exception kExceptions[] = {
    // Values in reports.
    {"gpsd_week_rollover", 443,
     "gpsd 3.22 (timebase.c, gpsd_utc_resolve) adds 1024 weeks (619 315 200 s) to any UTC time "
     "before 2017-01-01 because its build-time leap-second count (18) says such a date must be a "
     "GPS week-rollover victim. Most logs were recorded before 2017; we report the date the "
     "receiver sent."},
    {"gpsd_ignores_void_rmc_time", 2,
     "gpsd takes no time from an RMC whose status is V (no fix); its report keeps the time of "
     "the previous sentence (a ZDA), ours is the RMC's."},
    {"from_GLL", 412,
     "gpsd also takes time and position from GLL, which PLANS does not decode (not in the "
     "contract's sentence set); the report then shows the GLL's values, not the last GGA/RMC's."},
    {"from_PGRMZ", 2,
     "Garmin's proprietary $PGRMZ altitude (feet), which gpsd decodes into altMSL and we do not."},
    {"gpsd_derived_velocity", 571,
     "the cycle gpsd reports on has no RMC/VTG yet (its speed/track are from an earlier cycle or "
     "absent): gpsd fills speed and track from the change of position between fixes."},
    {"gpsd_geoid_model", 1461,
     "the cycle has no GGA geoid separation (the receiver leaves the field empty, or the cycle's "
     "GGA has not arrived): gpsd fills geoidSep from its own geoid model."},
    {"orientation_normalised", 4,
     "SkyTraq sends the GST error-ellipse orientation as a negative angle; we bring it into "
     "[0, 360), gpsd prints it as sent. Same axis."},
    // Lines.
    {"gpsd_lexer_unknown_talker", 51,
     "gpsd 3.22's packet lexer accepts only the talker ids it knows; $IM... (gpsdf.log) is not "
     "among them, so gpsd drops those GSA sentences and we decode them."},
    {"missing_crlf_kept", 2,
     "a sentence followed directly by the next '$' without CR LF (gp-320fw cold boot): its "
     "checksum is intact, so our framer keeps it; gpsd's lexer drops it."},
    {"mtk_placeholder_8960", 15,
     "MTK receivers without a fix send latitude 8960.0000 (89 degrees 60 minutes): minutes >= 60 "
     "is malformed and we reject the sentence; gpsd reads it as 90N (and reports no fix)."},
    {"short_sentence", 2,
     "fewer fields than NMEA defines for the type (a truncated GSA with a valid checksum, a VTG "
     "that lost its '*'): gpsd accepts and ignores the missing fields, we reject the sentence."},
    {"comment_text", 1,
     "text in a log comment that starts with '$' and has no checksum (\"$GPGSV for GNSS sats\"): "
     "gpsd echoes it as a checksum-less sentence, we reject it as not a sentence."},
    {"ashtech_binary", 16,
     "Ashtech binary packets ($PASHR,MCA / PBN with binary payload) that gpsd decodes; our framer "
     "skips them as binary (non-printable bytes)."},
};

struct Tally {
  int logs = 0;
  int reports = 0;          // TPV, SKY and GST reports
  int values_agreed = 0;    // report values equal to ours within the printed precision
  FramerCounters framed;    // summed over the logs
  std::map<std::string, int> exceptions;
  std::vector<std::string> mismatches;  // unexplained: must stay empty
};

// One quantity as we last decoded it, and the time of day of the cycle it was decoded in.
struct Value {
  double v = 0;
  double cycle_tod_s = -1;
  bool from_void_rmc = false;  // set by an RMC with status V
};

// Our running view of the receiver, updated by every sentence in gpsd's order.
class Receiver {
 public:
  std::map<std::string, Value> tpv, sky, gst;
  double cycle_tod_s = -2;  // time of day of the cycle being reported (GGA, RMC, GLL)
  // Keys that gpsd has meanwhile taken from a sentence we do not decode, and its type.
  std::map<std::string, std::string> undecoded;

  void decoded(const Sentence& s, std::optional<double> utc) {
    if (const auto* g = std::get_if<Gga>(&s.payload)) {
      if (g->time_of_day_s) cycle_tod_s = *g->time_of_day_s;
      set(tpv, "time", utc);
      set(tpv, "lat", g->lat_deg);
      set(tpv, "lon", g->lon_deg);
      set(tpv, "altMSL", g->alt_msl_m);
      set(tpv, "geoidSep", g->geoid_sep_m);
      set(sky, "hdop", g->hdop);
    } else if (const auto* r = std::get_if<Rmc>(&s.payload)) {
      if (r->time_of_day_s) cycle_tod_s = *r->time_of_day_s;
      set(tpv, "time", utc);
      if (utc && r->valid == false) tpv["time"].from_void_rmc = true;
      set(tpv, "lat", r->lat_deg);
      set(tpv, "lon", r->lon_deg);
      set(tpv, "speed", r->speed_mps);
      set(tpv, "track", r->track_deg);
    } else if (const auto* v = std::get_if<Vtg>(&s.payload)) {
      set(tpv, "speed", v->speed_mps);
      set(tpv, "track", v->track_deg);
    } else if (const auto* a = std::get_if<Gsa>(&s.payload)) {
      set(sky, "pdop", a->pdop);
      set(sky, "hdop", a->hdop);
      set(sky, "vdop", a->vdop);
    } else if (const auto* t = std::get_if<Gst>(&s.payload)) {
      set(gst, "time", utc);
      set(gst, "rms", t->rms_m);
      set(gst, "major", t->sigma_major_m);
      set(gst, "minor", t->sigma_minor_m);
      set(gst, "orient", t->orientation_deg);
      set(gst, "lat", t->sigma_lat_m);
      set(gst, "lon", t->sigma_lon_m);
      set(gst, "alt", t->sigma_alt_m);
    } else if (std::holds_alternative<Zda>(s.payload)) {
      set(tpv, "time", utc);
    }
  }

  // A sentence gpsd decodes and we do not (we only read its time field, to follow gpsd's cycle).
  void undecoded_sentence(const std::string& line) {
    const auto fields = split(line);
    if (fields.empty() || fields[0].size() < 4) return;
    const std::string type = fields[0][1] == 'P' ? fields[0].substr(1) : fields[0].substr(3);
    std::vector<std::string> keys;
    std::size_t time_field = 0;
    if (type == "GLL") {  // gpsd uses its time always, its position only when valid ('A')
      keys = {"time"};
      if (fields.size() > 6 && fields[6] == "A") keys = {"time", "lat", "lon"};
      time_field = 5;
    } else if (type == "PGRMZ") {
      keys = {"altMSL"};
    }
    for (const auto& k : keys) undecoded[k] = type;
    if (time_field != 0 && fields.size() > time_field && fields[time_field].size() >= 6) {
      const std::string& t = fields[time_field];
      cycle_tod_s = std::stoi(t.substr(0, 2)) * 3600.0 + std::stoi(t.substr(2, 2)) * 60.0 +
                    std::stod(t.substr(4));
    }
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line.substr(0, line.find('*')));
    while (std::getline(in, field, ',')) out.push_back(field);
    return out;
  }
  void set(std::map<std::string, Value>& m, const std::string& key, std::optional<double> v) {
    if (!v) return;
    m[key] = Value{*v, cycle_tod_s};
    undecoded.erase(key);
  }
};

double parse_iso(const std::string& iso) {  // "2027-08-08T19:32:21.000Z"
  const Date d{std::stoi(iso.substr(0, 4)), std::stoi(iso.substr(5, 2)), std::stoi(iso.substr(8, 2))};
  const double tod = std::stoi(iso.substr(11, 2)) * 3600.0 + std::stoi(iso.substr(14, 2)) * 60.0 +
                     std::stod(iso.substr(17, iso.size() - 18));
  return unix_time_s(d, tod);
}

constexpr double kRollover_s = 1024 * 7 * 86400.0;
constexpr double k2017_s = 1483228800.0;  // 2017-01-01T00:00:00Z, leap second 18

// Why gpsd's value differs from ours, or nullopt if nothing explains it.
std::optional<std::string> explain(const std::string& cls, const std::string& key, double theirs,
                                   const std::map<std::string, Value>& ours,
                                   const Receiver& rx) {
  const auto it = ours.find(key);
  if (key == "time" && it != ours.end() && it->second.v < k2017_s &&
      std::abs(theirs - it->second.v - kRollover_s) < 0.001) {
    return "gpsd_week_rollover";
  }
  if (cls == "TPV" && key == "time" && it != ours.end() && it->second.from_void_rmc) {
    return "gpsd_ignores_void_rmc_time";
  }
  if (cls == "TPV" && rx.undecoded.contains(key)) return "from_" + rx.undecoded.at(key);
  const bool stale = it == ours.end() || it->second.cycle_tod_s != rx.cycle_tod_s;
  if (cls == "TPV" && (key == "speed" || key == "track") && stale) return "gpsd_derived_velocity";
  if (cls == "TPV" && key == "geoidSep" && stale) return "gpsd_geoid_model";
  if (cls == "GST" && key == "orient" && it != ours.end() &&
      std::abs(std::remainder(theirs - it->second.v, 360.0)) < 1e-9) {
    return "orientation_normalised";
  }
  return std::nullopt;
}

void compare(const std::string& where, const Report& report, const std::map<std::string, Value>& ours,
             const Receiver& rx, std::initializer_list<const char*> keys, Tally& tally) {
  for (const std::string key : keys) {
    if (!report.has(key)) continue;  // gpsd has no value this cycle: nothing to compare
    const bool is_time = key == "time";
    const double theirs = is_time ? parse_iso(report.text(key)) : *report.number(key);
    const double tol = is_time ? 0.0005 + 1e-6 : report.half_ulp(key) * (1 + 1e-9) + 1e-12 * std::abs(theirs);
    const auto it = ours.find(key);
    if (it != ours.end() && std::abs(it->second.v - theirs) <= tol) {
      ++tally.values_agreed;
      continue;
    }
    if (const auto why = explain(report.cls, key, theirs, ours, rx)) {
      ++tally.exceptions[*why];
      continue;
    }
    std::ostringstream msg;
    msg.precision(12);
    msg << where << " " << report.cls << "." << key << ": gpsd " << report.value.at(key) << ", we ";
    if (it == ours.end()) {
      msg << "have none";
    } else {
      msg << it->second.v << (is_time ? " (" + iso8601(it->second.v) + ")" : "");
    }
    tally.mismatches.push_back(msg.str());
  }
}

bool printable(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

// A line gpsd echoed and we did not decode: why, or nullopt.
std::optional<std::string> explain_rejected(const FramedLine& mine) {
  const std::string& msg = mine.result.message;
  if (msg.find("has minutes >= 60") != std::string::npos && mine.text.find(",8960.") != std::string::npos) {
    return "mtk_placeholder_8960";
  }
  if (msg.find("fields after the address, expected") != std::string::npos) return "short_sentence";
  if (!mine.result.checksum_present && msg.rfind("address", 0) == 0) return "comment_text";
  return std::nullopt;
}

// A line we decoded and gpsd did not echo: why, or nullopt.
std::optional<std::string> explain_unechoed(const FramedLine& mine, const std::string& log) {
  if (mine.result.sentence->talker == "IM") return "gpsd_lexer_unknown_talker";
  if (log.find(mine.text + "$") != std::string::npos) return "missing_crlf_kept";
  return std::nullopt;
}

void replay(const std::string& name, Tally& tally) {
  const std::string log = slurp(kCorpus / name);
  const Framed framed = frame(log);
  const std::vector<FramedLine>& ours = framed.lines;
  const FramerCounters& counters = framed.counters;
  const auto chk = lines_of(slurp(kCorpus / (name + ".chk")));
  std::size_t next = 0;  // first of our lines not yet matched with gpsd's echo
  DateTracker clock;
  Receiver rx;
  for (std::size_t n = 0; n < chk.size(); ++n) {
    const std::string& line = chk[n];
    const std::string where = name + ".chk:" + std::to_string(n + 1);
    if (line.empty()) continue;
    if (line[0] == '$' || line[0] == '!') {
      std::size_t j = next;
      const std::size_t end = std::min(ours.size(), next + 400);
      while (j < end && ours[j].text != line) ++j;
      if (j == end) {
        if (!printable(line)) {
          ++tally.exceptions["ashtech_binary"];
        } else {
          tally.mismatches.push_back(where + ": gpsd echoed a line we did not frame: " + line);
        }
        continue;
      }
      for (std::size_t k = next; k < j; ++k) {
        if (!ours[k].result.ok()) continue;  // both rejected it
        if (const auto why = explain_unechoed(ours[k], log)) {
          ++tally.exceptions[*why];
        } else {
          tally.mismatches.push_back(name + ": we decoded a line gpsd did not echo: " + ours[k].text);
        }
      }
      const FramedLine& mine = ours[j];
      next = j + 1;
      if (mine.result.ok()) {
        rx.decoded(*mine.result.sentence, clock.update(*mine.result.sentence));
      } else if (mine.result.status == Status::unsupported) {
        rx.undecoded_sentence(line);
      } else if (const auto why = explain_rejected(mine)) {
        ++tally.exceptions[*why];
      } else {
        tally.mismatches.push_back(where + ": gpsd accepted a line we reject (" +
                                   mine.result.message + "): " + line);
      }
      continue;
    }
    const auto report = testing::parse_report(line);
    if (!report) continue;  // the rest of a binary packet gpsd echoed (ac12_binary)
    if (report->cls == "TPV") {
      compare(where, *report, rx.tpv, rx, {"time", "lat", "lon", "altMSL", "geoidSep", "speed", "track"},
              tally);
    } else if (report->cls == "SKY") {
      compare(where, *report, rx.sky, rx, {"hdop", "vdop", "pdop"}, tally);
    } else if (report->cls == "GST") {
      compare(where, *report, rx.gst, rx, {"time", "rms", "major", "minor", "orient", "lat", "lon", "alt"},
              tally);
    } else {
      continue;  // ATT (heading) and others: nothing we decode
    }
    ++tally.reports;
  }
  for (std::size_t k = next; k < ours.size(); ++k) {
    if (ours[k].result.ok()) {
      tally.mismatches.push_back(name + ": we decoded a line after gpsd's last echo: " + ours[k].text);
    }
  }
  tally.framed.sentences += counters.sentences;
  tally.framed.unsupported += counters.unsupported;
  tally.framed.bad_checksum += counters.bad_checksum;
  tally.framed.syntax_errors += counters.syntax_errors;
  tally.framed.overlong += counters.overlong;
  tally.framed.garbage_bytes += counters.garbage_bytes;
  ++tally.logs;
}

std::vector<std::string> corpus_logs() {
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(kCorpus)) {
    if (e.path().extension() == ".log") logs.push_back(e.path().filename().string());
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

TEST(GoldenLogs, TheCorpusIsComplete) {
  const auto logs = corpus_logs();
  EXPECT_EQ(logs.size(), 47u) << "the corpus in " << kCorpus << " changed";
  for (const auto& log : logs) EXPECT_TRUE(fs::exists(kCorpus / (log + ".chk"))) << log;
  EXPECT_TRUE(fs::exists(kCorpus / "COPYING"));
  EXPECT_TRUE(fs::exists(kCorpus / "README.txt"));
}

TEST(GoldenLogs, EveryReportAgreesWithGpsdOrIsANamedException) {
  Tally tally;
  for (const auto& log : corpus_logs()) replay(log, tally);
  const bool verbose = std::getenv("PLANS_GOLDEN_VERBOSE") != nullptr;

  EXPECT_EQ(tally.logs, 47);
  EXPECT_EQ(tally.reports, 4504);        // every TPV, SKY and GST report in the .chk files
  EXPECT_EQ(tally.values_agreed, 20655);     // values equal within the printed precision
  for (const auto& e : kExceptions) {
    EXPECT_EQ(tally.exceptions[e.name], e.expected) << e.name << ": " << e.why;
  }
  for (const auto& [name, count] : tally.exceptions) {
    EXPECT_TRUE(std::any_of(std::begin(kExceptions), std::end(kExceptions),
                            [&](const Exception& e) { return name == e.name; }))
        << "unlisted exception " << name;
  }
  EXPECT_TRUE(tally.mismatches.empty()) << tally.mismatches.size() << " unexplained differences, "
                                        << "the first: " << (tally.mismatches.empty() ? "" : tally.mismatches[0]);
  if (verbose) {
    for (const auto& [name, count] : tally.exceptions) std::cout << name << " " << count << "\n";
  }
  if (verbose || !tally.mismatches.empty()) {
    for (const auto& m : tally.mismatches) std::cout << m << "\n";
  }
  // What the framer made of the corpus (comments, binary data and corrupted lines included).
  EXPECT_EQ(tally.framed.sentences, 4614u);
  EXPECT_EQ(tally.framed.unsupported, 8660u);
  EXPECT_EQ(tally.framed.bad_checksum, 101u);
  EXPECT_EQ(tally.framed.syntax_errors, 31u);
  EXPECT_EQ(tally.framed.overlong, 0u);
  EXPECT_EQ(tally.framed.garbage_bytes, 15514u);
}

}  // namespace
}  // namespace plans::nmea
