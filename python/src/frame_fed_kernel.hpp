#pragma once
// What the frame-fed compute wrappers (VelocityCorrelation, StructureFactor) share: the C++
// compute object, built at the first frame because its defaults depend on the box, and its
// result for the requested block count, cached until the next frame or reset.

#include <pybind11/pybind11.h>

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gran/analysis/compute.hpp"
#include "numpy_views.hpp"

namespace gran::python {

/// One per-bin column of a wrapper's result, exposed as a read-only numpy property.
template <class Result>
struct ResultColumn {
  const char* name;
  std::vector<double> Result::*member;
  const char* doc;
};

/// Defines every column as a property of `cls` reading `Wrapper::result()`.
template <class Wrapper, class Result>
void def_result_columns(pybind11::class_<Wrapper>& cls,
                        std::span<const ResultColumn<Result>> columns) {
  for (const ResultColumn<Result>& c : columns) {
    cls.def_property_readonly(
        c.name, [member = c.member](Wrapper& self) { return read_only(self.result().*member); },
        c.doc);
  }
}

template <class Kernel>
class FrameFedKernel {
 public:
  using Result = decltype(std::declval<const Kernel&>().result(std::size_t{}));

  /// `name` is the Python class, for the message of a result read before any frame.
  FrameFedKernel(std::string name, std::size_t blocks) : name_(std::move(name)), blocks_(blocks) {}

  /// The kernel, built from `config` on the first call.
  template <class Config>
  Kernel& build_once(const Config& config) {
    if (!kernel_) kernel_.emplace(config);
    result_.reset();  // a frame is about to be added
    return *kernel_;
  }

  void reset() {
    kernel_.reset();
    result_.reset();
  }

  /// Adds the frames of `other` (a later piece of the same frames) to the last series.
  void join(FrameFedKernel& other) {
    if (!other.kernel_) return;
    if (kernel_) {
      kernel_->append(*other.kernel_, analysis::Series::continued);
    } else {
      kernel_.emplace(std::move(*other.kernel_));
    }
    other.reset();
    result_.reset();
  }

  [[nodiscard]] const Result& result() {
    if (!kernel_ || kernel_->frames() == 0) {
      throw std::logic_error(name_ + ": no frame computed yet; call compute() first");
    }
    if (!result_) result_ = kernel_->result(blocks_);
    return *result_;
  }

  [[nodiscard]] bool built() const { return kernel_.has_value(); }
  [[nodiscard]] const Kernel* get() const { return kernel_ ? &*kernel_ : nullptr; }
  [[nodiscard]] std::size_t frames() const { return kernel_ ? kernel_->frames() : 0; }
  [[nodiscard]] std::size_t requested_blocks() const { return blocks_; }

 private:
  std::string name_;
  std::size_t blocks_;
  std::optional<Kernel> kernel_;
  std::optional<Result> result_;
};

}  // namespace gran::python
