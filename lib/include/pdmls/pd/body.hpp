#pragma once
/// @file
/// A bond-based peridynamic body: points, families in CSR form, bond constants with the
/// partial-volume and energy surface corrections, forces (Eq. 12), energy, stable step,
/// and optional bond breakage (Eq. 10) and damage (Eq. 11).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "pdmls/core/types.hpp"

namespace pdmls {

/// What a scene states about its body. Only what is set is computed: no surface
/// correction unless asked, no breakage bookkeeping unless `critical_stretch` is given.
template <int Dim>
struct BodySetup {
  Points<Dim> points;             ///< reference positions [m]
  std::vector<double> volumes;    ///< per point [m^3]
  double spacing = 0.0;           ///< lattice spacing dx [m]; the partial-volume node radius is dx/2
  double horizon = 0.0;           ///< delta [m]; bonds are the pairs with |xi| <= delta
  double micromodulus = 0.0;      ///< c [N/m^6], see micromodulus<Dim>()
  double density = 0.0;           ///< rho [kg/m^3]
  double youngs_modulus = 0.0;    ///< E [Pa]; needed only by the surface correction
  bool partial_volume = true;     ///< scale each bond by partial_volume_factor()
  bool surface_correction = true; ///< energy-method correction (one fictitious uniaxial state per axis)
  double surface_correction_strain = 1e-3;  ///< strain of the fictitious states
  std::vector<std::uint8_t> fixed;  ///< 1 = point held at its initial state (no force, never moves); empty = none
  /// Per-point micromodulus scale s_i > 0 (a stiffer or softer material; empty = all 1). Bond (i, j)
  /// uses the harmonic mean 2 s_i s_j / (s_i + s_j): half of the bond lies in each material and the
  /// halves act as springs in series. The surface correction aims each point at s_i times the
  /// classical energy, so a point in the bulk of either material gets the classical modulus s_i E.
  std::vector<double> micromodulus_scale;
  std::optional<double> critical_stretch;  ///< s0 of Eq. 10; empty = bonds never break
};

/// The discrete body. Each ordered bond b = (i, j) of point i (j = neighbour(b)) carries a
/// stiffness k_b = c fac_b G_b V_j / |xi_b| [N/m^4 per unit length of stretch], so that the
/// force density on i is f_i = sum_b k_b (1 - |xi_b| / |y_b|) y_b with y_b the deformed bond
/// (the stretch of Eq. 6 as corrected in NOTES, times c V_j along the bond), and the strain
/// energy density is W_i = 1/4 sum_b k_b (|y_b| - |xi_b|)^2.
/// The surface correction factor G_b is `(g_i + g_j)/2` in 1D and the ellipse/ellipsoid
/// interpolation `(sum_d (n_d / gbar_d)^2)^(-1/2)` in 2D/3D (n = xi/|xi|, gbar_d = (g_i,d + g_j,d)/2),
/// where g_i,d makes point i's energy in the fictitious state u = eps x_d e_d classical.
template <int Dim>
class Body {
 public:
  /// Throws Error(input) naming the bad field: sizes that disagree, non-positive spacing,
  /// horizon, micromodulus, micromodulus scale, density or volume, E <= 0 with the surface
  /// correction on, a point with no bond.
  explicit Body(const BodySetup<Dim>& setup);

  [[nodiscard]] int size() const noexcept { return static_cast<int>(points_.size()); }
  [[nodiscard]] Eigen::Index dofs() const noexcept { return Dim * static_cast<Eigen::Index>(points_.size()); }
  [[nodiscard]] double density() const noexcept { return density_; }
  [[nodiscard]] double horizon() const noexcept { return horizon_; }
  [[nodiscard]] double micromodulus() const noexcept { return micromodulus_; }
  [[nodiscard]] const Points<Dim>& points() const noexcept { return points_; }
  [[nodiscard]] const std::vector<double>& volumes() const noexcept { return volumes_; }
  [[nodiscard]] bool is_fixed(int i) const noexcept { return !fixed_.empty() && fixed_[i] != 0; }

