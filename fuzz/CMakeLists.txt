# libFuzzer targets, one per parser. Configure a separate build with clang:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DSYSTOLE_BUILD_FUZZ=ON \
#     -DSYSTOLE_BUILD_TESTS=OFF -DSYSTOLE_BUILD_EXAMPLES=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# (see fuzz/README.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SYSTOLE_BUILD_FUZZ needs clang (libFuzzer)")
endif()
foreach(target off obj ply stl intrinsic expr surface_point intrinsic_delaunay geodesic output_paths)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE systole)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The command line itself (fuzz_cli) and the cycle files check-cycle reads
# (fuzz_cycle_file): the command-line sources are compiled into the targets.
set(SYSTOLE_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/cli/main.cpp ${PROJECT_SOURCE_DIR}/src/cli/cli_support.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/out_of_memory.cpp ${PROJECT_SOURCE_DIR}/src/cli/cmd_info.cpp ${PROJECT_SOURCE_DIR}/src/cli/cmd_make.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/cmd_geodesic.cpp ${PROJECT_SOURCE_DIR}/src/cli/cmd_delaunay.cpp ${PROJECT_SOURCE_DIR}/src/cli/cmd_cycles.cpp)
foreach(target cli cycle_file)
  add_executable(fuzz_${target} fuzz_${target}.cpp ${SYSTOLE_CLI_SOURCES})
  target_compile_definitions(fuzz_${target} PRIVATE SYSTOLE_NO_MAIN)
  target_include_directories(fuzz_${target} PRIVATE ${SYSTOLE_CLI11_INCLUDE_DIR} ${SYSTOLE_JSON_INCLUDE_DIR})
  target_link_libraries(fuzz_${target} PRIVATE systole flint gmp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
