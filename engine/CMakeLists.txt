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
  src/contact/parameters.cpp
  src/contact/mixing.cpp
  src/core/particles.cpp
  src/core/neighbour_list.cpp
  src/core/simulation.cpp
  src/core/timestep.cpp
  src/core/walls.cpp
  src/process/packing.cpp
  src/process/bed.cpp
  src/process/dose.cpp
  src/process/contact_case.cpp
  src/process/contact_runner.cpp
  src/process/motion.cpp
  src/process/tube.cpp
  src/process/step.cpp
  src/io/config.cpp
  src/io/hdf5_io.cpp
  src/io/vtk_output.cpp
  src/io/liggghts_io.cpp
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
