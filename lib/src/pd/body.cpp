#include "pdmls/pd/body.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdmls/core/error.hpp"
#include "pdmls/geometry/kd_tree.hpp"
#include "pdmls/pd/material.hpp"

namespace pdmls {
namespace {

// Below this many bonds an OpenMP fork/join costs more than it saves.
constexpr std::int64_t kParallelBonds = 20000;

template <int Dim>
Vec<Dim> point_dofs(const Dofs& u, int i) {
  return u.template segment<Dim>(static_cast<Eigen::Index>(Dim) * i);
}

}  // namespace

template <int Dim>
Body<Dim>::Body(const BodySetup<Dim>& s)
    : points_(s.points), volumes_(s.volumes), fixed_(s.fixed), horizon_(s.horizon),
      micromodulus_(s.micromodulus), density_(s.density), spacing_(s.spacing),
      partial_volume_(s.partial_volume), critical_stretch_(s.critical_stretch) {
  const std::size_t n = points_.size();
  require(n > 1, "Body: need at least two points, got {}", n);
  require(volumes_.size() == n, "Body: {} volumes for {} points", volumes_.size(), n);
  require(fixed_.empty() || fixed_.size() == n, "Body: fixed mask has {} entries for {} points", fixed_.size(), n);
  require(spacing_ > 0.0, "Body: spacing must be positive, got {}", spacing_);
  require(horizon_ > 0.0, "Body: horizon must be positive, got {}", horizon_);
  require(micromodulus_ > 0.0, "Body: micromodulus must be positive, got {}", micromodulus_);
  require(density_ > 0.0, "Body: density must be positive, got {}", density_);
  for (std::size_t i = 0; i < n; ++i) {
    require(volumes_[i] > 0.0, "Body: volume of point {} must be positive, got {}", i, volumes_[i]);
    for (int d = 0; d < Dim; ++d)
      require(std::isfinite(points_[i][d]), "Body: coordinate {} of point {} is not finite", d, i);
  }
  const auto& scale = s.micromodulus_scale;
  require(scale.empty() || scale.size() == n, "Body: micromodulus scale has {} entries for {} points", scale.size(),
          n);
  for (std::size_t i = 0; i < scale.size(); ++i)
    require(scale[i] > 0.0 && std::isfinite(scale[i]), "Body: micromodulus scale of point {} must be positive, got {}",
            i, scale[i]);
  if (critical_stretch_)
    require(*critical_stretch_ > 0.0, "Body: critical stretch must be positive, got {}", *critical_stretch_);

  // Families: all pairs with |xi| <= delta (inclusive, as in the book and LAMMPS peri).
  const KdTree<Dim> tree(points_);
  offset_.assign(n + 1, 0);
  std::vector<int> found;
  for (std::size_t i = 0; i < n; ++i) {
    tree.within(points_[i], horizon_, found);
    for (int j : found) {
      if (j == static_cast<int>(i)) continue;
      const double len = (points_[j] - points_[i]).norm();
      require(len > 0.0, "Body: points {} and {} coincide", i, j);
      neighbour_.push_back(j);
      length_.push_back(len);
    }
    offset_[i + 1] = static_cast<std::int64_t>(neighbour_.size());
    require(offset_[i + 1] > offset_[i], "Body: point {} has no neighbour within the horizon {}", i, horizon_);
  }

  const double node_radius = 0.5 * spacing_;
  stiffness_.resize(neighbour_.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
      const double fac = partial_volume_ ? partial_volume_factor(length_[b], horizon_, node_radius) : 1.0;
      stiffness_[b] = micromodulus_ * fac * volumes_[neighbour_[b]] / length_[b];
      if (!scale.empty()) {
        const double si = scale[i], sj = scale[neighbour_[b]];
        stiffness_[b] *= 2.0 * si * sj / (si + sj);
      }
    }

  surface_factors_.assign(n, Vec<Dim>::Ones());
  if (s.surface_correction) {
    require(s.youngs_modulus > 0.0, "Body: the surface correction needs E > 0, got {}", s.youngs_modulus);
    require(s.surface_correction_strain > 0.0, "Body: surface correction strain must be positive, got {}",
            s.surface_correction_strain);
    apply_surface_correction(s.youngs_modulus, s.surface_correction_strain, scale);
  }
  body_force_ = Dofs::Zero(dofs());
  if (critical_stretch_) intact_.assign(neighbour_.size(), 1);
}

template <int Dim>
void Body<Dim>::apply_surface_correction(double youngs_modulus, double strain, const std::vector<double>& scale) {
  const int n = size();
  const double classical = uniaxial_strain_energy_density<Dim>(youngs_modulus, strain);
  for (int d = 0; d < Dim; ++d) {
    Dofs u = Dofs::Zero(dofs());
    for (int i = 0; i < n; ++i) u[Dim * i + d] = strain * points_[i][d];
    const Eigen::VectorXd w = strain_energy_density(u);
    for (int i = 0; i < n; ++i) {
      if (!(w[i] > 0.0))
        fail_numerics("Body: surface correction: point {} stores no energy in the uniaxial state along axis {}", i,
                      d);
      surface_factors_[i][d] = (scale.empty() ? classical : scale[i] * classical) / w[i];
    }
  }
  for (int i = 0; i < n; ++i)
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
      const int j = neighbour_[b];
      const Vec<Dim> gbar = 0.5 * (surface_factors_[i] + surface_factors_[j]);
      double factor = gbar[0];
      if constexpr (Dim > 1) {
        const Vec<Dim> dir = (points_[j] - points_[i]) / length_[b];
        factor = 1.0 / std::sqrt(dir.cwiseQuotient(gbar).squaredNorm());
      }
      stiffness_[b] *= factor;
    }
}

