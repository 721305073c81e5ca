#include "server/http_types.h"

#include <algorithm>
#include <cctype>

namespace tandem::server {

std::string_view MethodName(Method method) {
  switch (method) {
    case Method::kGet:
      return "GET";
    case Method::kPost:
      return "POST";
    case Method::kPut:
      return "PUT";
    case Method::kPatch:
      return "PATCH";
    case Method::kDelete:
      return "DELETE";
  }
  return "?";
}

HttpError::HttpError(int status, std::string code, const std::string& message,
                     std::optional<std::string> field)
    : std::runtime_error(message),
      status_(status),
      code_(std::move(code)),
      field_(std::move(field)) {
  if (status_ < 400 || status_ > 599) {
    throw std::invalid_argument("HttpError status must be in [400, 599], got " +
                                std::to_string(status_));
  }
}

namespace {
std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}
}  // namespace

std::optional<std::string> Request::Header(std::string_view name) const {
  auto it = headers.find(Lower(name));
  if (it == headers.end()) return std::nullopt;
  return it->second;
}

nlohmann::json Request::JsonBody() const {
  if (body.empty()) return nlohmann::json::object();
  const std::string type = Lower(content_type.substr(0, content_type.find(';')));
  if (!type.empty() && type != "application/json") {
    throw HttpError(415, "unsupported_media_type",
                    "request body must be application/json, got '" + content_type + "'", "body");
  }
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw HttpError(
        400, "malformed_json",
        "request body is not valid JSON at byte " + std::to_string(e.byte) + ": " + e.what(),
        "body");
  } catch (const nlohmann::json::exception& e) {
    // A number out of range (1e309) and other values JSON cannot hold.
    throw HttpError(400, "malformed_json", std::string("request body: ") + e.what(), "body");
  }
  if (!value.is_object()) {
    throw HttpError(400, "malformed_json",
                    std::string("request body must be a JSON object, got ") + value.type_name(),
                    "body");
  }
  return value;
}

Response Response::Json(const nlohmann::json& value, int status) {
  Response r;
  r.status = status;
  r.content_type = "application/json";
  // Strings may carry bytes that are not UTF-8 (a path or body echoed in an error message):
  // they become U+FFFD instead of an exception that would turn the answer into a 500.
  r.body = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

Response Response::Bytes(std::string content_type, std::string bytes) {
  Response r;
  r.content_type = std::move(content_type);
  r.body = std::move(bytes);
  return r;
}

}  // namespace tandem::server
