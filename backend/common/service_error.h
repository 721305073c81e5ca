#pragma once
/**
 * @file The one error type of the services (selection, facets, jobs, clearing): a caller's
 * mistake or an expected refusal, with the request field it concerns. The HTTP server maps
 * each kind to one status (server/http_types.h HttpStatusOf); the CLI prints the message.
 */

#include <stdexcept>
#include <string>

namespace tandem {

/** What went wrong, from the caller's side. Each kind has one HTTP status. */
enum class ErrorKind {
  kBadInput,    ///< malformed or out-of-range field (HTTP 400)
  kTooLarge,    ///< over a size limit (413)
  kNotFound,    ///< unknown id (404)
  kConflict,    ///< not now, in this state: superseded, nothing to undo, e-stop engaged (409)
  kInfeasible,  ///< well-formed but cannot be done with this input: no background left (422)
  kBusy,        ///< the queue is full; try again later (429)
};

/** The API's default code word for a kind: "invalid_field", "too_large", "not_found", ... */
const char* DefaultErrorCode(ErrorKind kind);

class ServiceError : public std::runtime_error {
 public:
  /**
   * `field`: the request field, e.g. "rect", "strokes[2].points", "facet.id"; empty when none
   * applies. `code`: the snake_case word the API answers with ("estop_engaged",
   * "action_infeasible"); empty means DefaultErrorCode(kind).
   */
  ServiceError(ErrorKind kind, std::string field, const std::string& message, std::string code = "")
      : std::runtime_error(message),
        kind_(kind),
        field_(std::move(field)),
        code_(code.empty() ? DefaultErrorCode(kind) : std::move(code)) {}
  ErrorKind kind() const { return kind_; }
  const std::string& field() const { return field_; }
  /** Never empty. */
  const std::string& code() const { return code_; }

 private:
  ErrorKind kind_;
  std::string field_;
  std::string code_;
};

inline const char* DefaultErrorCode(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kBadInput:
      return "invalid_field";
    case ErrorKind::kTooLarge:
      return "too_large";
    case ErrorKind::kNotFound:
      return "not_found";
    case ErrorKind::kConflict:
      return "conflict";
    case ErrorKind::kInfeasible:
      return "infeasible";
    case ErrorKind::kBusy:
      return "busy";
  }
  return "invalid_field";
}

}  // namespace tandem
