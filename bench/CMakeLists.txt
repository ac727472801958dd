find_package(benchmark REQUIRED)
find_package(tinyobjloader REQUIRED)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE rectatlas benchmark::benchmark
                      tinyobjloader::tinyobjloader_double rectatlas_build_flags)
target_compile_definitions(bench_io PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(bench_cluster bench_cluster.cpp)
target_link_libraries(bench_cluster PRIVATE rectatlas rectatlas_build_flags)
target_compile_definitions(bench_cluster PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(bench_chart bench_chart.cpp)
target_link_libraries(bench_chart PRIVATE rectatlas rectatlas_build_flags)
target_compile_definitions(bench_chart PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(bench_pack bench_pack.cpp)
target_link_libraries(bench_pack PRIVATE rectatlas PkgConfig::stb rectatlas_build_flags)
# The packer's internal building blocks are measured alone too.
target_include_directories(bench_pack PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_pack PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(paper_tables paper_tables.cpp)
target_link_libraries(paper_tables PRIVATE nlohmann_json::nlohmann_json rectatlas_build_flags)

add_executable(bench_pde bench_pde.cpp)
target_link_libraries(bench_pde PRIVATE rectatlas benchmark::benchmark rectatlas_build_flags)
target_compile_definitions(bench_pde PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

# Closest points, beside CGAL's AABB_tree where CGAL is found (CGAL: a benchmark dependency only).
find_package(CGAL QUIET)
add_executable(bench_closest_point bench_closest_point.cpp)
target_link_libraries(bench_closest_point PRIVATE rectatlas benchmark::benchmark rectatlas_build_flags)
target_compile_definitions(bench_closest_point PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
if(CGAL_FOUND)
  target_link_libraries(bench_closest_point PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_closest_point PRIVATE RECTATLAS_BENCH_CGAL)
endif()

# Geodesics against CGAL's exact and heat-method distances (CGAL: a benchmark dependency only).
if(CGAL_FOUND)
  add_executable(bench_geodesics bench_geodesics.cpp)
  target_link_libraries(bench_geodesics PRIVATE rectatlas CGAL::CGAL rectatlas_build_flags)
  target_include_directories(bench_geodesics PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_geodesics PRIVATE
    RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
endif()

add_executable(bench_smoothing bench_smoothing.cpp)
target_link_libraries(bench_smoothing PRIVATE rectatlas benchmark::benchmark rectatlas_build_flags)
target_compile_definitions(bench_smoothing PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

# The denoising side by side with CGAL's smoothing (CGAL: a benchmark dependency only).
if(CGAL_FOUND)
  add_executable(bench_denoise bench_denoise.cpp)
  target_link_libraries(bench_denoise PRIVATE rectatlas CGAL::CGAL fmt::fmt rectatlas_build_flags)
  target_include_directories(bench_denoise PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_denoise PRIVATE
    RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
endif()

add_executable(bench_poisson bench_poisson.cpp)
target_link_libraries(bench_poisson PRIVATE rectatlas benchmark::benchmark rectatlas_build_flags)
target_compile_definitions(bench_poisson PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

# Stable fluids on the bunny's chart grids at 0.2M, 0.8M and 3.2M samples (a CLI timer).
add_executable(bench_fluid bench_fluid.cpp)
target_link_libraries(bench_fluid PRIVATE rectatlas rectatlas_build_flags)
target_compile_definitions(bench_fluid PRIVATE
  RECTATLAS_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
