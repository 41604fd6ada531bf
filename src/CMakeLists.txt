# The library: one target, sources grouped by layer (DESIGN.md).
add_library(systole
  exact/integer.cpp
  exact/rational.cpp
  exact/expr.cpp
  exact/expr_arb.cpp
  exact/expr_calcium.cpp
  exact/calcium_bridge.c
  exact/expr_modular.cpp
  exact/expr_multiquadratic.cpp
  exact/expr_nested.cpp
  exact/radical_field.cpp
  exact/expr_text.cpp
  exact/real_functions.cpp
  exact/ball.cpp
  exact/sign_sum_sqrt.cpp
  mesh/halfedge_mesh.cpp
  mesh/soup_analysis.cpp
  geometry/surface.cpp
  geometry/scaled_coordinates.cpp
  geometry/angles.cpp
  geometry/layout.cpp
  geometry/surface_point.cpp
  mesh/gluing.cpp
  intrinsic/intrinsic_triangulation.cpp
  intrinsic/delaunay.cpp
  topology/tree_cotree.cpp
  topology/curve_topology.cpp
  topology/graph_cycles.cpp
  topology/geodesic_cycles.cpp
  intrinsic/tracing.cpp
  intrinsic/common_subdivision.cpp
  geodesic/engine_run.cpp
  geodesic/engine_windows.cpp
  geodesic/engine_pseudo_sources.cpp
  geodesic/engine_replay.cpp
  geodesic/engine_ties.cpp
  geodesic/engine_paths.cpp
  geodesic/distance.cpp
  geodesic/windowed_solve.cpp
  geodesic/trace.cpp
  geodesic/delaunay_geodesics.cpp
  io/read_off.cpp
  io/read_obj.cpp
  io/read_ply.cpp
  io/read_stl.cpp
  io/read_intrinsic.cpp
  io/triangulate.cpp
  io/input.cpp
  io/writers.cpp
  io/output_files.cpp
  io/info.cpp
  io/render.cpp
  builtin/surfaces.cpp
)
add_library(systole::systole ALIAS systole)
# CGAL's double intervals need a compiler that respects the FPU rounding mode
# (no constant folding or reordering across a mode change); CGAL's own CMake
# adds -frounding-math for GCC. The geodesic engine runs whole stretches with
# the rounding upward (unprotected intervals), and a file of it built without
# the flag silently loses the certificate: so the whole library has it (at
# round-to-nearest it changes no result).
target_compile_options(systole PRIVATE $<$<CXX_COMPILER_ID:GNU>:-frounding-math>)
target_include_directories(systole PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(systole PRIVATE ${SYSTOLE_CGAL_INCLUDE_DIR} ${SYSTOLE_JSON_INCLUDE_DIR})
target_include_directories(systole SYSTEM PRIVATE ${SYSTOLE_STB_INCLUDE_DIR})
target_compile_options(systole PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${SYSTOLE_WARNINGS}>)
# Calcium 0.4's headers are not valid C++; the one file that includes them is
# C (exact/calcium_bridge.c), so no -fpermissive is needed anywhere.
target_link_libraries(systole PUBLIC gmpxx gmp PRIVATE calcium flint-arb flint mpfr)
set_target_properties(systole PROPERTIES EXPORT_NAME systole)
if(SYSTOLE_SANITIZE)
  # Consumers of a sanitized static library must link the sanitizer runtimes.
  target_link_options(systole INTERFACE -fsanitize=address,undefined)
endif()

add_executable(systole_cli cli/main.cpp cli/cli_support.cpp cli/out_of_memory.cpp cli/cmd_info.cpp cli/cmd_make.cpp cli/cmd_geodesic.cpp cli/cmd_delaunay.cpp cli/cmd_cycles.cpp)
target_link_libraries(systole_cli PRIVATE systole flint gmp)
target_include_directories(systole_cli PRIVATE ${SYSTOLE_CLI11_INCLUDE_DIR} ${SYSTOLE_JSON_INCLUDE_DIR})
target_compile_options(systole_cli PRIVATE ${SYSTOLE_WARNINGS})
set_target_properties(systole_cli PROPERTIES OUTPUT_NAME systole RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
