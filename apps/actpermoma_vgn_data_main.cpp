// actpermoma-vgn-data: VGN's training data labelled in our simulator, resumable (a thin main
// over apm_vgn_data; docs/vgn_data.md).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apm/experiments/vgn_data_cli.hpp"
#include "apm/experiments/vgn_data_run.hpp"

int main(int argc, char** argv) {
  try {
    const auto config = apm::experiments::parseVgnDataArgs({argv + 1, argv + argc});
    if (!config) {
      std::cout << apm::experiments::vgnDataUsage();
      return 0;
    }
    (void)apm::experiments::runVgnData(*config, std::cout);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "actpermoma-vgn-data: " << e.what() << "\n";
    return 1;
  }
}
