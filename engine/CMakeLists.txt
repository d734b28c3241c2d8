# The git revision goes into every trace and bed file (program_version), so results name the code that
# made them. It is read at every build (not only when cmake configures), into one generated source file.
set(DOSATOR_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
set(DOSATOR_VERSION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
    -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in -DOUT=${DOSATOR_VERSION_SOURCE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake)
execute_process(COMMAND ${DOSATOR_VERSION_COMMAND}) # so that the file exists before the first build
add_custom_target(dosator_git_version COMMAND ${DOSATOR_VERSION_COMMAND} BYPRODUCTS ${DOSATOR_VERSION_SOURCE}
                  COMMENT "git revision for program_version")

# Three libraries, one per concern; the direction is core <- io <- process (docs: ARCHITECTURE.md).
# core (engine/src/{core,contact}): particles, box, cell grid, neighbour list, walls, simulation, time step and
#   the contact laws. Links neither toml++ nor HDF5.
# io (engine/src/io): configuration (toml++), atomic files, HDF5 (private), VTK, LIGGGHTS data files.
# process (engine/src/process): bed, dose, tube, motion, packing, step, contact runner.
file(GLOB DOSATOR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/*.cpp)
file(GLOB DOSATOR_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)
file(GLOB DOSATOR_PROCESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/process/*.cpp)

add_library(dosator_core STATIC ${DOSATOR_CORE_SOURCES} ${DOSATOR_VERSION_SOURCE})
add_dependencies(dosator_core dosator_git_version)
target_include_directories(dosator_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_compile_features(dosator_core PUBLIC cxx_std_20)
target_link_libraries(dosator_core PUBLIC OpenMP::OpenMP_CXX dosator_fp PRIVATE dosator_warnings)

# The SIMD pair loop (engine/src/core/pair_{sse2,avx2,avx512}.cpp, ARCHITECTURE.md): each unit is compiled
# for its instruction set alone and runs only where the CPU has it (runtime dispatch, pair_kernels.cpp).
# -ffp-contract=off (dosator_fp) holds for them too, so the FMA units AVX2/AVX-512 bring never fuse a
# product into a sum: every path gives the scalar path's bits. Other processors run the scalar path.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(src/core/pair_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(src/core/pair_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  target_compile_definitions(dosator_core PRIVATE DOSATOR_PAIR_SSE2 DOSATOR_PAIR_AVX2 DOSATOR_PAIR_AVX512)
  # Those units share no code with the rest: one strong external symbol each (nm, cmake/check_isa_units.cmake).
  if(CMAKE_NM)
    add_test(NAME isa_units_link_privately
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:dosator_core>" -P
                     ${PROJECT_SOURCE_DIR}/cmake/check_isa_units.cmake)
    set_tests_properties(isa_units_link_privately PROPERTIES LABELS unit)
  endif()
endif()

add_library(dosator_io STATIC ${DOSATOR_IO_SOURCES})
target_link_libraries(dosator_io PUBLIC dosator_core PkgConfig::TOMLPP PRIVATE dosator_warnings HDF5::HDF5)

add_library(dosator_process STATIC ${DOSATOR_PROCESS_SOURCES})
target_link_libraries(dosator_process PUBLIC dosator_core dosator_io PRIVATE dosator_warnings)

# The whole engine, for programs, tests and outside projects (dosator::engine).
add_library(dosator_engine INTERFACE)
target_link_libraries(dosator_engine INTERFACE dosator_core dosator_io dosator_process)

file(GLOB DOSATOR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(dosator ${DOSATOR_APP_SOURCES})
target_include_directories(dosator SYSTEM PRIVATE ${CLI11_INCLUDE_DIR}) # CLI11 is the program's alone
target_link_libraries(dosator PRIVATE dosator_engine dosator_warnings)
target_compile_definitions(dosator PRIVATE DOSATOR_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

add_subdirectory(tests)
