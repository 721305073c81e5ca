#pragma once
/** @file Token and cookie helpers for HttpServer (private). */

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::server::internal {

/** Compares in time independent of where the strings differ (lengths may leak). */
bool ConstantTimeEquals(std::string_view a, std::string_view b);
/** `bytes` bytes from std::random_device as lower-case hex (2 * bytes digits). */
std::string RandomHex(int bytes);
/** Parses a Cookie header "a=1; b=2" into {a: 1, b: 2}. */
std::map<std::string, std::string> ParseCookies(std::string_view header);
/** The value after "Bearer " in an Authorization header, if it has that form. */
std::optional<std::string> BearerToken(std::string_view authorization);
/** True for 127.0.0.0/8, ::1 and "localhost". */
bool IsLoopbackAddress(std::string_view address);

}  // namespace tandem::server::internal
