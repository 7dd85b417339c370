#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "apm/experiments/paper_tables.hpp"
#include "apm/experiments/report.hpp"
#include "apm/experiments/report_csv.hpp"
#include "apm/experiments/report_files.hpp"
#include "apm/experiments/report_markdown.hpp"
#include "apm/experiments/report_provenance.hpp"
#include "apm/experiments/report_svg.hpp"
#include "temp_dir.hpp"

namespace apm::experiments {
namespace {

using O = EpisodeOutcome;

EpisodeResult episode(const std::string& policy, sim::SceneKind kind, std::uint64_t seed, O outcome) {
  EpisodeResult r;
  r.spec.policy = policy;
  r.spec.scene_kind = kind;
  r.spec.seed = seed;
  r.outcome = outcome;
  r.detail = "ok";
  r.base_distance_m = 2.0 + 0.2 * static_cast<double>(seed);
  r.views = static_cast<int>(seed % 4) + 3;
  r.steps = 2;
  if (outcome != O::Abort) r.attempts.push_back({1, 0.9, outcome, "judged", outcome, "judged"});
  r.plan_ms_mean = 10.0 + static_cast<double>(seed);
  r.plan_ms_max = 50.0;
  r.wall_s = 30.0 + static_cast<double>(seed);
  r.config_json = "{}";
  return r;
}

// Simple/naive: 10 episodes, 5 success, 2 abort, 3 grasp failures. Complex: actpermoma (3),
// actpermoma q=0.7 (1). Complex hard: breyer (2), one with a detail that needs CSV quoting.
std::vector<EpisodeResult> fixedSet() {
  std::vector<EpisodeResult> v;
  const O naive[] = {O::Success, O::Abort, O::Success, O::Slipped, O::Success,
                     O::Collided, O::Success, O::Abort, O::NoIk, O::Success};
  for (std::uint64_t s = 0; s < 10; ++s) v.push_back(episode("naive", sim::SceneKind::Simple, s, naive[s]));
  v.push_back(episode("actpermoma", sim::SceneKind::Complex, 0, O::Success));
  v.push_back(episode("actpermoma", sim::SceneKind::Complex, 1, O::Abort));
  v.push_back(episode("actpermoma", sim::SceneKind::Complex, 2, O::Success));
  EpisodeResult q = episode("actpermoma", sim::SceneKind::Complex, 0, O::Success);
  q.spec.overrides.quality_threshold = 0.7;
  v.push_back(q);
  v.push_back(episode("breyer", sim::SceneKind::ComplexHard, 0, O::Missed));
  EpisodeResult quoted = episode("breyer", sim::SceneKind::ComplexHard, 1, O::NoArmPlan);
  quoted.detail = "no plan, \"RRTConnect\" timed out";
  quoted.config_json = R"({"a":1,"b":"x"})";
  v.push_back(quoted);
  return v;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool hasLine(const std::string& text, const std::string& line) {
  const auto ls = lines(text);
  return std::find(ls.begin(), ls.end(), line) != ls.end();
}

TEST(Report, SummarizeCountsRatesAndMoments) {
  const auto cells = summarize(fixedSet());
  ASSERT_EQ(cells.size(), 4U);
  EXPECT_EQ(cells[0].cell, "naive");
  EXPECT_EQ(cells[1].cell, "actpermoma");
  EXPECT_EQ(cells[2].cell, "actpermoma q=0.7");
  EXPECT_EQ(cells[3].cell, "breyer");
  const CellSummary& n = cells[0];
  EXPECT_EQ(n.n, 10U);
  EXPECT_EQ(n.success.count, 5U);
  EXPECT_DOUBLE_EQ(n.success.percent, 50.0);
  EXPECT_NEAR(n.success.lo_percent, 23.65931, 1e-4);
  EXPECT_EQ(n.abort.count, 2U);
  EXPECT_EQ(n.grasp_failure.count, 3U);
  EXPECT_NEAR(n.grasp_failure.hi_percent, 60.32219, 1e-4);
  EXPECT_NEAR(n.base_distance_m.mean, 2.9, 1e-12);
  EXPECT_NEAR(n.base_distance_m.std, 0.60553007, 1e-8);
  EXPECT_NEAR(n.views.mean, 4.3, 1e-12);
  EXPECT_DOUBLE_EQ(n.plan_ms_per_step, 14.5);
  EXPECT_DOUBLE_EQ(n.wall_s_mean, 34.5);
  EXPECT_EQ(n.outcomes[static_cast<std::size_t>(O::Slipped)], 1U);
  EXPECT_EQ(n.outcomes[static_cast<std::size_t>(O::NoArmPlan)], 0U);
  EXPECT_TRUE(std::isnan(cells[2].base_distance_m.std));  // one episode: no sample std
}

TEST(Report, PlanningTimeIsWeightedBySteps) {
  std::vector<EpisodeResult> v = {episode("naive", sim::SceneKind::Simple, 0, O::Success),
                                  episode("naive", sim::SceneKind::Simple, 1, O::Success)};
  v[0].steps = 1;   // 10 ms
  v[1].steps = 3;   // 11 ms
  EXPECT_DOUBLE_EQ(summarize(v)[0].plan_ms_per_step, (10.0 + 3 * 11.0) / 4.0);
}

TEST(Report, RowOrderFollowsThePaper) {
  std::vector<EpisodeResult> v;
  for (const char* p : {"actpermoma_no_weights", "breyer", "actpermoma", "random", "naive",
                               "actpermoma_ig_only"})
    v.push_back(episode(p, sim::SceneKind::Complex, 0, O::Success));
  const auto add = [&v](auto set) {
    EpisodeResult r = episode("actpermoma", sim::SceneKind::Complex, 0, O::Success);
    set(r.spec.overrides);
    v.push_back(r);
  };
  add([](PolicyOverrides& o) { o.momentum = 700.0; });
  add([](PolicyOverrides& o) { o.momentum = 0.0; });
  add([](PolicyOverrides& o) { o.stable_window = 5; });
  add([](PolicyOverrides& o) { o.quality_threshold = 0.9; });
  add([](PolicyOverrides& o) { o.quality_threshold = 0.7; });
  add([](PolicyOverrides& o) { o.ig_weight = 3.0; });
  v.push_back(episode("naive", sim::SceneKind::Simple, 0, O::Success));
  std::vector<std::string> order;
  for (const auto& c : summarize(v)) order.push_back(c.cell);
  const std::vector<std::string> expected = {
      "naive", "naive", "random", "breyer", "actpermoma", "actpermoma q=0.7", "actpermoma q=0.9",
      "actpermoma n_stab=5", "actpermoma w_ig=3", "actpermoma momentum=0", "actpermoma momentum=700",
      "actpermoma_ig_only", "actpermoma_no_weights"};
  EXPECT_EQ(order, expected);
}

TEST(Report, OutputsDoNotDependOnInputOrder) {
  std::vector<EpisodeResult> v = fixedSet();
  const std::string md = markdownReport(summarize(v));
  const std::string svg = ratesSvg(summarize(v));
  const std::string csv = episodesCsv(v);
  const std::string sum = summaryCsv(summarize(v));
  std::mt19937 rng(3);
  for (int i = 0; i < 5; ++i) {
    std::shuffle(v.begin(), v.end(), rng);
    EXPECT_EQ(markdownReport(summarize(v)), md);
    EXPECT_EQ(ratesSvg(summarize(v)), svg);
    EXPECT_EQ(episodesCsv(v), csv);
    EXPECT_EQ(summaryCsv(summarize(v)), sum);
  }
}

TEST(ReportCsv, QuotingAndEpisodeRows) {
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
  const std::string csv = episodesCsv(fixedSet());
  const auto ls = lines(csv);
  ASSERT_EQ(ls.size(), 1U + 16U);
  EXPECT_EQ(ls[0],
            "scene_kind,cell,policy,seed,quality_threshold,stable_window,ig_weight,momentum,"
            "criterion,detector,preset,grasp_rule,baseline_arms,exec_check,grasp_choice,table_check,max_views,outcome,"
            "detail,views,base_distance_m,steps,grasp_attempts,grasp_quality,"
            "plan_ms_mean,plan_ms_max,wall_s,attempts_json,config_json");
  const std::string success_attempt =
      "\"[{\"\"physical\"\":\"\"success\"\",\"\"physical_detail\"\":\"\"judged\"\",\"\"quality\"\":0.9,"
      "\"\"reference\"\":\"\"success\"\",\"\"reference_detail\"\":\"\"judged\"\",\"\"step\"\":1}]\"";
  // The setup's columns are what the episode resolved to (the reference preset by default).
  const std::string setup = "geometric,reference,any,reference,false,best_reach,false,30,";
  EXPECT_EQ(ls[1], "simple,naive,naive,0,,,,,reference," + setup + "success,ok,3,2,2,1,0.9,10,50,30," +
                       success_attempt + ",{}");
  EXPECT_TRUE(hasLine(csv, "complex,actpermoma q=0.7,actpermoma,0,0.7,,,,reference," + setup +
                           "success,ok,3,2,2,1,"
                           "0.9,10,50,30," + success_attempt + ",{}"));
  EXPECT_EQ(ls.back(),
            "complex_hard,breyer,breyer,1,,,,,reference,geometric,reference,side_only,reference,"
            "false,best_reach,false,40,no_arm_plan,\"no plan, \"\"RRTConnect\"\" "
            "timed out\",4,2.2,2,1,0.9,11,50,31,"
            "\"[{\"\"physical\"\":\"\"no_arm_plan\"\",\"\"physical_detail\"\":\"\"judged\"\",\"\"quality\"\":0.9,"
            "\"\"reference\"\":\"\"no_arm_plan\"\",\"\"reference_detail\"\":\"\"judged\"\",\"\"step\"\":1}]\","
            "\"{\"\"a\"\":1,\"\"b\"\":\"\"x\"\"}\"");
}

TEST(ReportCsv, SummaryRows) {
  const std::string csv = summaryCsv(summarize(fixedSet()));
  const auto ls = lines(csv);
  ASSERT_EQ(ls.size(), 5U);
  EXPECT_EQ(ls[0],
            "scene_kind,cell,policy,n,sr_pct,sr_lo95_pct,sr_hi95_pct,ar_pct,ar_lo95_pct,ar_hi95_pct,"
            "gfr_pct,gfr_lo95_pct,gfr_hi95_pct,d_total_mean_m,d_total_std_m,v_total_mean,v_total_std,"
            "plan_ms_per_step,wall_s_mean,success,slipped,collided,missed,no_ik,no_arm_plan,abort");
  EXPECT_EQ(ls[1],
            "simple,naive,naive,10,50.0000,23.6593,76.3407,20.0000,5.6682,50.9838,30.0000,10.7791,"
            "60.3222,2.9000,0.6055,4.3000,1.1595,14.5000,34.5000,5,1,1,0,1,0,2");
  // One episode: the std fields are empty, not 0.
  EXPECT_EQ(ls[3].rfind("complex,actpermoma q=0.7,actpermoma,1,100.0000,", 0), 0U) << ls[3];
  EXPECT_NE(ls[3].find(",2.0000,,3.0000,,"), std::string::npos) << ls[3];
}

TEST(ReportMarkdown, LaidOutLikeThePaperWithItsNumbers) {
  const std::string md = markdownReport(summarize(fixedSet()));
  const auto ls = lines(md);
  ASSERT_FALSE(ls.empty());
  EXPECT_EQ(ls[0], "# ActPerMoMa reproduction: results");
  // Sections in scene order.
  const auto at = [&md](const std::string& s) { return md.find(s); };
  ASSERT_NE(at("\n## Simple scenes\n"), std::string::npos);
  ASSERT_NE(at("\n## Complex scenes\n"), std::string::npos);
  ASSERT_NE(at("\n## Complex scenes (hard grasps)\n"), std::string::npos);
  EXPECT_LT(at("## Simple scenes"), at("## Complex scenes\n"));
  EXPECT_LT(at("## Complex scenes\n"), at("## Complex scenes (hard grasps)"));
  EXPECT_TRUE(hasLine(md,
                      "| Approach | n | SR (%) ↑ | AR (%) ↓ | GFR (%) ↓ | d_total (m) ↓ | v_total ↓ | "
                      "Paper row | SR | AR | GFR | d_total | v_total |"));
  EXPECT_TRUE(hasLine(md,
                      "| naive | 10 | 50.0 [23.7, 76.3] | 20.0 [5.7, 51.0] | 30.0 [10.8, 60.3] | "
                      "2.90 ± 0.61 | 4.30 ± 1.16 | Naive (Table II) | 95.2 | 1.2 | 3.6 | "
                      "1.36 ± 0.28 | 5.93 ± 3.77 |"));
  // The default ActPerMoMa on complex scenes is in both tables, with different numbers.
  EXPECT_NE(md.find("| ActPerMoMa (ours) (Table II) | 92.6 | 2.2 | 5.2 | 4.57 ± 2.51 | 16.20 ± 8.65 |"),
            std::string::npos);
  EXPECT_TRUE(hasLine(md,
                      "| ″ |  |  |  |  |  |  | ActPerMoMa [†] (Table I) | 92.6 | 1.8 | 5.6 | "
                      "4.31 ± 2.27 | 15.60 ± 8.39 |"));
  EXPECT_NE(md.find("| actpermoma q=0.7 | 1 | 100.0 [20.7, 100.0] | 0.0 [0.0, 79.3] | "
                    "0.0 [0.0, 79.3] | 2.00 ± – | 3.00 ± – | ActPerMoMa-Quality (0.7) (Table I) | "
                    "91.4 | 0.6 | 8.0 | 4.57 ± 2.39 | 16.47 ± 8.78 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| breyer | 2 | 0.0 [0.0, 65.8] | 0.0 [0.0, 65.8] | 100.0 [34.2, 100.0] |"),
            std::string::npos)
      << md;
  EXPECT_TRUE(hasLine(md, "| naive | 5 | 1 | 1 | 0 | 1 | 0 | 2 | 14.5 | 34.5 |"));
}

TEST(ReportMarkdown, CellsWithoutAPaperRowShowDashes) {
  std::vector<EpisodeResult> v = {episode("random", sim::SceneKind::Simple, 0, O::Success)};
  v[0].spec.overrides.momentum = 5.0;
  const std::string md = markdownReport(summarize(v));
  EXPECT_NE(md.find("| random momentum=5 | 1 |"), std::string::npos);
  EXPECT_NE(md.find("| – | – | – | – | – | – |"), std::string::npos);
  EXPECT_EQ(md.find("## Complex"), std::string::npos);
}

TEST(ReportSvg, BarsWithWilsonErrorBars) {
  const std::string svg = ratesSvg(summarize(fixedSet()));
  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0U);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  const auto count = [&svg](const std::string& s) {
    std::size_t n = 0;
    for (std::size_t p = svg.find(s); p != std::string::npos; p = svg.find(s, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<g class=\"panel\""), 3U);
  EXPECT_EQ(count("</g>"), 3U);
  EXPECT_EQ(count("fill=\"#2a9d8f\""), 1U + 4U);  // legend + one SR bar per cell
  EXPECT_EQ(count("fill=\"#e76f51\""), 1U + 4U);
  EXPECT_EQ(count("stroke-width=\"1\""), 3U * 3U * 4U);  // whisker and two caps per bar
  EXPECT_EQ(count("<text"), count("</text>"));
  EXPECT_NE(svg.find("<title>naive SR 50.0% [23.7, 76.3], n=10</title>"), std::string::npos);
  // naive's SR whisker in the first panel: 0 % at y = 240, 100 % at y = 80.
  EXPECT_NE(svg.find("<line x1=\"77.0\" y1=\"202.1\" x2=\"77.0\" y2=\"117.9\" stroke=\"black\" stroke-width=\"1\"/>"),
            std::string::npos);
  EXPECT_NE(svg.find(">Complex scenes (hard grasps)</text>"), std::string::npos);
}

TEST(ReportFiles, WritesEveryFile) {
  const test::TempDir dir;
  const auto out = dir / "report" / "nested";
  writeReportFiles(out, fixedSet());
  for (const char* name : {"episodes.csv", "summary.csv", "results.md", "configs.json", "rates.svg"}) {
    ASSERT_TRUE(std::filesystem::is_regular_file(out / name)) << name;
    EXPECT_GT(std::filesystem::file_size(out / name), 100U) << name;
    EXPECT_FALSE(std::filesystem::exists(out / (std::string(name) + ".tmp")));
  }
  std::ifstream md(out / "results.md");
  const std::string text{std::istreambuf_iterator<char>(md), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text, markdownReport(summarize(fixedSet())) +
                      provenanceMarkdown(provenanceOf(fixedSet())));
}

TEST(PaperTables, NumbersAndKeys) {
  EXPECT_EQ(paperRows().size(), 12U + 13U);
  const auto naive = paperRowsFor("naive", sim::SceneKind::Simple);
  ASSERT_EQ(naive.size(), 1U);
  EXPECT_EQ(naive[0].sr, 95.2);
  EXPECT_EQ(naive[0].ar, 1.2);
  EXPECT_EQ(naive[0].gfr, 3.6);
  EXPECT_EQ(naive[0].d_mean, 1.36);
  EXPECT_EQ(naive[0].d_std, 0.28);
  EXPECT_EQ(naive[0].v_mean, 5.93);
  EXPECT_EQ(naive[0].v_std, 3.77);
  const auto apm = paperRowsFor("actpermoma", sim::SceneKind::Complex);
  ASSERT_EQ(apm.size(), 2U);
  EXPECT_STREQ(apm[0].table, "Table II");
  EXPECT_EQ(apm[1].ar, 1.8);
  EXPECT_TRUE(paperRowsFor("actpermoma q=0.7", sim::SceneKind::Simple).empty());
  const auto random_hard = paperRowsFor("random", sim::SceneKind::ComplexHard);
  ASSERT_EQ(random_hard.size(), 1U);
  EXPECT_EQ(random_hard[0].sr, 24.6);
  EXPECT_EQ(random_hard[0].v_std, 11.07);

  // The keys are what cellLabel makes of Table I's settings.
  const auto key = [](auto set) {
    EpisodeSpec s;
    set(s.overrides);
    return cellLabel(s);
  };
  for (const std::string& cell :
       {key([](PolicyOverrides& o) { o.quality_threshold = 0.7; }),
        key([](PolicyOverrides& o) { o.quality_threshold = 0.9; }),
        key([](PolicyOverrides& o) { o.stable_window = 1; }),
        key([](PolicyOverrides& o) { o.stable_window = 5; }),
        key([](PolicyOverrides& o) { o.ig_weight = 3.0; }),
        key([](PolicyOverrides& o) { o.ig_weight = 0.2; }),
        key([](PolicyOverrides& o) { o.momentum = 0.0; }),
        key([](PolicyOverrides& o) { o.momentum = 700.0; })})
    EXPECT_EQ(paperRowsFor(cell, sim::SceneKind::Complex).size(), 1U) << cell;
  for (const PaperRow& r : paperRows()) {
    EXPECT_GE(r.sr + r.ar + r.gfr, 99.0) << r.approach;  // the paper's own rows sum to ~100
    EXPECT_LE(r.sr + r.ar + r.gfr, 101.0 + 1e-9) << r.approach;
  }
}

}  // namespace
}  // namespace apm::experiments
