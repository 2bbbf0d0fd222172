#pragma once
/// @file
/// Rectangular minimum-cost assignment (Hungarian / Munkres method, solved as
/// successive shortest augmenting paths with row and column potentials), in
/// static memory. Used by the tracker's global-nearest-neighbour association
/// (docs/method.md section 3), usable for any rows x cols problem up to the
/// capacities.
///
/// Semantics: an entry of +infinity means "this pair is forbidden" (gated).
/// The solver returns, among all assignments with the largest possible number
/// of assigned rows (each row to a distinct column through a finite entry),
/// one of minimum total cost. Rows that cannot be assigned get kUnassigned.
/// This holds for any shape (rows < cols, rows == cols, rows > cols), for an
/// empty problem and for a fully gated one.
///
/// Cost: O(rows^2 * (cols + rows)) in the worst case; no heap.

#include <array>
#include <cstddef>
#include <cstdint>

#include "common/capacities.hpp"

namespace radavoid::tracking {

enum class [[nodiscard]] AssignmentStatus : std::uint8_t{
    kOk = 0,           ///< solved; `row_to_col` and `total_cost` are valid
    kInvalidSize = 1,  ///< rows or cols above the capacity; nothing solved
    kInvalidCost = 2,  ///< an entry is NaN or -infinity; nothing solved
};

class AssignmentSolver {
 public:
  static constexpr std::size_t kMaxRows = kMaxAssignmentRows;
  static constexpr std::size_t kMaxCols = kMaxAssignmentCols;
  static constexpr std::int16_t kUnassigned = -1;

  /// Row-major cost storage; only the top-left rows x cols block is read.
  using CostMatrix = std::array<std::array<float, kMaxCols>, kMaxRows>;
  using RowAssignment = std::array<std::int16_t, kMaxRows>;

  /// Solves the top-left rows x cols block of `cost`. On kOk, row_to_col[r]
  /// is the column of row r or kUnassigned (r < rows), and total_cost is the
  /// sum of the chosen (finite) entries.
  AssignmentStatus solve(const CostMatrix& cost, std::size_t rows, std::size_t cols, RowAssignment& row_to_col,
                         float& total_cost) noexcept;

 private:
  /// A cost with a priority level: one unit of `level` outweighs any float
  /// `value`. Assigning a row to its own "unassigned" column costs level 1, so
  /// the solver first maximises the number of finitely assigned rows, then
  /// minimises the sum of the values, exactly (no big-M rounding).
  struct LexCost {
    std::int32_t level = 0;
    float value = 0.0F;
  };

  static constexpr std::size_t kMaxTotalCols = kMaxCols + kMaxRows;  // + one "unassigned" column per row
  std::array<LexCost, kMaxRows + 1> row_potential_{};
  std::array<LexCost, kMaxTotalCols + 1> col_potential_{};
  std::array<LexCost, kMaxTotalCols + 1> min_slack_{};
  std::array<bool, kMaxTotalCols + 1> slack_finite_{};
  std::array<std::uint8_t, kMaxTotalCols + 1> col_row_{};  ///< 1-based row matched to column, 0 = free
  std::array<std::uint8_t, kMaxTotalCols + 1> col_way_{};  ///< previous column on the augmenting path
  std::array<bool, kMaxTotalCols + 1> col_used_{};
};

}  // namespace radavoid::tracking
