// The DEM simulation: particles, box, walls, contact law, neighbour list and the velocity-Verlet step.
// Process code (bed, dosator, measurements) lives outside and drives this class.
#pragma once
#include "dosator/contact/laws.hpp"
#include "dosator/core/box.hpp"
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/pair_gather.hpp"
#include "dosator/core/pair_kernels.hpp"
#include "dosator/core/particles.hpp"
#include "dosator/core/slab_pipeline.hpp"
#include "dosator/core/slot_histories.hpp"
#include "dosator/core/wall_candidates.hpp"
#include "dosator/core/wall_history.hpp"
#include "dosator/core/walls.hpp"

#include <memory>
#include <vector>

namespace dosator {

// A material: its parameters for every registered law (material.hertz, material.luding, ...; only the
// run's law is used) and its density.
struct Material : LawTables {
  double density = 1539.0; // [kg/m^3] Lactohale 100 (thesis 3.2.3)
};

struct SimulationSettings {
  ContactModelKind model = ContactModelKind::luding;
  double dt = 1e-7;          // [s]
  Vec3 gravity{0, 0, -9.81}; // [m/s^2]
  // Linear drag a = -drag_rate v [1/s]; drag_rate = |g| / v_terminal gives terminal velocity v_terminal
  // (the bed settling of thesis 2.4.1). 0 = no drag.
  double drag_rate = 0.0;
  double skin = 0.0; // Verlet skin [m]; 0 picks default_skin() (neighbour_list.hpp)
  int threads = 0;   // 0 = OpenMP default
};

class Simulation {
public:
  Simulation(const Box& box, const SimulationSettings& settings, std::vector<Material> materials);

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const Box& box() const { return box_; }
  const SimulationSettings& settings() const { return settings_; }
  const std::vector<Material>& materials() const { return materials_; }
  const NeighbourList& neighbour_list() const { return list_; }

  // Takes ownership; returns the wall index.
  std::size_t add_wall(std::unique_ptr<Wall> wall);
  std::size_t wall_count() const { return walls_.size(); }
  const Wall& wall(std::size_t w) const { return *walls_[w]; }
  // Total force exerted by the particles on wall w (all its contact slots) during the last force
  // evaluation [N], and the part of it exerted through one slot (e.g. the piston face of the tube).
  Vec3 wall_force(std::size_t w) const;
  const Vec3& wall_slot_force(std::size_t w, int slot) const {
    return slot_force_[wall_slot_base_[w] + static_cast<std::size_t>(slot)];
  }
  Wall& wall(std::size_t w) { return *walls_[w]; }
  // History of particle i's contact with wall w, slot s (zero when not touching).
  const ContactHistory& wall_history(std::size_t w, int slot, std::size_t i) const;
  // The wall contact slots of all walls in order (wall 0's slots, then wall 1's, ...; 0 before prepare())
  // and one slot's histories of every particle (State::wall_history[slot]; sparse, as the simulation's).
  std::size_t wall_slot_count() const;
  SlotHistories wall_slot_history(std::size_t slot) const;
  // Bytes of the wall histories, their contact masks and the walls' candidate lists (capacities).
  std::size_t wall_history_bytes() const;

  // Validates materials, builds the neighbour list and evaluates the initial forces. Called by step()
  // on first use; call it explicitly after adding particles to read forces at t = 0.
  void prepare();
  void step();
  void run(long steps) {
    for (long k = 0; k < steps; ++k)
      step();
  }

  double time() const { return time_; }
  long step_count() const { return steps_; }
  // Touching (delta_n > 0) pairs + wall contacts, and touching pairs alone; pairs within a cohesion range
  // but apart are not counted.
  std::size_t contact_count() const { return contact_count_; }
  std::size_t pair_contact_count() const { return pair_contact_count_; }
  double kinetic_energy() const; // translational + rotational [J]

