# A downstream project: proves that an installed systole is usable through
# find_package(systole) alone.
cmake_minimum_required(VERSION 3.20)
project(systole_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(systole 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE systole::systole)
