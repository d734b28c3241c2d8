// dosator export-liggghts-run: the deck, its meshes, data file, run script and manifest (liggghts_run.hpp).
#include "dosator/process/liggghts_run.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/digest.hpp"
#include "dosator/io/liggghts_io.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/process/liggghts_bed.hpp"
#include "dosator/version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sys/stat.h>

namespace dosator {

namespace {

struct RunParts {
  const DoseConfig& c;
  const BedFile& bed;
  MotionProfile motion;
  TubeGeometry tube;
  LiggghtsMaterials materials;
  TubeMeshes meshes;
  long steps = 0;
  int processes = 1;
};

const char* const mesh_names[4] = {"inner_wall", "outer_wall", "rim", "piston"};

std::string header(const RunParts& p) {
  std::string s =
      "# LIGGGHTS-PUBLIC 3.8 deck of a dosator dosing run, written by dosator " + std::string(version) +
      " (export-liggghts-run) from " + p.c.source +
      ".\n"
      "# Run: ./run.sh (mpirun -np N liggghts -in in.dose -log log.liggghts); -var steps N runs N steps.\n"
      "# Import: dosator import-liggghts-trace THIS_FOLDER --out trace.h5. Atom types: 1 particles, "
      "2 floor, 3 tube.\n# What differs from dosator's run (docs/liggghts.md):\n";
  for (const std::string& n : p.materials.notes)
    s += "#  - " + n + "\n";
  return s;
}

std::string setup_lines(const RunParts& p) {
  const std::string& opt = p.materials.options;
  std::string s = "units si\natom_style granular\natom_modify map array\nboundary p p f\nnewton off\n"
                  "communicate single vel yes\nprocessors * * 1\nread_data bed.data\n"
                  "neighbor " +
                  deck_number(p.bed.state.list.skin) + " bin\nneigh_modify delay 0\n" +
                  property_lines(p.materials) + "pair_style gran " + p.materials.model + " " + opt +
                  "\npair_coeff * *\n"
                  "fix floor all wall/gran " +
                  p.materials.model + " primitive type 2 zplane 0.0 " + opt + "\n";
  for (const char* m : mesh_names)
    s += "fix " + std::string(m) + " all mesh/surface/stress file " + m + ".stl type 3\n";
  s += "fix tube all wall/gran " + p.materials.model +
       " mesh n_meshes 4 meshes inner_wall outer_wall rim piston " + opt + "\n";
  s += "variable zero equal 0\nvariable vz equal \"" + liggghts_velocity_formula(p.motion) + "\"\n";
  s += "variable zb equal \"" + liggghts_position_formula(p.motion) + "\"\n";
  for (const char* m : mesh_names)
    s += "fix move_" + std::string(m) + " all move/mesh mesh " + m + " linear/variable v_zero v_zero v_vz\n";
  s += "fix gravity all gravity 9.81 vector 0.0 0.0 -1.0\nfix integrate all nve/sphere\ntimestep " +
       deck_number(p.c.dt) + "\n";
  return s;
}

// The measurements of the trace (dose.cpp's rows): centres strictly inside the analytic chamber. The output
// also carries the mesh velocity v_vz (tube_velocity, not a trace row): a check that LIGGGHTS reads the
// formula as Eq. 26.
std::string measurement_lines(const RunParts& p) {
  const double ri = 0.5 * p.tube.inner_diameter;
  const std::string ax = deck_number(p.tube.axis_x), ay = deck_number(p.tube.axis_y);
  std::string s = "variable in_chamber atom \"((x-" + ax + ")*(x-" + ax + ")+(y-" + ay + ")*(y-" + ay + ")<" +
                  deck_number(ri * ri) + ")*(z>v_zb)*(z<v_zb+" + deck_number(p.tube.chamber_length) + ")\"\n";
  s += "variable chamber_mass atom \"v_in_chamber*mass\"\n"
       "compute chamber all reduce sum v_chamber_mass v_in_chamber\n"
       "compute ke all ke\ncompute erot all erotate/sphere\n"
       "variable t equal time\nvariable z equal v_zb\nvariable mass equal c_chamber[1]\n"
       "variable n_chamber equal c_chamber[2]\nvariable ekin equal c_ke+c_erot\n";
  for (int axis = 1; axis <= 3; ++axis) {
    std::string sum;
    for (const char* m : mesh_names)
      sum += std::string(sum.empty() ? "" : "+") + "f_" + m + "[" + std::to_string(axis) + "]";
    s += "variable tube_" + std::string(1, "xyz"[axis - 1]) + " equal " + sum + "\n";
  }
  for (const char* m : mesh_names)
    s += "variable " + std::string(m) + "_z equal f_" + m + "[3]\n";
  return s;
}

const char* const row_columns =
    "t z mass particles_in_chamber piston_force inner_wall_force_z outer_wall_force_z "
    "rim_force_z tube_force_x tube_force_y kinetic_energy tube_velocity";
const char* const row_values = "${t} ${z} ${mass} ${n_chamber} ${piston_z} ${inner_wall_z} ${outer_wall_z} "
                               "${rim_z} ${tube_x} ${tube_y} ${ekin} ${vz}";

std::string run_lines(const RunParts& p) {
  const std::string every = std::to_string(p.c.output_every), row = row_values;
  return "variable steps index " + std::to_string(p.steps) +
         "\nthermo_style custom step atoms c_chamber[1] c_chamber[2] c_ke c_erot v_tube_z\nthermo " + every +
         "\nrun 0\n"
         "print \"# dosator-liggghts-output 1 columns: " +
         std::string(row_columns) +
         "\" file dose.txt screen no\n"
         "print \"" +
         row +
         "\" append dose.txt screen no\n"
         "fix output all print " +
         every + " \"" + row +
         "\" append dose.txt screen no title none\n"
         "run ${steps}\nunfix output\n"
         "# The last sample when steps is not a multiple of output.every (dosator samples the end too).\n"
         "variable rest equal \"v_steps-floor(v_steps/" +
         every + ")*" + every +
         "\"\n"
         "if \"${rest} > 0\" then \"run 0\" \"print '" +
         row +
         "' append dose.txt screen no\"\n"
         "print \"# end steps ${steps}\" append dose.txt screen no\n";
}

std::string run_script(int processes) {
  return "#!/bin/sh\n# Written by dosator export-liggghts-run: the deck on " + std::to_string(processes) +
         " MPI process(es); on a cluster change -np (or submit this line). DOSATOR_MPIRUN_FLAGS adds mpirun\n"
         "# options (e.g. --oversubscribe).\ncd \"$(dirname \"$0\")\" || exit 1\n"
         "exec mpirun ${DOSATOR_MPIRUN_FLAGS:-} -np " +
         std::to_string(processes) + " liggghts -in in.dose -log log.liggghts \"$@\"\n";
}

std::string manifest(const RunParts& p, const std::filesystem::path& bed) {
  std::string s = "# dosator export-liggghts-run manifest 1 (key value), read by import-liggghts-trace\n";
  const auto put = [&s](const std::string& k, const std::string& v) { s += k + " " + v + "\n"; };
  put("model", std::string(to_string(p.c.model)));
  put("dt", deck_number(p.c.dt));
  put("steps", std::to_string(p.steps));
  put("output_every", std::to_string(p.c.output_every));
  put("bed_height", deck_number(p.bed.bed_height));
  put("gap", deck_number(p.c.gap));
  put("z0", deck_number(p.motion.z0));
  put("machine_speed", deck_number(p.c.machine_speed));
  put("inner_diameter", deck_number(p.tube.inner_diameter));
  put("chamber_length", deck_number(p.tube.chamber_length));
  put("wall_thickness", deck_number(p.tube.wall_thickness));
  put("theta", deck_number(p.motion.theta));
  put("v_hat", deck_number(p.motion.v_hat));
  put("omega", deck_number(p.motion.omega));
  put("particle_density", deck_number(p.bed.density));
  put("particles", std::to_string(p.bed.state.particles.size()));
  put("box_x", deck_number(p.bed.box_x));
  put("box_y", deck_number(p.bed.box_y));
  put("mesh_sides", std::to_string(p.meshes.sides));
  put("mesh_area_error", deck_number(p.meshes.area_error));
  put("bed_digest", file_digest(bed).hex());
  put("bed", std::filesystem::absolute(bed).string());
  return s;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

double mean_radius(const BedFile& bed) {
  double sum = 0;
  for (double r : bed.state.particles.radius)
    sum += r;
  return bed.state.particles.size() > 0 ? sum / static_cast<double>(bed.state.particles.size()) : 0.0;
}

void prepare_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder))
    throw InputError("--out " + folder.string() + ": not a folder and cannot be made one" +
                     (ec ? ": " + ec.message() : std::string()));
}

} // namespace

