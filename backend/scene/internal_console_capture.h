#pragma once
/**
 * @file Captures what urdfdom reports through console_bridge while one parse runs, so that
 * its errors go into our exceptions and its warnings into RobotModel::warnings() instead of
 * the terminal.
 */

#include <memory>
#include <string>
#include <vector>

namespace tandem::scene::internal {

/**
 * While alive, console_bridge messages are collected here and not printed. console_bridge's
 * handler is process-wide, so captures are serialised by a lock held for the object's life:
 * keep the scope to the urdfdom call.
 */
class ConsoleCapture {
 public:
  ConsoleCapture();
  ~ConsoleCapture();
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  const std::vector<std::string>& errors() const;
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::scene::internal
