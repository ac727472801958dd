configure_file(${PROJECT_SOURCE_DIR}/include/rectatlas/version.h.in
               ${PROJECT_BINARY_DIR}/include/rectatlas/version.h @ONLY)

add_library(rectatlas STATIC
  mesh/error.cpp
  mesh/edge_table.cpp
  mesh/mesh.cpp
  mesh/mesh_split.cpp
  mesh/mesh_check.cpp
  mesh/repair.cpp
  mesh/repair_manifold.cpp
  mesh/triangulate.cpp
  mesh/topology.cpp
  mesh/geometry.cpp
  mesh/refine.cpp
  mesh/renumber.cpp
  mesh/shapes.cpp
  mesh/shapes_small.cpp
  cluster/cluster.cpp
  cluster/growth.cpp
  cluster/realign.cpp
  cluster/cross_field.cpp
  cluster/lattice_seeds.cpp
  cluster/seeds.cpp
  cluster/smooth_borders.cpp
  cluster/border_editor.cpp
  cluster/merge_small.cpp
  cluster/move_junctions.cpp
  cluster/straighten_borders.cpp
  cluster/territories.cpp
  cluster/check.cpp
  cluster/carry.cpp
  chart/borders.cpp
  chart/corners.cpp
  chart/clustering_editor.cpp
  chart/rectangle_embedding.cpp
  chart/cut_surface.cpp
  chart/optimize.cpp
  chart/parameterize.cpp
  chart/check_chart_set.cpp
  chart/loop_fit.cpp
  chart/split_chart.cpp
  chart/embedding_cache.cpp
  chart/fair_borders.cpp
  chart/order_by_chart.cpp
  chart/border_table.cpp
  chart/embedding.cpp
  chart/stretch.cpp
  atlas/pack.cpp
  atlas/maxrects.cpp
  atlas/skyline.cpp
  atlas/pictures.cpp
  atlas/geometry_image.cpp
  atlas/texture.cpp
  atlas/make_atlas.cpp
  atlas/canonical_frame.cpp
  io/file.cpp
  io/read.cpp
  io/read_mesh.cpp
  io/read_obj.cpp
  io/read_ply.cpp
  io/read_off.cpp
  io/read_stl.cpp
  io/write_obj.cpp
  io/write_ply.cpp
  io/write_exr.cpp
  io/write_glb.cpp
  render/rasterizer.cpp
  render/image.cpp
  render/text.cpp
)
add_library(rectatlas::rectatlas ALIAS rectatlas)
target_include_directories(rectatlas
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# tinyexr and tinygltf are shared libraries that a consumer of the static rectatlas links too:
# they are exported (as link-only dependencies) and rectatlasConfig.cmake finds them.
find_package(tinyexr REQUIRED)
find_package(TinyGLTF REQUIRED)
target_link_libraries(rectatlas
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt TBB::tbb PNG::PNG tinyexr::tinyexr TinyGLTF::TinyGLTF
          $<BUILD_INTERFACE:rectatlas_build_flags>)
target_compile_features(rectatlas PUBLIC cxx_std_20)
