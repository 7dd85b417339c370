// URDF: robot/'s parser (parseUrdf, as loadUrdfFile reads a file) on arbitrary text. Invariants:
// it never throws (errors are the result's text); a model it accepts is the one tree it promises:
// every joint's links exist, and from every link the parent joints lead to the root in fewer steps
// than there are links (no cycle hides beside the root).
#include <cstddef>
#include <cstdint>
#include <string>

#include "apm/robot/urdf.hpp"
#include "fuzz_check.hpp"

namespace {

void checkTree(const apm::robot::UrdfModel& model) {
  for (const auto& joint : model.joints)
    apm::fuzz::check(model.findLink(joint.parent_link) && model.findLink(joint.child_link),
                     "an accepted joint's links exist", joint.name);
  for (const auto& link : model.links) {
    std::string at = link.name;
    std::size_t steps = 0;
    while (const auto* joint = model.parentJoint(at)) {
      apm::fuzz::check(++steps < model.links.size(), "every link leads to the root", link.name);
      at = joint->parent_link;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto result = apm::robot::parseUrdf(std::string(reinterpret_cast<const char*>(data), size));
  if (result.ok()) checkTree(result.model);
  return 0;
}
