// The analysis of a calibration study and its report folder (private to dosator_validation).
#pragma once
#include "dosator/validation/calibrate.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace dosator::validation {

struct ResponseAnalysis {
  std::vector<doe::Effect> effects; // up to the study's model_order, one per alias set
  doe::Model model;                 // least squares on the effects' terms (or the main effects, see note)
  std::string note;                 // why the model differs from the effects' terms, if it does
  double factorial_mean = 0, centre_mean = 0; // centre_mean - factorial_mean: curvature (centre points only)
};

struct Analysis {
  bool complete = false;                      // every point has every response
  std::vector<std::vector<double>> responses; // points x responses (NaN: the point failed)
  std::vector<ResponseAnalysis> per_response;
  bool has_optimum = false;
  doe::Optimum optimum;             // coded; predicted per targeted response, in study order
  std::vector<double> confirmation; // measured at the optimum (empty until run)
};

// "full factorial 2^3", "fractional factorial 2^(5-2), resolution III", "OFAT"
std::string design_name(const doe::Design& d);

// Effects, models and the optimum (when a response has a target) from the responses of every point.
Analysis analyse(const Study& s, const std::vector<std::vector<double>>& responses);

// README.md, design.csv, effects.csv, model.csv and (through plot_effects) the Pareto charts, atomically.
void write_calibration_report(const Study& s, const Analysis& a, const std::filesystem::path& dir,
                              const CalibrateOptions::PlotEffects& plot_effects);

} // namespace dosator::validation
