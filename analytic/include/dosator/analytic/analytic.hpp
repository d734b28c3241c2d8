// Umbrella header of the analytic reference library (dosator_analytic).
#pragma once
#include "dosator/analytic/closed_form.hpp"
#include "dosator/analytic/solve_contact.hpp"
