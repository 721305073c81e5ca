#include "app/service_http.h"

#include <string>

namespace tandem::app {

int HttpStatusOf(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kBadInput:
      return 400;
    case ErrorKind::kTooLarge:
      return 413;
    case ErrorKind::kNotFound:
      return 404;
    case ErrorKind::kConflict:
      return 409;
    case ErrorKind::kInfeasible:
      return 422;
    case ErrorKind::kBusy:
      return 429;
  }
  return 400;
}

std::optional<server::HttpError> ServiceHttpError(const std::exception& e) {
  const auto* service = dynamic_cast<const ServiceError*>(&e);
  if (service == nullptr) return std::nullopt;
  std::optional<std::string> field;
  if (!service->field().empty()) field = service->field();
  return server::HttpError(HttpStatusOf(service->kind()), service->code(), service->what(), field);
}

}  // namespace tandem::app
