# atlas.json's and the mesh report's JSON, and the batch manifest and summary, shared by the CLI
# and the Python module (its Dask driver) so that both write the same fields.
add_library(rectatlas_reports STATIC atlas_report.cpp mesh_report.cpp batch_manifest.cpp)
target_include_directories(rectatlas_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rectatlas_reports PUBLIC rectatlas CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt rectatlas_build_flags)

add_executable(rectatlas_cli
  main.cpp
  command_info.cpp
  command_demo.cpp
  command_cluster.cpp
  command_atlas.cpp
  output_dir.cpp
  folder_lock.cpp
  progress.cpp
  pde_input.cpp
  command_reaction_diffusion.cpp
  atlas_folder.cpp
  atlas_folder_json.cpp
  atlas_folder_mesh.cpp
  atlas_folder_borders.cpp
  command_geodesics.cpp
  command_quad_mesh.cpp
  command_smooth.cpp
  command_fluid.cpp
  fluid_forces.cpp
  dye_picture.cpp
  command_batch.cpp
  batch_inputs.cpp
  batch_pool.cpp
)
set_target_properties(rectatlas_cli PROPERTIES OUTPUT_NAME rectatlas)
target_link_libraries(rectatlas_cli PRIVATE rectatlas rectatlas_reports CLI11::CLI11 nlohmann_json::nlohmann_json
                      fmt::fmt TBB::tbb rectatlas_build_flags)
