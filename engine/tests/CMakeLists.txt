include(GoogleTest)
file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(engine_tests ${ENGINE_TEST_SOURCES})
target_link_libraries(engine_tests PRIVATE dosator_engine dosator_warnings GTest::gtest_main)
gtest_discover_tests(engine_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_subdirectory(faults)
add_subdirectory(peer)
add_subdirectory(scripts)
