find_package(ZLIB REQUIRED)  # the writer compresses chunks it writes directly

# gran::formats: H5MD trajectory writer and reader, result writer, schema validation.
configure_file(include/gran/formats/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/gran/formats/version.hpp @ONLY)

# data-schema/trajectory.tsv is compiled in: validate_trajectory() checks files against it.
set(GRAN_TRAJECTORY_SCHEMA ${PROJECT_SOURCE_DIR}/data-schema/trajectory.tsv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRAN_TRAJECTORY_SCHEMA})
file(READ ${GRAN_TRAJECTORY_SCHEMA} GRAN_TRAJECTORY_TSV)
configure_file(src/trajectory_schema.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/trajectory_schema.cpp @ONLY)

# The git commit, taken at every build (the file changes only when the commit does).
set(GRAN_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(gran_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GRAN_GIT_COMMIT_CPP}
    -P ${PROJECT_SOURCE_DIR}/cmake/GranGitCommit.cmake
  BYPRODUCTS ${GRAN_GIT_COMMIT_CPP}
  VERBATIM)

add_library(gran_formats
  ${GRAN_GIT_COMMIT_CPP}
  ${CMAKE_CURRENT_BINARY_DIR}/generated/trajectory_schema.cpp
  src/hdf5_attributes.cpp
  src/hdf5_internals/checked_read_driver.cpp
  src/hdf5_internals/heap_guards.cpp
  src/hdf5_internals/ordered_write_driver.cpp
  src/hdf5_internals/row_appender.cpp
  src/hdf5_io.cpp
  src/output_lock.cpp
  src/parameters_io.cpp
  src/child_process.cpp
  src/csv_results.cpp
  src/progress.cpp
  src/removed_on_signal.cpp
  src/repack.cpp
  src/result_writer.cpp
  src/partial_result.cpp
  src/result_files.cpp
  src/schema.cpp
  src/schema_version.cpp
  src/trajectory_reader.cpp
  src/trajectory_reader_checks.cpp
  src/trajectory_reader_layout.cpp
  src/trajectory_size.cpp
  src/trajectory_writer.cpp
  src/trajectory_writer_layout.cpp
  src/validation.cpp
)
add_library(gran::formats ALIAS gran_formats)
# repack_trajectory runs the h5repack of the HDF5 gran is built with (hdf5-tools), else PATH's.
find_program(GRAN_H5REPACK h5repack)
set_property(SOURCE src/repack.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "GRAN_H5REPACK_PROGRAM=\"$<$<BOOL:${GRAN_H5REPACK}>:${GRAN_H5REPACK}>\"")
add_dependencies(gran_formats gran_git_commit)
target_include_directories(gran_formats PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(gran_formats PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_SOURCE_DIR}/src/hdf5_internals)
target_include_directories(gran_formats SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(gran_formats PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(gran_formats
  PUBLIC Eigen3::Eigen
  PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB gran::warnings gran::tuning)

# Kill-test builds only (data-schema/on-disk.md): a small chunk-index node size K (istore_k)
# for new files makes chunk-index splits, root splits included, happen every few frames.
set(GRAN_STRESS_ISTORE_K "" CACHE STRING "istore_k of new files in a kill-test build (empty: HDF5's default)")
if(GRAN_STRESS_ISTORE_K)
  set_property(SOURCE src/hdf5_io.cpp APPEND PROPERTY
    COMPILE_DEFINITIONS GRAN_STRESS_ISTORE_K=${GRAN_STRESS_ISTORE_K})
endif()
