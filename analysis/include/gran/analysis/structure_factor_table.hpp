#pragma once
// The result table of `gran-analyze structure` (data-schema/results/structure.md) from an
// accumulated StructureFactor.

#include <cstddef>

#include "gran/analysis/structure_factor.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

/// The table's columns (k .. s_perp_over_T_error) and the attributes that describe the
/// computation: dk, k_max, method, method_requested, grid_x, grid_y, window_width,
/// oversampling, direct_up_to, lab_frame, blocks, temperature, temperature_error. The caller
/// adds the input's attributes (source_file, particles, box_x, box_y, frames_used,
/// frame_selection, first_frame, last_frame, first_time, last_time) and the table's name.
/// `blocks` is clipped to the frames accumulated; throws std::invalid_argument without a frame.
formats::ResultTable structure_factor_table(const StructureFactor& sf, std::size_t blocks);

}  // namespace gran::analysis
