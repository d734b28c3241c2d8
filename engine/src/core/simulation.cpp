#include "dosator/core/simulation.hpp"

#include "dosator/error.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <omp.h>
#include <sstream>

namespace dosator {

Simulation::Simulation(const Box& box, const SimulationSettings& settings, std::vector<Material> materials)
    : box_(box), settings_(settings), materials_(std::move(materials)) {
  if (materials_.empty()) throw InputError("simulation: at least one material is required");
  require_positive(settings_.dt, "simulation", "dt");
  require_non_negative(settings_.drag_rate, "simulation", "drag_rate");
  require_non_negative(settings_.skin, "simulation", "skin");
  for (int a = 0; a < 3; ++a)
    if (box_.periodic[a] && !(box_.hi[a] > box_.lo[a]))
      throw InputError(std::string("box: periodic axis ") + "xyz"[a] + " needs hi > lo");
  if (settings_.threads > 0) omp_set_num_threads(settings_.threads);
}

std::size_t Simulation::add_wall(std::unique_ptr<Wall> wall) {
  if (wall->material >= materials_.size())
    throw InputError("wall '" + wall->name + "': material index " + std::to_string(wall->material) +
                     " is not defined");
  walls_.push_back(std::move(wall));
  prepared_ = false;
  return walls_.size() - 1;
}

const ContactHistory& Simulation::wall_history(std::size_t w, int slot, std::size_t i) const {
  static const ContactHistory zero{};
  const ContactHistory* h = wall_history_[w].find(i);
  return h == nullptr ? zero : h[slot];
}

std::size_t Simulation::wall_slot_count() const {
  std::size_t slots = 0;
  for (const WallHistories& h : wall_history_)
    slots += h.slots();
  return slots;
}

SlotHistories Simulation::wall_slot_history(std::size_t slot) const {
  std::size_t w = 0;
  while (slot >= wall_history_[w].slots())
    slot -= wall_history_[w++].slots();
  return wall_history_[w].slot(slot);
}

std::size_t Simulation::wall_history_bytes() const {
  std::size_t bytes = 0;
  for (std::size_t w = 0; w < wall_history_.size(); ++w)
    bytes += wall_history_[w].bytes() + (w < wall_touching_.size() ? wall_touching_[w].capacity() : 0);
  for (const WallCandidates& c : wall_candidates_)
    bytes += c.bytes();
  return bytes;
}

ContactHistory Simulation::pair_history(std::size_t i, std::size_t j) const {
  return list_.pair_history(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
}

void Simulation::validate_materials() const {
  for (std::size_t k = 0; k < materials_.size(); ++k) {
    const std::string ctx = "material " + std::to_string(k);
    require_positive(materials_[k].density, ctx, "density");
    validate(settings_.model, materials_[k], ctx + " [" + std::string(to_string(settings_.model)) + "]");
  }
}

void Simulation::mix_pair_tables() {
  const std::size_t m = materials_.size();
  visit_contact_model(settings_.model, [&]<class Model>(LawTag<Model>) {
    PairTable<Model>& table = std::get<PairTable<Model>>(pair_tables_);
    table.particles.assign(m * m, {});
    table.walls.assign(m * m, {});
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m; ++b) {
        const auto& pa = law_parameters<Model>(materials_[a]);
        const auto& pb = law_parameters<Model>(materials_[b]);
        const double rho = 0.5 * (materials_[a].density + materials_[b].density);
        table.particles[a * m + b] = Model::mix(pa, pb, false, rho);
        table.walls[a * m + b] = Model::mix(pa, pb, true, materials_[a].density);
      }
    // How far apart a pair still interacts (law_traits.hpp): the pair loop's and the list's reach is the
    // largest of the particle table; a wall contact uses its own entry's.
    pair_range_ = 0.0;
    for (const auto& entry : table.particles)
      pair_range_ = std::max(pair_range_, interaction_range(entry));
    wall_range_.assign(m * m, 0.0);
    for (std::size_t k = 0; k < m * m; ++k)
      wall_range_[k] = interaction_range(table.walls[k]);
  });
}

void Simulation::prepare() {
  const std::size_t m = materials_.size();
  validate_materials();
  for (std::uint16_t mat : particles_.material)
    if (mat >= m) throw InputError("particle: material index " + std::to_string(mat) + " is not defined");
  mix_pair_tables();
  if (settings_.skin == 0.0) settings_.skin = default_skin(particles_.radius);
  wall_slot_base_.clear();
  std::size_t slots = 0;
  for (const auto& w : walls_) {
    if (w->max_contacts() < 1 || w->max_contacts() > 8)
      throw InputError("wall '" + w->name + "': 1 to 8 contact slots are supported");
    wall_slot_base_.push_back(slots);
    slots += static_cast<std::size_t>(w->max_contacts());
  }
  slot_force_.assign(slots, Vec3{});
  wall_history_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto wall_slots = static_cast<std::size_t>(walls_[w]->max_contacts());
    if (wall_history_[w].slots() != wall_slots)
      wall_history_[w].reset(wall_slots, particles_.size());
    else
      wall_history_[w].resize(particles_.size());
  }
  list_ = NeighbourList{};
  prepared_ = true;
  rebuild();
  // Forces at t = 0 for the first half kick. The springs must not advance here (spring_dt = 0): the
  // first step's evaluation adds the first displacement; doing it twice would be a first-order error.
  compute_forces(0.0);
}

