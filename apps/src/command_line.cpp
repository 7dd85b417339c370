#include "apm/app/command_line.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace apm::app {
namespace {
bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

CommandLine parseCommandLine(const std::vector<std::string>& args,
                             const std::vector<std::string>& known_flags,
                             const std::vector<std::string>& switches) {
  CommandLine cl;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      if (!cl.command.empty()) throw std::invalid_argument("unexpected argument '" + a + "'");
      cl.command = a;
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (contains(switches, name)) {
      if (value) throw std::invalid_argument("--" + name + " takes no value");
      cl.flags[name] = "";
      continue;
    }
    if (!contains(known_flags, name)) throw std::invalid_argument("unknown option --" + name);
    if (!value) {
      if (i + 1 >= args.size()) throw std::invalid_argument("--" + name + " needs a value");
      value = args[++i];
    }
    if (cl.flags.count(name) != 0) throw std::invalid_argument("--" + name + " given twice");
    cl.flags[name] = *value;
  }
  return cl;
}

std::optional<std::int64_t> intFlag(const CommandLine& cl, const std::string& name,
                                    std::int64_t lo, std::int64_t hi) {
  const auto it = cl.flags.find(name);
  if (it == cl.flags.end()) return std::nullopt;
  const std::string& s = it->second;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    throw std::invalid_argument("--" + name + ": '" + s + "' is not an integer");
  if (v < lo || v > hi)
    throw std::invalid_argument("--" + name + ": " + s + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  return v;
}

std::optional<double> doubleFlag(const CommandLine& cl, const std::string& name, double lo,
                                 double hi) {
  const auto it = cl.flags.find(name);
  if (it == cl.flags.end()) return std::nullopt;
  const std::string& s = it->second;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    throw std::invalid_argument("--" + name + ": '" + s + "' is not a number");
  if (v < lo || v > hi)
    throw std::invalid_argument("--" + name + ": " + s + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  return v;
}

std::optional<std::string> stringFlag(const CommandLine& cl, const std::string& name) {
  const auto it = cl.flags.find(name);
  if (it == cl.flags.end()) return std::nullopt;
  return it->second;
}

bool hasSwitch(const CommandLine& cl, const std::string& name) {
  return cl.flags.count(name) != 0;
}

}  // namespace apm::app
