# The git revision goes into every trace and bed file (program_version), so results name the code that
# made them. It is read at every build (not only when cmake configures), into one generated source file.
set(DOSATOR_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
set(DOSATOR_VERSION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
    -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in -DOUT=${DOSATOR_VERSION_SOURCE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake)
execute_process(COMMAND ${DOSATOR_VERSION_COMMAND}) # so that the file exists before the first build
add_custom_target(dosator_git_version COMMAND ${DOSATOR_VERSION_COMMAND} BYPRODUCTS ${DOSATOR_VERSION_SOURCE}
                  COMMENT "git revision for program_version")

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
  ${DOSATOR_VERSION_SOURCE}
)
target_include_directories(dosator_engine PUBLIC include)
add_dependencies(dosator_engine dosator_git_version)
target_include_directories(dosator_engine SYSTEM PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(dosator_engine PUBLIC OpenMP::OpenMP_CXX PkgConfig::TOMLPP dosator_fp
                      PRIVATE dosator_warnings HDF5::HDF5)

add_executable(dosator app/main.cpp)
target_link_libraries(dosator PRIVATE dosator_engine dosator_warnings)
target_compile_definitions(dosator PRIVATE DOSATOR_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

add_subdirectory(tests)
