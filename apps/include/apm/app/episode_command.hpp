#pragma once
// `actpermoma episode`: one whole episode in the internal simulator, its outcome printed and its
// step-by-step log (every planning snapshot) written as JSON.
#include <ostream>
#include <string>

#include "apm/app/command_line.hpp"

namespace apm::app {

// Flags: --policy NAME --scene KIND --seed N [--views N] [--reachability PATH] [--out DIR].
int runEpisodeCommand(const CommandLine& cl, std::ostream& out, std::ostream& log);

}  // namespace apm::app