LiggghtsRunExport export_liggghts_run(const DoseConfig& c, const std::filesystem::path& bed_path,
                                      const std::filesystem::path& folder,
                                      const LiggghtsRunOptions& options) {
  if (options.processes < 1)
    throw InputError("--processes " + std::to_string(options.processes) + " is out of range: must be >= 1");
  const BedFile bed = read_bed_file(bed_path);
  RunParts p{c, bed, dose_motion(c, bed.bed_height), place_tube(c, bed), {}, {}, 0, options.processes};
  p.materials = liggghts_materials({c.model, c.material, c.floor_material, c.tube_material, c.source},
                                   options.hertz_cohesion, mean_radius(bed), bed.density);
  p.meshes = tube_meshes(p.tube, p.motion.z0, polygon_sides(options.max_area_error));
  p.steps = static_cast<long>(std::ceil((p.motion.duration() + c.settle_after) / c.dt - 1e-9)); // as run_dose
  p.materials.notes.push_back(
      "tube: 4 meshes, polygons of " + std::to_string(p.meshes.sides) +
      " sides inscribed in the circles (area error " + deck_number(p.meshes.area_error) +
      "); no separate edge slots: LIGGGHTS handles facet edges inside each mesh, so the "
      "rim-edge forces are part of the rim and wall forces (no edge_force_z column)");
  p.materials.notes.push_back(
      "motion: move/mesh linear/variable with Eq. 26's velocity at the step's end time; the "
      "mesh position is its sum over steps (dosator sets Eq. 27 exactly); the chamber is "
      "measured with Eq. 27's exact lower edge and the true circle r < d/2");
  p.materials.notes.push_back(
      "contact history starts empty (a data file has none); the bed's tangential springs "
      "and Luding delta_max are lost");
  p.materials.notes.push_back("not measured: floor_force_z, contacts; no snapshots or checkpoints");
  prepare_folder(folder);
  LiggghtsData data =
      bed_to_liggghts(bed, "LIGGGHTS data file (atom_style granular, SI) written by dosator " +
                               std::string(version) + " for in.dose");
  data.atom_types = 3;
  double d_max = 0;
  for (double r : bed.state.particles.radius)
    d_max = std::max(d_max, 2 * r);
  data.hi.z = std::max(data.hi.z, p.motion.z0 + p.tube.length + 4 * d_max); // the tube stays in the box
  write_liggghts_data(folder / "bed.data", data);
  for (const StlSolid* s : {&p.meshes.inner_wall, &p.meshes.outer_wall, &p.meshes.rim, &p.meshes.piston})
    write_stl(folder / (s->name + ".stl"), *s);
  write_text(folder / "in.dose", header(p) + setup_lines(p) + measurement_lines(p) + run_lines(p));
  write_text(folder / "run.sh", run_script(p.processes));
  ::chmod((folder / "run.sh").c_str(), 0755);
  write_text(folder / "run.toml", c.toml_text);
  write_text(folder / "run.info", manifest(p, bed_path));
  return {bed.state.particles.size(), p.steps, p.meshes.sides, p.meshes.area_error, p.materials.notes};
}

} // namespace dosator
