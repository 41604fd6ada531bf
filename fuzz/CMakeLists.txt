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
