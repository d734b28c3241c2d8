include(GoogleTest)
file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(engine_tests ${ENGINE_TEST_SOURCES})
# HDF5's C library too: test_hdf5_io.cpp writes a file's bytes the engine would never write.
target_link_libraries(engine_tests PRIVATE dosator_engine dosator_warnings GTest::gtest_main HDF5::HDF5)
gtest_discover_tests(engine_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_subdirectory(faults)
add_subdirectory(peer)
add_subdirectory(scripts)
