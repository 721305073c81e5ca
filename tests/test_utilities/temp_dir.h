#pragma once
// A fresh folder for one test, unique across processes and runs (mkdtemp), so tests of the same
// name never share one under `ctest -j` or in two checkouts at once.
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace tandem::testing {

/** The folders made by UniqueTempDir in this process, removed when it exits normally. */
inline std::vector<std::filesystem::path>& MadeTempDirs() {
  static std::vector<std::filesystem::path>* dirs = [] {
    auto* d = new std::vector<std::filesystem::path>();
    std::atexit([] {
      std::error_code ec;
      for (const auto& p : MadeTempDirs()) std::filesystem::remove_all(p, ec);
    });
    return d;
  }();
  return *dirs;
}

/**
 * Creates $TMPDIR/tandem_<name>_XXXXXX and returns it; it is removed when the process exits.
 * Throws std::runtime_error on failure.
 */
inline std::filesystem::path UniqueTempDir(const std::string& name) {
  std::string templ =
      (std::filesystem::temp_directory_path() / ("tandem_" + name + "_XXXXXX")).string();
  if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + templ);
  MadeTempDirs().push_back(templ);
  return templ;
}

/** A UniqueTempDir for one test's scope: made on construction, removed on destruction. */
class ScopedTempDir {
 public:
  explicit ScopedTempDir(const std::string& name = "test") : path_(UniqueTempDir(name)) {}
  ~ScopedTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace tandem::testing
