# Fault tests (ctest label `faults`, issue 14): damaged files, killed runs, full disks, hostile names and
# paths. GoogleTest cases in *.cpp (one executable, fault_tests) and black-box scripts in *.sh that drive the
# installed-shaped program: each script is run as `bash SCRIPT DOSATOR_PROGRAM SCRATCH_DIR` and fails the test
# with a non-zero exit. Each must stay within a few tens of seconds on 2 cores (the label runs in CI).
file(GLOB FAULT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FAULT_TEST_SOURCES)
  add_executable(fault_tests ${FAULT_TEST_SOURCES})
  target_include_directories(fault_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(fault_tests PRIVATE dosator_engine dosator_warnings GTest::gtest_main)
  target_compile_definitions(fault_tests PRIVATE DOSATOR_PROGRAM="$<TARGET_FILE:dosator>")
  add_dependencies(fault_tests dosator)
  gtest_discover_tests(fault_tests PROPERTIES LABELS faults DISCOVERY_TIMEOUT 60)
endif()

file(GLOB FAULT_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
foreach(script ${FAULT_TEST_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME faults.${name}
           COMMAND bash ${script} $<TARGET_FILE:dosator> ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name})
  set_tests_properties(faults.${name} PROPERTIES LABELS faults TIMEOUT 300)
endforeach()
