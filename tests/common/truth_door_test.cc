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

// Files that read the truth today although they decide: each goes when planning and
// execution use the perceived world model (issue 12, item 3).
const std::map<std::string, std::string>& KnownTruthReaders() {
  static const std::map<std::string, std::string> files = {
      {"task/base_motion.cc", "base placement aims at the true object pose"},
      {"task/compliant_grasp.cc", "the drop check and the object held (judge, to split out)"},
      {"task/compliant_push.cc", "the push's moved check (judge, to split out)"},
      {"task/compliant_runner.cc", "the acted-on object (judge, to split out)"},
      {"task/pick_execution.cc", "the checker's object poses: planning against the truth"},
      {"task/pick_runner.cc", "the lift check's start pose (judge, to split out)"},
      {"task/pick_stages.cc", "grasp targets and the place from the true pose"},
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
