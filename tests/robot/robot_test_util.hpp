#pragma once
// The TIAGo++ model shared by the robot tests (loaded once from the shipped URDF).
#include <memory>

#include <gtest/gtest.h>

#include "apm/robot/tiago_model.hpp"

namespace apm::robot::test {

inline std::shared_ptr<const TiagoModel> model() {
  static const auto loaded = TiagoModel::load();
  EXPECT_TRUE(loaded.ok()) << loaded.error;
  return loaded.model;
}

}  // namespace apm::robot::test
