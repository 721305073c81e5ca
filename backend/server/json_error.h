#pragma once
/** @file The one JSON error shape of the API: {"error": {"code", "message", "field"}}. */

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "server/http_types.h"

namespace tandem::server {

/** {"error": {"code": code, "message": message, "field": field or null}}. */
nlohmann::json ErrorJson(const std::string& code, const std::string& message,
                         const std::optional<std::string>& field = std::nullopt);

/** A Response with `status` and ErrorJson(...) as its body. */
Response ErrorResponse(int status, const std::string& code, const std::string& message,
                       const std::optional<std::string>& field = std::nullopt);

}  // namespace tandem::server
