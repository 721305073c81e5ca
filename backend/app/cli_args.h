#pragma once
/** @file A small command-line parser for the `tandem` subcommands. */

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::app {

/** A command-line mistake: main prints it with the subcommand's usage and exits with 2. */
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * Parses `--name value`, `--name=value` and bare `--flag` options plus positional arguments.
 * Each option must be declared: unknown options are UsageErrors (so typos never pass
 * silently). Repeatable options collect every value.
 */
class CliArgs {
 public:
  /** Declares an option that takes a value; `repeatable` allows it more than once. */
  CliArgs& Option(const std::string& name, bool repeatable = false);
  /** Declares a boolean flag. */
  CliArgs& Flag(const std::string& name);
  /** Parses args (without the program and subcommand names). Throws UsageError. */
  void Parse(const std::vector<std::string>& args);

  bool Has(const std::string& name) const;
  std::optional<std::string> Get(const std::string& name) const;
  std::string GetOr(const std::string& name, const std::string& fallback) const;
  std::vector<std::string> GetAll(const std::string& name) const;
  /** Integer value in [lo, hi]; throws UsageError naming the option and the range. */
  int GetInt(const std::string& name, int fallback, int lo, int hi) const;
  double GetDouble(const std::string& name, double fallback, double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, bool> takes_value_;
  std::map<std::string, bool> repeatable_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

}  // namespace tandem::app
