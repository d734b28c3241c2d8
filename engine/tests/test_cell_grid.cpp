// Cell grid: cell coordinates (wrap on periodic axes, clamp on open ones), the stable counting sort, the
// neighbour-cell stencil and the candidate pairs it yields against an all-pairs search.
#include "dosator/core/box.hpp"
#include "dosator/core/cell_grid.hpp"
#include "dosator/process/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

using namespace dosator;

namespace {

// Grid over [lo, lo + extent) per axis with cells of at least min_size.
CellGrid make_grid(const Vec3& lo, const Vec3& extent, double min_size, std::array<bool, 3> periodic) {
  CellGrid g;
  for (int a = 0; a < 3; ++a)
    g.fit_axis(a, lo[a], extent[a], min_size, periodic[a]);
  return g;
}

// Cyclic (periodic) or plain distance of two cell coordinates on an axis of n cells.
int axis_distance(int a, int b, int n, bool periodic) {
  const int d = std::abs(a - b);
  return periodic ? std::min(d, n - d) : d;
}

} // namespace

// Protects the cell count and size: floor(extent / min_size) cells of extent / count each (>= min_size),
// one cell of max(extent, min_size) when fewer than two fit.
TEST(CellGrid, FitsCellsNoSmallerThanTheMinimum) {
  CellGrid g;
  g.fit_axis(0, 0.0, 1.0, 0.3, true);
  EXPECT_EQ(g.cells(0), 3);
  EXPECT_EQ(g.cell_size(0), 1.0 / 3.0);
  g.fit_axis(1, 2.0, 0.25, 0.3, false); // shorter than one cell
  EXPECT_EQ(g.cells(1), 1);
  EXPECT_EQ(g.cell_size(1), 0.3);
  g.fit_axis(2, 0.0, 0.0, 0.3, false); // all points at one height: still a positive size
  EXPECT_EQ(g.cells(2), 1);
  EXPECT_EQ(g.cell_size(2), 0.3);
  g.set_cell_count(0, 2); // re-divide the same extent
  EXPECT_EQ(g.cells(0), 2);
  EXPECT_EQ(g.cell_size(0), 0.5);
  g.set_axis(2, -1.0, 0.25, 8, false);
  EXPECT_EQ(g.cells(2), 8);
  EXPECT_EQ(g.cell_size(2), 0.25);
  EXPECT_EQ(g.cell_count(), 2u * 1u * 8u);
}

// Protects the cell of a point: floor((x - origin) / size); periodic axes wrap (x one period further is in
// the same cell), open axes clamp points outside to the edge cells; indices with x slowest, z fastest.
TEST(CellGrid, CellOfAPointWrapsPeriodicAxesAndClampsOpenOnes) {
  const CellGrid g = make_grid({-1.0, 0.0, 10.0}, {4.0, 3.0, 5.0}, 1.0, {true, false, true});
  ASSERT_EQ(g.cells(0), 4);
  ASSERT_EQ(g.cells(1), 3);
  ASSERT_EQ(g.cells(2), 5);
  EXPECT_EQ(g.coordinate(0, -0.5), 0);
  EXPECT_EQ(g.coordinate(0, 2.5), 3);
  EXPECT_EQ(g.coordinate(0, 3.5), 0);  // one period above -0.5
  EXPECT_EQ(g.coordinate(0, -1.5), 3); // one period below 2.5
  EXPECT_EQ(g.coordinate(1, -7.0), 0); // open: clamped
  EXPECT_EQ(g.coordinate(1, 1.5), 1);
  EXPECT_EQ(g.coordinate(1, 9.0), 2);
  EXPECT_EQ(g.coordinate(2, 14.5), 4);
  EXPECT_EQ(g.coordinate(2, 15.5), 0);
  const CellGrid::Coordinates c = g.coordinates({0.2, 2.9, 12.1});
  EXPECT_EQ(c, (CellGrid::Coordinates{1, 2, 2}));
  EXPECT_EQ(g.index(c), (1u * 3u + 2u) * 5u + 2u);
  EXPECT_EQ(g.index_of({0.2, 2.9, 12.1}), g.index(c));
  // A point inside the extent: clamped on every axis, so the upper face stays in the last cell.
  EXPECT_EQ(g.coordinates_inside({3.0, 3.0, 15.0}), (CellGrid::Coordinates{3, 2, 4}));
  EXPECT_EQ(g.coordinates({3.0, 3.0, 15.0}), (CellGrid::Coordinates{0, 2, 0}));
}

