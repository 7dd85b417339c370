#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "apm/experiments/episode_result.hpp"
#include "apm/experiments/number_format.hpp"

namespace apm::experiments {
namespace {

TEST(EpisodeOutcome, NamesRoundTrip) {
  const char* names[] = {"success", "slipped", "collided", "missed", "no_ik", "no_arm_plan", "abort"};
  for (int i = 0; i < 7; ++i) {
    const auto o = static_cast<EpisodeOutcome>(i);
    EXPECT_STREQ(toString(o), names[i]);
    EXPECT_EQ(episodeOutcomeFromString(names[i]), o);
  }
}

TEST(EpisodeOutcome, UnknownNameIsAnErrorNamingIt) {
  try {
    (void)episodeOutcomeFromString("Success");  // case matters: the stored strings are exact
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Success'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)episodeOutcomeFromString(""), std::invalid_argument);
  EXPECT_THROW((void)toString(static_cast<EpisodeOutcome>(42)), std::invalid_argument);
}

TEST(EpisodeOutcome, GraspFailuresAreEverythingButSuccessAndAbort) {
  EXPECT_FALSE(isGraspFailure(EpisodeOutcome::Success));
  EXPECT_FALSE(isGraspFailure(EpisodeOutcome::Abort));
  for (const auto o : {EpisodeOutcome::Slipped, EpisodeOutcome::Collided, EpisodeOutcome::Missed,
                       EpisodeOutcome::NoIk, EpisodeOutcome::NoArmPlan})
    EXPECT_TRUE(isGraspFailure(o)) << toString(o);
}

TEST(CellLabel, DocumentedFormat) {
  EpisodeSpec s;
  EXPECT_EQ(cellLabel(s), "actpermoma");
  s.overrides.quality_threshold = 0.7;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.7");
  s.overrides = {};
  s.overrides.stable_window = 5;
  EXPECT_EQ(cellLabel(s), "actpermoma n_stab=5");
  s.overrides = {};
  s.overrides.ig_weight = 3.0;
  EXPECT_EQ(cellLabel(s), "actpermoma w_ig=3");
  s.overrides = {};
  s.overrides.momentum = 0.0;
  EXPECT_EQ(cellLabel(s), "actpermoma momentum=0");
  // Fixed order whatever the order they were set in.
  s.overrides.ig_weight = 0.2;
  s.overrides.stable_window = 5;
  s.overrides.quality_threshold = 0.9;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.9 n_stab=5 w_ig=0.2 momentum=0");
  s.policy = "naive";
  s.overrides = {};
  s.overrides.momentum = 700.0;
  EXPECT_EQ(cellLabel(s), "naive momentum=700");
}

TEST(CellLabel, ShortestRoundTripDecimals) {
  EpisodeSpec s;
  s.overrides.quality_threshold = 0.1 + 0.2;  // 0.30000000000000004: a different cell than 0.3
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.30000000000000004");
  s.overrides.quality_threshold = -0.0;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0");
  EXPECT_EQ(shortestDecimal(1e21), "1e+21");
  EXPECT_EQ(fixedDecimal(-0.04, 1), "0.0");
  EXPECT_EQ(fixedDecimal(2.25, 1), "2.2");
  EXPECT_EQ(fixedDecimal(92.6, 1), "92.6");
}

TEST(EpisodeValidation, SpecsAndResults) {
  EpisodeSpec s;
  EXPECT_EQ(validateEpisodeSpec(s), "");
  for (const std::string& p : policyNames()) {
    s.policy = p;
    EXPECT_EQ(validateEpisodeSpec(s), "") << p;
  }
  EXPECT_EQ(policyNames().size(), 6U);
  s.policy = "actpermoma_ig";
  EXPECT_NE(validateEpisodeSpec(s).find("policy"), std::string::npos);
  s.policy = "actpermoma";
  s.overrides.quality_threshold = 1.5;
  EXPECT_NE(validateEpisodeSpec(s).find("quality_threshold"), std::string::npos);
  s.overrides = {};
  s.overrides.stable_window = 0;
  EXPECT_NE(validateEpisodeSpec(s).find("stable_window"), std::string::npos);
  s.overrides = {};
  s.overrides.momentum = std::numeric_limits<double>::infinity();
  EXPECT_NE(validateEpisodeSpec(s).find("momentum"), std::string::npos);

  EpisodeResult r;
  EXPECT_EQ(validateEpisodeResult(r), "");
  r.steps = 5;
  r.attempts.push_back({7, 0.9, EpisodeOutcome::Success, "", EpisodeOutcome::Slipped, ""});
  EXPECT_NE(validateEpisodeResult(r).find("attempts[0].step"), std::string::npos);
  r.attempts[0].step = 4;
  r.attempts[0].quality = 1.5;
  EXPECT_NE(validateEpisodeResult(r).find("attempts[0].quality"), std::string::npos);
  r.attempts[0].quality = 0.9;
  r.attempts[0].physical = EpisodeOutcome::Abort;
  EXPECT_NE(validateEpisodeResult(r).find("attempts[0].physical"), std::string::npos);
  r.attempts[0].physical = EpisodeOutcome::Slipped;
  EXPECT_EQ(validateEpisodeResult(r), "");
  r.wall_s = std::nan("");
  EXPECT_NE(validateEpisodeResult(r).find("wall_s"), std::string::npos);
  r.wall_s = 1.0;
  r.views = -1;
  EXPECT_NE(validateEpisodeResult(r).find("views"), std::string::npos);
  r.views = 3;
  r.spec.overrides.ig_weight = -1.0;
  EXPECT_NE(validateEpisodeResult(r).find("spec.overrides.ig_weight"), std::string::npos);
}

}  // namespace
}  // namespace apm::experiments
