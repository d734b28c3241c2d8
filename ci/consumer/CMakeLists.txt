# An outside project that uses an installed dosator (ci/test.sh builds it against `cmake --install`):
#   cmake -S ci/consumer -B BUILD -DCMAKE_PREFIX_PATH=PREFIX && cmake --build BUILD && BUILD/dosator_consumer
cmake_minimum_required(VERSION 3.25)
project(dosator_consumer LANGUAGES CXX)
find_package(dosator 0.1 CONFIG REQUIRED)
add_executable(dosator_consumer main.cpp)
target_link_libraries(dosator_consumer PRIVATE dosator::engine dosator::analytic)
if(NOT TARGET dosator::verification)
  message(FATAL_ERROR "the dosator package lacks dosator::verification")
endif()