// Protects the wrap: periodic coordinates move by whole periods into [origin, origin + period); a point
// a rounding below the origin, whose shifted value rounds to the upper face, lands on the origin.
TEST(CellGrid, WrapMovesPeriodicCoordinatesIntoTheBox) {
  const CellGrid g = make_grid({-1.0, 0.0, 0.0}, {4.0, 1.0, 1.0}, 0.5, {true, true, false});
  std::vector<Vec3> x{{-1.5, 2.25, -3.0}, {3.0, -0.25, 7.0}, {0.5, 0.5, 0.5}, {0.0, -1e-18, 0.0}};
  g.wrap(x);
  EXPECT_EQ(x[0], (Vec3{2.5, 0.25, -3.0}));
  EXPECT_EQ(x[1], (Vec3{-1.0, 0.75, 7.0}));
  EXPECT_EQ(x[2], (Vec3{0.5, 0.5, 0.5}));
  EXPECT_EQ(x[3].y, 0.0); // -1e-18 + 1 rounds to 1 = the upper face
}

// Protects the counting sort: a permutation, cells in increasing index, original order kept within a
// cell (stable), and cell_start the running count of the cells.
TEST(CellGrid, SortIsAStablePermutationIntoCells) {
  const CellGrid g = make_grid({0, 0, 0}, {1.0, 0.8, 0.6}, 0.2, {true, false, true});
  Random rng(7);
  std::vector<Vec3> x(2000);
  for (Vec3& p : x)
    p = {rng.uniform(), 0.8 * rng.uniform(), 0.6 * rng.uniform()};
  for (std::size_t k = 0; k < 50; ++k)
    x.push_back(x[k]); // repeated points: ties to keep in order
  const CellBins bins = g.bin(x);
  ASSERT_EQ(bins.order.size(), x.size());
  ASSERT_EQ(bins.cell_start.size(), g.cell_count() + 1);
  EXPECT_EQ(bins.cell_start.front(), 0u);
  EXPECT_EQ(bins.cell_start.back(), x.size());
  std::vector<std::uint32_t> sorted = bins.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k)
    ASSERT_EQ(sorted[k], k);
  for (std::size_t c = 0; c < g.cell_count(); ++c)
    for (std::uint32_t k = bins.cell_start[c]; k < bins.cell_start[c + 1]; ++k) {
      ASSERT_EQ(g.index_of(x[bins.order[k]]), c);
      if (k > bins.cell_start[c]) {
        ASSERT_LT(bins.order[k - 1], bins.order[k]) << "not stable in cell " << c;
      }
    }
}

// The in-place sort (the rebuild's, kept in ListCarry): into bins that hold another sort's arrays, larger
// or smaller, it gives the same order and offsets as a fresh sort, and a second sort of as many points
// refills the same storage.
TEST(CellGrid, SortIntoKeptBinsEqualsAFreshSortAndKeepsItsStorage) {
  const CellGrid g = make_grid({0, 0, 0}, {1.0, 0.8, 0.6}, 0.2, {true, false, true});
  Random rng(11);
  std::vector<Vec3> x(3000);
  for (Vec3& p : x)
    p = {rng.uniform(), 0.8 * rng.uniform(), 0.6 * rng.uniform()};
  const std::vector<Vec3> fewer(x.begin(), x.begin() + 700);
  const CellGrid coarse = make_grid({0, 0, 0}, {1.0, 0.8, 0.6}, 0.4, {true, false, true});
  for (const std::vector<Vec3>* before : {&fewer, static_cast<const std::vector<Vec3>*>(&x)}) {
    CellBins kept = coarse.bin(*before); // another grid's and another count's arrays
    g.bin(x, kept);
    const CellBins fresh = g.bin(x);
    EXPECT_EQ(kept.order, fresh.order);
    EXPECT_EQ(kept.cell_start, fresh.cell_start);
    const std::uint32_t* order = kept.order.data();
    const std::uint32_t* start = kept.cell_start.data();
    g.bin(x, kept);
    EXPECT_EQ(kept.order.data(), order);
    EXPECT_EQ(kept.cell_start.data(), start);
    EXPECT_EQ(kept.order, fresh.order);
  }
}

