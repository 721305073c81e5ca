// The module rules of ARCHITECTURE.md ("Dependencies point down"), checked on the sources:
// every `#include "<module>/..."` of every file under backend/<module>/, and every tandem::
// target each module's CMakeLists.txt links, must be one the table below allows. Also: no
// module includes another module's internal_* header, only app includes "server/..." and
// <nlohmann/json.hpp> (known exceptions listed, issue 11), only server includes <httplib.h>.
// A failure names the file, the line and the rule.
//
// The table is today's target_link_libraries of each module, narrowed where ARCHITECTURE.md
// says so: perception reaches common and scene only (never render, sensor, grasp, server);
// grasp consumes perception's fits; planning never sim (its validity check is injected);
// task never server or store; only app knows HTTP and JSON. A new module needs a row here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace tandem {
namespace {

namespace fs = std::filesystem;

struct Rule {
  std::set<std::string> may_include;  // other modules; a module always includes itself
  std::string why;                    // quoted in the failure
};

const std::map<std::string, Rule>& Rules() {
  static const std::map<std::string, Rule> rules = {
      {"common", {{}, "common depends on nothing"}},
      {"scene", {{"common"}, "scene depends on common only"}},
      {"render", {{"common", "scene"}, "render depends on common and scene"}},
      {"sensor", {{"common", "scene", "render"}, "sensor depends on common, scene and render"}},
      {"perception",
       {{"common", "scene"}, "perception never reaches render, sensor, grasp or server"}},
      {"grasp",
       {{"common", "scene", "perception"},
        "grasp depends on common, scene and perception (it consumes perception's fits)"}},
      {"planning",
       {{"common", "scene"}, "planning does not depend on sim (it takes a validity function)"}},
      {"sim", {{"common", "scene"}, "sim depends on common and scene"}},
      {"store", {{"common"}, "store depends on common only"}},
      {"voice", {{"common"}, "voice depends on common only: its seams are plain strings"}},
      // tandem_server links no module of ours (domain-free); common would need a link first.
      {"server", {{}, "server is domain-free: it includes no other module"}},
      // Modules of ARCHITECTURE.md not written yet.
      {"task",
       {{"common", "scene", "render", "sensor", "perception", "grasp", "planning", "sim", "ros"},
        "task never reaches server or store"}},
      {"experiment",
       {{"common", "scene", "render", "sensor", "perception", "grasp", "planning", "sim", "task",
         "store", "ros"},
        "only app knows HTTP: experiment never reaches server"}},
      {"ros",
       {{"common", "scene", "render", "sensor"},
        "ros is a robot interface and sensor source (common, scene, render, sensor)"}},
      {"app",
       {{"common", "scene", "render", "sensor", "perception", "grasp", "planning", "sim", "task",
         "experiment", "ros", "store", "server", "voice"},
        "app may include anything"}},
  };
  return rules;
}

// Files outside app that include <nlohmann/json.hpp> today. Known exceptions: issue 11
// (items 1 and 3) moves JSON out of them to app; until then each is listed, and no other
// file may join them. An entry whose file no longer includes JSON fails as stale.
const std::map<std::string, std::string>& JsonExceptions() {
  static const std::map<std::string, std::string> files = {
      {"scene/internal_json_field.h", "scene files (issue 11)"},
      {"sensor/internal_json.h", "snapshot.json and intrinsics files (issue 11)"},
      {"grasp/grasp_cache.cc", "the grasp cache's files (issue 11)"},
      {"server/event_hub.h", "SSE event bodies (issue 11)"},
      {"server/http_types.h", "Request::JsonBody, Response::Json (issue 11)"},
      {"server/json_error.h", "the JSON error body (issue 11)"},
      {"server/request_fields.h", "field checks on JSON bodies (issue 11)"},
  };
  return files;
}

struct Include {
  int line = 0;
  bool quoted = false;  // "..." rather than <...>
  std::string path;
};

struct Source {
  std::string module;
  std::string rel;  // relative to backend/, e.g. "perception/facets.cc"
  std::vector<Include> includes;
};

fs::path Backend() { return fs::path(TANDEM_SOURCE_DIR) / "backend"; }

bool IsSource(const fs::path& p) {
  static const std::set<std::string> kExt = {".h", ".hpp", ".cc", ".cpp", ".inc", ".ipp"};
  return kExt.contains(p.extension().string());
}

std::vector<Include> ReadIncludes(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^">]+)[">])");
  std::ifstream in(file);
  std::vector<Include> out;
  std::string line;
  std::smatch m;
  for (int n = 1; std::getline(in, line); ++n)
    if (std::regex_search(line, m, kInclude)) out.push_back({n, m[1] == "\"", m[2].str()});
  return out;
}

