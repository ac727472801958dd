# A separate project that uses the installed package: find_package(rectatlas) must work.
cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
find_package(rectatlas 0.2 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rectatlas::rectatlas)
