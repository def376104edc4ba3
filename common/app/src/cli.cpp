#include "stride/app/cli.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "stride/app/config.hpp"
#include "stride/app/exit_codes.hpp"

namespace stride::app {

CommandLine::CommandLine(std::string program, std::string usage)
    : program_(std::move(program)), usage_(std::move(usage)) {}

CommandLine& CommandLine::option(const std::string& name) {
  declared_[name] = true;
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name) {
  declared_[name] = false;
  return *this;
}

void CommandLine::printUsage() const {
  std::fprintf(stderr, "usage: %s %s\n", program_.c_str(), usage_.c_str());
}

bool CommandLine::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      printUsage();
      exit_code_ = kExitOk;
      return false;
    }
    std::string name = a.rfind("--", 0) == 0 ? a.substr(2) : "";
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const auto it = declared_.find(name);
    if (name.empty() || it == declared_.end()) {
      std::fprintf(stderr, "%s: unknown argument '%s'\n", program_.c_str(), a.c_str());
      printUsage();
      exit_code_ = kExitBadInput;
      return false;
    }
    if (!it->second) {
      values_[name] = "";
      continue;
    }
    if (inline_value) {
      values_[name] = *inline_value;
    } else if (i + 1 < argc) {
      values_[name] = argv[++i];
    } else {
      std::fprintf(stderr, "%s: --%s needs a value\n", program_.c_str(), name.c_str());
      printUsage();
      exit_code_ = kExitBadInput;
      return false;
    }
  }
  return true;
}

bool CommandLine::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> CommandLine::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string CommandLine::value(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

double CommandLine::number(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || end != v->c_str() + v->size() || !std::isfinite(d))
    throw ConfigError(program_ + ": --" + name + " = '" + *v + "': not a number");
  return d;
}

double CommandLine::seconds(const std::string& name, double fallback, bool positive) const {
  const double d = number(name, fallback);
  if (has(name) && (positive ? !(d > 0.0) : !(d >= 0.0)))
    throw ConfigError(program_ + ": --" + name + " = '" + *value(name) + "': expected seconds " +
                      (positive ? "> 0" : ">= 0"));
  return d;
}

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

StopFlag::StopFlag() {
  static const bool installed = [] {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    return true;
  }();
  (void)installed;
}

bool StopFlag::requested() const { return g_stop.load(); }
const std::atomic<bool>* StopFlag::flag() const { return &g_stop; }

std::string configDir() {
  if (const char* dir = std::getenv("STRIDE_CONFIG_DIR"); dir && *dir) return dir;
  return STRIDE_APP_CONFIG_DIR;
}

std::string configPath(const std::string& name) { return configDir() + "/" + name; }

}  // namespace stride::app
