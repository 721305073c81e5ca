// Issue 12, item 1: the simulator's truth enters only through sim/ground_truth.h, and only the
// judge, the experiments' scoring, the simulated operator and the labelled truth overlay may
// include it. The test reads every backend source's #include lines and fails naming the file
// and line of any other includer. Files that still decide with the truth are listed below with
// what replaces it; an entry whose file no longer includes the door fails as stale, so the
// list can only shrink.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace tandem {
namespace {

namespace fs = std::filesystem;

constexpr char kDoor[] = "#include \"sim/ground_truth.h\"";

// Modules whose every file may read the truth: sim (the simulator itself, its pile settling and
// judge) and experiment (the protocols' scoring and simulated operators).
const std::set<std::string>& AllowedModules() {
  static const std::set<std::string> modules = {"sim", "experiment"};
  return modules;
}

// Files that read the truth today although they decide. Picks and drives of a perceived object
// (PickRequest::perceived_object, the page's and the experiment's) no longer do; what is left
// is the legacy pick by object name (tests, `tandem pick --object`) and the compliant actions,
// each to move onto the world model.
const std::map<std::string, std::string>& KnownTruthReaders() {
  static const std::map<std::string, std::string> files = {
      {"task/compliant_grasp.cc",
       "compliant actions plan on the true scene; the drop check (judge)"},
      {"task/compliant_push.cc",
       "compliant actions plan on the true scene; the moved check (judge)"},
      {"task/compliant_runner.cc", "compliant actions plan on the true scene; the acted-on object"},
      {"task/pick_execution.cc",
       "named-object picks plan on the truth; where the object is (judge)"},
      {"task/pick_runner.cc",
       "named-object picks believe the true pose (perceived_object does not)"},
      {"task/pick_stages.cc", "named-object picks' lift check and place aim; the judge"},
      {"task/robot_executor.cc", "the world state the page draws (the simulated world's view)"},
  };
  return files;
}

TEST(TruthDoor, OnlyTheJudgeTheExperimentsAndKnownReadersIncludeTheTruth) {
  const fs::path backend = fs::path(TANDEM_SOURCE_DIR) / "backend";
  std::set<std::string> seen;
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(backend)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".cc" && ext != ".h")) continue;
    ++files;
    const std::string rel = fs::relative(e.path(), backend).generic_string();
    const std::string module = rel.substr(0, rel.find('/'));
    std::ifstream in(e.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.rfind(kDoor, 0) != 0) continue;
      seen.insert(rel);
      if (AllowedModules().contains(module) || KnownTruthReaders().contains(rel)) continue;
      ADD_FAILURE() << "backend/" << rel << ":" << n << ": " << line
                    << "\n  rule: only the judge (sim), the experiments' scoring and simulated "
                       "operator (experiment) and the page's labelled truth overlay read the "
                       "simulator's truth (ARCHITECTURE.md; issue 12): decide from the robot's "
                       "sensors and the world model instead";
    }
  }
  EXPECT_GT(files, 100) << "the sources were not found under " << backend;
  for (const auto& [file, why] : KnownTruthReaders()) {
    if (!seen.contains(file)) {
      ADD_FAILURE() << "backend/" << file << " is listed as a known truth reader (" << why
                    << ") but no longer includes sim/ground_truth.h: remove it from the list";
    }
  }
}

}  // namespace
}  // namespace tandem