  // The pair loop's evaluation path: DOSATOR_SIMD when constructed (pair_path_from_environment), else
  // what set_pair_path chose; every path gives bitwise the same results.
  void set_pair_path(PairPath path) { pair_kernels_ = pair_kernels(path); }
  const PairKernels& pair_loop() const { return pair_kernels_; }
  // The pair loop's parallel schedule: DOSATOR_PAIR_SCHEDULE when constructed (pair_gather.hpp), else what
  // set_pair_schedule chose; every schedule gives bitwise the same results. parallel_schedule() is the one
  // the next step runs (automatic resolved for the current thread count and list) and its work units.
  void set_pair_schedule(PairSchedule schedule) { pair_schedule_ = schedule; }
  ParallelSchedule parallel_schedule() const;
  // Whether the pair loop's compaction prefetches the later passes' partner data (pair_kernels.hpp,
  // PrefetchLater): DOSATOR_PREFETCH_LATER when constructed, else what set_prefetch_later chose; automatic
  // resolved for the current particles and list. A hint only: the results are bitwise the same either way.
  void set_prefetch_later(PrefetchLater mode) { prefetch_later_ = mode; }
  bool prefetches_later() const;
  // Bytes of the gather schedule's arrays (0 until a step has run it).
  std::size_t pair_gather_bytes() const { return pair_gather_.bytes(); }

  // Pair history as seen from i (zero when not listed); see NeighbourList::find.
  ContactHistory pair_history(std::size_t i, std::size_t j) const;

  // The complete dynamic state. Restoring a saved state into a simulation with the same settings,
  // materials and walls continues bitwise identically to an uninterrupted run (checkpoints).
  struct State {
    Particles particles;
    NeighbourList list;
    std::vector<SlotHistories> wall_history; // [wall slot], sparse; restore(): an empty slot is zero
    double time = 0.0;
    long steps = 0;
  };
  State state() const;
  // The state moved out, without a copy (for writing it at the end); the simulation is empty afterwards and
  // must be restored before it steps again.
  State take_state() &&;
  void restore(State s);
  // Frees what the rebuild keeps between calls so as not to allocate (the carry's and the sort's index
  // arrays, the last permutation, the wall histories' spare: ~35 B per particle), so that a checkpoint's
  // buffers can take their place at the run's memory peak (bench/RESULTS.md, "The rebuild's scratch
  // kept"). Changes no value: the next rebuild allocates them again, as after a restore.
  void release_rebuild_scratch();
  // Re-evaluates the forces of the current state without advancing time or the springs (after changing
  // settings that enter the forces, e.g. switching the settling drag off or adding a wall).
  void reevaluate_forces() { compute_forces(0.0); }
  void set_drag_rate(double rate) { settings_.drag_rate = rate; }
  // Removes the particles for which keep(i) is false (e.g. trimming a bed), keeping contact history of the
  // remaining pairs; forces are re-evaluated.
  template <class Keep>
  void remove_particles_if_not(Keep keep);

private:
  void rebuild();
  // spring_dt: the time over which the tangential springs advance (dt in a step, 0 when only re-evaluating).
  void compute_forces(double spring_dt);
  // The scalar path: one fused pass over the list.
  template <class Law>
  void pair_forces_fused(const std::vector<typename Law::Parameters>& table, double dt);
  // The SIMD path. table: the law's pair table (const Law::Parameters*); evaluate: the law's evaluator
  // (pair_kernels.hpp). The three passes over rows begin .. end:
  void pair_forces(const void* table, PairEvaluator evaluate, double dt);
  // Pass (1) for this run's reach (ranged when pair_range_ > 0) and materials.
  PairContacts compact(std::uint32_t begin, std::uint32_t end, const Vec3& half, const Vec3& full,
                       PairScratch& scratch);
  static void pad_contacts(PairScratch& scratch, std::size_t n);
  void accumulate_rows(std::uint32_t begin, std::uint32_t end, const PairScratch& scratch);
  // The gather schedule's pass A (pair_gather.hpp) on the fused scalar path and on the SIMD path; pass B is
  // PairGather::sum_into.
  PairSchedule resolved_schedule() const;
  template <class Law>
  void pair_forces_fused_gather(const std::vector<typename Law::Parameters>& table, double dt);
  void pair_forces_gather(const void* table, PairEvaluator evaluate, double dt);
  void store_gather_rows(std::uint32_t begin, std::uint32_t end, const PairScratch& scratch,
                         const PairContacts& contacts, GatherBlock& block);
  template <class Law>
  void wall_forces(const std::vector<typename Law::Parameters>& table, double dt);
  template <class Law, bool Ranged>
  std::size_t wall_block_forces(std::size_t w, const std::vector<typename Law::Parameters>& table, double dt);

