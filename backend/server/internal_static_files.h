#pragma once
/** @file The operator page's files, from a folder or compiled in (private). */

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace tandem::server::internal {

struct StaticFile {
  std::string content_type;
  std::string body;
};

/**
 * Looks up page files by URL path ("/" is "/index.html"). With a web root, reads files under
 * it (never outside: ".." and symlinks out are refused); otherwise serves the copies of web/
 * embedded at build time (only the paths listed in the build's manifest). Thread-safe.
 */
class StaticFiles {
 public:
  explicit StaticFiles(std::filesystem::path web_root);
  std::optional<StaticFile> Find(std::string_view url_path) const;

 private:
  std::optional<std::string> ReadFromRoot(const std::string& relative) const;
  std::filesystem::path web_root_;
};

/** Content type by extension: .html, .js, .css, .svg, .png, .json, ... */
std::string ContentTypeFor(std::string_view path);

}  // namespace tandem::server::internal