void Simulation::rebuild() {
  rebuild_neighbour_list(particles_, box_, settings_.skin, list_, new_to_old_, pair_range_, &list_carry_);
  pair_gather_.current = false;
  find_uniform_pair();
  for (auto& h : wall_history_)
    h.gather(new_to_old_, wall_history_spare_);
  refresh_wall_masks();
}

void Simulation::release_rebuild_scratch() {
  list_carry_ = ListCarry{};
  wall_history_spare_ = WallHistories{};
  std::vector<std::uint32_t>().swap(new_to_old_);
}

// A bed of one particle material (the walls may have others) uses one pair table entry: the SIMD path then
// reads no per-contact index (compact). The particles change only with a rebuild or a restore.
void Simulation::find_uniform_pair() {
  const std::vector<std::uint16_t>& material = particles_.material;
  const bool one =
      std::adjacent_find(material.begin(), material.end(), std::not_equal_to<>()) == material.end();
  uniform_pair_ = one && !material.empty() ? material[0] * static_cast<std::uint32_t>(materials_.size() + 1)
                                           : no_uniform_pair;
}

void Simulation::refresh_wall_masks() {
  const std::size_t n = particles_.size();
  wall_touching_.resize(walls_.size());
  for (std::vector<std::uint8_t>& touching : wall_touching_)
    touching.assign(n, 0); // in place: no n-byte temporary per rebuild
  wall_candidates_.resize(walls_.size());
  for (WallCandidates& c : wall_candidates_)
    c.current = false; // the particles were reordered or replaced: listed again at the next use
  // Per block of the histories' pools (remove() touches only particle i's block): the same pools for any
  // thread count.
  const std::size_t blocks = (n + WallHistories::block - 1) / WallHistories::block;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t i = b * WallHistories::block; i < std::min(n, (b + 1) * WallHistories::block); ++i) {
        const ContactHistory* h = wall_history_[w].find(i);
        for (std::size_t s = 0; h != nullptr && s < wall_history_[w].slots(); ++s)
          if (holds_history(h[s])) wall_touching_[w][i] |= static_cast<std::uint8_t>(1u << s);
        if (wall_touching_[w][i] == 0) wall_history_[w].remove(i); // zero histories: as none
      }
  }
}

std::vector<SlotHistories> Simulation::wall_slot_histories() const {
  std::vector<SlotHistories> slots(wall_slot_count());
  for (std::size_t g = 0; g < slots.size(); ++g)
    slots[g] = wall_slot_history(g);
  return slots;
}

// The slots are checked by restore(): each of every particle, or empty (zero).
void Simulation::restore_wall_history(const std::vector<SlotHistories>& slots) {
  const std::size_t n = particles_.size();
  for (std::size_t w = 0; w < wall_history_.size(); ++w) {
    wall_history_[w].reset(wall_history_[w].slots(), n);
    wall_history_[w].assign(&slots[wall_slot_base_[w]]);
  }
  refresh_wall_masks();
}

