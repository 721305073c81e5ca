#pragma once
// The recorded data other people made (../shared/data, see its README), found by relative path
// from the source tree: never copied into the repository.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace tandem::testing {

/** The files of `dir` whose extension is `extension` (".pcd"), sorted by name; none if absent. */
inline std::vector<std::filesystem::path> FilesWithExtension(const std::filesystem::path& dir,
                                                             const std::string& extension) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == extension) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace tandem::testing
