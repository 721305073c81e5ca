#include "server/json_error.h"

namespace tandem::server {

nlohmann::json ErrorJson(const std::string& code, const std::string& message,
                         const std::optional<std::string>& field) {
  nlohmann::json error = {{"code", code}, {"message", message}, {"field", nullptr}};
  if (field) error["field"] = *field;
  return {{"error", error}};
}

Response ErrorResponse(int status, const std::string& code, const std::string& message,
                       const std::optional<std::string>& field) {
  return Response::Json(ErrorJson(code, message, field), status);
}

}  // namespace tandem::server
