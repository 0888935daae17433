# A project of its own that uses the installed ipack package, as an embedding
# application would: find_package(ipack), link ipack::engine. Built and run by
# the CTest test "install: ..." (tests/consumer/run.cmake); README's API example.
cmake_minimum_required(VERSION 3.20)
project(ipack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ipack 0.1 REQUIRED)
add_executable(ipack_consumer main.cpp)
target_link_libraries(ipack_consumer PRIVATE ipack::engine)
