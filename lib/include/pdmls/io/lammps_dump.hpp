#pragma once
/// @file
/// Reading a LAMMPS `dump custom` text file (one or many timesteps) as a time history.

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pdmls {

/// One timestep of a dump: the requested per-atom columns, atoms in ascending id order.
struct LammpsFrame {
  long timestep = 0;
  std::optional<double> time;  ///< `ITEM: TIME` (written with `dump_modify ... time yes`), if present
  std::string box_flags;       ///< what follows `ITEM: BOX BOUNDS`, e.g. "pp pp pp" or "xy xz yz pp pp pp"
  /// The three bound lines: lo, hi and (triclinic boxes only, else 0) the tilt factor.
  std::array<std::array<double, 3>, 3> box{};
  long line = 0;                ///< line of this frame's `ITEM: TIMESTEP`
  std::vector<double> values;   ///< atoms x requested columns, row-major (atom a, column k at a * columns + k)
  std::vector<long> atom_lines;  ///< the line each atom was read from, in id order
};

/// A whole `dump custom` file, e.g. from `dump 1 all custom 100 out.dump id type x y z c_d[1]`:
///
///     [ITEM: UNITS / ITEM: TIME blocks]   (optional, as LAMMPS writes them)
///     ITEM: TIMESTEP          <integer>
///     ITEM: NUMBER OF ATOMS   <integer>
///     ITEM: BOX BOUNDS <flags> then 3 lines "lo hi" (or "lo hi tilt")
///     ITEM: ATOMS id <names...> then one line per atom, in any order (MPI ranks write theirs in turn)
///
/// repeated once per timestep. Only the requested columns are parsed (others may hold text,
/// e.g. `element`). Every timestep must have the same `ITEM: ATOMS` columns and the same set of
/// atom ids (no duplicates); atoms are sorted by id, so row a is the same atom in every frame.
/// Every failure is an Error(input) naming `source:line` (and the column for a bad number):
/// a missing file, a truncated dump (the file ends inside a timestep, or in an atom line
/// without its line end, as a killed run leaves it), a line with the wrong
/// number of values, a missing or duplicated column, a non-numeric or non-finite value, or an
/// inconsistent atom set.
class LammpsDump {
 public:
  /// Reads `path`, keeping `columns` (names from the `ITEM: ATOMS` line, e.g. "x", "c_d[1]").
  static LammpsDump read(const std::filesystem::path& path, const std::vector<std::string>& columns);
  /// Parses `text`; `source` names it in error messages.
  static LammpsDump parse(std::string_view text, std::string source, const std::vector<std::string>& columns);

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// The requested columns, in the order asked for.
  [[nodiscard]] const std::vector<std::string>& columns() const noexcept { return columns_; }
  /// Every column named on the `ITEM: ATOMS` line.
  [[nodiscard]] const std::vector<std::string>& atom_columns() const noexcept { return atom_columns_; }
  /// Atom ids, ascending (the same for every frame).
  [[nodiscard]] const std::vector<long>& ids() const noexcept { return ids_; }
  [[nodiscard]] std::size_t atoms() const noexcept { return ids_.size(); }
  [[nodiscard]] const std::vector<LammpsFrame>& frames() const noexcept { return frames_; }

  /// Position of a requested column; Error(input) if `name` was not requested.
  [[nodiscard]] std::size_t index(std::string_view name) const;
  /// Requested column `name` of frame `frame`, one value per atom in id order.
  [[nodiscard]] std::vector<double> column(std::size_t frame, std::string_view name) const;

 private:
  std::string source_;
  std::vector<std::string> columns_, atom_columns_;
  std::vector<long> ids_;
  std::vector<LammpsFrame> frames_;
};

}  // namespace pdmls
