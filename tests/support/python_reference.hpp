#pragma once
// The Python side of the tests that compare C++ with a reference (scripts/vgn: VGN's network in
// PyTorch, SciPy's filters, NumPy reading our files): Debian's interpreter, which has
// python3-torch, python3-scipy and python3-numpy (scripts/setup-deps); APM_PYTHON overrides it.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace apm::test {

inline std::string referencePython() {
  if (const char* p = std::getenv("APM_PYTHON")) return p;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

// scripts/vgn/make_reference.py OUT_DIR --seed N (seeded weights in VGN's format and converted,
// a grid, torch's outputs); its output goes to OUT_DIR/log.txt. The command's exit status.
inline int makeVgnReference(const std::filesystem::path& out_dir, int seed) {
  const std::string cmd = referencePython() + " " + APM_SOURCE_DIR + "/scripts/vgn/make_reference.py " +
                          out_dir.string() + " --seed " + std::to_string(seed) + " > " +
                          (out_dir / "log.txt").string() + " 2>&1";
  return std::system(cmd.c_str());
}

}  // namespace apm::test
