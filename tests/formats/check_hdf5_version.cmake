# cmake -DSOURCE_DIR=... -DVERSION=X.Y.Z [-DGRAN_ALLOW_UNTESTED_HDF5=ON] -P check_hdf5_version.cmake
# Runs the configure-time HDF5 version check on VERSION alone.
include(${SOURCE_DIR}/cmake/GranHdf5Version.cmake)
gran_check_hdf5_version("${VERSION}")
message(STATUS "HDF5 ${VERSION} accepted")
