cmake_minimum_required(VERSION 3.25)
project(gran VERSION 0.1.0 DESCRIPTION "Driven two-dimensional granular gases: simulation and analysis"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(GRAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GRAN_NATIVE "Optimise for the build machine (-march=native)" OFF)
option(GRAN_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(GRAN_BUILD_TESTS "Build the test suite" ON)
option(GRAN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GRAN_BUILD_PYTHON "Build the Python package gran (pybind11)" ON)
option(GRAN_ALLOW_UNTESTED_HDF5 "Build against an HDF5 gran was not verified on (at your own risk)" OFF)

include(cmake/GranBuildOptions.cmake)

find_package(HDF5 REQUIRED COMPONENTS C)
include(cmake/GranHdf5Version.cmake)
gran_check_hdf5_version("${HDF5_VERSION}")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # gran-analyze snapshot (PNG/SVG/PDF)
find_package(GSL REQUIRED)
find_package(Threads REQUIRED)
# Debian's interpreter: it sees python3-mdanalysis, -h5py, -numpy and -matplotlib.
set(GRAN_PYTHON /usr/bin/python3 CACHE FILEPATH "Python used by gran-plot and the Python tests")

# All programs land in <build>/bin (gran-sim, gran-analyze, and links to the Python tools).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(analysis)

if(GRAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(python)
