// The grasp detector as a dimension of the experiments: its names, the cell labels (the geometric
// default keeps today's), a sweep over both detectors giving separate cells that the store keeps
// apart and reads back, the spec's JSON, and a results file of the schema before the detector
// column read as geometric.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include <sqlite3.h>

#include "apm/experiments/episode_json.hpp"
#include "apm/experiments/result_store.hpp"
#include "apm/experiments/sweep.hpp"
#include "synthetic_episode.hpp"
#include "sqlite_exec.hpp"
#include "temp_dir.hpp"

namespace apm::experiments {
namespace {

using test::syntheticEpisode;
using test::TempDir;

using test::execSql;

TEST(GraspDetectorKind, NamesRoundTripAndUnknownOnesAreNamed) {
  for (const std::string& name : graspDetectorNames())
    EXPECT_EQ(toString(graspDetectorFromString(name)), name);
  EXPECT_EQ(graspDetectorNames(), (std::vector<std::string>{"geometric", "vgn"}));
  try {
    (void)graspDetectorFromString("learnt");
    FAIL() << "accepted 'learnt'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'learnt'"), std::string::npos) << e.what();
  }
}

TEST(GraspDetectorKind, LabelsAddVgnAndKeepTheGeometricOnes) {
  EpisodeSpec s;
  s.policy = "actpermoma";
  EXPECT_EQ(cellLabel(s), "actpermoma");
  s.detector = GraspDetectorKind::Vgn;
  EXPECT_EQ(cellLabel(s), "actpermoma vgn");
  s.criterion = SuccessCriterion::Physical;
  EXPECT_EQ(cellLabel(s), "actpermoma physical vgn");
  s.overrides.quality_threshold = 0.7;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.7 physical vgn");
  s.detector = GraspDetectorKind::Geometric;
  EXPECT_EQ(cellLabel(s), "actpermoma q=0.7 physical");
}

TEST(GraspDetectorKind, SpecJsonCarriesTheDetectorAndDefaultsToGeometric) {
  EpisodeSpec s;
  s.policy = "naive";
  s.seed = 4;
  s.detector = GraspDetectorKind::Vgn;
  const nlohmann::json j = toJson(s);
  EXPECT_EQ(j["detector"], "vgn");
  EXPECT_EQ(episodeSpecFromJson(j), s);
  EXPECT_EQ(episodeSpecFromJson(nlohmann::json::parse(
                R"({"policy":"naive","scene_kind":"simple","seed":3})"))
                .detector,
            GraspDetectorKind::Geometric);
  try {
    (void)episodeSpecFromJson(nlohmann::json::parse(
        R"({"policy":"naive","scene_kind":"simple","seed":3,"detector":"learnt"})"));
    FAIL() << "accepted detector 'learnt'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("detector"), std::string::npos) << e.what();
  }
}

SweepGrid bothDetectors() {
  SweepGrid g;
  g.policies = {"naive", "actpermoma"};
  g.scene_kinds = {sim::SceneKind::Simple};
  g.seeds = 3;
  g.criteria = {SuccessCriterion::Reference, SuccessCriterion::Physical};
  g.detectors = {GraspDetectorKind::Geometric, GraspDetectorKind::Vgn};
  return g;
}

TEST(SweepWithDetectors, EachDetectorIsACellOfItsOwn) {
  const SweepPlan plan = SweepPlan::fromGrid(bothDetectors());
  ASSERT_EQ(plan.size(), 2U * 2U * 2U * 3U);
  std::set<std::string> cells;
  for (const EpisodeSpec& s : plan.specs) cells.insert(cellLabel(s));
  EXPECT_EQ(cells, (std::set<std::string>{"naive", "naive vgn", "actpermoma", "actpermoma vgn",
                                          "naive physical", "naive physical vgn",
                                          "actpermoma physical", "actpermoma physical vgn"}));
  // The geometric-only plan is the one a grid without detectors gives (same fingerprint).
  SweepGrid geometric = bothDetectors();
  geometric.detectors = {GraspDetectorKind::Geometric};
  SweepGrid unset = bothDetectors();
  unset.detectors = SweepGrid{}.detectors;
  EXPECT_EQ(SweepPlan::fromGrid(geometric).fingerprint(), SweepPlan::fromGrid(unset).fingerprint());
  EXPECT_NE(SweepPlan::fromGrid(geometric).fingerprint(), plan.fingerprint());

  SweepGrid none = bothDetectors();
  none.detectors.clear();
  EXPECT_NE(none.validate().find("detector"), std::string::npos) << none.validate();
}

