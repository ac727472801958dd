configure_file(${PROJECT_SOURCE_DIR}/include/rectatlas/version.h.in
               ${PROJECT_BINARY_DIR}/include/rectatlas/version.h @ONLY)

# One static library per layer, each linking only the layers below it (docs/architecture.md):
# mesh → io, param → render, cluster → chart → atlas → pde, writers, pipeline. Every layer target
# waits for rectatlas_layers, which fails the build on an include that goes upwards or into
# another layer's private headers (cmake/check_layers.cmake).
file(GLOB_RECURSE rectatlas_layer_files CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp
     ${PROJECT_SOURCE_DIR}/include/rectatlas/*.h)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P
          ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  DEPENDS ${rectatlas_layer_files} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking that every include goes to a lower layer"
  VERBATIM)
add_custom_target(rectatlas_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.checked)

# tinyexr and tinygltf are shared libraries that a consumer of the static writers links too:
# they are exported (as link-only dependencies) and rectatlasConfig.cmake finds them.
find_package(tinyexr REQUIRED)
find_package(TinyGLTF REQUIRED)

set(rectatlas_layers)
function(rectatlas_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPENDS;PRIVATE_LIBS" ${ARGN})
  add_library(rectatlas_${name} STATIC ${L_SOURCES})
  add_library(rectatlas::${name} ALIAS rectatlas_${name})
  add_dependencies(rectatlas_${name} rectatlas_layers)
  target_include_directories(rectatlas_${name}
    PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
      $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  list(TRANSFORM L_DEPENDS PREPEND rectatlas_)
  target_link_libraries(rectatlas_${name} PUBLIC ${L_DEPENDS}
                        PRIVATE ${L_PRIVATE_LIBS} $<BUILD_INTERFACE:rectatlas_build_flags>)
  target_compile_features(rectatlas_${name} PUBLIC cxx_std_20)
  set_target_properties(rectatlas_${name} PROPERTIES EXPORT_NAME ${name})
  set(rectatlas_layers ${rectatlas_layers} rectatlas_${name} PARENT_SCOPE)
endfunction()
rectatlas_layer(mesh
  SOURCES
    mesh/closest_point.cpp
    mesh/edge_table.cpp
    mesh/error.cpp
    mesh/geometry.cpp
    mesh/mesh.cpp
    mesh/mesh_check.cpp
    mesh/mesh_split.cpp
    mesh/polygon_mesh.cpp
    mesh/refine.cpp
    mesh/renumber.cpp
    mesh/repair.cpp
    mesh/repair_manifold.cpp
    mesh/shapes.cpp
    mesh/shapes_small.cpp
    mesh/surface_distance.cpp
    mesh/topology.cpp
    mesh/triangulate.cpp
  PRIVATE_LIBS TBB::tbb fmt::fmt)
rectatlas_layer(io
  SOURCES
    io/atomic_file.cpp
    io/read.cpp
    io/read_mesh.cpp
    io/read_obj.cpp
    io/read_off.cpp
    io/read_ply.cpp
    io/read_stl.cpp
    io/write_obj.cpp
    io/write_ply.cpp
  DEPENDS mesh
  PRIVATE_LIBS fmt::fmt)
rectatlas_layer(param
  SOURCES
    param/embedding.cpp
    param/stretch.cpp
  DEPENDS mesh
  PRIVATE_LIBS fmt::fmt TBB::tbb)
rectatlas_layer(render
  SOURCES
    render/image.cpp
    render/rasterizer.cpp
    render/text.cpp
  DEPENDS mesh io
  PRIVATE_LIBS fmt::fmt TBB::tbb PNG::PNG)
rectatlas_layer(cluster
  SOURCES
    cluster/border_editor.cpp
    cluster/carry.cpp
    cluster/check.cpp
    cluster/cluster.cpp
    cluster/cross_field.cpp
    cluster/growth.cpp
    cluster/lattice_seeds.cpp
    cluster/merge_small.cpp
    cluster/move_junctions.cpp
    cluster/realign.cpp
    cluster/seeds.cpp
    cluster/smooth_borders.cpp
    cluster/straighten_borders.cpp
    cluster/territories.cpp
  DEPENDS mesh param
  PRIVATE_LIBS fmt::fmt TBB::tbb)
rectatlas_layer(chart
  SOURCES
    chart/border_table.cpp
    chart/borders.cpp
    chart/check_chart_set.cpp
    chart/clustering_editor.cpp
    chart/corners.cpp
    chart/cut_surface.cpp
    chart/embedding_cache.cpp
    chart/fair_borders.cpp
    chart/loop_fit.cpp
    chart/optimize.cpp
    chart/order_by_chart.cpp
    chart/parameterize.cpp
    chart/rectangle_embedding.cpp
    chart/split_chart.cpp
  DEPENDS mesh param cluster
  PRIVATE_LIBS fmt::fmt TBB::tbb)
rectatlas_layer(atlas
  SOURCES
    atlas/geometry_image.cpp
    atlas/maxrects.cpp
    atlas/pack.cpp
    atlas/pictures.cpp
    atlas/skyline.cpp
    atlas/texture.cpp
  DEPENDS mesh io param render cluster chart
  PRIVATE_LIBS fmt::fmt TBB::tbb)
rectatlas_layer(pde
  SOURCES
    pde/catmull_clark.cpp
    pde/catmull_clark_refine.cpp
    pde/chart_grids.cpp
    pde/differential.cpp
    pde/grid.cpp
    pde/geodesic_path.cpp
    pde/geodesics.cpp
    pde/halo.cpp
    pde/operators.cpp
    pde/poisson.cpp
    pde/poisson_levels.cpp
    pde/quad_mesh.cpp
    pde/reaction_diffusion.cpp
    pde/smoothing.cpp
    pde/solver.cpp
    pde/stencil.cpp
    pde/topology.cpp
  DEPENDS mesh io param render cluster chart atlas
  PRIVATE_LIBS fmt::fmt TBB::tbb ${OSD_CPU_LIBRARY})
target_include_directories(rectatlas_pde SYSTEM PRIVATE ${OSD_INCLUDE_DIR})
# The smoothing's row loops vectorize only where a float compare or conversion may be assumed not
# to trap (no trap handlers are installed: the results are the same).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(pde/smoothing.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
rectatlas_layer(writers
  SOURCES
    writers/write_exr.cpp
    writers/write_glb.cpp
  DEPENDS mesh io param render cluster chart atlas
  PRIVATE_LIBS fmt::fmt TBB::tbb tinyexr::tinyexr TinyGLTF::TinyGLTF)
rectatlas_layer(pipeline
  SOURCES
    pipeline/canonical_frame.cpp
    pipeline/make_atlas.cpp
  DEPENDS mesh io param render cluster chart atlas
  PRIVATE_LIBS fmt::fmt TBB::tbb)
# mesh/parallel.h includes oneTBB's task arena.
target_link_libraries(rectatlas_mesh PUBLIC Eigen3::Eigen TBB::tbb)

# The one target a program links: every layer.
add_library(rectatlas INTERFACE)
add_library(rectatlas::rectatlas ALIAS rectatlas)
target_link_libraries(rectatlas INTERFACE ${rectatlas_layers})
set(RECTATLAS_LAYER_TARGETS ${rectatlas_layers} PARENT_SCOPE)
