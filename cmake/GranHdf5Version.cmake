# gran's HDF5 file drivers and its checks of damaged files (formats/src/hdf5_internals/) rely on
# how HDF5 lays out and writes its files, beyond its public interface. They were verified on
# HDF5 1.10.8 (Debian 12) and 1.14.5 (Debian 13); a build accepts those two release series from
# the verified release on, and refuses any other HDF5 unless GRAN_ALLOW_UNTESTED_HDF5 is set.
set(GRAN_HDF5_VERIFIED_SERIES "1.10.8...<1.11" "1.14.5...<1.15")

function(gran_check_hdf5_version version)
  foreach(range IN LISTS GRAN_HDF5_VERIFIED_SERIES)
    string(REGEX MATCH "^([0-9.]+)\\.\\.\\.<([0-9.]+)$" _ "${range}")
    if(version VERSION_GREATER_EQUAL CMAKE_MATCH_1 AND version VERSION_LESS CMAKE_MATCH_2)
      return()
    endif()
  endforeach()
  set(message "gran is verified on HDF5 1.10.8 to 1.10.x and 1.14.5 to 1.14.x; found HDF5 \"${version}\" (${HDF5_C_INCLUDE_DIRS}). Its crash-safe writer and its checks of damaged files depend on HDF5's on-disk behaviour (formats/src/hdf5_internals/), which another version may change. Point CMake at a verified HDF5 (-DHDF5_ROOT=...), or configure with -DGRAN_ALLOW_UNTESTED_HDF5=ON to build anyway at your own risk, then run the suite (ctest) before trusting the files it writes.")
  if(GRAN_ALLOW_UNTESTED_HDF5)
    message(WARNING "${message}")
  else()
    message(FATAL_ERROR "${message}")
  endif()
endfunction()