  Box box_;
  SimulationSettings settings_;
  std::vector<Material> materials_;
  Particles particles_;
  NeighbourList list_;
  ListCarry list_carry_; // the rebuild's index arrays for the carried histories (rebuild_neighbour_list)
  std::vector<std::unique_ptr<Wall>> walls_;
  std::vector<WallHistories> wall_history_; // [wall]: only particles touching the wall hold an entry
  WallHistories wall_history_spare_;        // the rebuild's gather refills its index, then swaps (gather)
  std::vector<std::size_t> wall_slot_base_;
  // [wall][particle] bit s set while slot s holds (possibly non-zero) history: lets the wall loop skip
  // far particles without touching their history; a particle holds a wall_history_ entry while its mask is
  // not zero. Derived from wall_history_ (refresh_wall_masks()).
  std::vector<std::vector<std::uint8_t>> wall_touching_;
  // [wall] the particles the wall loop visits (core/wall_candidates.hpp); not current after every rebuild
  // and restore, listed again when stale.
  std::vector<WallCandidates> wall_candidates_;
  const WallCandidates& current_wall_candidates(std::size_t w);
  void refresh_wall_masks();
  std::vector<SlotHistories> wall_slot_histories() const; // State::wall_history
  void restore_wall_history(const std::vector<SlotHistories>& slots);
  std::vector<Vec3> slot_force_;  // [wall slot]
  std::vector<Vec3> block_force_; // scratch of wall_forces, kept to avoid an allocation per step
  void remove_particles(const std::vector<std::uint8_t>& keep);
  // Mixed constants of every material pair for law Model ([m_i * M + m_j]; walls: m_j = the wall's).
  template <class Model>
  struct PairTable {
    std::vector<typename Model::PairParameters> particles, walls;
  };
  ContactLaws::map<PairTable> pair_tables_; // only the run's law's table is filled (prepare())
  // Separation up to which pairs interact (law_traits.hpp interaction_range): the largest of the particle
  // table (the pair loop's and the list's reach), and per wall table entry. 0: in contact only.
  double pair_range_ = 0.0;
  std::vector<double> wall_range_;
  void validate_materials() const;
  void mix_pair_tables();
  std::vector<std::uint32_t> new_to_old_;
  PairKernels pair_kernels_ = pair_kernels(pair_path_from_environment());
  // The particle pair table index (m_i * M + m_j) of every pair when all particles have one material (set
  // at rebuild), else no_uniform_pair.
  static constexpr std::uint32_t no_uniform_pair = 0xFFFFFFFFu;
  std::uint32_t uniform_pair_ = no_uniform_pair;
  void find_uniform_pair();
  std::vector<PairScratch> pair_scratch_; // one per OpenMP thread
  SlabPipeline slab_pipeline_;            // the slab schedule's loop (core/slab_pipeline.hpp)
  PairSchedule pair_schedule_ = pair_schedule_from_environment();
  PrefetchLater prefetch_later_ = prefetch_later_from_environment();
  PairGather pair_gather_; // the gather schedule's index (rebuilt with the list) and pass A's output
  bool prepared_ = false;
  double time_ = 0.0;
  long steps_ = 0;
  std::size_t contact_count_ = 0;
  std::size_t pair_contact_count_ = 0;
};

template <class Keep>
void Simulation::remove_particles_if_not(Keep keep) {
  std::vector<std::uint8_t> flags(particles_.size());
  for (std::size_t i = 0; i < flags.size(); ++i)
    flags[i] = keep(i) ? 1 : 0;
  remove_particles(flags);
}

} // namespace dosator
