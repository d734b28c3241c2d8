# `cmake --install BUILD --prefix P` installs the program, the headers, the libraries and a CMake package, so
# an outside project does `find_package(dosator CONFIG REQUIRED)` and links dosator::engine (core + io +
# process), dosator::analytic, dosator::verification or dosator::validation. ci/consumer/ is such a project;
# ci/test.sh builds it against an install.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DOSATOR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dosator)
set(DOSATOR_EXPORTED_TARGETS dosator_core dosator_io dosator_process dosator_engine dosator_fp dosator_warnings)
foreach(t dosator_analytic dosator_verification dosator_validation)
  if(TARGET ${t})
    list(APPEND DOSATOR_EXPORTED_TARGETS ${t})
  endif()
endforeach()
# Exported names without the prefix: dosator::engine, dosator::core, dosator::analytic, ...
foreach(t ${DOSATOR_EXPORTED_TARGETS})
  string(REPLACE "dosator_" "" short ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
endforeach()

install(TARGETS ${DOSATOR_EXPORTED_TARGETS} EXPORT dosator-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dosator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `dosator plot` (and calibrate, study, compare) find their scripts beside an installed program
# (engine/app/scripts.cpp): every script of engine/scripts/, so that a new one cannot be forgotten here.
file(GLOB DOSATOR_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/scripts/*.py)
install(FILES ${DOSATOR_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/dosator/scripts)
foreach(dir engine analytic verification validation)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/include/dosator)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/dosator DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(EXPORT dosator-targets NAMESPACE dosator:: DESTINATION ${DOSATOR_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dosator-config.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/dosator-config.cmake
                              INSTALL_DESTINATION ${DOSATOR_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dosator-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dosator-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/dosator-config-version.cmake
        DESTINATION ${DOSATOR_INSTALL_CMAKEDIR})