template <int Dim>
void Body<Dim>::set_body_force(int i, const Vec<Dim>& b) {
  require(i >= 0 && i < size(), "Body::set_body_force: point index {} outside [0, {})", i, size());
  body_force_.template segment<Dim>(static_cast<Eigen::Index>(Dim) * i) = b;
}

template <int Dim>
template <bool Breakable>
void Body<Dim>::forces_impl(const Dofs& u, Dofs& f) const {
  const int n = size();
  const double* uu = u.data();
  double* ff = f.data();
#pragma omp parallel for schedule(static) if (bond_count() > kParallelBonds)
  for (int i = 0; i < n; ++i) {
    Vec<Dim> fi = Vec<Dim>::Zero();
    if (!is_fixed(i)) {
      const Vec<Dim> xi_i = points_[i];
      const Eigen::Map<const Vec<Dim>> ui(uu + Dim * i);
      for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
        if constexpr (Breakable) {
          if (!intact_[b]) continue;
        }
        const int j = neighbour_[b];
        const Eigen::Map<const Vec<Dim>> uj(uu + Dim * j);
        // y = xi + eta, formed from the reference bond and the relative displacement
        // separately: far more accurate than differencing current positions.
        const Vec<Dim> y = (points_[j] - xi_i) + (uj - ui);
        if constexpr (Dim == 1) {
          // (1 - L/|y|) y = y - L sign(y): no square root, no division.
          fi[0] += stiffness_[b] * (y[0] - std::copysign(length_[b], y[0]));
        } else {
          fi += (stiffness_[b] * (1.0 - length_[b] / y.norm())) * y;
        }
      }
      fi += body_force_.template segment<Dim>(static_cast<Eigen::Index>(Dim) * i);
    }
    Eigen::Map<Vec<Dim>>(ff + Dim * i) = fi;
  }
}

template <int Dim>
void Body<Dim>::forces(const Dofs& u, Dofs& f) const {
  require(u.size() == dofs(), "Body::forces: displacement has {} entries, the body {} DOFs", u.size(), dofs());
  f.resize(dofs());
  if (breakable())
    forces_impl<true>(u, f);
  else
    forces_impl<false>(u, f);
}

