# A project outside hpn that uses its installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(hpn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(hpn 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE hpn::hpn)