  /// Families in CSR form: the bonds of point i are b in [bond_begin(i), bond_begin(i + 1)).
  [[nodiscard]] std::int64_t bond_begin(int i) const noexcept { return offset_[i]; }
  [[nodiscard]] std::int64_t bond_count() const noexcept { return offset_.back(); }
  [[nodiscard]] int neighbour(std::int64_t b) const noexcept { return neighbour_[b]; }
  /// |xi_b| [m].
  [[nodiscard]] double bond_length(std::int64_t b) const noexcept { return length_[b]; }
  /// k_b = c fac G V_j / |xi_b| (see the class comment).
  [[nodiscard]] double bond_stiffness(std::int64_t b) const noexcept { return stiffness_[b]; }
  /// False only for a bond broken by break_bonds().
  [[nodiscard]] bool bond_intact(std::int64_t b) const noexcept { return intact_.empty() || intact_[b] != 0; }
  /// g_i,d of the surface correction (all 1 when it is off).
  [[nodiscard]] const Points<Dim>& surface_factors() const noexcept { return surface_factors_; }

  /// Body force density b_i [N/m^3] on point i (e.g. a boundary-layer load).
  void set_body_force(int i, const Vec<Dim>& b);
  [[nodiscard]] const Dofs& body_force() const noexcept { return body_force_; }

  /// f = internal force density + body force density [N/m^3] per DOF; 0 at fixed points.
  /// Deterministic: each point sums its own bonds in order, so the result is bitwise the
  /// same for any number of OpenMP threads.
  void forces(const Dofs& u, Dofs& f) const;

  /// W_i [J/m^3] per point.
  [[nodiscard]] Eigen::VectorXd strain_energy_density(const Dofs& u) const;
  /// sum_i W_i V_i [J].
  [[nodiscard]] double strain_energy(const Dofs& u) const;
  /// 1/2 rho sum_i V_i |v_i|^2 [J].
  [[nodiscard]] double kinetic_energy(const Dofs& v) const;
  /// sum_i V_i b_i . u_i [J].
  [[nodiscard]] double external_work(const Dofs& u) const;
  /// Kinetic + strain energy - external work [J]: conserved by the exact dynamics.
  [[nodiscard]] double energy(const Dofs& u, const Dofs& v) const {
    return kinetic_energy(v) + strain_energy(u) - external_work(u);
  }

  /// dt_crit = min over free points of sqrt(2 rho / sum_b k_b) (Silling & Askari 2005, with
  /// the bond constants actually used, i.e. including fac and G) [s].
  [[nodiscard]] double stable_time_step() const;

  /// Whether bonds can break (a critical stretch was given).
  [[nodiscard]] bool breakable() const noexcept { return critical_stretch_.has_value(); }
  /// Breaks every intact bond whose stretch exceeds s0 (irreversibly); returns how many broke.
  /// No-op returning 0 for an unbreakable body.
  int break_bonds(const Dofs& u);
  /// D_i = 1 - (intact bond volume) / (initial bond volume), Eq. 11; all 0 if unbreakable.
  [[nodiscard]] Eigen::VectorXd damage() const;

 private:
  template <bool Breakable>
  void forces_impl(const Dofs& u, Dofs& f) const;
  void apply_surface_correction(double youngs_modulus, double strain, const std::vector<double>& scale);

  Points<Dim> points_;
  std::vector<double> volumes_;
  std::vector<std::uint8_t> fixed_;
  double horizon_, micromodulus_, density_, spacing_;
  bool partial_volume_;
  std::vector<std::int64_t> offset_;
  std::vector<int> neighbour_;
  std::vector<double> length_;
  std::vector<double> stiffness_;
  Points<Dim> surface_factors_;
  Dofs body_force_;
  std::optional<double> critical_stretch_;
  std::vector<std::uint8_t> intact_;  ///< per bond, only when breakable
};

}  // namespace pdmls
