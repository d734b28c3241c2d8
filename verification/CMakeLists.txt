# Verification gate (issue 3): engine path vs analytic/ references, method-derived tolerances.
add_library(dosator_verification STATIC
  src/cases.cpp
  src/run.cpp
  src/report.cpp
  src/liggghts_deck.cpp
  src/liggghts_dump.cpp
  src/liggghts_verify.cpp
  src/liggghts_report.cpp)
target_include_directories(dosator_verification PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(dosator_verification PUBLIC dosator_engine dosator_analytic PRIVATE dosator_warnings)
target_compile_definitions(dosator_verification PRIVATE
  DOSATOR_VERIFICATION_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_verification.py")

# `dosator verify --report DIR` (engine/app/verify.cpp and its line in engine/app/subcommand.hpp compile only
# with DOSATOR_HAVE_VERIFY).
target_link_libraries(dosator PRIVATE dosator_verification)
target_compile_definitions(dosator PRIVATE DOSATOR_HAVE_VERIFY)

include(GoogleTest)
add_executable(verification_tests tests/test_verification.cpp)
target_link_libraries(verification_tests PRIVATE dosator_verification GTest::gtest_main dosator_warnings)
gtest_discover_tests(verification_tests TEST_PREFIX "verification." PROPERTIES LABELS verification
                     DISCOVERY_TIMEOUT 60)
# The same cases on the scalar pair loop (DOSATOR_SIMD=off; the line above runs the widest SIMD path the
# CPU has): both paths of the engine stay under the gate.
gtest_discover_tests(verification_tests TEST_PREFIX "verification.scalar." PROPERTIES LABELS verification
                     ENVIRONMENT DOSATOR_SIMD=off DISCOVERY_TIMEOUT 60)

# LIGGGHTS under the same gate (issue 19, item 4): the deck writer and dump reader (unit), and three cases run
# in LIGGGHTS-PUBLIC whose verdicts must be those of the committed report/liggghts/cases.csv (peer; needs the
# Debian package liggghts).
add_executable(liggghts_unit_tests tests/test_liggghts_deck.cpp tests/test_liggghts_dump.cpp
               tests/test_liggghts_verify.cpp)
target_link_libraries(liggghts_unit_tests PRIVATE dosator_verification GTest::gtest_main dosator_warnings)
gtest_discover_tests(liggghts_unit_tests TEST_PREFIX "verification.liggghts." PROPERTIES LABELS unit
                     DISCOVERY_TIMEOUT 60)
add_executable(liggghts_peer_tests tests/test_liggghts_peer.cpp)
target_link_libraries(liggghts_peer_tests PRIVATE dosator_verification GTest::gtest_main dosator_warnings)
target_compile_definitions(liggghts_peer_tests PRIVATE
  DOSATOR_LIGGGHTS_REPORT_CSV="${CMAKE_CURRENT_SOURCE_DIR}/report/liggghts/cases.csv")
gtest_discover_tests(liggghts_peer_tests TEST_PREFIX "peer." PROPERTIES LABELS peer DISCOVERY_TIMEOUT 60)
