find_package(GTest REQUIRED)

add_executable(rectatlas_tests
  test_mesh.cpp
  test_mesh_split.cpp
  test_attribute.cpp
  test_repair.cpp
  test_topology.cpp
  test_geometry.cpp
  test_shapes.cpp
  test_read_obj.cpp
  test_read_ply.cpp
  test_read_off_stl.cpp
  test_round_trip.cpp
  test_shared_meshes.cpp
  test_bad_inputs.cpp
  test_render.cpp
  test_cluster.cpp
  test_cli_cluster.cpp
  test_chart_borders.cpp
  test_chart_corners.cpp
  test_chart_embed.cpp
  test_embedding.cpp
  test_stretch.cpp
  test_chart_optimize.cpp
  test_parameterize.cpp
  test_atlas.cpp
  atlas_checker.cpp
)
target_link_libraries(rectatlas_tests PRIVATE rectatlas GTest::gtest_main nlohmann_json::nlohmann_json
                      rectatlas_build_flags)
target_include_directories(rectatlas_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
# Tests read shared meshes from ../shared/meshes beside the checkout and run the CLI binary.
target_compile_definitions(rectatlas_tests PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
  RECTATLAS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RECTATLAS_CLI="$<TARGET_FILE:rectatlas_cli>")
add_dependencies(rectatlas_tests rectatlas_cli)
include(GoogleTest)
gtest_discover_tests(rectatlas_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
