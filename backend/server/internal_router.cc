#include "server/internal_router.h"

#include <stdexcept>

namespace tandem::server::internal {

std::vector<std::string> SplitPath(std::string_view path) {
  std::vector<std::string> segments;
  if (path.empty() || path.front() != '/') return segments;
  size_t start = 1;
  while (true) {
    const size_t slash = path.find('/', start);
    segments.emplace_back(path.substr(start, slash - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return segments;
}

namespace {

bool IsParam(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '{' && segment.back() == '}';
}

bool Matches(const std::vector<std::string>& pattern, const std::vector<std::string>& path,
             std::map<std::string, std::string>* params) {
  if (pattern.size() != path.size()) return false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (IsParam(pattern[i])) {
      if (path[i].empty()) return false;
      if (params) (*params)[pattern[i].substr(1, pattern[i].size() - 2)] = path[i];
    } else if (pattern[i] != path[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

void Router::Add(Method method, const std::string& pattern, Handler handler) {
  if (pattern.empty() || pattern.front() != '/') {
    throw std::invalid_argument("route pattern must start with '/', got '" + pattern + "'");
  }
  if (!handler) throw std::invalid_argument("route " + pattern + " has an empty handler");
  std::vector<std::string> segments = SplitPath(pattern);
  for (const std::string& s : segments) {
    const bool has_brace = s.find_first_of("{}") != std::string::npos;
    if (has_brace && !IsParam(s)) {
      std::string message = "route pattern '";
      message.append(pattern).append("': segment '").append(s);
      message += "' must be a whole {name} or contain no braces";
      throw std::invalid_argument(message);
    }
  }
  for (const Route& r : routes_) {
    if (r.method == method && r.segments == segments) {
      throw std::logic_error("route " + std::string(MethodName(method)) + " " + pattern +
                             " is already registered");
    }
  }
  routes_.push_back({method, pattern, std::move(segments), std::move(handler)});
}

Router::Result Router::Find(Method method, std::string_view path) const {
  const std::vector<std::string> segments = SplitPath(path);
  Result result;
  // Literal routes win over parameterised ones registered earlier: prefer fewer params.
  int best_params = -1;
  for (const Route& r : routes_) {
    std::map<std::string, std::string> params;
    if (!Matches(r.segments, segments, &params)) continue;
    result.allowed.push_back(r.method);
    if (r.method != method) continue;
    const int n = static_cast<int>(params.size());
    if (best_params < 0 || n < best_params) {
      best_params = n;
      result.handler = &r.handler;
      result.path_params = std::move(params);
    }
  }
  if (result.handler) {
    result.outcome = Outcome::kFound;
  } else if (!result.allowed.empty()) {
    result.outcome = Outcome::kWrongMethod;
  }
  return result;
}

std::vector<std::pair<Method, std::string>> Router::List() const {
  std::vector<std::pair<Method, std::string>> out;
  out.reserve(routes_.size());
  for (const Route& r : routes_) out.emplace_back(r.method, r.pattern);
  return out;
}

}  // namespace tandem::server::internal
