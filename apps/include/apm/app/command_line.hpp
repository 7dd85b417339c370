#pragma once
// Parsing of `actpermoma <command> [--flag value ...]`: strict (unknown flags, missing values and
// out-of-range numbers are errors with a message), so a typo never runs a silently different job.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace apm::app {

struct CommandLine {
  std::string command;                       // first positional argument
  std::map<std::string, std::string> flags;  // "--name value" or "--name=value"; "--help" -> ""
};

// Throws std::invalid_argument with a message for malformed input.
CommandLine parseCommandLine(const std::vector<std::string>& args,
                             const std::vector<std::string>& known_flags,
                             const std::vector<std::string>& switches = {});

// Typed access; throw std::invalid_argument naming the flag when the value does not parse or
// lies outside [lo, hi].
std::optional<std::int64_t> intFlag(const CommandLine& cl, const std::string& name,
                                    std::int64_t lo, std::int64_t hi);
std::optional<double> doubleFlag(const CommandLine& cl, const std::string& name, double lo,
                                 double hi);
std::optional<std::string> stringFlag(const CommandLine& cl, const std::string& name);
bool hasSwitch(const CommandLine& cl, const std::string& name);

}  // namespace apm::app
