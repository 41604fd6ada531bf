find_package(GTest REQUIRED)
set(SYSTOLE_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" CACHE PATH "Folder with the shared test meshes")
add_executable(systole_tests
  test_errors.cpp
  test_integer.cpp
  test_rational.cpp
  test_expr.cpp
  test_mesh.cpp
  test_geometry.cpp
  test_io.cpp
  test_builtin.cpp
  test_cli.cpp
  geodesic/test_distances.cpp
  geodesic/test_paths.cpp
  geodesic/test_stops.cpp
  geodesic/test_ties.cpp
  geodesic/test_switches.cpp
  geodesic/test_straightest.cpp
  test_intrinsic.cpp
  test_engine_interval.cpp
  test_window_comparison.cpp
  test_window_step.cpp
  test_continuation_sector.cpp
  test_indexed_heap.cpp
  test_window_records.cpp
  io/test_output_files.cpp
  cli/test_outputs.cpp
  cli/test_reliability.cpp
  geodesic/test_all_vertices_stop.cpp
  exact/test_square_radicands.cpp
  geodesic/test_digits.cpp
  intrinsic/test_lattice_flips.cpp
  intrinsic/test_invariants.cpp
  intrinsic/test_boundary_corners.cpp
  geodesic/test_radius_needles.cpp
  geodesic/test_winding_windows.cpp
  cli/test_docs_agree.cpp
  cli/test_cycles_cli.cpp
  geodesic/test_delaunay_geodesics.cpp
  geodesic/test_windowed_solve.cpp
  topology/test_curve_topology.cpp
  topology/test_graph_cycles.cpp
  topology/test_geodesic_cycles.cpp
)
target_include_directories(systole_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The engine's intervals rely on the FPU rounding mode (as in src/).
set_source_files_properties(test_engine_interval.cpp test_window_comparison.cpp test_window_step.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-frounding-math>")
target_link_libraries(systole_tests PRIVATE systole GTest::gtest GTest::gtest_main mpfr)
target_compile_definitions(systole_tests PRIVATE SYSTOLE_SHARED_MESHES="${SYSTOLE_SHARED_MESHES}"
  SYSTOLE_CLI="$<TARGET_FILE:systole_cli>" SYSTOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(systole_tests PRIVATE ${SYSTOLE_WARNINGS})
# The CGAL comparison lives in its own executable: CGAL's headers are heavy,
# and only this file pays for them (GPL CGAL packages stay out of the library).
add_executable(systole_tests_cgal test_geodesic_cgal.cpp topology/test_graph_cycles_cgal.cpp)
target_link_libraries(systole_tests_cgal PRIVATE systole GTest::gtest GTest::gtest_main)
target_include_directories(systole_tests_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(systole_tests_cgal PRIVATE ${SYSTOLE_CGAL_INCLUDE_DIR})
target_compile_definitions(systole_tests_cgal PRIVATE SYSTOLE_SHARED_MESHES="${SYSTOLE_SHARED_MESHES}")

include(GoogleTest)
gtest_discover_tests(systole_tests_cgal DISCOVERY_TIMEOUT 60)
gtest_discover_tests(systole_tests DISCOVERY_TIMEOUT 60)

# find_package(systole) from an installed tree, in a separate CMake project.
add_test(NAME install_and_consume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)

# The examples must run.
add_test(NAME example_exact_torus COMMAND example_exact_torus)
set_tests_properties(example_exact_torus PROPERTIES PASS_REGULAR_EXPRESSION "decided by field")
add_test(NAME example_validate COMMAND example_validate)
set_tests_properties(example_validate PROPERTIES PASS_REGULAR_EXPRESSION "genus 2")
add_test(NAME example_intrinsic_delaunay COMMAND example_intrinsic_delaunay)
set_tests_properties(example_intrinsic_delaunay PROPERTIES PASS_REGULAR_EXPRESSION "T\\(60\\): 60 flips.*computed on the iDT")
