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

TEST(CellLabel, SetupOverridesThenPresetThenCriterionThenDetector) {
  EpisodeSpec s;
  s.overrides.max_views = 40;
  s.overrides.grasp_rule = GraspRule::SideOnly;
  s.overrides.baseline_arms = BaselineArms::Ranked;
  s.overrides.exec_check = false;
  s.overrides.quality_threshold = 0.7;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.7 views=40 rule=side_only arms=ranked exec_check=off");
  s.overrides = {};
  s.preset = Preset::Robot;
  s.criterion = SuccessCriterion::Physical;
  s.detector = GraspDetectorKind::Vgn;
  s.overrides.exec_check = true;
  EXPECT_EQ(cellLabel(s), "actpermoma exec_check=on robot physical vgn");
  s.overrides.grasp_choice = core::GraspChoice::BestQualityReachable;
  EXPECT_EQ(cellLabel(s), "actpermoma exec_check=on choice=best_quality_reachable robot physical vgn");
  s.overrides.table_check = true;
  EXPECT_EQ(cellLabel(s),
            "actpermoma exec_check=on choice=best_quality_reachable table_check=on robot physical vgn");
}

TEST(EpisodeSetup, PresetsPerSceneKindAndOverridesOverThem) {
  using enum sim::SceneKind;
  for (const Preset p : {Preset::Reference, Preset::Robot}) {
    // The hard cell is side grasps only with 40 views, whatever the preset: that is the kind.
    EXPECT_EQ(presetSetup(p, ComplexHard).grasp_rule, GraspRule::SideOnly);
    EXPECT_EQ(presetSetup(p, ComplexHard).max_views, 40);
    for (const auto kind : {Simple, Complex, ComplexOccluded}) {
      EXPECT_EQ(presetSetup(p, kind).grasp_rule, GraspRule::Any);
      EXPECT_EQ(presetSetup(p, kind).max_views, 30);
    }
  }
  const EpisodeSetup ref = presetSetup(Preset::Reference, Complex);
  EXPECT_EQ(ref.baseline_arms, BaselineArms::Reference);
  EXPECT_FALSE(ref.exec_check);
  EXPECT_FALSE(ref.top_grasps_dropped_in_detector);
  EXPECT_TRUE(ref.vgn_reference_postprocess);
  const EpisodeSetup robot = presetSetup(Preset::Robot, Complex);
  EXPECT_EQ(robot.baseline_arms, BaselineArms::Ranked);
  EXPECT_TRUE(robot.exec_check);
  EXPECT_TRUE(robot.top_grasps_dropped_in_detector);
  EXPECT_FALSE(robot.vgn_reference_postprocess);

  EpisodeSpec spec;
  spec.scene_kind = ComplexHard;
  EXPECT_EQ(resolvedSetup(spec), presetSetup(Preset::Reference, ComplexHard));
  spec.overrides.grasp_rule = GraspRule::Any;
  spec.overrides.max_views = 30;
  spec.overrides.exec_check = true;
  spec.overrides.baseline_arms = BaselineArms::Ranked;
  EXPECT_EQ(ref.grasp_choice, core::GraspChoice::BestReach);
  EXPECT_EQ(robot.grasp_choice, core::GraspChoice::BestReach);
  EXPECT_FALSE(ref.table_check);
  spec.overrides.table_check = true;
  EXPECT_TRUE(resolvedSetup(spec).table_check);
  spec.overrides.grasp_choice = core::GraspChoice::BestQualityReachable;
  EXPECT_EQ(resolvedSetup(spec).grasp_choice, core::GraspChoice::BestQualityReachable);
  EXPECT_EQ(graspChoiceFromString(toString(core::GraspChoice::BestQualityReachable)),
            core::GraspChoice::BestQualityReachable);
  EXPECT_THROW((void)graspChoiceFromString("quality"), std::invalid_argument);
  const EpisodeSetup s = resolvedSetup(spec);
  EXPECT_EQ(s.grasp_rule, GraspRule::Any);
  EXPECT_EQ(s.max_views, 30);
  EXPECT_TRUE(s.exec_check);
  EXPECT_EQ(s.baseline_arms, BaselineArms::Ranked);
}

TEST(EpisodeSetup, TheGraspRuleSaysWhichPoliciesDropTopGrasps) {
  for (const std::string& p : policyNames()) {
    EXPECT_FALSE(dropsTopGrasps(GraspRule::Any, p)) << p;
    EXPECT_TRUE(dropsTopGrasps(GraspRule::SideOnly, p)) << p;
    EXPECT_EQ(dropsTopGrasps(GraspRule::ActPerMoMaSideOnly, p), p.rfind("actpermoma", 0) == 0) << p;
  }
}

TEST(EpisodeSetup, NamesRoundTripAndUnknownNamesAreNamed) {
  for (const std::string& n : graspRuleNames()) EXPECT_EQ(toString(graspRuleFromString(n)), n);
  for (const std::string& n : baselineArmsNames()) EXPECT_EQ(toString(baselineArmsFromString(n)), n);
  for (const std::string& n : presetNames()) EXPECT_EQ(toString(presetFromString(n)), n);
  try {
    (void)graspRuleFromString("top_only");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown grasp rule 'top_only' (known: any, side_only, actpermoma_side_only)");
  }
  EXPECT_THROW((void)presetFromString("paper"), std::invalid_argument);
  EXPECT_THROW((void)baselineArmsFromString(""), std::invalid_argument);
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
  s.overrides = {};
  s.overrides.max_views = 0;
  EXPECT_NE(validateEpisodeSpec(s).find("overrides.max_views"), std::string::npos);
  s.overrides.max_views = 1001;
  EXPECT_NE(validateEpisodeSpec(s).find("overrides.max_views"), std::string::npos);
  s.overrides = {};
  s.overrides.grasp_rule = static_cast<GraspRule>(9);
  EXPECT_NE(validateEpisodeSpec(s).find("overrides.grasp_rule"), std::string::npos);
  s.overrides = {};
  s.preset = static_cast<Preset>(5);
  EXPECT_NE(validateEpisodeSpec(s).find("preset"), std::string::npos);
  s.preset = Preset::Reference;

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
