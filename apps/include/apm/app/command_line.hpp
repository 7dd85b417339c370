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

// What one command of a multi-command tool accepts.
struct CommandOptions {
  std::vector<std::string> flags;     // take a value
  std::vector<std::string> switches;  // take none ("help" is always accepted)
};

// Parses against the options of the command named first, so an option of another command is
// rejected ("--arc-deg is not an option of 'episode'") instead of silently ignored. No command,
// or one not in `commands`, parses with no options but --help.
CommandLine parseCommandLine(const std::vector<std::string>& args,
                             const std::map<std::string, CommandOptions>& commands);

// Typed access; throw std::invalid_argument naming the flag when the value does not parse or
// lies outside [lo, hi].
std::optional<std::int64_t> intFlag(const CommandLine& cl, const std::string& name,
                                    std::int64_t lo, std::int64_t hi);
std::optional<double> doubleFlag(const CommandLine& cl, const std::string& name, double lo,
                                 double hi);
std::optional<std::string> stringFlag(const CommandLine& cl, const std::string& name);
bool hasSwitch(const CommandLine& cl, const std::string& name);

}  // namespace apm::app
