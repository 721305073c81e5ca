#pragma once
/**
 * @file What every route file of app writes with: the server's request, response, error and
 * method types, its field checks, and nlohmann::json, by their short names (as task_names.h
 * does for the task module). For app's routes .cc files only.
 */

#include <nlohmann/json.hpp>

#include "server/http_types.h"
#include "server/request_fields.h"

namespace tandem::app {

using nlohmann::json;
using server::HttpError;
using server::Method;
using server::Request;
using server::Response;

}  // namespace tandem::app
