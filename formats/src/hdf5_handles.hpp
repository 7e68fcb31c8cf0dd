#pragma once
// Private to gran::formats: RAII ownership of HDF5 identifiers. Nothing here leaks into the
// public headers; every hid_t the library opens lives in exactly one Handle.

#include <hdf5.h>

#include <utility>

namespace gran::formats::detail {

/// Owns one HDF5 identifier and closes it with the matching H5?close function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  ~Handle() { reset(); }

  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }

  /// Closes now; returns false if HDF5 reported an error while closing (e.g. a failed flush).
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && closer_ != nullptr) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Makes the Handle of an identifier that `close_id` (H5Fclose, H5Gclose, ...) releases.
template <herr_t (*close_id)(hid_t)>
struct HandleOf {
  Handle operator()(hid_t id) const { return {id, close_id}; }
};

inline constexpr HandleOf<H5Fclose> file_handle;
inline constexpr HandleOf<H5Gclose> group_handle;
inline constexpr HandleOf<H5Dclose> dataset_handle;
inline constexpr HandleOf<H5Sclose> space_handle;
inline constexpr HandleOf<H5Tclose> type_handle;
inline constexpr HandleOf<H5Aclose> attribute_handle;
inline constexpr HandleOf<H5Pclose> plist_handle;
/// For identifiers of unknown kind (H5Oopen).
inline constexpr HandleOf<H5Oclose> object_handle;

}  // namespace gran::formats::detail