void Simulation::step() {
  if (!prepared_) prepare();
  const double dt = settings_.dt, half = 0.5 * dt;
  const Vec3 g = settings_.gravity;
  Particles& p = particles_;
  const std::size_t n = p.size();
  // Velocity Verlet, kick-drift-kick (as LIGGGHTS' fix nve/sphere). Velocity-dependent forces (damping,
  // drag) are evaluated with the half-step velocity; the tangential spring increment v_t dt with it is
  // the exact midpoint displacement.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double im = p.inverse_mass[i];
    const Vec3 acc = im * p.force[i] + (im > 0.0 ? g : Vec3{});
    p.velocity[i] += half * acc;
    p.angular_velocity[i] += (half * p.inverse_inertia[i]) * p.torque[i];
    p.position[i] += dt * p.velocity[i];
  }
  ++steps_;
  time_ = static_cast<double>(steps_) * dt; // no drift from summing dt
  for (auto& w : walls_)
    w->move_to(time_);
  if (list_.needs_rebuild(p)) rebuild();
  compute_forces(dt);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double im = p.inverse_mass[i];
    const Vec3 acc = im * p.force[i] + (im > 0.0 ? g : Vec3{});
    p.velocity[i] += half * acc;
    p.angular_velocity[i] += (half * p.inverse_inertia[i]) * p.torque[i];
  }
}

void Simulation::compute_forces(double spring_dt) {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const double drag = settings_.drag_rate;
  const bool gather = resolved_schedule() == PairSchedule::gather;
  if (!gather) { // the gather schedule starts from these values in its pass B
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      p.force[i] = (-drag * p.mass[i]) * p.velocity[i];
      p.torque[i] = {};
    }
  } else if (!pair_gather_.current) {
    pair_gather_.build(list_); // once per list
  }
  // One branch per law here; the wall loop is a template over it, so its kernel inlines; the pair loop calls
  // the law's evaluator of the chosen instruction set (pair_kernels.hpp), or the fused scalar loop.
  visit_contact_model(settings_.model, [&]<class Model>(LawTag<Model>) {
    const PairTable<Model>& table = std::get<PairTable<Model>>(pair_tables_);
    const PairEvaluator evaluate = pair_kernels_.evaluate[ContactLaws::index_of<Model>];
    // The SIMD path's table: from the one entry every pair uses, where there is one (compact).
    const auto* pair_table = table.particles.data() + (uniform_pair_ == no_uniform_pair ? 0 : uniform_pair_);
    if (gather) {
      if (evaluate == nullptr)
        pair_forces_fused_gather<LawOf<Model>>(table.particles, spring_dt);
      else
        pair_forces_gather(pair_table, evaluate, spring_dt);
      pair_gather_.sum_into(p, drag);
    } else if (evaluate == nullptr) {
      pair_forces_fused<LawOf<Model>>(table.particles, spring_dt);
    } else {
      pair_forces(pair_table, evaluate, spring_dt);
    }
    wall_forces<LawOf<Model>>(table.walls, spring_dt);
  });
}

PairSchedule Simulation::resolved_schedule() const {
  if (pair_schedule_ != PairSchedule::automatic) return pair_schedule_;
  const std::size_t even_slabs = (list_.slab_count() + 1) / 2;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  return even_slabs >= 2 * threads ? PairSchedule::slabs : PairSchedule::gather;
}

ParallelSchedule Simulation::parallel_schedule() const {
  if (resolved_schedule() == PairSchedule::slabs) return {PairSchedule::slabs, (list_.slab_count() + 1) / 2};
  const std::size_t blocks =
      pair_gather_.current ? pair_gather_.block_count() : gather_blocks(list_.row_start).size() - 1;
  return {PairSchedule::gather, blocks};
}

namespace {

// Row i of the fused scalar loop: evaluates its entries in list order, adds the contacts' parts on i to fi
// and ti, and hands each contact's parts on its partner to emit(entry, j, F, r_j n x F_t); a separated entry
// drops its history and goes to apart(entry). Returns the row's touching count. Shared by the slab and the
// gather schedules, so both run the same operations.
template <class Law>
struct FusedRows {
  Particles& p;
  NeighbourList& list;
  const std::vector<typename Law::Parameters>& table;
  std::size_t materials;
  Vec3 half, full;
  double dt;
  double range; // Simulation::pair_range_: pairs apart by up to it are evaluated too

