#include "app/activity_routes.h"

#include <cmath>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/route_names.h"

namespace tandem::app {
namespace {

store::ActivityRecord ParseEntry(const json& e, size_t i, const Request& req) {
  const std::string at = "entries[" + std::to_string(i) + "]";
  if (!e.is_object()) throw HttpError(400, "invalid_field", at + " must be an object", at);
  store::ActivityRecord r;
  r.session_id = req.session_id;
  const auto t = e.find("time_ms");
  if (t == e.end() || !t->is_number() || !std::isfinite(t->get<double>()) || t->get<double>() < 0 ||
      t->get<double>() > 1e14) {
    throw HttpError(400, "invalid_field", at + ".time_ms must be a Unix time in ms (0..1e14)",
                    at + ".time_ms");
  }
  r.time_unix_ms = static_cast<int64_t>(t->get<double>());
  const auto tone = e.find("tone");
  r.tone = tone != e.end() && tone->is_string() ? tone->get<std::string>() : "";
  if (r.tone != "info" && r.tone != "ok" && r.tone != "warn" && r.tone != "bad") {
    throw HttpError(400, "invalid_field", at + ".tone must be one of info, ok, warn, bad",
                    at + ".tone");
  }
  const auto text = e.find("text");
  if (text == e.end() || !text->is_string() || text->get<std::string>().empty()) {
    throw HttpError(400, "invalid_field", at + ".text must be a non-empty string", at + ".text");
  }
  r.text = text->get<std::string>();
  if (static_cast<int>(r.text.size()) > kMaxActivityText) {
    throw HttpError(413, "too_long",
                    at + ".text has " + std::to_string(r.text.size()) + " bytes, at most " +
                        std::to_string(kMaxActivityText),
                    at + ".text");
  }
  return r;
}

}  // namespace

void RegisterActivityRoutes(server::HttpServer& srv, store::Store& store) {
  srv.Handle(Method::kPost, "/api/v1/activity", [&store](const Request& req) {
    const json body = req.JsonBody();
    if (!body.is_object() || !body.contains("entries") || !body["entries"].is_array()) {
      throw HttpError(400, "invalid_field", "the body must be {\"entries\": [...]}", "entries");
    }
    const json& entries = body["entries"];
    if (static_cast<int>(entries.size()) > kMaxActivityEntries) {
      throw HttpError(413, "too_many",
                      "entries has " + std::to_string(entries.size()) + " lines, at most " +
                          std::to_string(kMaxActivityEntries) + " per request",
                      "entries");
    }
    std::vector<store::ActivityRecord> lines;
    for (size_t i = 0; i < entries.size(); ++i) lines.push_back(ParseEntry(entries[i], i, req));
    store.RecordActivity(lines);
    return Response::Json({{"added", lines.size()}}, 201);
  });
  srv.Handle(Method::kGet, "/api/v1/activity", [&store](const Request& req) {
    const int limit = server::QueryInt(req, "limit", 200, 1, 1000);
    json entries = json::array();
    for (const auto& r : store.ListActivity(limit)) {
      entries.push_back({{"time_ms", r.time_unix_ms}, {"tone", r.tone}, {"text", r.text}});
    }
    return Response::Json({{"entries", entries}});
  });
}

server::CompletionHook StoreHook(store::Store& db) {
  auto seen = std::make_shared<std::pair<std::mutex, std::set<std::string>>>();
  return [&db, seen](const server::RequestLog& log) {
    if (log.session_id) {
      std::lock_guard<std::mutex> lock(seen->first);
      if (seen->second.insert(*log.session_id).second) {
        db.RecordSession({*log.session_id, log.time_unix_ms, "", ""});
      }
    }
    store::RequestRecord r;
    r.session_id = log.session_id;
    r.time_unix_ms = log.time_unix_ms;
    r.method = std::string(server::MethodName(log.method));
    r.path = log.path;
    for (const auto& [k, v] : log.query) {
      if (!r.query.empty()) r.query += '&';
      r.query.append(k).append("=").append(v);
    }
    r.request_body = log.request_body;
    r.status = log.status;
    r.response_content_type = log.response_content_type;
    r.response_body = log.response_body;
    r.duration_ms = log.duration_ms;
    db.RecordRequest(r);
  };
}

}  // namespace tandem::app
