find_package(GTest REQUIRED)
set(SYSTOLE_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" CACHE PATH "Folder with the shared test meshes")
add_executable(systole_tests
  test_integer.cpp
  test_rational.cpp
  test_expr.cpp
  test_mesh.cpp
  test_geometry.cpp
  test_io.cpp
  test_builtin.cpp
  test_cli.cpp
)
target_link_libraries(systole_tests PRIVATE systole GTest::gtest GTest::gtest_main mpfr)
target_compile_definitions(systole_tests PRIVATE SYSTOLE_SHARED_MESHES="${SYSTOLE_SHARED_MESHES}"
  SYSTOLE_CLI="$<TARGET_FILE:systole_cli>" SYSTOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(systole_tests PRIVATE ${SYSTOLE_WARNINGS})
include(GoogleTest)
gtest_discover_tests(systole_tests DISCOVERY_TIMEOUT 60)
