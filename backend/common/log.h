#pragma once
/** @file Minimal thread-safe logging to stderr. */

#include <sstream>
#include <string_view>

namespace tandem {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

/** Messages below this level are dropped. Default kInfo; TANDEM_LOG_LEVEL=debug lowers it. */
void SetLogLevel(LogLevel level);
LogLevel log_level();

/** Writes one line "[level] message" to stderr atomically. Thread-safe. */
void LogLine(LogLevel level, std::string_view message);

}  // namespace tandem

#define TANDEM_LOG(level, msg)                                                   \
  do {                                                                           \
    if (::tandem::LogLevel::level >= ::tandem::log_level()) {                    \
      std::ostringstream tandem_log_os;                                          \
      tandem_log_os << msg; /* NOLINT(bugprone-macro-parentheses): a << chain */ \
      ::tandem::LogLine(::tandem::LogLevel::level, tandem_log_os.str());         \
    }                                                                            \
  } while (false)
