#pragma once
/** @file Path-pattern routing for HttpServer (private). */

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/http_types.h"

namespace tandem::server::internal {

/**
 * Routes (method, path) to a handler. Patterns are '/'-separated segments; a segment
 * `{name}` matches any one non-empty segment. Not thread-safe for Add(); Find() is const and
 * may run concurrently once all routes are added.
 */
class Router {
 public:
  enum class Outcome { kFound, kWrongMethod, kNotFound };
  struct Result {
    Outcome outcome = Outcome::kNotFound;
    const Handler* handler = nullptr;
    std::map<std::string, std::string> path_params;
    /** Methods the path accepts (for 405's Allow header). */
    std::vector<Method> allowed;
  };

  /** Throws std::invalid_argument for a malformed pattern, std::logic_error for a duplicate. */
  void Add(Method method, const std::string& pattern, Handler handler);
  Result Find(Method method, std::string_view path) const;
  /** Every route's method and pattern, in the order added. */
  std::vector<std::pair<Method, std::string>> List() const;

 private:
  struct Route {
    Method method;
    std::string pattern;
    std::vector<std::string> segments;
    Handler handler;
  };
  std::vector<Route> routes_;
};

/** Splits "/a/b/c" into {"a", "b", "c"}; a trailing '/' gives a final empty segment. */
std::vector<std::string> SplitPath(std::string_view path);

}  // namespace tandem::server::internal
