// actpermoma-ig: rear-side IG of camera views over a saved grid, printed as JSON (a thin main over
// apm::app::igToolMain; the request format is documented in apm/app/ig_tool.hpp).
#include <iostream>
#include <string>
#include <vector>

#include "apm/app/ig_tool.hpp"

int main(int argc, char** argv) {
  return apm::app::igToolMain(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