template <int Dim>
Eigen::VectorXd Body<Dim>::strain_energy_density(const Dofs& u) const {
  require(u.size() == dofs(), "Body::strain_energy_density: displacement has {} entries, the body {} DOFs", u.size(),
          dofs());
  const int n = size();
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) {
    double wi = 0.0;
    const Vec<Dim> ui = point_dofs<Dim>(u, i);
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
      if (!intact_.empty() && !intact_[b]) continue;
      const int j = neighbour_[b];
      const Vec<Dim> y = (points_[j] - points_[i]) + (point_dofs<Dim>(u, j) - ui);
      const double e = y.norm() - length_[b];
      wi += stiffness_[b] * e * e;
    }
    w[i] = 0.25 * wi;
  }
  return w;
}

template <int Dim>
double Body<Dim>::strain_energy(const Dofs& u) const {
  const Eigen::VectorXd w = strain_energy_density(u);
  double e = 0.0;
  for (int i = 0; i < size(); ++i) e += w[i] * volumes_[i];
  return e;
}

template <int Dim>
double Body<Dim>::kinetic_energy(const Dofs& v) const {
  require(v.size() == dofs(), "Body::kinetic_energy: velocity has {} entries, the body {} DOFs", v.size(), dofs());
  double e = 0.0;
  for (int i = 0; i < size(); ++i) e += volumes_[i] * point_dofs<Dim>(v, i).squaredNorm();
  return 0.5 * density_ * e;
}

template <int Dim>
double Body<Dim>::external_work(const Dofs& u) const {
  require(u.size() == dofs(), "Body::external_work: displacement has {} entries, the body {} DOFs", u.size(), dofs());
  double e = 0.0;
  for (int i = 0; i < size(); ++i)
    e += volumes_[i] * point_dofs<Dim>(body_force_, i).dot(point_dofs<Dim>(u, i));
  return e;
}

template <int Dim>
double Body<Dim>::stable_time_step() const {
  double dt = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    if (is_fixed(i)) continue;
    double sum = 0.0;
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) sum += stiffness_[b];
    dt = std::min(dt, std::sqrt(2.0 * density_ / sum));
  }
  return dt;
}

template <int Dim>
int Body<Dim>::break_bonds(const Dofs& u) {
  if (!breakable()) return 0;
  require(u.size() == dofs(), "Body::break_bonds: displacement has {} entries, the body {} DOFs", u.size(), dofs());
  int broken = 0;
  const double s0 = *critical_stretch_;
  for (int i = 0; i < size(); ++i) {
    const Vec<Dim> ui = point_dofs<Dim>(u, i);
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
      if (!intact_[b]) continue;
      const int j = neighbour_[b];
      const Vec<Dim> y = (points_[j] - points_[i]) + (point_dofs<Dim>(u, j) - ui);
      if ((y.norm() - length_[b]) / length_[b] > s0) {
        intact_[b] = 0;
        ++broken;
      }
    }
  }
  return broken;
}

template <int Dim>
Eigen::VectorXd Body<Dim>::damage() const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(size());
  if (!breakable()) return d;
  const double node_radius = 0.5 * spacing_;
  for (int i = 0; i < size(); ++i) {
    double all = 0.0, intact = 0.0;
    for (std::int64_t b = offset_[i]; b < offset_[i + 1]; ++b) {
      const double fac = partial_volume_ ? partial_volume_factor(length_[b], horizon_, node_radius) : 1.0;
      const double vol = fac * volumes_[neighbour_[b]];
      all += vol;
      if (intact_[b]) intact += vol;
    }
    d[i] = 1.0 - intact / all;
  }
  return d;
}

template class Body<1>;
template class Body<2>;
template class Body<3>;

}  // namespace pdmls
