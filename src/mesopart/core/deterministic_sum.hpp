// block_sum: a reduction whose result is bit-identical for any number of OpenMP threads.
// Terms are summed sequentially in fixed blocks of kSumBlock indices (one thread per block),
// and the block sums are then added serially in block order, so the floating-point rounding
// never depends on how the work was split. Use it for energies, virials and kinetic sums.
#pragma once
#include "mesopart/core/parallel.hpp"
#include <cstddef>
#include <vector>

namespace mesopart {

/// Terms per block. Part of the result's definition: changing it changes the last bits.
inline constexpr std::size_t kSumBlock = 4096;

/// Sum of term(i) for i in [0, n). T needs value-initialisation to zero and +=; term must be
/// safe to call from several threads at once (it is called exactly once per index).
template <class T, class F>
T block_sum(std::size_t n, F&& term) {
  const std::size_t n_blocks = (n + kSumBlock - 1) / kSumBlock;
  if (n_blocks <= 1) {
    // The one-block case is the same arithmetic without a parallel region.
    T s{};
    for (std::size_t i = 0; i < n; ++i) s += term(i);
    return s;
  }
  std::vector<T> partial(n_blocks, T{});
#ifdef MESOPART_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
#endif
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const std::size_t end = (b + 1) * kSumBlock < n ? (b + 1) * kSumBlock : n;
    T s{};
    for (std::size_t i = b * kSumBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  T total{};
  for (const T& s : partial) total += s;
  return total;
}

}  // namespace mesopart
