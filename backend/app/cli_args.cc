#include "app/cli_args.h"

#include <cmath>
#include <cstdlib>

namespace tandem::app {

CliArgs& CliArgs::Option(const std::string& name, bool repeatable) {
  takes_value_[name] = true;
  repeatable_[name] = repeatable;
  return *this;
}

CliArgs& CliArgs::Flag(const std::string& name) {
  takes_value_[name] = false;
  repeatable_[name] = false;
  return *this;
}

void CliArgs::Parse(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const auto it = takes_value_.find(name);
    if (it == takes_value_.end()) throw UsageError("unknown option --" + name);
    std::string value;
    if (it->second) {
      if (inline_value) {
        value = *inline_value;
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        throw UsageError("option --" + name + " needs a value");
      }
    } else if (inline_value) {
      throw UsageError("flag --" + name + " takes no value");
    }
    auto& slot = values_[name];
    if (!slot.empty() && !repeatable_[name]) throw UsageError("option --" + name + " given twice");
    slot.push_back(value);
  }
}

bool CliArgs::Has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> CliArgs::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::string CliArgs::GetOr(const std::string& name, const std::string& fallback) const {
  return Get(name).value_or(fallback);
}

std::vector<std::string> CliArgs::GetAll(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int CliArgs::GetInt(const std::string& name, int fallback, int lo, int hi) const {
  const double v = GetDouble(name, fallback, lo, hi);
  if (v != std::floor(v)) throw UsageError("--" + name + " must be an integer");
  return static_cast<int>(v);
}

double CliArgs::GetDouble(const std::string& name, double fallback, double lo, double hi) const {
  const auto s = Get(name);
  if (!s) return fallback;
  char* end = nullptr;
  const double v = std::strtod(s->c_str(), &end);
  if (s->empty() || end != s->c_str() + s->size() || !std::isfinite(v)) {
    throw UsageError("--" + name + " must be a number, got '" + *s + "'");
  }
  if (v < lo || v > hi) {
    throw UsageError("--" + name + " = " + *s + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace tandem::app
