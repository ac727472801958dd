find_package(GTest REQUIRED)

add_executable(rectatlas_tests
  test_mesh.cpp
  test_mesh_split.cpp
  test_mesh_closest_point.cpp
  test_attribute.cpp
  test_repair.cpp
  test_topology.cpp
  test_geometry.cpp
  test_helpers.cpp
  test_shapes.cpp
  test_read_obj.cpp
  test_read_ply.cpp
  test_read_off_stl.cpp
  test_read_text_variants.cpp
  test_round_trip.cpp
  test_shared_meshes.cpp
  test_bad_inputs.cpp
  test_render.cpp
  test_cluster.cpp
  test_cluster_borders.cpp
  test_cluster_junctions.cpp
  test_cluster_merge.cpp
  test_cluster_lattice.cpp
  test_cli_cluster.cpp
  test_cli_global.cpp
  test_output_dir.cpp
  test_chart_borders.cpp
  test_chart_corners.cpp
  test_chart_embed.cpp
  test_embedding.cpp
  test_stretch.cpp
  test_chart_optimize.cpp
  test_parameterize.cpp
  test_fair_borders.cpp
  test_order_by_chart.cpp
  test_renumber.cpp
  test_atlas.cpp
  test_pack.cpp
  test_border_table.cpp
  test_atlas_pictures.cpp
  test_geometry_image.cpp
  test_gltf.cpp
  test_atlas_outputs.cpp
  test_pipeline.cpp
  test_hard_inputs.cpp
  test_cli_info.cpp
  test_geometry_scale.cpp
  test_cli_clusters_json.cpp
  test_library_threads.cpp
  test_quality_floors.cpp
  test_pde_grids.cpp
  test_pde_catmull_clark.cpp
  test_pde_operators.cpp
  test_pde_poisson.cpp
  test_pde_quad_mesh.cpp
  test_pde_fluid.cpp
  test_cli_fluid.cpp
  test_cli_batch.cpp
  test_pde_reaction_diffusion.cpp
  test_pde_smoothing.cpp
  test_cli_atlas_folder.cpp
  test_pde_geodesics.cpp
  test_cli_geodesics.cpp
  test_cli_quad_mesh.cpp
  test_writers_webp.cpp
  test_dye_picture.cpp
  atlas_checker.cpp
  # The atlas folder reader is the CLI's; its tests call it directly.
  ${PROJECT_SOURCE_DIR}/apps/rectatlas/atlas_folder.cpp
  ${PROJECT_SOURCE_DIR}/apps/rectatlas/atlas_folder_json.cpp
  ${PROJECT_SOURCE_DIR}/apps/rectatlas/atlas_folder_mesh.cpp
  ${PROJECT_SOURCE_DIR}/apps/rectatlas/atlas_folder_borders.cpp
  # The fluid command's dye texture, likewise.
  ${PROJECT_SOURCE_DIR}/apps/rectatlas/dye_picture.cpp
)
find_package(tinyexr REQUIRED)
find_package(TinyGLTF REQUIRED)
target_link_libraries(rectatlas_tests PRIVATE rectatlas GTest::gtest_main nlohmann_json::nlohmann_json
                      fmt::fmt tinyexr::tinyexr TinyGLTF::TinyGLTF PkgConfig::webp rectatlas_build_flags)
target_include_directories(rectatlas_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/apps/rectatlas)
# Tests read shared meshes from ../shared/meshes beside the checkout and run the CLI binary.
target_compile_definitions(rectatlas_tests PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
  RECTATLAS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RECTATLAS_CLI="$<TARGET_FILE:rectatlas_cli>"
  # The Khronos glTF validator, installed by scripts/setup.sh (tests skip when it is missing).
  RECTATLAS_GLTF_VALIDATOR="${PROJECT_SOURCE_DIR}/build/tools/node_modules/gltf-validator"
  RECTATLAS_VALIDATE_GLTF_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.mjs")
add_dependencies(rectatlas_tests rectatlas_cli)
# CGAL's exact and heat-method geodesics are references of the geodesics tests only (the library
# does not depend on CGAL); without it that test is left out.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_sources(rectatlas_tests PRIVATE test_pde_geodesics_cgal.cpp)
  target_link_libraries(rectatlas_tests PRIVATE CGAL::CGAL)
endif()
include(GoogleTest)
gtest_discover_tests(rectatlas_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
