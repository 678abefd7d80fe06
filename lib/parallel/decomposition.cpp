#include "parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "parallel/communicator.hpp"

#ifdef MLSALE_MPI
#include <mpi.h>
#endif

namespace mlsale::parallel {

namespace {

// Spreads the low 21 bits of v so that Dim - 1 zero bits separate consecutive ones.
std::uint64_t spread_bits(std::uint64_t v, int dim) {
  std::uint64_t r = 0;
  for (int b = 0; b < 21; ++b) r |= ((v >> b) & 1u) << (b * dim);
  return r;
}

std::vector<int> offsets_of(const std::vector<int>& counts) {
  std::vector<int> off(counts.size() + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), off.begin() + 1);
  return off;
}

}  // namespace

template <int Dim>
std::vector<std::uint64_t> morton_keys(const Box<Dim>& box,
                                       const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x,
                                       Real cell) {
  if (!(cell > 0)) throw Error("morton_keys: cell size must be positive");
  std::array<std::int64_t, Dim> ncell{};
  for (int k = 0; k < Dim; ++k)
    ncell[k] = std::max<std::int64_t>(
        1, std::min<std::int64_t>(std::int64_t(1) << 21,
                                  static_cast<std::int64_t>(std::ceil(box.length()[k] / cell))));
  std::vector<std::uint64_t> keys(static_cast<std::size_t>(x.cols()));
  for (Index i = 0; i < x.cols(); ++i) {
    std::uint64_t key = 0;
    for (int k = 0; k < Dim; ++k) {
      auto c = static_cast<std::int64_t>(std::floor((x(k, i) - box.lo[k]) / cell));
      c = std::clamp<std::int64_t>(c, 0, ncell[k] - 1);
      key |= spread_bits(static_cast<std::uint64_t>(c), Dim) << k;
    }
    keys[static_cast<std::size_t>(i)] = key;
  }
  return keys;
}

std::vector<int> morton_owners(const std::vector<std::uint64_t>& keys, int ranks) {
  const auto n = static_cast<Index>(keys.size());
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) {
    return keys[static_cast<std::size_t>(a)] < keys[static_cast<std::size_t>(b)];
  });
  std::vector<int> owner(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k)
    owner[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] =
        static_cast<int>((k * ranks) / std::max<Index>(n, 1));
  return owner;
}

std::vector<int> halo_levels(const std::vector<int>& owner, const std::vector<Index>& offsets,
                             const std::vector<Index>& indices, int layers, int rank) {
  // Breadth-first over the neighbour graph from the owned particles, `layers` steps.
  std::vector<int> level(owner.size(), -1);
  std::vector<Index> front;
  for (std::size_t i = 0; i < owner.size(); ++i)
    if (owner[i] == rank) {
      level[i] = 0;
      front.push_back(static_cast<Index>(i));
    }
  for (int l = 1; l <= layers; ++l) {
    std::vector<Index> next;
    for (Index i : front)
      for (Index k = offsets[static_cast<std::size_t>(i)];
           k < offsets[static_cast<std::size_t>(i) + 1]; ++k) {
        const auto j = static_cast<std::size_t>(indices[static_cast<std::size_t>(k)]);
        if (level[j] < 0) {
          level[j] = l;
          next.push_back(static_cast<Index>(j));
        }
      }
    front.swap(next);
  }
  return level;
}

