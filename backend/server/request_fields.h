#pragma once
/**
 * @file Validated reads of request fields. Each throws HttpError 400 whose message names the
 * field, the value and the accepted range, and whose `field` is the field's name, so the page
 * can point at the offending control.
 */

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "server/http_types.h"

namespace tandem::server {

/** body[field] as a finite number in [min, max]; 400 if missing, not a number or out of range. */
double RequireNumber(const nlohmann::json& body, std::string_view field, double min, double max);
/** As RequireNumber, but nullopt when the field is absent or null. */
std::optional<double> OptionalNumber(const nlohmann::json& body, std::string_view field, double min,
                                     double max);
/**
 * object[key] as an integer in [min, max]; 400 invalid_field naming `field_path` (the key's
 * place in the body, e.g. "facet.id") when missing, not an integer or out of range.
 */
int RequireInt(const nlohmann::json& object, std::string_view key, std::string_view field_path,
               int min, int max);
/** body[field] as a bool; nullopt when absent or null; 400 when another type. */
std::optional<bool> OptionalBool(const nlohmann::json& body, std::string_view field);
/** body[field] as a non-empty string; 400 when missing or another type. */
std::string RequireString(const nlohmann::json& body, std::string_view field);

/** Query parameter `name` as a number in [min, max], or `fallback` when absent. */
double QueryNumber(const Request& request, std::string_view name, double fallback, double min,
                   double max);
/** Query parameter `name` as an integer in [min, max], or `fallback` when absent. */
int QueryInt(const Request& request, std::string_view name, int fallback, int min, int max);

}  // namespace tandem::server