  template <class Emit, class Apart>
  std::size_t row(std::uint32_t i, Vec3& fi, Vec3& ti, Emit&& emit, Apart&& apart) const {
    const Vec3 xi = p.position[i], vi = p.velocity[i], wi = p.angular_velocity[i];
    const double ri = p.radius[i], mi = p.mass[i];
    const std::size_t row_material = p.material[i] * materials;
    std::size_t touching = 0;
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const std::uint32_t j = list.partner[e];
      const Vec3 d = minimum_image(xi - p.position[j], half, full);
      const double rj = p.radius[j];
      const double sum_r = ri + rj;
      const double dist2 = dot(d, d);
      PackedHistory& stored = list.history[e];
      const double reach = sum_r + range; // range 0: sum_r, bit for bit
      if (dist2 >= reach * reach) {
        stored = PackedHistory{}; // the pair separated: history is dropped
        apart(e);
        continue;
      }
      touching += range > 0.0 ? static_cast<std::size_t>(!(dist2 >= sum_r * sum_r)) : 1; // touching alone
      const PairKinematics k = pair_kinematics(d, std::sqrt(dist2), ri, rj, mi, p.mass[j], vi, wi,
                                               p.velocity[j], p.angular_velocity[j]);
      ContactHistory h = unpack(stored);
      const ContactForce c = Law::evaluate(k, table[row_material + p.material[j]], h, dt);
      stored = pack(h);
      const Vec3 lever = cross(k.normal, c.tangential); // torque_i = -r_i n x F_t, torque_j = -r_j n x F_t
      fi += c.force;
      ti -= ri * lever;
      emit(e, j, c.force, rj * lever);
    }
    return touching;
  }
};

// Rows first .. last in chunks of about pair_chunk_entries list entries (so that the SIMD path's buffers stay
// in the first-level cache): f(begin, end) per chunk.
template <class F>
void for_each_chunk(const std::vector<std::uint32_t>& row_start, std::uint32_t first, std::uint32_t last,
                    F&& f) {
  constexpr std::uint32_t pair_chunk_entries = 256;
  for (std::uint32_t begin = first, end = first; begin < last; begin = end) {
    while (end < last && row_start[end] - row_start[begin] < pair_chunk_entries)
      ++end;
    f(begin, end);
  }
}

} // namespace

// The scalar path (and a law without lane evaluators): one fused pass per row, the physics inlined.
template <class Law>
void Simulation::pair_forces_fused(const std::vector<typename Law::Parameters>& table, double dt) {
  Particles& p = particles_;
  const FusedRows<Law> rows{p,  list_,      table, materials_.size(), box_.half_length(), box_.full_length(),
                            dt, pair_range_};
  const NeighbourList& list = list_;
  // Even slabs, then odd slabs: a slab's rows touch only its own and the next slab's particles, so slabs
  // of one parity never write the same particle, and each particle's sum order is fixed by the list alone
  // (bitwise identical results for any thread count). A thread owns a contiguous block of slabs, i.e. about
  // the particles it owns in the integration loops (sorted by x), so particle data stays in its core's
  // cache (the measured gain over schedule(dynamic, 1): bench/RESULTS.md, "Static slab schedule"); an odd
  // slab waits for its two even neighbours only (core/slab_pipeline.hpp).
  const std::size_t touching = slab_pipeline_.run(list, [&](std::size_t s, std::size_t) {
    std::size_t count = 0;
    for (std::uint32_t i = list.slab_start[s]; i < list.slab_start[s + 1]; ++i) {
      Vec3 fi{}, ti{};
      count += rows.row(
          i, fi, ti,
          [&](std::uint32_t, std::uint32_t j, const Vec3& f, const Vec3& tj) {
            p.force[j] -= f;
            p.torque[j] -= tj;
          },
          [](std::uint32_t) {});
      p.force[i] += fi;
      p.torque[i] += ti;
    }
    return count;
  });
  contact_count_ = touching;
  pair_contact_count_ = touching;
}

// The gather schedule's pass A on the fused scalar path: the rows of each block in order, the partners'
// parts stored in the block (pair_gather.hpp), each row's own sums written to p.force / p.torque.
template <class Law>
void Simulation::pair_forces_fused_gather(const std::vector<typename Law::Parameters>& table, double dt) {
  Particles& p = particles_;
  const FusedRows<Law> rows{p,  list_,      table, materials_.size(), box_.half_length(), box_.full_length(),
                            dt, pair_range_};
  PairGather& gather = pair_gather_;
  const std::size_t blocks = gather.block_count();
  std::size_t touching = 0;
  // Static schedule: a thread's blocks are about the particles it owns in pass B and the integration loops.
#pragma omp parallel for schedule(static) reduction(+ : touching)
  for (std::size_t b = 0; b < blocks; ++b) {
    GatherBlock& block = gather.blocks[b];
    block.count = 0;
    for (std::uint32_t i = gather.block_start[b]; i < gather.block_start[b + 1]; ++i) {
      GatherContact* out = block.reserve(block.count + list_.row_start[i + 1] - list_.row_start[i]);
      Vec3 fi{}, ti{};
      touching += rows.row(
          i, fi, ti,
          [&](std::uint32_t e, std::uint32_t, const Vec3& f, const Vec3& tj) {
            out[block.count] = {f, tj};
            gather.incoming_contact[gather.position_of_entry[e]] = block.count++;
          },
          [&](std::uint32_t e) { gather.incoming_contact[gather.position_of_entry[e]] = separated_entry; });
      p.force[i] = fi;
      p.torque[i] = ti;
    }
  }
  contact_count_ = touching;
  pair_contact_count_ = touching;
}

