#pragma once
/**
 * @file The one mapping from the services' error (common/service_error.h) to HTTP:
 * kBadInput 400, kTooLarge 413, kNotFound 404, kConflict 409, kInfeasible 422, kBusy 429, with
 * the error's code, message and field. RegisterApiRoutes installs it as the server's
 * ErrorMapper, so routes let ServiceErrors escape instead of catching them.
 */

#include <exception>
#include <optional>

#include "common/service_error.h"
#include "server/http_types.h"

namespace tandem::app {

/** The HTTP status of a kind. */
int HttpStatusOf(ErrorKind kind);

/** `e` as the HTTP error to answer with when it is a ServiceError; nullopt otherwise. */
std::optional<server::HttpError> ServiceHttpError(const std::exception& e);

}  // namespace tandem::app
