# The Python module rectatlas._rectatlas, and beside it the pure-Python files, so that
# build/<config>/python is an importable package (the tests' and setup.py's source).
find_package(tinyexr REQUIRED)
# NO_EXTRAS: no link-time optimization, whose flags clang-tidy (scripts/lint.sh) rejects.
pybind11_add_module(rectatlas_python MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/errors.cpp
  src/bind_mesh.cpp
  src/bind_atlas.cpp
  src/atlas_object.cpp
  src/bind_pde.cpp
  src/bind_surface.cpp
  src/bind_exr.cpp
  src/bind_batch.cpp
)
set(package_dir ${PROJECT_BINARY_DIR}/python/rectatlas)
set_target_properties(rectatlas_python PROPERTIES OUTPUT_NAME _rectatlas
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(rectatlas_python PRIVATE rectatlas rectatlas_reports tinyexr::tinyexr
                      nlohmann_json::nlohmann_json fmt::fmt TBB::tbb rectatlas_build_flags)

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rectatlas/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/rectatlas/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/rectatlas/py.typed)
foreach(f IN LISTS package_files)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()