// Protects the stencil: around every cell of grids with every combination of periodic axes (3 to 5
// cells, and the degenerate periodic 1 and 2), the visited cells are exactly those whose coordinates
// differ by at most 1 (cyclically on periodic axes), each once, in lexicographic offset order; 27 in the
// interior, fewer at open edges. first_dx = 0 keeps exactly the offsets dx >= 0.
TEST(CellGrid, NeighbourCellsAreTheAdjacentCellsEachOnce) {
  for (const std::array<int, 3> n : {std::array<int, 3>{5, 4, 3}, std::array<int, 3>{1, 2, 3}})
    for (int mask = 0; mask < 8; ++mask) {
      const std::array<bool, 3> periodic{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
      CellGrid g;
      for (int a = 0; a < 3; ++a)
        g.set_axis(a, 0.0, 1.0, n[a], periodic[a]);
      for (int x = 0; x < n[0]; ++x)
        for (int y = 0; y < n[1]; ++y)
          for (int z = 0; z < n[2]; ++z) {
            const CellGrid::Coordinates c{x, y, z};
            std::set<std::size_t> expected, expected_forward;
            for (int u = 0; u < n[0]; ++u)
              for (int v = 0; v < n[1]; ++v)
                for (int w = 0; w < n[2]; ++w) {
                  const CellGrid::Coordinates o{u, v, w};
                  bool adjacent = true;
                  for (int a = 0; a < 3; ++a)
                    adjacent = adjacent && axis_distance(c[a], o[a], n[a], periodic[a]) <= 1;
                  if (!adjacent) continue;
                  expected.insert(g.index(o));
                  // dx >= 0: the same column or the next one (cyclically on a periodic x of >= 2 cells)
                  const bool forward = u == x || (n[0] >= 2 && (periodic[0] ? (x + 1) % n[0] : x + 1) == u);
                  if (forward) expected_forward.insert(g.index(o));
                }
            std::vector<std::size_t> visited;
            std::vector<CellGrid::Coordinates> offsets;
            g.for_each_neighbour_cell(c, [&](std::size_t cell, const CellGrid::Coordinates& d) {
              visited.push_back(cell);
              offsets.push_back(d);
            });
            EXPECT_EQ(std::set<std::size_t>(visited.begin(), visited.end()), expected);
            EXPECT_EQ(visited.size(), expected.size()) << "a cell visited twice";
            EXPECT_TRUE(std::is_sorted(offsets.begin(), offsets.end()))
                << "offsets out of lexicographic order";
            if (n[0] >= 3 && n[1] >= 3 && n[2] >= 3 && mask == 7) {
              EXPECT_EQ(visited.size(), 27u);
            }
            std::vector<std::size_t> forward;
            g.for_each_neighbour_cell(
                c,
                [&](std::size_t cell, const CellGrid::Coordinates& d) {
                  EXPECT_GE(d[0], 0);
                  forward.push_back(cell);
                },
                0);
            EXPECT_EQ(std::set<std::size_t>(forward.begin(), forward.end()), expected_forward);
            EXPECT_EQ(forward.size(), expected_forward.size());
          }
    }
}

// Protects the use the neighbour list, the packing and the insertion make of the grid: with cells no
// smaller than the reach, the pairs among the candidates of each point's neighbour cells that lie within
// reach (minimum image) are exactly the pairs an all-pairs search finds, for random points in boxes
// periodic on every combination of axes. Same distance formula on both sides: no tolerance.
TEST(CellGrid, CandidatePairsAgreeWithAllPairs) {
  const double reach = 0.11;
  int compared = 0;
  for (int mask = 0; mask < 8; ++mask)
    for (std::uint64_t seed : {1u, 2u}) {
      Box box;
      box.lo = {-0.3, 0.1, 0.0};
      box.hi = {0.3, 0.6, 0.45}; // 5 x 4 x 4 cells of reach
      box.periodic = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
      CellGrid g;
      for (int a = 0; a < 3; ++a)
        g.fit_axis(a, box.lo[a], box.length(a), reach, box.periodic[a]);
      Random rng(seed + 100 * static_cast<std::uint64_t>(mask));
      std::vector<Vec3> x(600);
      for (Vec3& p : x)
        for (int a = 0; a < 3; ++a)
          p[a] = box.lo[a] + box.length(a) * rng.uniform();
      const Vec3 half = box.half_length(), full = box.full_length();
      auto within = [&](std::size_t i, std::size_t j) {
        const Vec3 d = minimum_image(x[i] - x[j], half, full);
        return dot(d, d) < reach * reach;
      };
      std::set<std::pair<std::size_t, std::size_t>> brute, grid_pairs;
      for (std::size_t i = 0; i < x.size(); ++i)
        for (std::size_t j = i + 1; j < x.size(); ++j)
          if (within(i, j)) brute.insert({i, j});
      const CellBins bins = g.bin(x);
      for (std::size_t i = 0; i < x.size(); ++i)
        g.for_each_neighbour_cell(g.coordinates(x[i]), [&](std::size_t cell, const CellGrid::Coordinates&) {
          for (std::uint32_t k = bins.cell_start[cell]; k < bins.cell_start[cell + 1]; ++k) {
            const std::size_t j = bins.order[k];
            if (j != i && within(i, j)) grid_pairs.insert({std::min(i, j), std::max(i, j)});
          }
        });
      ASSERT_GT(brute.size(), 100u);
      EXPECT_EQ(grid_pairs, brute) << "periodic mask " << mask << " seed " << seed;
      ++compared;
    }
  EXPECT_EQ(compared, 16);
}