TEST(SweepWithDetectors, TheStoreKeepsTheCellsApartAndReadsTheDetectorBack) {
  const TempDir dir;
  ResultStore store(dir / "r.db");
  const SweepPlan plan = SweepPlan::fromGrid(bothDetectors());
  SweepOptions options;
  options.threads = 2;
  const SweepSummary s =
      runSweep(plan, store, [](const EpisodeSpec& spec) { return syntheticEpisode(spec, false); },
               options);
  EXPECT_EQ(s.done, plan.size());
  EXPECT_EQ(s.failed, 0U);
  std::size_t vgn = 0;
  for (const EpisodeResult& r : store.all()) {
    vgn += r.spec.detector == GraspDetectorKind::Vgn ? 1 : 0;
    EXPECT_EQ(r.spec.detector == GraspDetectorKind::Vgn,
              cellLabel(r.spec).ends_with(" vgn"))
        << cellLabel(r.spec);
  }
  EXPECT_EQ(vgn, plan.size() / 2);
  ResultFilter only;
  only.cell_label = "actpermoma vgn";
  EXPECT_EQ(store.query(only).size(), 3U);
  // Run again: everything is there already.
  EXPECT_EQ(runSweep(plan, store, [](const EpisodeSpec& spec) { return syntheticEpisode(spec, false); },
                     options)
                .skipped,
            plan.size());
}

TEST(ResultStoreSchema, AVersion2FileIsUpgradedItsRowsGeometric) {
  const TempDir dir;
  const auto path = dir / "v2.db";
  // What version 2 wrote: the table without the detector (and setup) columns.
  execSql(path, R"sql(
CREATE TABLE episodes (
  id INTEGER PRIMARY KEY, sweep_key TEXT NOT NULL, cell_label TEXT NOT NULL, policy TEXT NOT NULL,
  scene_kind TEXT NOT NULL, seed INTEGER NOT NULL, quality_threshold REAL, stable_window INTEGER,
  ig_weight REAL, momentum REAL, outcome TEXT NOT NULL, detail TEXT NOT NULL,
  views INTEGER NOT NULL, base_distance_m REAL NOT NULL, steps INTEGER NOT NULL,
  grasp_attempts INTEGER NOT NULL, grasp_quality REAL NOT NULL, plan_ms_mean REAL NOT NULL,
  plan_ms_max REAL NOT NULL, wall_s REAL NOT NULL, criterion TEXT NOT NULL,
  attempts_json TEXT NOT NULL, config_json TEXT NOT NULL, UNIQUE (cell_label, scene_kind, seed));
INSERT INTO episodes VALUES (1, 'k', 'naive', 'naive', 'simple', 9, NULL, NULL, NULL, NULL,
  'success', 'lifted', 5, 1.0, 5, 0, 0.0, 1.0, 2.0, 3.0, 'reference', '[]', '{}');
PRAGMA user_version = 2;
)sql");
  EpisodeSpec spec;
  spec.policy = "naive";
  spec.seed = 9;
  {
    const ResultStore store(path, ResultStore::Open::ExistingOnly);
    const auto rows = store.all();
    ASSERT_EQ(rows.size(), 1U);
    EXPECT_EQ(rows[0].spec.detector, GraspDetectorKind::Geometric);  // as every version-2 episode ran
    EXPECT_EQ(rows[0].spec.overrides.baseline_arms, BaselineArms::Ranked);
    EXPECT_EQ(rows[0].outcome, EpisodeOutcome::Success);
    EXPECT_EQ(rows[0].detail, "lifted");
  }
  ResultStore store(path);  // upgraded once: opens as the current version
  EpisodeSpec vgn = spec;
  vgn.detector = GraspDetectorKind::Vgn;
  store.insert(syntheticEpisode(vgn, false), "k");
  EXPECT_TRUE(store.contains(vgn));
  EXPECT_FALSE(store.contains(spec));  // the old row ran another setup
  EXPECT_EQ(store.size(), 2U);
}

}  // namespace
}  // namespace apm::experiments
