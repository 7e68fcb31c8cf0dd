#pragma once
// What the parts of a snapshot picture share (snapshot.cpp draws the disks, snapshot_keys.cpp
// the colour bar and the strip of keys below the box): the colour maps and the text size.

#include <cairo.h>

#include <array>
#include <cstddef>

#include "gran/analysis/snapshot.hpp"

namespace gran::analysis::detail {

struct Rgb {
  double r, g, b;
};

using ColourMap = std::array<Rgb, 9>;

/// The map of a colouring with a colour bar (vx, vy: coolwarm; speed: viridis).
[[nodiscard]] const ColourMap& map_of(SnapshotColor color);

[[nodiscard]] inline bool has_colour_bar(SnapshotColor color) {
  return color != SnapshotColor::sign_vx;
}

/// Font size of every text in the picture, pixels.
[[nodiscard]] double text_size(int box_height);

/// Height of the strip of keys below the box, pixels.
[[nodiscard]] int key_strip_pixels(int box_height);

/// Width of the colour bar panel right of the box, pixels (0 for sign-vx).
[[nodiscard]] int colour_bar_pixels(const SnapshotRenderConfig& options);

/// The 1-2-5 length nearest (on a log scale) to a fifth of `box_width`, sigma.
[[nodiscard]] double scale_bar_length(double box_width);

/// The colour bar (colour maps), and below the box the time stamp of frame `frame_index` at
/// `time` (sigma/v0), the scale bar and, for sign-vx, the legend of the disk colours.
void draw_keys(cairo_t* cr, double time, std::size_t frame_index,
               const SnapshotRenderConfig& options, const SnapshotImage& image);

}  // namespace gran::analysis::detail
