cmake_minimum_required(VERSION 3.20)
project(systole VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Exact geodesics and shortest nontrivial cycles on PL surfaces")

option(SYSTOLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SYSTOLE_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(SYSTOLE_BUILD_EXAMPLES "Build the example programs" ON)
option(SYSTOLE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SYSTOLE_WERROR "Treat warnings as errors" OFF)
option(SYSTOLE_SANITIZE "Build with -fsanitize=address,undefined" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache makes CI rebuilds cheap when it is present; never required.
find_program(SYSTOLE_CCACHE ccache)
if(SYSTOLE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SYSTOLE_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${SYSTOLE_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# Before any target: the install include dir is used in src/'s usage requirements.
include(GNUInstallDirs)
include(SystoleDependencies)

set(SYSTOLE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
if(SYSTOLE_WERROR)
  list(APPEND SYSTOLE_WARNINGS -Werror)
endif()
if(SYSTOLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SYSTOLE_BUILD_FUZZ)
  # Coverage instrumentation for the library too, so the fuzzer sees inside it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)

if(SYSTOLE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SYSTOLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SYSTOLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SYSTOLE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install and export: find_package(systole) for downstream projects ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/systole DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS systole systole_cli EXPORT systoleTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT systoleTargets NAMESPACE systole:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/systole)
configure_package_config_file(cmake/systoleConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/systoleConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/systole)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/systoleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systoleConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/systoleConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/systole)
