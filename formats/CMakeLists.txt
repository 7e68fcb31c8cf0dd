configure_file(include/gran/formats/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/gran/formats/version.hpp @ONLY)

# Headers only until the H5MD writer/reader sources land (issue 2).
add_library(gran_formats INTERFACE)
add_library(gran::formats ALIAS gran_formats)
target_include_directories(gran_formats INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gran_formats INTERFACE Eigen3::Eigen)
