#pragma once
// Stiffness matrix and load vectors of a bonded contact network (DESIGN.md section 2, "Exact
// linear response"): three unknowns (v_x, v_y, w) per load-bearing particle, two when kt = 0
// (rotations carry no stiffness and are dropped). The global translations are fixed by pinning
// the translations of the first load-bearing particle. The matrix is stored as its lower
// triangle (column-major CSC), assembled block by block directly into its final pattern.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "granmod/elasticity/contact_law.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::elasticity {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Unknowns: dof(particle, comp) with comp 0 = v_x, 1 = v_y, 2 = w; -1 where absent.
struct DofMap {
  bool rotations = true;
  std::int64_t pinned = -1;         // particle whose translations are fixed
  std::vector<std::int64_t> index;  // 3 entries per particle
  std::size_t size = 0;
  std::int64_t dof(std::size_t particle, int comp) const {
    return index[3 * particle + static_cast<std::size_t>(comp)];
  }
};

/// Numbers the unknowns of the particles with load_bearing != 0, in particle order. Throws
/// ComputeError if there is no load-bearing particle.
DofMap make_dof_map(const std::vector<std::uint8_t>& load_bearing, bool rotations);

/// The three unit strains of the Voigt columns: xx, yy and engineering shear xy (E_xy = 1/2).
std::array<core::Mat2, 3> unit_strains();

struct LinearSystem {
  SparseMatrix lower;     // lower triangle of the symmetric stiffness matrix
  Eigen::MatrixXd loads;  // one column per unit strain (xx, yy, xy)
};

/// Geometry of contact c of `net` for the contact law (lever arms are the radii).
ContactGeometry contact_geometry(const packing::ContactNetwork& net,
                                 const packing::Particles& particles, std::size_t c);

/// Assembles the stiffness matrix and the three unit-strain loads of the contacts of `net`
/// (all of whose particles must have unknowns). `prestress` holds the normal force f0 of each
/// contact (tension positive) or is empty.
LinearSystem assemble_system(const packing::ContactNetwork& net,
                             const packing::Particles& particles, const BondedLinearLaw& law,
                             const DofMap& dofs, std::span<const double> prestress);

}  // namespace granmod::elasticity
