// The validation suites of the thesis' Table 4 (validation/README.md): a suite manifest
// (validation/runs/<suite>/suite.toml) lists beds and dosing runs; `dosator validate` creates the beds,
// runs the doses (several at once as child `dosator` processes), compares each trace with its reference
// (validation/reference/<suite>/) or rewrites the references, and for the full suite writes a report like
// Table 4 with plots. This header gathers the parts.
#pragma once
#include "dosator/validation/compare.hpp"
#include "dosator/validation/report.hpp"
#include "dosator/validation/suite.hpp"
#include "dosator/validation/table4.hpp"
#include "dosator/validation/validate.hpp"
