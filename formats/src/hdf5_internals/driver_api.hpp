#pragma once
// Private to gran::formats: the public file-driver interface of the supported HDF5 versions.
// 1.10 declares H5FD_class_t in H5FDpublic.h (included by hdf5.h); 1.14 moved it, with the
// H5FD* calls a driver makes on another driver, to H5FDdevelop.h and added a class version, a
// driver value and the vector, selection, del and ctl callbacks. Both drivers fill their class
// with designated initializers, so each field is checked by name on either version.
// Verified on HDF5 1.10.8 (Debian 12) and 1.14.5 (Debian 13).

#include <hdf5.h>

#if H5_VERSION_GE(1, 14, 0)
#include <H5FDdevelop.h>
#endif

namespace gran::formats::detail {

#if H5_VERSION_GE(1, 14, 0)
// Driver values 256-511 are HDF5's range for drivers that are not registered with the HDF Group.
inline constexpr H5FD_class_value_t checked_read_driver_value = 486;
inline constexpr H5FD_class_value_t ordered_write_driver_value = 487;
#endif

}  // namespace gran::formats::detail
