#include "scene/internal_console_capture.h"

#include <console_bridge/console.h>

#include <mutex>

namespace tandem::scene::internal {
namespace {

/** console_bridge's output handler is process-wide, so its capture lock must be too. */
std::mutex& CaptureMutex() {
  static std::mutex mu;
  return mu;
}

class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors, warnings;
};

}  // namespace

struct ConsoleCapture::Impl {
  std::lock_guard<std::mutex> lock{CaptureMutex()};
  Collector collector;
  console_bridge::LogLevel old_level = console_bridge::getLogLevel();
};

ConsoleCapture::ConsoleCapture() : impl_(std::make_unique<Impl>()) {
  console_bridge::useOutputHandler(&impl_->collector);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
}

ConsoleCapture::~ConsoleCapture() {
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(impl_->old_level);
}

const std::vector<std::string>& ConsoleCapture::errors() const { return impl_->collector.errors; }
const std::vector<std::string>& ConsoleCapture::warnings() const {
  return impl_->collector.warnings;
}

}  // namespace tandem::scene::internal