std::vector<std::string> ModuleDirs() {
  std::vector<std::string> dirs;
  for (const auto& e : fs::directory_iterator(Backend()))
    if (e.is_directory()) dirs.push_back(e.path().filename().string());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<Source> Sources() {
  std::vector<Source> out;
  for (const std::string& module : ModuleDirs()) {
    for (const auto& e : fs::recursive_directory_iterator(Backend() / module)) {
      if (!e.is_regular_file() || !IsSource(e.path())) continue;
      out.push_back(
          {module, fs::relative(e.path(), Backend()).generic_string(), ReadIncludes(e.path())});
    }
  }
  std::sort(out.begin(), out.end(), [](const Source& a, const Source& b) { return a.rel < b.rel; });
  return out;
}

std::string Join(const std::set<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "no other module" : s;
}

std::string Where(const Source& s, const Include& inc) {
  return "backend/" + s.rel + ":" + std::to_string(inc.line) + ": #include " +
         (inc.quoted ? "\"" + inc.path + "\"" : "<" + inc.path + ">");
}

TEST(DependencyRules, EveryModuleHasARule) {
  for (const std::string& module : ModuleDirs())
    if (!Rules().contains(module))
      ADD_FAILURE() << "backend/" << module
                    << "/ has no row in tests/common/dependency_rules_test.cc "
                    << "(add its allowed dependencies there and in ARCHITECTURE.md's module table)";
}

TEST(DependencyRules, ModulesIncludeOnlyAllowedModules) {
  const std::vector<Source> sources = Sources();
  ASSERT_GT(sources.size(), 100u) << "backend/ sources not found under " << Backend();
  for (const Source& s : sources) {
    const auto rule = Rules().find(s.module);
    if (rule == Rules().end()) continue;  // EveryModuleHasARule reports it
    for (const Include& inc : s.includes) {
      if (!inc.quoted) continue;
      const size_t slash = inc.path.find('/');
      if (slash == std::string::npos) continue;
      const std::string target = inc.path.substr(0, slash);
      if (!Rules().contains(target) && !fs::is_directory(Backend() / target)) continue;
      if (target == s.module) continue;
      if (!rule->second.may_include.contains(target))
        ADD_FAILURE() << Where(s, inc) << "\n  rule: " << s.module << " may include "
                      << Join(rule->second.may_include) << ", not " << target << " ("
                      << rule->second.why << "; ARCHITECTURE.md, \"Dependencies point down\")";
      const std::string file = fs::path(inc.path).filename().string();
      if (file.starts_with("internal_"))
        ADD_FAILURE() << Where(s, inc)
                      << "\n  rule: internal_* headers are private to their module (" << target
                      << "); use its public header (STYLE.md)";
    }
  }
}

TEST(DependencyRules, OnlyAppIncludesJsonServerAndHttplib) {
  std::set<std::string> json_seen;
  for (const Source& s : Sources()) {
    for (const Include& inc : s.includes) {
      if (inc.path.starts_with("nlohmann/") && s.module != "app") {
        json_seen.insert(s.rel);
        if (!JsonExceptions().contains(s.rel))
          ADD_FAILURE()
              << Where(s, inc)
              << "\n  rule: only app includes <nlohmann/json.hpp> (ARCHITECTURE.md: only app "
                 "knows HTTP and JSON); return plain values and let app write the JSON";
      }
      if (inc.quoted && inc.path.starts_with("server/") && s.module != "app" &&
          s.module != "server") {
        ADD_FAILURE() << Where(s, inc)
                      << "\n  rule: only app includes server/ (ARCHITECTURE.md: only app "
                         "knows HTTP)";
      }
      if (inc.path == "httplib.h" && s.module != "server") {
        ADD_FAILURE() << Where(s, inc)
                      << "\n  rule: only server includes <httplib.h> (STYLE.md: the library "
                         "hidden behind our own types)";
      }
    }
  }
  for (const auto& [file, why] : JsonExceptions())
    if (!json_seen.contains(file))
      ADD_FAILURE() << "backend/" << file << " is listed as a JSON exception (" << why
                    << ") but no longer includes nlohmann: remove it from JsonExceptions()";
}

// The same table against what each module's CMakeLists.txt links: a tandem:: target of another
// module must be an allowed one (an include can be dropped while the link stays).
TEST(DependencyRules, CMakeLinksOnlyAllowedModules) {
  static const std::regex kTarget(R"(tandem::([a-z_]+))");
  for (const std::string& module : ModuleDirs()) {
    const auto rule = Rules().find(module);
    const fs::path cmake = Backend() / module / "CMakeLists.txt";
    if (rule == Rules().end() || !fs::exists(cmake)) continue;
    std::ifstream in(cmake);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const std::string code = line.substr(0, line.find('#'));
      for (auto it = std::sregex_iterator(code.begin(), code.end(), kTarget);
           it != std::sregex_iterator(); ++it) {
        const std::string target = (*it)[1].str();
        if (target == module || !Rules().contains(target)) continue;
        if (!rule->second.may_include.contains(target))
          ADD_FAILURE() << "backend/" << module << "/CMakeLists.txt:" << n
                        << ": links tandem::" << target << "\n  rule: " << module
                        << " may depend on " << Join(rule->second.may_include) << " ("
                        << rule->second.why << "; ARCHITECTURE.md)";
      }
    }
  }
}

}  // namespace
}  // namespace tandem
