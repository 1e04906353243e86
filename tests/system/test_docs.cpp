// The integrator's documents are the repository's own (issue 12, items 5 and 7): no document cites
// a file outside the tree, every repository path a document names exists, the CAN guide covers every
// frame of bridges/plans.dbc with its rate, the CSV formats are the programs' own, and the install
// table of docs/operations.md is what `cmake --install` puts where.
// GCC 12 warns falsely inside std::regex's std::function under -fsanitize (-Wmaybe-uninitialized in
// bits/std_function.h, GCC bug 105562), which -Werror would make an error in the sanitizer build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <regex>

#include "daemon/core/filter_core.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;

fs::path source_dir() { return fs::path(PLANS_SOURCE_DATA_DIR).parent_path(); }

// The project's documents: the top-level ones, docs/, and each module's README.
std::vector<fs::path> documents() {
  std::vector<fs::path> out;
  const fs::path top = source_dir();
  for (const auto& e : fs::recursive_directory_iterator(top)) {
    const auto rel = fs::relative(e.path(), top).string();
    if (rel.starts_with("build") || rel.starts_with(".git") || rel.starts_with("tests/data")) continue;
    if (e.is_regular_file() && e.path().extension() == ".md") out.push_back(e.path());
  }
  return out;
}

TEST(Docs, NoDocumentCitesAFileOutsideTheRepository) {
  const auto docs = documents();
  ASSERT_GT(docs.size(), 5u);
  for (const auto& d : docs) {
    const std::string text = read_text(d);
    for (const char* outside : {"../shared", "/work/shared", "INTERFACES.md", "shared/design"}) {
      EXPECT_EQ(text.find(outside), std::string::npos) << d << " cites " << outside;
    }
  }
}

TEST(Docs, EveryRepositoryPathADocumentNamesExists) {
  // `api/README.md`, `bridges/plans.dbc`, `docs/interfaces.md`, ... in backquotes.
  const std::regex path(R"(`((?:api|bridges|bus|daemon|data|docs|etc|filter|geodata|packaging|scripts|sim|storage|tests|tools|bench)/[A-Za-z0-9_./-]*[A-Za-z0-9_])`)");
  int checked = 0;
  for (const auto& d : documents()) {
    const std::string text = read_text(d);
    for (auto m = std::sregex_iterator(text.begin(), text.end(), path); m != std::sregex_iterator(); ++m) {
      const std::string named = (*m)[1];
      // Wildcards, and the install table's paths relative to an install prefix.
      if (named.find('*') != std::string::npos || named.starts_with("etc/plans/")) continue;
      ++checked;
      EXPECT_TRUE(fs::exists(source_dir() / named)) << d << " names " << named << ", which does not exist";
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Docs, TheCanGuideCoversEveryFrameOfTheDbcWithItsIdAndRate) {
  const std::string guide = read_text(source_dir() / "docs/interfaces.md");
  const std::string dbc = read_text(source_dir() / "bridges/plans.dbc");
  const std::regex frame(R"(BO_ (\d+) (\w+):)");
  int frames = 0;
  for (auto m = std::sregex_iterator(dbc.begin(), dbc.end(), frame); m != std::sregex_iterator(); ++m) {
    ++frames;
    char id[16];
    std::snprintf(id, sizeof id, "0x%X", static_cast<unsigned>(std::stoul((*m)[1])));
    const std::string name = (*m)[2];
    // Its table row: the default ID, the name, and a rate to send it at.
    const std::regex row("\\| base\\+\\d \\(" + std::string(id) + "\\) \\| " + name + " \\|[^\\n]*\\| [^|\\n]*Hz[^|\\n]* \\|");
    EXPECT_TRUE(std::regex_search(guide, row)) << name << " (" << id << ") has no row with a send rate";
  }
  EXPECT_EQ(frames, 6);
  for (const char* topic : {"ip link set can0 type can bitrate", "base_id", "bridges/plans.dbc", "MAG3", "ATTITUDE",
                            "sensor time", "dialout"}) {
    EXPECT_NE(guide.find(topic), std::string::npos) << "docs/interfaces.md says nothing of " << topic;
  }
}

TEST(Docs, TheCsvFormatsDocumentedAreThePrograms) {
  const std::string guide = read_text(source_dir() / "docs/interfaces.md");
  EXPECT_NE(guide.find(daemon::track_csv_header()), std::string::npos);
  const std::string fixes_header =
      "time,source,lat_deg,lon_deg,sigma_m,innovation_north_m,innovation_east_m,test_ratio,accepted,reason";
  EXPECT_NE(guide.find(fixes_header), std::string::npos);
  EXPECT_NE(guide.find("`time,kind,detail`"), std::string::npos);
}

// Item 7: `cmake --install` into a fresh prefix puts the files docs/operations.md's table lists
// there, all under the prefix, and the installed programs find their data and configuration.
TEST(Docs, TheInstallTableIsWhatCmakeInstallDoes) {
  const auto prefix = temp_dir("install");
  const auto r = run({"cmake", "--install", PLANS_BINARY_DIR, "--prefix", prefix.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string ops = read_text(source_dir() / "docs/operations.md");
  const auto section = ops.find("## Installing");
  ASSERT_NE(section, std::string::npos);
  const std::regex row(R"(\n\| `((?:s?bin|etc|share)/[^`]+)` \|)");
  int rows = 0;
  for (auto m = std::sregex_iterator(ops.begin() + static_cast<std::ptrdiff_t>(section), ops.end(), row);
       m != std::sregex_iterator(); ++m) {
    ++rows;
    EXPECT_TRUE(fs::exists(prefix / std::string((*m)[1]))) << (*m)[1] << " is not installed under the prefix";
  }
  EXPECT_GE(rows, 7);
  // Nothing outside the prefix: every line of the manifest is under it.
  const std::string manifest = read_text(fs::path(PLANS_BINARY_DIR) / "install_manifest.txt");
  std::istringstream lines(manifest);
  for (std::string l; std::getline(lines, l);) EXPECT_EQ(l.rfind(prefix.string(), 0), 0u) << l;
  // The installed programs run from there: the data beside them, the configuration it installed.
  const auto check = run({(prefix / "sbin/plansd").string(), "--check-config", (prefix / "etc/plans/plansd.toml").string()});
  EXPECT_EQ(check.status, 0) << check.output;
  const auto geomag = run({"env", "-u", "PLANS_DATA_DIR", (prefix / "bin/plansctl").string(), "geomag", "--lat", "75", "--lon", "-99", "--json"});
  EXPECT_EQ(geomag.status, 0) << geomag.output;
  fs::remove_all(prefix);
}

}  // namespace
}  // namespace plans::system_test
