#include "server/internal_static_files.h"

#include <array>
#include <fstream>
#include <sstream>
#include <utility>

#include "server/internal_web_manifest.h"

namespace tandem::server::internal {

std::string ContentTypeFor(std::string_view path) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".json", "application/json"},
      {".ico", "image/x-icon"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
  }};
  for (const auto& [ext, type] : kTypes) {
    if (path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext) {
      return std::string(type);
    }
  }
  return "application/octet-stream";
}

StaticFiles::StaticFiles(std::filesystem::path web_root) : web_root_(std::move(web_root)) {
  if (!web_root_.empty()) web_root_ = std::filesystem::weakly_canonical(web_root_);
}

std::optional<std::string> StaticFiles::ReadFromRoot(const std::string& relative) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path full = fs::weakly_canonical(web_root_ / relative, ec);
  if (ec) return std::nullopt;
  // The resolved path must stay inside the root (defeats "..", encoded or not, and symlinks).
  const auto [root_end, _] = std::mismatch(web_root_.begin(), web_root_.end(), full.begin());
  if (root_end != web_root_.end() || !fs::is_regular_file(full, ec)) return std::nullopt;
  std::ifstream in(full, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::optional<StaticFile> StaticFiles::Find(std::string_view url_path) const {
  if (url_path.empty() || url_path.front() != '/') return std::nullopt;
  std::string relative(url_path.substr(1));
  if (relative.empty() || relative.back() == '/') relative += "index.html";
  if (relative.find("..") != std::string::npos || relative.find('\\') != std::string::npos) {
    return std::nullopt;
  }
  std::optional<std::string> body;
  if (!web_root_.empty()) {
    body = ReadFromRoot(relative);
  } else {
    body = EmbeddedWebFile(relative);
  }
  if (!body) return std::nullopt;
  return StaticFile{ContentTypeFor(relative), std::move(*body)};
}

}  // namespace tandem::server::internal
