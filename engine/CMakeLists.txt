# The git revision goes into every trace and bed file (program_version), so results name the code that
# made them. Re-run cmake to refresh it; "unknown" outside a git checkout.
execute_process(COMMAND git describe --always --dirty --abbrev=10 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE DOSATOR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DOSATOR_GIT_REVISION)
  set(DOSATOR_GIT_REVISION unknown)
endif()
configure_file(include/dosator/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dosator/version.hpp @ONLY)

add_library(dosator_engine STATIC
  src/parameters.cpp
  src/contact_parameters.cpp
  src/particles.cpp
  src/neighbour_list.cpp
  src/simulation.cpp
  src/timestep.cpp
  src/walls.cpp
  src/packing.cpp
  src/bed.cpp
  src/dose.cpp
  src/config.cpp
  src/contact_case.cpp
  src/contact_runner.cpp
  src/hdf5_io.cpp
  src/vtk_output.cpp
  src/motion.cpp
  src/dosator_tube.cpp
  src/validation.cpp
  src/liggghts_io.cpp
  src/bed_step.cpp
)
target_include_directories(dosator_engine PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(dosator_engine SYSTEM PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(dosator_engine PUBLIC OpenMP::OpenMP_CXX PkgConfig::TOMLPP dosator_fp
                      PRIVATE dosator_warnings HDF5::HDF5)

add_executable(dosator app/main.cpp)
target_link_libraries(dosator PRIVATE dosator_engine dosator_warnings)
target_compile_definitions(dosator PRIVATE DOSATOR_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

add_subdirectory(tests)
