// actpermoma-server: the planning server (REST now; episodes, WebSocket and the UI to come), a
// thin main over apm_app.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apm/app/server_command.hpp"

int main(int argc, char** argv) {
  try {
    return apm::app::runServerCommand(std::vector<std::string>(argv + 1, argv + argc), std::cout,
                                      std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "actpermoma-server: " << e.what() << "\n";
    return 1;
  }
}
