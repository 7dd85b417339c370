#pragma once
// A 2D grid of Free / Occupied / Unknown cells on the floor plane (world x, y).
// Cell (ix, iy) covers [origin + ix * cell, origin + (ix + 1) * cell) in x (same in y);
// storage index = iy * width + ix.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace apm::core {

enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // Throws std::invalid_argument for non-positive sizes.
  OccupancyGrid(int width_cells, int height_cells, double cell_m, const Eigen::Vector2d& origin_W,
                CellState fill = CellState::Unknown);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] double cellSize_m() const { return cell_m_; }
  [[nodiscard]] const Eigen::Vector2d& origin_W() const { return origin_W_; }  // min corner

  [[nodiscard]] bool inBounds(int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < width_ && iy < height_;
  }
  [[nodiscard]] std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(ix);
  }
  // Out-of-bounds cells read Unknown.
  [[nodiscard]] CellState at(int ix, int iy) const {
    return inBounds(ix, iy) ? cells_[index(ix, iy)] : CellState::Unknown;
  }
  void set(int ix, int iy, CellState s) {
    if (inBounds(ix, iy)) cells_[index(ix, iy)] = s;
  }
  [[nodiscard]] bool isFree(int ix, int iy) const { return at(ix, iy) == CellState::Free; }

  // The cell containing p (floor); may be out of bounds.
  [[nodiscard]] Eigen::Vector2i worldToCell(const Eigen::Vector2d& p_W) const;
  [[nodiscard]] Eigen::Vector2d cellCentre_W(int ix, int iy) const {
    return origin_W_ + cell_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  [[nodiscard]] CellState atWorld(const Eigen::Vector2d& p_W) const {
    const Eigen::Vector2i c = worldToCell(p_W);
    return at(c.x(), c.y());
  }

  [[nodiscard]] const std::vector<CellState>& cells() const { return cells_; }
  [[nodiscard]] std::size_t count(CellState s) const;

  // Copy in which every cell whose centre lies within radius_m of an Occupied cell's centre is
  // Occupied (Free and Unknown cells alike; Unknown cells are not inflated).
  [[nodiscard]] OccupancyGrid inflated(double radius_m) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 1.0;
  Eigen::Vector2d origin_W_ = Eigen::Vector2d::Zero();
  std::vector<CellState> cells_;
};

}  // namespace apm::core