// The SIMD path: the slab's rows in chunks (for_each_chunk), each in three passes (pair_kernels.hpp).
void Simulation::pair_forces(const void* table, PairEvaluator evaluate, double dt) {
  Particles& p = particles_;
  const Vec3 half = box_.half_length(), full = box_.full_length();
  const PairParticles view{p.velocity.data(), p.angular_velocity.data(), p.radius.data(), p.mass.data()};
  pair_scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  // The schedule of pair_forces_fused; within a chunk: compact the touching entries, evaluate them (W at a
  // time; contacts are independent there), then sum them in list order, so each particle's sums run in the
  // fused loop's order.
  const std::size_t touching = slab_pipeline_.run(list_, [&](std::size_t s, std::size_t thread) {
    PairScratch& scratch = pair_scratch_[thread];
    std::size_t count = 0;
    for_each_chunk(list_.row_start, list_.slab_start[s], list_.slab_start[s + 1],
                   [&](std::uint32_t begin, std::uint32_t end) {
                     const PairContacts contacts = compact(begin, end, half, full, scratch);
                     evaluate(contacts, view, list_.history.data(), table, dt);
                     accumulate_rows(begin, end, scratch);
                     count += contacts.touching;
                   });
    return count;
  });
  contact_count_ = touching;
  pair_contact_count_ = touching;
}

// The gather schedule's pass A on the SIMD path: the chunks of pair_forces over each block's rows, the sums
// replaced by store_gather_rows.
void Simulation::pair_forces_gather(const void* table, PairEvaluator evaluate, double dt) {
  Particles& p = particles_;
  const Vec3 half = box_.half_length(), full = box_.full_length();
  const PairParticles view{p.velocity.data(), p.angular_velocity.data(), p.radius.data(), p.mass.data()};
  pair_scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  const std::size_t blocks = pair_gather_.block_count();
  std::size_t touching = 0;
#pragma omp parallel for schedule(static) reduction(+ : touching)
  for (std::size_t b = 0; b < blocks; ++b) {
    PairScratch& scratch = pair_scratch_[static_cast<std::size_t>(omp_get_thread_num())];
    GatherBlock& block = pair_gather_.blocks[b];
    block.count = 0;
    for_each_chunk(list_.row_start, pair_gather_.block_start[b], pair_gather_.block_start[b + 1],
                   [&](std::uint32_t begin, std::uint32_t end) {
                     const PairContacts contacts = compact(begin, end, half, full, scratch);
                     evaluate(contacts, view, list_.history.data(), table, dt);
                     store_gather_rows(begin, end, scratch, contacts, block);
                     touching += contacts.touching;
                   });
  }
  contact_count_ = touching;
  pair_contact_count_ = touching;
}

// accumulate_rows for the gather schedule: each row's own sums (the same operations in the same order) go to
// p.force[i] / p.torque[i], the partners' parts to the block, and every entry of the chunk gets its slot.
void Simulation::store_gather_rows(std::uint32_t begin, std::uint32_t end, const PairScratch& scratch,
                                   const PairContacts& contacts, GatherBlock& block) {
  Particles& p = particles_;
  std::uint32_t* slot = pair_gather_.incoming_contact.data();
  const std::uint32_t* position = pair_gather_.position_of_entry.data();
  for (std::uint32_t e = list_.row_start[begin]; e < list_.row_start[end]; ++e)
    slot[position[e]] = separated_entry; // the touching ones are overwritten below
  GatherContact* out = block.reserve(block.count + contacts.count) + block.count;
  std::uint32_t k = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    Vec3 fi{}, ti{};
    for (const std::uint32_t row_end = scratch.row_end[i - begin]; k < row_end; ++k) {
      const Vec3 f{contacts.fx[k], contacts.fy[k], contacts.fz[k]};
      fi += f;
      ti -= Vec3{contacts.tix[k], contacts.tiy[k], contacts.tiz[k]};
      out[k] = {f, Vec3{contacts.tjx[k], contacts.tjy[k], contacts.tjz[k]}};
      slot[position[contacts.entry[k]]] = block.count + k;
    }
    p.force[i] = fi;
    p.torque[i] = ti;
  }
  block.count += static_cast<std::uint32_t>(contacts.count);
}

