# A project outside this tree that uses the installed library: find_package(fopid) and link
# fopid::fopid. Run by the CTest test install_consumer (tests/consumer/run_consumer_test.cmake).
cmake_minimum_required(VERSION 3.22)
project(fopid_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fopid 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fopid::fopid)
