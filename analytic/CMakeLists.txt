# dosator_analytic: reference solutions for single contacts (closed forms + SUNDIALS CVODE), independent
# of the engine's contact kernels. Uses dosator_engine only for dosator/parameters.hpp and
# dosator/contact_case.hpp.

# SUNDIALS (Debian libsundials-dev 6.x ships no CMake config for the split packages we need).
if(NOT TARGET SUNDIALS::cvode)
  find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
  find_library(SUNDIALS_CVODE_LIBRARY sundials_cvode REQUIRED)
  find_library(SUNDIALS_NVECSERIAL_LIBRARY sundials_nvecserial REQUIRED)
  find_library(SUNDIALS_SUNMATRIXDENSE_LIBRARY sundials_sunmatrixdense REQUIRED)
  find_library(SUNDIALS_SUNLINSOLDENSE_LIBRARY sundials_sunlinsoldense REQUIRED)
  find_library(SUNDIALS_GENERIC_LIBRARY sundials_generic) # SUNContext etc.; optional in 6.x
  add_library(SUNDIALS::cvode INTERFACE IMPORTED GLOBAL)
  target_include_directories(SUNDIALS::cvode SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR})
  target_link_libraries(SUNDIALS::cvode INTERFACE
    ${SUNDIALS_CVODE_LIBRARY} ${SUNDIALS_SUNLINSOLDENSE_LIBRARY} ${SUNDIALS_SUNMATRIXDENSE_LIBRARY}
    ${SUNDIALS_NVECSERIAL_LIBRARY})
  if(SUNDIALS_GENERIC_LIBRARY)
    target_link_libraries(SUNDIALS::cvode INTERFACE ${SUNDIALS_GENERIC_LIBRARY})
  endif()
endif()

add_library(dosator_analytic STATIC
  src/closed_form.cpp
  src/solve_contact.cpp)
target_include_directories(dosator_analytic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_compile_features(dosator_analytic PUBLIC cxx_std_20)
target_link_libraries(dosator_analytic
  PUBLIC dosator_engine
  PRIVATE GSL::gsl SUNDIALS::cvode dosator_warnings)

include(GoogleTest)
add_executable(analytic_tests
  tests/test_closed_form.cpp
  tests/test_solve_contact.cpp)
target_link_libraries(analytic_tests PRIVATE dosator_analytic GTest::gtest_main dosator_warnings)
gtest_discover_tests(analytic_tests TEST_PREFIX "analytic." PROPERTIES LABELS unit)
