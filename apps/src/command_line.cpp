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

CommandLine parseCommandLine(const std::vector<std::string>& args,
                             const std::map<std::string, CommandOptions>& commands) {
  const auto first = std::find_if(args.begin(), args.end(),
                                  [](const std::string& a) { return a.rfind("--", 0) != 0; });
  const auto it = first == args.end() ? commands.end() : commands.find(*first);
  CommandOptions options = it == commands.end() ? CommandOptions{} : it->second;
  options.switches.push_back("help");
  try {
    return parseCommandLine(args, options.flags, options.switches);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string prefix = "unknown option --";
    if (it == commands.end() || what.rfind(prefix, 0) != 0) throw;
    const std::string name = what.substr(prefix.size());
    std::string others;
    for (const auto& [command, o] : commands)
      if (contains(o.flags, name) || contains(o.switches, name))
        others += (others.empty() ? "" : ", ") + command;
    throw std::invalid_argument("--" + name + " is not an option of '" + it->first + "'" +
                                (others.empty() ? std::string() : " (it is one of " + others + ")"));
  }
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
