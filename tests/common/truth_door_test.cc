// Issue 12, item 1: the simulator's truth enters only through sim/ground_truth.h, and only the
// judge (sim/outcome_judge.h), the experiments' scoring, oracle and simulated operator
// (experiment) may include it. The test reads every backend source's #include lines and fails
// naming the file and line of any other includer. Task code senses and acts through the robot
// interface (scene/robot_interface.h) and asks the judge only to score its outcomes.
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

// The sensor simulation's feed (sim/sensor_scene.h): the simulator renders its physics state
// as the robot's camera, so the code that hands that state to the renderer includes it; nothing
// else outside sim may.
constexpr char kSensorFeed[] = "#include \"sim/sensor_scene.h\"";
const std::map<std::string, std::string>& SensorFeedIncluders() {
  static const std::map<std::string, std::string> files = {
      {"task/robot_executor.cc", "publishes the physics state to the simulated camera's renderer"},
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
      if (line.rfind(kSensorFeed, 0) == 0 && !AllowedModules().contains(module) &&
          !SensorFeedIncluders().contains(rel)) {
        ADD_FAILURE() << "backend/" << rel << ":" << n << ": " << line
                      << "\n  rule: only the robot executor hands the physics state to the "
                         "simulated camera (sim/sensor_scene.h); decide from the world model";
      }
      if (line.rfind(kDoor, 0) != 0) continue;
      seen.insert(rel);
      if (AllowedModules().contains(module)) continue;
      ADD_FAILURE() << "backend/" << rel << ":" << n << ": " << line
                    << "\n  rule: only the judge (sim), the experiments' scoring and simulated "
                       "operator (experiment) and the page's labelled truth overlay read the "
                       "simulator's truth (ARCHITECTURE.md; issue 12): decide from the robot's "
                       "sensors and the world model instead";
    }
  }
  EXPECT_GT(files, 100) << "the sources were not found under " << backend;
  // The door is used: the judge and the experiments read it.
  EXPECT_TRUE(seen.contains("sim/outcome_judge.cc"));
  EXPECT_TRUE(seen.contains("experiment/oracle_world.cc"));
}

}  // namespace
}  // namespace tandem
