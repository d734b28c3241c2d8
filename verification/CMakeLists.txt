# Verification gate (issue 3): engine path vs analytic/ references, method-derived tolerances.
add_library(dosator_verification STATIC
  src/cases.cpp
  src/run.cpp
  src/report.cpp)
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
