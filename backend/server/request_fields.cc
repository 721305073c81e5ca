#include "server/request_fields.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace tandem::server {
namespace {

std::string Range(double min, double max) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "]";
  return os.str();
}

HttpError Invalid(std::string_view field, const std::string& what) {
  return HttpError(400, "invalid_field", std::string(field) + " " + what, std::string(field));
}

double CheckRange(std::string_view field, double value, double min, double max) {
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream os;
    os << "is " << value << ", outside the accepted range " << Range(min, max);
    throw HttpError(400, "out_of_range", std::string(field) + " " + os.str(), std::string(field));
  }
  return value;
}

}  // namespace

std::optional<double> OptionalNumber(const nlohmann::json& body, std::string_view field, double min,
                                     double max) {
  auto it = body.find(field);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) {
    throw Invalid(
        field, std::string("must be a number in ") + Range(min, max) + ", got " + it->type_name());
  }
  return CheckRange(field, it->get<double>(), min, max);
}

double RequireNumber(const nlohmann::json& body, std::string_view field, double min, double max) {
  auto value = OptionalNumber(body, field, min, max);
  if (!value) throw Invalid(field, "is required (a number in " + Range(min, max) + ")");
  return *value;
}

int RequireInt(const nlohmann::json& object, std::string_view key, std::string_view field_path,
               int min, int max) {
  const auto it = object.find(key);
  const bool ok = it != object.end() && it->is_number() &&
                  it->get<double>() == std::floor(it->get<double>()) && it->get<double>() >= min &&
                  it->get<double>() <= max;
  if (!ok) {
    throw Invalid(field_path, "must be an integer in [" + std::to_string(min) + ", " +
                                  std::to_string(max) + "]");
  }
  return it->get<int>();
}

std::optional<bool> OptionalBool(const nlohmann::json& body, std::string_view field) {
  auto it = body.find(field);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_boolean())
    throw Invalid(field, std::string("must be a boolean, got ") + it->type_name());
  return it->get<bool>();
}

std::string RequireString(const nlohmann::json& body, std::string_view field) {
  auto it = body.find(field);
  if (it == body.end() || !it->is_string() || it->get<std::string>().empty()) {
    throw Invalid(field, "is required (a non-empty string)");
  }
  return it->get<std::string>();
}

double QueryNumber(const Request& request, std::string_view name, double fallback, double min,
                   double max) {
  auto it = request.query.find(std::string(name));
  if (it == request.query.end() || it->second.empty()) return fallback;
  const std::string& text = it->second;
  double value = 0.0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw Invalid(name, "must be a number in " + Range(min, max) + ", got '" + text + "'");
  }
  return CheckRange(name, value, min, max);
}

int QueryInt(const Request& request, std::string_view name, int fallback, int min, int max) {
  const double value = QueryNumber(request, name, fallback, min, max);
  if (value != std::floor(value)) {
    std::ostringstream os;
    os << "must be an integer, got " << value;
    throw Invalid(name, os.str());
  }
  return static_cast<int>(value);
}

}  // namespace tandem::server
