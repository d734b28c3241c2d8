# Validation (issue 5, validation/README.md): the runs of the thesis' Table 4 as a regression gate.
# One file per concern (Table 4, manifest, comparison, report, child processes, the command): a glob.
file(GLOB DOSATOR_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dosator_validation STATIC ${DOSATOR_VALIDATION_SOURCES})
target_include_directories(dosator_validation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(dosator_validation PUBLIC dosator_engine PRIVATE dosator_warnings GSL::gsl)
target_link_libraries(dosator PRIVATE dosator_validation)
# `dosator validate` finds the manifests under this folder (validation/runs/<suite>/suite.toml).
target_compile_definitions(dosator PRIVATE DOSATOR_VALIDATION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Unit tests of the machinery (manifest, comparison, report arithmetic, designs of experiments): label unit.
include(GoogleTest)
file(GLOB DOSATOR_VALIDATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(validation_unit_tests ${DOSATOR_VALIDATION_TEST_SOURCES})
target_link_libraries(validation_unit_tests PRIVATE dosator_validation dosator_warnings GTest::gtest_main)
target_compile_definitions(validation_unit_tests PRIVATE DOSATOR_VALIDATION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(validation_unit_tests TEST_PREFIX "validation_unit." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The committed run configurations are what validation/generate_runs.py writes (edit the script, not them).
find_program(DOSATOR_PYTHON3 python3)
if(DOSATOR_PYTHON3)
  add_test(NAME validation.generated_up_to_date
           COMMAND ${DOSATOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/generate_runs.py --check)
  set_tests_properties(validation.generated_up_to_date PROPERTIES LABELS validation TIMEOUT 60)
endif()

# The numbers of the sensitivity studies' table script (sensitivity/tall_bed.py) on traces it writes;
# Debian's python3 (h5py, numpy from ci/install-deps.sh), as the other script tests.
add_test(NAME scripts.tall_bed
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_tall_bed.py
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch/tall_bed)
set_tests_properties(scripts.tall_bed PROPERTIES LABELS scripts TIMEOUT 60)

# The regression gate (label validation): the 12 Luding runs of the ci suite against the committed
# references, two jobs. Registered only once references exist (the lead generates them on a quiet machine
# with `dosator validate --suite ci --update-reference --jobs 2`); until then the label is empty.
# The Hertz gate: runs 1, 8 and 12 of the ci-hertz suite (the runs the Hertz calibration is chosen on, one per
# bed height of 5, 10 and 12.5 mm) against reference/ci-hertz/; the other nine have references too
# (`dosator validate --suite ci-hertz` gates all twelve), but all twelve would double the gate's time.
file(GLOB DOSATOR_CI_HERTZ_REFERENCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/ci-hertz/*.h5)
if(DOSATOR_CI_HERTZ_REFERENCES)
  add_test(NAME validation.ci_hertz
           COMMAND dosator validate --suite ci-hertz --runs 1,8,12 --jobs 2 --threads 1 --work
                   ${CMAKE_CURRENT_BINARY_DIR}/ci-hertz)
  set_tests_properties(validation.ci_hertz PROPERTIES LABELS validation TIMEOUT 1800 PROCESSORS 2)
endif()
file(GLOB DOSATOR_CI_REFERENCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/ci/*.h5)
if(DOSATOR_CI_REFERENCES)
  add_test(NAME validation.ci
           COMMAND dosator validate --suite ci --jobs 2 --threads 1 --work ${CMAKE_CURRENT_BINARY_DIR}/ci)
  set_tests_properties(validation.ci PROPERTIES LABELS validation TIMEOUT 1800 PROCESSORS 2)
  # The gate has teeth: ci run 1 with k1 changed by 1e-6 (relative) must fail against its reference.
  add_test(NAME validation.ci_catches_change
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_catches_change.sh $<TARGET_FILE:dosator>
                   ${CMAKE_CURRENT_BINARY_DIR}/ci-changed)
  set_tests_properties(validation.ci_catches_change PROPERTIES LABELS validation TIMEOUT 600)
  # The Table 4 report (what `--suite full` writes) from ci run 1: rows, mean |dev|, bed and trace tables.
  add_test(NAME validation.report
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/report_from_ci.sh $<TARGET_FILE:dosator>
                   ${CMAKE_CURRENT_BINARY_DIR}/ci-report)
  set_tests_properties(validation.report PROPERTIES LABELS validation TIMEOUT 600)
  # The dry run's plan counts what is left of a resumed run, and validate resumes it to the reference bits.
  add_test(NAME validation.plan_resumed
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/plan_resumed.sh $<TARGET_FILE:dosator>
                   ${CMAKE_CURRENT_BINARY_DIR}/ci-plan-resumed)
  set_tests_properties(validation.plan_resumed PROPERTIES LABELS validation TIMEOUT 600)
  # The trace store: a finished trace is kept, stands for its run on a new work folder, and not when stale.
  add_test(NAME validation.trace_store
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/trace_store.sh $<TARGET_FILE:dosator>
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/trace-store)
  set_tests_properties(validation.trace_store PROPERTIES LABELS validation TIMEOUT 600)
endif()

# `dosator calibrate` end to end on a small study (validation/calibration/ci_luding_bed.toml, 6 small beds).
add_test(NAME validation.calibrate_small
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/calibrate_small.sh $<TARGET_FILE:dosator>
                 ${CMAKE_CURRENT_BINARY_DIR}/calibrate-small)
set_tests_properties(validation.calibrate_small PROPERTIES LABELS validation TIMEOUT 600 PROCESSORS 2)

# `dosator study` end to end on a small sweep (validation/studies/ci_gap: one bed, three doses of ci run 1).
add_test(NAME validation.study_small
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/study_small.sh $<TARGET_FILE:dosator>
                 ${CMAKE_CURRENT_BINARY_DIR}/study-small)
set_tests_properties(validation.study_small PROPERTIES LABELS validation TIMEOUT 600 PROCESSORS 2)

# The trace store of a study: a finished point is kept, stands for it on a new work folder (no bed made, the
# same summary.csv), and not when its run, override or bed changed; an unwritable store is a warning.
add_test(NAME validation.study_store
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/study_store.sh $<TARGET_FILE:dosator>
                 ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/study-store)
set_tests_properties(validation.study_store PROPERTIES LABELS validation TIMEOUT 300)

# `dosator compare` on two committed ci references (seconds; validation/README.md "Comparing two traces").
add_test(NAME validation.compare_ci_references
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/compare_ci_references.sh $<TARGET_FILE:dosator>
                 ${CMAKE_CURRENT_BINARY_DIR}/compare-ci)
# label validation, not unit: it runs the program, which the sanitizer build of ci/test.sh does not build
set_tests_properties(validation.compare_ci_references PROPERTIES LABELS validation TIMEOUT 120)
