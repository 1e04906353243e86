// plans-sim accuracy: the report's table beside PLANS today, and the figures, into docs/.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "sim/accuracy_report.hpp"
#include "sim/cli/commands.hpp"
#include "sim/cli/common.hpp"
#include "tools/cli/args.hpp"

namespace plans::sim::cli {

using plans::cli::Options;

const char* const accuracy_help = R"(usage: plans-sim accuracy [--out-dir DIR] [--runs N] [--hours H] [--seed S] [--threads T]

Runs every scenario (the report's four and today's) as 'plans-sim montecarlo' does, then writes
  DIR/accuracy/<scenario>-position.svg and -heading.svg   RMS error over the runs against time,
                                                          with the filter's 95 % bound
  DIR/accuracy.md   its generated section (between the plans-sim markers) replaced by the table of
                    PLANS today against the report's §7 table; the rest of the file is kept
and prints the table. Defaults: --out-dir docs, --runs 20, --hours 24, --seed 1 (the report's 20 × 24 h).
Exit status 0 also when a figure misses its bar (marked ✗ in the table); 1 when a file cannot be written.
)";

namespace {
std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) return {};
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write '" + p.string() + "': " + std::strerror(errno));
  f << text;
  if (!f) throw std::runtime_error("cannot write '" + p.string() + "': write failed");
}
}  // namespace

int run_accuracy(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"out-dir", "runs", "hours", "seed", "threads"}, {});
  opt.max_positional(0);
  const std::filesystem::path dir = opt.value("out-dir").value_or("docs");
  MonteCarloOptions mc;
  mc.runs = static_cast<int>(integer_option(opt, "runs", 1, 1000, 20));
  mc.hours = opt.has("hours") ? opt.number("hours", 0.1, 240) : 24.0;
  mc.seed = static_cast<std::uint64_t>(integer_option(opt, "seed", 0, 9007199254740992.0, 1));
  mc.threads = static_cast<int>(integer_option(opt, "threads", 1, 64, 0));
  std::error_code ec;
  std::filesystem::create_directories(dir / "accuracy", ec);
  if (ec) throw std::runtime_error("cannot create '" + (dir / "accuracy").string() + "': " + ec.message());

  std::vector<ScenarioResult> results;
  for (const auto& s : all_scenarios()) {
    if (s.calibration) continue;  // a quarter-hour calibration session, not a day's navigation
    const auto env = Environment::load(s);
    results.push_back({s, mc, monte_carlo(s, sensor_model(s), env, mc)});
    print_summary_table(out, s, mc, results.back().result);
    out << "\n";
    write_file(dir / "accuracy" / (s.name + "-position.svg"), position_svg(results.back()));
    write_file(dir / "accuracy" / (s.name + "-heading.svg"), heading_svg(results.back()));
  }
  std::string command = "plans-sim accuracy";
  for (const auto& a : args) command += " " + a;
  const auto md = dir / "accuracy.md";
  write_file(md, replace_section(read_file(md), accuracy_section(results, "accuracy", command)));
  out << "wrote " << md.string() << " and " << (dir / "accuracy").string() << "/*.svg\n";
  return 0;
}

}  // namespace plans::sim::cli
