#include "apm/experiments/paper_tables.hpp"

namespace apm::experiments {

const std::vector<PaperRow>& paperRows() {
  using K = sim::SceneKind;
  static const std::vector<PaperRow> rows = {
      // Table II: Comparison with baselines.
      {"Table II", "Naive", "naive", K::Simple, 95.2, 1.2, 3.6, 1.36, 0.28, 5.93, 3.77},
      {"Table II", "Random", "random", K::Simple, 93.2, 5.0, 1.8, 4.38, 1.98, 15.24, 6.47},
      {"Table II", "Breyer et al. [2]", "breyer", K::Simple, 92.0, 8.0, 0.0, 3.71, 1.78, 12.56, 6.12},
      {"Table II", "ActPerMoMa (ours)", "actpermoma", K::Simple, 95.4, 1.4, 3.2, 3.59, 1.69, 12.67, 5.39},
      {"Table II", "Naive", "naive", K::Complex, 86.8, 2.6, 10.6, 1.55, 0.45, 8.72, 8.89},
      {"Table II", "Random", "random", K::Complex, 90.4, 5.8, 3.2, 3.97, 1.56, 13.98, 5.39},
      {"Table II", "Breyer et al. [2]", "breyer", K::Complex, 90.0, 6.0, 4.0, 3.32, 1.47, 12.32, 6.13},
      {"Table II", "ActPerMoMa (ours)", "actpermoma", K::Complex, 92.6, 2.2, 5.2, 4.57, 2.51, 16.20, 8.65},
      {"Table II", "Naive", "naive", K::ComplexHard, 43.8, 49.2, 7.0, 6.06, 3.81, 27.25, 13.95},
      {"Table II", "Random", "random", K::ComplexHard, 24.6, 68.4, 7.0, 3.82, 2.23, 16.29, 11.07},
      {"Table II", "Breyer et al. [2]", "breyer", K::ComplexHard, 47.2, 48.8, 4.0, 5.11, 3.83, 24.03, 14.88},
      {"Table II", "ActPerMoMa (ours)", "actpermoma", K::ComplexHard, 61.8, 29.6, 8.6, 7.19, 4.17, 24.81, 13.24},
      // Table I: Ablations & hyperparameter study, complex scenes.
      {"Table I", "ActPerMoMa-Quality (0.7)", "actpermoma q=0.7", K::Complex, 91.4, 0.6, 8.0, 4.57, 2.39, 16.47, 8.78},
      {"Table I", "ActPerMoMa-Quality (0.9)", "actpermoma q=0.9", K::Complex, 88.8, 5.0, 6.2, 4.84, 2.73, 17.11, 9.54},
      {"Table I", "ActPerMoMa-StableGrasp (1)", "actpermoma n_stab=1", K::Complex, 92.6, 2.2, 5.2, 4.57, 2.51, 16.20, 8.65},
      {"Table I", "ActPerMoMa-StableGrasp (5)", "actpermoma n_stab=5", K::Complex, 91.2, 2.8, 6.0, 4.92, 2.48, 17.47, 8.80},
      {"Table I", "ActPerMoMa-IGweight (3.0)", "actpermoma w_ig=3", K::Complex, 85.8, 8.6, 5.6, 5.10, 3.18, 17.83, 10.38},
      {"Table I", "ActPerMoMa-IGweight (0.2)", "actpermoma w_ig=0.2", K::Complex, 92.6, 1.8, 5.6, 4.31, 2.27, 15.60, 8.39},
      {"Table I", "ActPerMoMa-momentum (0)", "actpermoma momentum=0", K::Complex, 83.2, 13.0, 3.8, 5.45, 3.40, 18.77, 11.06},
      {"Table I", "ActPerMoMa-momentum (700)", "actpermoma momentum=700", K::Complex, 90.6, 3.8, 5.6, 4.56, 2.53, 16.28, 9.11},
      {"Table I", "ActPerMoMa [†]", "actpermoma", K::Complex, 92.6, 1.80, 5.6, 4.31, 2.27, 15.60, 8.39},
      {"Table I", "ActPerMoMa-IG-only", "actpermoma_ig_only", K::Complex, 96.8, 0.8, 2.4, 3.52, 1.61, 12.87, 6.31},
      {"Table I", "ActPerMoMa-no-weights", "actpermoma_no_weights", K::Complex, 48.4, 42.0, 10.6, 9.05, 3.79, 13.28, 10.44},
      {"Table I", "ActPerMoMa [†]", "actpermoma", K::ComplexHard, 61.8, 29.6, 8.6, 7.19, 4.17, 24.81, 13.24},
      {"Table I", "ActPerMoMa-IG-only", "actpermoma_ig_only", K::ComplexHard, 56.2, 36.2, 7.6, 5.77, 4.11, 25.52, 13.82},
  };
  return rows;
}

std::vector<PaperRow> paperRowsFor(const std::string& cell, sim::SceneKind kind) {
  std::vector<PaperRow> out;
  for (const PaperRow& r : paperRows())
    if (r.scene_kind == kind && cell == r.cell) out.push_back(r);
  return out;
}

}  // namespace apm::experiments