bool Simulation::prefetches_later() const {
  std::size_t per_particle = 0; // bytes of one particle's entries in the particles' arrays
  particles_.for_each_field(
      [&per_particle](const char*, const char*, const auto& v) { per_particle += sizeof(v[0]); });
  const std::size_t bytes = particles_.size() * per_particle +
                            list_.partner.size() * (sizeof(list_.partner[0]) + sizeof(list_.history[0]));
  return dosator::prefetches_later(prefetch_later_, bytes);
}

// Pass (1) over rows begin .. end (pair_kernels.hpp): the path's compactor where every pair uses one pair
// table entry (the table pair_forces gets then begins there), else the scalar one with each contact's
// entry; the separated pairs' histories are dropped and the padding repeats the last contact.
PairContacts Simulation::compact(std::uint32_t begin, std::uint32_t end, const Vec3& half, const Vec3& full,
                                 PairScratch& scratch) {
  const Particles& p = particles_;
  NeighbourList& list = list_;
  const std::size_t m = materials_.size();
  PairContacts c = scratch.reserve(list.row_start[end] - list.row_start[begin]);
  if (scratch.row_end.size() < end - begin) scratch.row_end.resize(end - begin);
  const bool one_entry = m == 1 || uniform_pair_ != no_uniform_pair;
  const PairCompactInput in{p.position.data(),
                            p.radius.data(),
                            p.material.data(),
                            one_entry ? 1 : m,
                            list.partner.data(),
                            list.row_start.data(),
                            list.history.data(),
                            static_cast<std::uint32_t>(list.partner.size() - 1),
                            half,
                            full,
                            pair_range_,
                            prefetches_later() ? PairPrefetch{p.velocity.data(), p.angular_velocity.data(),
                                                              p.mass.data(), p.force.data(), p.torque.data()}
                                               : PairPrefetch{}};
  const PairCompactor compactor =
      one_entry && pair_kernels_.compact != nullptr ? pair_kernels_.compact : &compact_rows_scalar;
  const PairCompaction r = compactor(in, begin, end, scratch.compact_arrays());
  for (std::uint32_t a = 0; a < r.apart; ++a)
    list.history[scratch.separated[a]] = PackedHistory{}; // the pair separated: history is dropped
  pad_contacts(scratch, r.kept);
  c.count = r.kept;
  c.touching = r.touching;
  if (one_entry) c.pair = nullptr; // every contact uses the table's first entry
  return c;
}

void Simulation::pad_contacts(PairScratch& scratch, std::size_t n) {
  if (n == 0) return;
  for (std::size_t k = n; k % pair_padding != 0; ++k) {
    for (auto* v : {&scratch.first, &scratch.second, &scratch.entry, &scratch.pair})
      (*v)[k] = (*v)[n - 1];
    for (auto* v : {&scratch.dx, &scratch.dy, &scratch.dz, &scratch.ri, &scratch.rj})
      (*v)[k] = (*v)[n - 1];
  }
}

void Simulation::accumulate_rows(std::uint32_t begin, std::uint32_t end, const PairScratch& scratch) {
  Particles& p = particles_;
  std::uint32_t k = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    Vec3 fi{}, ti{};
    for (const std::uint32_t row_end = scratch.row_end[i - begin]; k < row_end; ++k) {
      const std::uint32_t j = scratch.second[k];
      const Vec3 f{scratch.fx[k], scratch.fy[k], scratch.fz[k]};
      fi += f;
      ti -= Vec3{scratch.tix[k], scratch.tiy[k], scratch.tiz[k]};
      p.force[j] -= f;
      p.torque[j] -= Vec3{scratch.tjx[k], scratch.tjy[k], scratch.tjz[k]};
    }
    p.force[i] += fi;
    p.torque[i] += ti;
  }
}

