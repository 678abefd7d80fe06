#pragma once
// Decomposition of a fixed particle cloud over the MPI ranks (issue 21, docs/scaling.md):
//   owners   particles sorted by the Morton (Z-order) key of their cell in a grid of the
//            interaction radius (the cell list's cells), ties by global index, cut into
//            `ranks` contiguous pieces of equal count; rank r owns piece r.
//   halo     every particle within `layers` neighbour-graph steps of an owned one (the
//            neighbour list's pairs, periodic images included: the list is built with minimum
//            images, so a halo particle across a periodic side is simply its global particle).
//   local    owned + halo, in ascending global index: the local cloud keeps the serial order,
//            so each owned particle's neighbour rows, sums and fluxes are the serial ones.
// Why two layers (the driver's default): the flux of a pair (i, j) with i owned reconstructs
// at j with j's MLS gradient, which needs j's neighbours (layer 2) and their states; j's
// shape functions need the positions of layer 2 as well. Layer-2 particles' own gradients are
// wrong (their neighbourhoods are cut) but no owned row reads them. The areas A_ij are not
// recomputed locally (their consistent/closed corrections are global solves): the local
// geometry takes the whole cloud's (Geometry::adopt_areas). Measured: 1 layer differs from the
// serial run (1.3e-5 on the CI Taylor-Green vortex at 4 ranks), 2 and 3 give it bit for bit.
// Only the state is exchanged (exchange()); gradients are recomputed on the halo.
// First version: the owners and the neighbour graph are computed from the whole cloud on every
// rank (set-up memory O(N) per rank); the time loop touches local data only.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "particles/box.hpp"

namespace mlsale::parallel {

// Z-order key of the cell of each position: cells of size `cell` from box.lo, clamped to the
// box (positions outside a non-periodic box fall into its edge cells).
template <int Dim>
std::vector<std::uint64_t> morton_keys(const Box<Dim>& box,
                                       const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                       Real cell);

// owner[i] in [0, ranks): contiguous pieces of the Morton order of equal size (+-1).
std::vector<int> morton_owners(const std::vector<std::uint64_t>& keys, int ranks);

// Neighbour-graph distance of every particle from the particles owned by `rank` (0 for those),
// up to `layers`; -1 beyond. offsets/indices: the neighbour list (CSR).
std::vector<int> halo_levels(const std::vector<int>& owner, const std::vector<Index>& offsets,
                             const std::vector<Index>& indices, int layers, int rank);

class Decomposition {
 public:
  // owner: of every global particle; offsets/indices: the global neighbour list (CSR, rows
  // contain i itself); layers >= 1: halo depth in neighbour-graph steps. Collective (exchanges
  // the halo requests with MPI_Alltoallv).
  Decomposition(std::vector<int> owner, const std::vector<Index>& offsets,
                const std::vector<Index>& indices, int layers, int rank, int ranks);

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  int layers() const { return layers_; }
  Index global_size() const { return static_cast<Index>(owner_.size()); }
  const std::vector<int>& owner() const { return owner_; }
  // Global index of every local particle, ascending.
  const std::vector<Index>& local_to_global() const { return local_to_global_; }
  Index local_size() const { return static_cast<Index>(local_to_global_.size()); }
  // Local indices of the owned particles, ascending (so also in global order).
  const std::vector<Index>& owned() const { return owned_; }
  Index owned_size() const { return static_cast<Index>(owned_.size()); }
  Index halo_size() const { return local_size() - owned_size(); }
  // Particle values sent and received by one exchange() (over all peers), and the peers.
  Index sent_per_exchange() const { return static_cast<Index>(send_local_.size()); }
  int peers() const;

  // Copies the owned particles' `width` values per particle (particle-major blocks, local
  // numbering) into the halo copies on the other ranks: MPI_Alltoallv. Collective.
  void exchange(Real* local, int width) const;
  // Every rank receives the owned values of all ranks, in global order: global[g * width + v].
  // owned_values are in the order of owned(). Collective (MPI_Allgatherv).
  void gather_all(const Real* owned_values, int width, std::vector<Real>& global) const;

 private:
  int rank_, ranks_, layers_;
  std::vector<int> owner_;
  std::vector<Index> local_to_global_, owned_;
  // Exchange plan, in particles: per peer rank counts and offsets into send_local_/recv_local_.
  std::vector<int> send_count_, send_offset_, recv_count_, recv_offset_;
  std::vector<Index> send_local_, recv_local_;
  // gather_all: the owned particles of rank r are by_owner_[owner_offset_[r] ..), ascending.
  std::vector<int> owner_count_, owner_offset_;
  std::vector<Index> by_owner_;
};

}  // namespace mlsale::parallel
