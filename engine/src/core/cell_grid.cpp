#include "dosator/core/cell_grid.hpp"

#include <algorithm>
#include <omp.h>

namespace dosator {

void CellGrid::fit_axis(int a, double origin, double extent, double min_size, bool periodic) {
  cells_[a] = std::max(1, static_cast<int>(std::min(std::floor(extent / min_size), 1.0e6)));
  origin_[a] = origin;
  extent_[a] = extent;
  size_[a] = cells_[a] > 1 ? extent / cells_[a] : std::max(extent, min_size);
  periodic_[a] = periodic;
}

void CellGrid::set_axis(int a, double origin, double size, int count, bool periodic) {
  cells_[a] = count;
  origin_[a] = origin;
  extent_[a] = count * size;
  size_[a] = size;
  periodic_[a] = periodic;
}

void CellGrid::set_cell_count(int a, int count) {
  cells_[a] = count;
  size_[a] = extent_[a] / count;
}

// Per point, the axes in turn: the same operations on every point as a serial loop, so any static split
// of the points gives the same bits.
void CellGrid::wrap(std::vector<Vec3>& points) const {
  if (!periodic_[0] && !periodic_[1] && !periodic_[2]) return;
  const std::size_t n = points.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3& x = points[i];
    for (int a = 0; a < 3; ++a) {
      const double lo = origin_[a], len = extent_[a];
      if (!periodic_[a] || (x[a] >= lo && x[a] < lo + len)) continue;
      x[a] -= len * std::floor((x[a] - lo) / len);
      if (x[a] >= lo + len) x[a] = lo; // rounding at the upper face
    }
  }
}

namespace {

// Thread t of `threads` takes the points [n t / threads, n (t + 1) / threads): contiguous static blocks in
// thread order, so that the points each thread meets come in their original order.
std::size_t block_begin(std::size_t n, std::size_t t, std::size_t threads) {
  return n * t / threads;
}

// counts[t * ncell + c] (points of cell c in thread t's block) becomes the first sorted position of those
// points: the cells in order, within a cell the threads in order, i.e. the original order (stable). Adds up
// cell_start on the way.
void offsets_by_cell_and_thread(std::vector<std::uint32_t>& counts, std::size_t threads,
                                std::vector<std::uint32_t>& cell_start) {
  const std::size_t ncell = cell_start.size() - 1;
  std::uint32_t running = 0;
  for (std::size_t c = 0; c < ncell; ++c) {
    for (std::size_t t = 0; t < threads; ++t) {
      const std::uint32_t k = counts[t * ncell + c];
      counts[t * ncell + c] = running;
      running += k;
    }
    cell_start[c + 1] = running;
  }
}

} // namespace

// A counting sort in parallel that gives exactly the serial stable order: each thread counts the cells of
// its static block of points, a prefix over (cell, thread) pairs gives every (cell, block) its first
// position, and each thread then places its block's points in their order. One count per cell and thread
// (4 B x cells x threads) beside the per-point cell index.
CellBins CellGrid::bin(const std::vector<Vec3>& points) const {
  const std::size_t n = points.size(), ncell = cell_count();
  std::vector<std::uint32_t> cell_of(n);
  CellBins bins;
  bins.cell_start.assign(ncell + 1, 0);
  bins.order.resize(n);
  std::vector<std::uint32_t> counts;
  std::size_t threads = 1;
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    {
      threads = static_cast<std::size_t>(omp_get_num_threads());
      counts.assign(threads * ncell, 0);
    } // implied barrier: counts is ready
    const std::size_t begin = block_begin(n, t, threads), end = block_begin(n, t + 1, threads);
    std::uint32_t* count = counts.data() + t * ncell;
    for (std::size_t i = begin; i < end; ++i) {
      cell_of[i] = static_cast<std::uint32_t>(index_of(points[i]));
      ++count[cell_of[i]];
    }
#pragma omp barrier
#pragma omp single
    offsets_by_cell_and_thread(counts, threads, bins.cell_start);
    for (std::size_t i = begin; i < end; ++i)
      bins.order[count[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  return bins;
}

} // namespace dosator