template <class Law>
void Simulation::wall_forces(const std::vector<typename Law::Parameters>& table, double dt) {
  const std::size_t blocks = (particles_.size() + WallHistories::block - 1) / WallHistories::block;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const std::size_t slots = static_cast<std::size_t>(walls_[w]->max_contacts());
    block_force_.assign(blocks * slots, Vec3{});
    contact_count_ += current_wall_candidates(w).ranged ? wall_block_forces<Law, true>(w, table, dt)
                                                        : wall_block_forces<Law, false>(w, table, dt);
    // Wall totals are summed over fixed blocks of particles, then the blocks in order, so the sum does not
    // depend on the thread count.
    for (std::size_t s = 0; s < slots; ++s) {
      Vec3 sum{};
      for (std::size_t b = 0; b < blocks; ++b)
        sum += block_force_[b * slots + s];
      slot_force_[wall_slot_base_[w] + s] = sum;
    }
  }
}

// Wall w's candidates (core/wall_candidates.hpp), listed again when the list was rebuilt or the wall has
// moved too far since.
const WallCandidates& Simulation::current_wall_candidates(std::size_t w) {
  WallCandidates& c = wall_candidates_[w];
  const Wall& wall = *walls_[w];
  if (!c.stale(wall.translation(), particles_.size())) return c;
  const std::size_t m = materials_.size();
  std::vector<double> range(m);
  for (std::size_t a = 0; a < m; ++a)
    range[a] = wall_range_[a * m + wall.material];
  list_wall_candidates(wall, particles_, list_.position_at_build, range, wall_touching_[w], list_.skin,
                       WallHistories::block, c);
  return c;
}

// Wall w's contacts with its candidates, per block of particles (the blocks of the wall's history pools):
// forces and torques onto the particles, the slots' forces into block_force_. Returns the touching count.
// A particle that is not a candidate cannot touch the wall and holds no history with it
// (wall_candidates.hpp). Ranged (a cohesion range s_c in the wall's entries): the wall is asked for a sphere
// larger by s_c (overlap = R + s_c - distance for every wall shape) and the overlap is corrected back;
// without, the radius as is.
template <class Law, bool Ranged>
std::size_t Simulation::wall_block_forces(std::size_t w, const std::vector<typename Law::Parameters>& table,
                                          double dt) {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const std::size_t m = materials_.size();
  constexpr std::size_t block = WallHistories::block;
  const std::size_t blocks = (n + block - 1) / block;
  const Wall& wall = *walls_[w];
  const std::size_t slots = static_cast<std::size_t>(wall.max_contacts());
  WallHistories& histories = wall_history_[w]; // its pools are the blocks below
  std::vector<Vec3>& block_force = block_force_;
  std::size_t touching = 0;
  const WallCandidates& candidates = wall_candidates_[w]; // listed by wall_forces for this step
#pragma omp parallel for schedule(static) reduction(+ : touching)
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::uint32_t e = candidates.block_start[b]; e < candidates.block_start[b + 1]; ++e) {
      const std::uint32_t i = candidates.index[e];
      std::uint8_t& mask = wall_touching_[w][i];
      double range = 0.0, reach = p.radius[i];
      if constexpr (Ranged) {
        range = wall_range_[p.material[i] * m + wall.material];
        reach += range;
      }
      if (!wall.may_touch(p.position[i], reach)) {
        if (mask != 0) histories.remove(i); // far: history is dropped
        mask = 0;
        continue;
      }
      // The particle's entry (mask != 0), added at its first contact, freed when it touches no slot.
      ContactHistory* entry = mask != 0 ? histories.find(i) : nullptr;
      for (std::size_t s = 0; s < slots; ++s) {
        const auto bit = static_cast<std::uint8_t>(1u << s);
        WallContact wc;
        if (!wall.contact(static_cast<int>(s), p.position[i], reach, wc)) {
          if (mask & bit) entry[s] = ContactHistory{}; // separated: history is dropped
          mask = static_cast<std::uint8_t>(mask & ~bit);
          continue;
        }
        if (entry == nullptr) entry = histories.find_or_add(i);
        ContactHistory& h = entry[s];
        mask |= bit;
        PairKinematics k;
        k.normal = wc.normal;
        k.overlap = wc.overlap;
        if constexpr (Ranged) {
          k.overlap -= range;
          touching += static_cast<std::size_t>(k.overlap > 0.0); // touching alone, not apart within s_c
        } else {
          ++touching;
        }
        k.effective_radius = p.radius[i]; // R_wall = infinity (Eq. 7)
        k.effective_mass = p.mass[i];     // m_wall = infinity (Eq. 8)
        k.relative_velocity = contact_relative_velocity(p.velocity[i], p.angular_velocity[i], p.radius[i],
                                                        wc.surface_velocity, Vec3{}, 0.0, wc.normal);
        const ContactForce c = Law::evaluate(k, table[p.material[i] * m + wall.material], h, dt);
        p.force[i] += c.force;
        p.torque[i] -= p.radius[i] * cross(wc.normal, c.tangential);
        block_force[b * slots + s] -= c.force;
      }
      if (mask == 0 && entry != nullptr) histories.remove(i);
    }
  }
  return touching;
}

