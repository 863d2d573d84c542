// Cell kinds of the configuration-space grid and their one-byte codes.
//
// This table is the single definition of the cell-kind encoding: the `.npy` grid format, the
// chip's cell-configuration memory (rtl/), the host driver and docs/grid-model.md all use it.
// It is header-only and depends on nothing, so rtl/ may include it without depending on the core.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace hfgrid {

/// The kind of one grid cell (Connolly & Grupen 1993, §2 and §3.1).
enum class CellKind : std::uint8_t {
  Free = 0,               ///< free space: the potential is harmonic here (eq. 3)
  DirichletObstacle = 1,  ///< obstacle held at the obstacle potential 1
  NeumannObstacle = 2,    ///< obstacle with no flux across its faces
  Goal = 3,               ///< goal, held at 0
  Source = 4,             ///< flow source, held at 1
};

inline constexpr std::uint8_t kCellKindCount = 5;

/// Decodes a one-byte cell-kind code; std::nullopt for an invalid code.
constexpr std::optional<CellKind> cell_kind_from_code(std::uint8_t code) {
  if (code < kCellKindCount) return static_cast<CellKind>(code);
  return std::nullopt;
}

constexpr std::uint8_t cell_kind_code(CellKind kind) { return static_cast<std::uint8_t>(kind); }

/// True for cells whose potential is fixed (a Dirichlet condition): obstacles held high, sources, goals.
constexpr bool is_clamped(CellKind kind) {
  return kind == CellKind::DirichletObstacle || kind == CellKind::Source || kind == CellKind::Goal;
}

/// True for cells a path may not enter.
constexpr bool is_blocked(CellKind kind) {
  return kind == CellKind::DirichletObstacle || kind == CellKind::NeumannObstacle || kind == CellKind::Source;
}

constexpr std::string_view to_string(CellKind kind) {
  switch (kind) {
    case CellKind::Free: return "free";
    case CellKind::DirichletObstacle: return "dirichlet-obstacle";
    case CellKind::NeumannObstacle: return "neumann-obstacle";
    case CellKind::Goal: return "goal";
    case CellKind::Source: return "source";
  }
  return "invalid";
}

}  // namespace hfgrid
