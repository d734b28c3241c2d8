#include "dosator/core/pair_gather.hpp"

#include "dosator/error.hpp"
#include "environment_choice.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dosator {

PairSchedule pair_schedule_from_environment() {
  return environment_choice(
      "DOSATOR_PAIR_SCHEDULE", PairSchedule::automatic,
      {{"slabs", PairSchedule::slabs}, {"gather", PairSchedule::gather}, {"auto", PairSchedule::automatic}});
}

std::string ParallelSchedule::description() const {
  if (kind == PairSchedule::gather) return "gather, " + std::to_string(units) + " blocks";
  return "slabs, " + std::to_string(units) + " per phase";
}

GatherContact* GatherBlock::reserve(std::size_t n) {
  if (contacts.capacity() < n) contacts.reserve(n + n / 8);
  if (contacts.size() < n) contacts.resize(n);
  return contacts.data();
}

std::vector<std::uint32_t> gather_blocks(const std::vector<std::uint32_t>& row_start) {
  const std::size_t n = row_start.empty() ? 0 : row_start.size() - 1;
  const std::size_t entries = n == 0 ? 0 : row_start[n];
  // Block ids are 16 bits (incoming_block): larger blocks rather than more than 65535 of them.
  const std::size_t per_block = std::max<std::size_t>(PairGather::block_entries, (entries + 65534) / 65535);
  const std::size_t wanted = std::max<std::size_t>(1, (entries + per_block - 1) / per_block);
  std::vector<std::uint32_t> start{0};
  for (std::size_t k = 1; k < wanted; ++k) {
    const auto row = static_cast<std::uint32_t>(
        std::lower_bound(row_start.begin(), row_start.end(), k * per_block) - row_start.begin());
    if (row > start.back() && row < n) start.push_back(row);
  }
  start.push_back(static_cast<std::uint32_t>(n));
  return start;
}

namespace {

// The slabs whose rows can list a partner in slab t (its own and the previous one, cyclically), in the order
// the slab loop runs them: even phase first, then by index.
std::array<std::size_t, 2> source_slabs(std::size_t t, std::size_t slabs, std::size_t& count) {
  if (slabs < 2) { // one slab: its own rows only
    count = 1;
    return {t, t};
  }
  std::array<std::size_t, 2> s{t, (t + slabs - 1) % slabs};
  count = 2;
  if (s[1] % 2 < s[0] % 2 || (s[1] % 2 == s[0] % 2 && s[1] < s[0])) std::swap(s[0], s[1]);
  return s;
}

// Calls visit(slab, row, entry, partner) for every entry whose partner lies in slab t, in the slab loop's
// order.
template <class Visit>
void for_each_incoming(const NeighbourList& list, std::size_t t, Visit&& visit) {
  std::size_t count = 0;
  const std::array<std::size_t, 2> sources = source_slabs(t, list.slab_count(), count);
  const std::uint32_t lo = list.slab_start[t], hi = list.slab_start[t + 1];
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t s = sources[k];
    for (std::uint32_t i = list.slab_start[s]; i < list.slab_start[s + 1]; ++i)
      for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
        const std::uint32_t j = list.partner[e];
        if (j >= lo && j < hi) visit(s, i, e, j);
      }
  }
}

} // namespace

void PairGather::build(const NeighbourList& list) {
  const std::size_t n = list.row_start.empty() ? 0 : list.row_start.size() - 1;
  const std::size_t entries = list.partner.size();
  block_start = gather_blocks(list.row_start);
  blocks.resize(block_count());
  incoming_contact.assign(entries, separated_entry);
  std::vector<std::uint16_t> block_of_row(n);
  const std::size_t nb = block_count();
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b)
    for (std::uint32_t i = block_start[b]; i < block_start[b + 1]; ++i)
      block_of_row[i] = static_cast<std::uint16_t>(b);
  incoming_start.assign(n + 1, 0);
  const std::size_t slabs = list.slab_count();
  // Per target slab (one thread writes its particles' counts and items): count, then fill in order.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t t = 0; t < slabs; ++t)
    for_each_incoming(list, t, [&](std::size_t, std::uint32_t, std::uint32_t, std::uint32_t j) {
      ++incoming_start[j + 1];
    });
  for (std::size_t q = 0; q < n; ++q)
    incoming_start[q + 1] += incoming_start[q];
  if (incoming_start[n] != entries)
    throw std::logic_error("pair gather: a list entry's partner lies outside its row's slab and the next");
  position_of_entry.resize(entries);
  incoming_block.resize(entries);
  incoming_split.assign(incoming_start.begin(), incoming_start.end() - 1);
  std::vector<std::uint32_t> cursor(incoming_start.begin(), incoming_start.end() - 1);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t t = 0; t < slabs; ++t)
    for_each_incoming(list, t, [&](std::size_t s, std::uint32_t i, std::uint32_t e, std::uint32_t j) {
      const std::uint32_t k = cursor[j]++;
      position_of_entry[e] = k;
      incoming_block[k] = block_of_row[i];
      // Before j's own row: an earlier phase, or the same phase and an earlier row.
      if (s % 2 < t % 2 || (s % 2 == t % 2 && i < j)) ++incoming_split[j];
    });
  current = true;
}

void PairGather::sum_into(Particles& p, double drag) const {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) {
    // The start values of compute_forces, then the slab loop's operations on q in its order.
    Vec3 f = (-drag * p.mass[q]) * p.velocity[q];
    Vec3 t{};
    auto subtract = [&](std::uint32_t from, std::uint32_t to) {
      for (std::uint32_t k = from; k < to; ++k) {
        const std::uint32_t c = incoming_contact[k];
        if (c == separated_entry) continue;
        const GatherContact& g = blocks[incoming_block[k]].contacts[c];
        f -= g.force;
        t -= g.partner_torque;
      }
    };
    subtract(incoming_start[q], incoming_split[q]);
    f += p.force[q]; // q's own row, summed by pass A
    t += p.torque[q];
    subtract(incoming_split[q], incoming_start[q + 1]);
    p.force[q] = f;
    p.torque[q] = t;
  }
}

std::size_t PairGather::bytes() const {
  std::size_t b = 0;
  for (const auto* v :
       {&block_start, &incoming_start, &incoming_split, &position_of_entry, &incoming_contact})
    b += v->capacity() * sizeof(std::uint32_t);
  b += incoming_block.capacity() * sizeof(std::uint16_t);
  for (const GatherBlock& g : blocks)
    b += g.contacts.capacity() * sizeof(GatherContact);
  return b;
}

} // namespace dosator