Vec3 Simulation::wall_force(std::size_t w) const {
  Vec3 sum{};
  for (int s = 0; s < walls_[w]->max_contacts(); ++s)
    sum += wall_slot_force(w, s);
  return sum;
}

Simulation::State Simulation::state() const {
  return State{particles_, list_, wall_slot_histories(), time_, steps_};
}

Simulation::State Simulation::take_state() && {
  prepared_ = false; // restore() prepares again
  pair_gather_.current = false;
  std::vector<SlotHistories> walls = wall_slot_histories();
  wall_history_.clear();
  wall_touching_.clear();
  return State{std::move(particles_), std::move(list_), std::move(walls), time_, steps_};
}

void Simulation::restore(State s) {
  if (!prepared_) prepare();
  if (s.wall_history.size() != wall_slot_count())
    throw InputError("checkpoint: it has " + std::to_string(s.wall_history.size()) +
                     " wall contact slots, this run has " + std::to_string(wall_slot_count()));
  // A slot holds every particle's history, or none (all zero: e.g. the tube a dosing run adds to a bed).
  for (std::size_t g = 0; g < s.wall_history.size(); ++g)
    if (!s.wall_history[g].empty() && s.wall_history[g].size() != s.particles.size())
      throw InputError("checkpoint: wall contact slot " + std::to_string(g) + " has " +
                       std::to_string(s.wall_history[g].size()) + " histories for " +
                       std::to_string(s.particles.size()) + " particles");
  particles_ = std::move(s.particles);
  list_ = std::move(s.list);
  pair_gather_.current = false;
  find_uniform_pair();
  restore_wall_history(s.wall_history);
  std::vector<SlotHistories>().swap(s.wall_history);
  time_ = s.time;
  steps_ = s.steps;
  for (auto& w : walls_)
    w->move_to(time_);
  // A list saved for another reach (e.g. a bed settled without the cohesion range a dosing run adds) may
  // miss pairs within this run's: rebuilt, its histories carried. The saved forces stay (see below).
  if (list_.reach != pair_range_ && list_.row_start.size() == particles_.size() + 1) rebuild();
  // The saved forces are those of the last step; recomputing them would advance the tangential springs
  // a second time, so they are kept as saved.
}

void Simulation::remove_particles(const std::vector<std::uint8_t>& keep) {
  if (!prepared_) prepare();
  const std::size_t n = particles_.size();
  std::vector<std::uint32_t> kept; // new -> old
  std::vector<std::uint32_t> old_to_new(n, UINT32_MAX);
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) {
      old_to_new[i] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(static_cast<std::uint32_t>(i));
    }
  // Compact the particle arrays and the wall histories (a gather with a shorter index list).
  particles_.permute(kept);
  for (auto& h : wall_history_)
    h.gather(kept);
  refresh_wall_masks();
  // Rebuild the pair list over the survivors, carrying the history of surviving pairs.
  NeighbourList old = std::move(list_);
  list_ = NeighbourList{};
  rebuild();
  std::vector<std::uint32_t> old_index(particles_.size()); // new -> index before the removal
  for (std::size_t k = 0; k < old_index.size(); ++k)
    old_index[k] = kept[new_to_old_[k]];
  carry_history(old, old_index, list_);
  compute_forces(0.0); // no spring increment: time does not advance here
}

double Simulation::kinetic_energy() const {
  const Particles& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]);
    if (p.inverse_inertia[i] > 0.0)
      e += 0.5 / p.inverse_inertia[i] * dot(p.angular_velocity[i], p.angular_velocity[i]);
  }
  return e;
}

} // namespace dosator