Decomposition::Decomposition(std::vector<int> owner, const std::vector<Index>& offsets,
                             const std::vector<Index>& indices, int layers, int rank, int ranks)
    : rank_(rank), ranks_(ranks), layers_(layers), owner_(std::move(owner)) {
  const Index n = global_size();
  if (layers < 1) throw ConfigError("parallel decomposition: halo layers must be >= 1");
  if (static_cast<Index>(offsets.size()) != n + 1)
    throw Error("Decomposition: neighbour list and owner array differ in size");
  const std::vector<int> level = halo_levels(owner_, offsets, indices, layers, rank);
  std::vector<Index> global_to_local(static_cast<std::size_t>(n), -1);
  for (Index i = 0; i < n; ++i)
    if (level[static_cast<std::size_t>(i)] >= 0) {
      global_to_local[static_cast<std::size_t>(i)] = local_size();
      if (level[static_cast<std::size_t>(i)] == 0) owned_.push_back(local_size());
      local_to_global_.push_back(i);
    }

  // Halo particles by owner (ascending global index within each owner): what this rank receives.
  recv_count_.assign(static_cast<std::size_t>(ranks), 0);
  for (Index g : local_to_global_)
    if (owner_[static_cast<std::size_t>(g)] != rank)
      ++recv_count_[owner_[static_cast<std::size_t>(g)]];
  recv_offset_ = offsets_of(recv_count_);
  recv_local_.assign(static_cast<std::size_t>(recv_offset_.back()), 0);
  std::vector<Index> request(recv_local_.size());
  {
    std::vector<int> fill(recv_offset_.begin(), recv_offset_.end() - 1);
    for (Index l = 0; l < local_size(); ++l) {
      const Index g = local_to_global_[static_cast<std::size_t>(l)];
      const int o = owner_[static_cast<std::size_t>(g)];
      if (o == rank) continue;
      recv_local_[static_cast<std::size_t>(fill[o])] = l;
      request[static_cast<std::size_t>(fill[o]++)] = g;
    }
  }
  // The owners learn which of their particles each peer holds as halo.
  send_count_.assign(static_cast<std::size_t>(ranks), 0);
  std::vector<Index> asked;
#ifdef MLSALE_MPI
  if (ranks > 1) {
    MPI_Alltoall(recv_count_.data(), 1, MPI_INT, send_count_.data(), 1, MPI_INT, MPI_COMM_WORLD);
    send_offset_ = offsets_of(send_count_);
    asked.resize(static_cast<std::size_t>(send_offset_.back()));
    static_assert(sizeof(Index) == sizeof(std::int64_t), "Index is 64-bit");
    MPI_Alltoallv(request.data(), recv_count_.data(), recv_offset_.data(), MPI_INT64_T,
                  asked.data(), send_count_.data(), send_offset_.data(), MPI_INT64_T,
                  MPI_COMM_WORLD);
  }
#endif
  if (send_offset_.empty()) send_offset_ = offsets_of(send_count_);
  if (ranks > 1 && !mpi_built()) throw ConfigError("parallel decomposition: built without MPI");
  send_local_.resize(asked.size());
  for (std::size_t k = 0; k < asked.size(); ++k) {
    const Index l = global_to_local[static_cast<std::size_t>(asked[k])];
    if (l < 0 || owner_[static_cast<std::size_t>(asked[k])] != rank)
      throw Error("Decomposition: a peer asked for a particle this rank does not own");
    send_local_[k] = l;
  }

  // gather_all's order: particles grouped by owner, ascending within each.
  owner_count_.assign(static_cast<std::size_t>(ranks), 0);
  for (int o : owner_) ++owner_count_[static_cast<std::size_t>(o)];
  owner_offset_ = offsets_of(owner_count_);
  by_owner_.resize(static_cast<std::size_t>(n));
  std::vector<int> fill(owner_offset_.begin(), owner_offset_.end() - 1);
  for (Index i = 0; i < n; ++i) by_owner_[static_cast<std::size_t>(fill[owner_[i]]++)] = i;
}

int Decomposition::peers() const {
  int p = 0;
  for (int r = 0; r < ranks_; ++r)
    if (send_count_[static_cast<std::size_t>(r)] > 0 ||
        recv_count_[static_cast<std::size_t>(r)] > 0)
      ++p;
  return p;
}

void Decomposition::exchange(Real* local, int width) const {
  if (ranks_ == 1) return;
#ifdef MLSALE_MPI
  std::vector<Real> send(send_local_.size() * static_cast<std::size_t>(width)),
      recv(recv_local_.size() * static_cast<std::size_t>(width));
  for (std::size_t k = 0; k < send_local_.size(); ++k)
    for (int v = 0; v < width; ++v) send[k * width + v] = local[send_local_[k] * width + v];
  std::vector<int> sc(send_count_), so(send_offset_.begin(), send_offset_.end() - 1),
      rc(recv_count_), ro(recv_offset_.begin(), recv_offset_.end() - 1);
  for (auto* a : {&sc, &so, &rc, &ro})
    for (int& c : *a) c *= width;
  MPI_Alltoallv(send.data(), sc.data(), so.data(), MPI_DOUBLE, recv.data(), rc.data(), ro.data(),
                MPI_DOUBLE, MPI_COMM_WORLD);
  for (std::size_t k = 0; k < recv_local_.size(); ++k)
    for (int v = 0; v < width; ++v) local[recv_local_[k] * width + v] = recv[k * width + v];
#endif
}

void Decomposition::gather_all(const Real* owned_values, int width,
                               std::vector<Real>& global) const {
  const std::size_t w = static_cast<std::size_t>(width);
  global.resize(owner_.size() * w);
  if (ranks_ == 1) {
    std::copy(owned_values, owned_values + global.size(), global.begin());
    return;
  }
#ifdef MLSALE_MPI
  std::vector<Real> grouped(global.size());
  std::vector<int> counts(owner_count_), offs(owner_offset_.begin(), owner_offset_.end() - 1);
  for (int& c : counts) c *= width;
  for (int& c : offs) c *= width;
  MPI_Allgatherv(owned_values, static_cast<int>(owned_.size() * w), MPI_DOUBLE, grouped.data(),
                 counts.data(), offs.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  for (std::size_t k = 0; k < by_owner_.size(); ++k)
    for (std::size_t v = 0; v < w; ++v)
      global[static_cast<std::size_t>(by_owner_[k]) * w + v] = grouped[k * w + v];
#endif
}

template std::vector<std::uint64_t> morton_keys<2>(const Box<2>&,
                                                   const Eigen::Matrix<Real, 2, Eigen::Dynamic>&,
                                                   Real);
template std::vector<std::uint64_t> morton_keys<3>(const Box<3>&,
                                                   const Eigen::Matrix<Real, 3, Eigen::Dynamic>&,
                                                   Real);

}  // namespace mlsale::parallel
