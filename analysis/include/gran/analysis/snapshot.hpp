#pragma once
// Pictures of one frame (paper Fig. 6): every disk drawn to scale in the periodic box (disks
// that cross an edge are drawn on both sides), coloured by its velocity relative to the frame's
// mean velocity (white-noise forcing makes the whole system drift; the picture shows the
// structure, not the drift).
//  - sign-vx (default, Fig. 6): black for v_x > 0, white with a thin black outline for v_x <= 0;
//  - vx, vy: a diverging blue-white-red map, symmetric about zero;
//  - speed: the viridis map from zero;
// with a colour bar labelled with the quantity in v0 for the maps. The map's range is the 99th
// percentile of |value| (values beyond it take the end colour), so a few freshly kicked
// particles do not wash out the rest. Below the box a strip holds the time stamp (t in
// sigma/v0 and the frame index), a scale bar (a 1-2-5 length in sigma near a fifth of the box
// width) and, for sign-vx, the legend of the two disk colours.
// Rendering uses Cairo: PNG (pixels), SVG and PDF (vector; one pixel = one point), or pixels in
// memory (the frames of gran-analyze movie).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/frame.hpp"

namespace gran::analysis {

enum class SnapshotColor { sign_vx, vx, vy, speed };

/// Parses the --color value; throws std::invalid_argument listing the accepted values.
SnapshotColor parse_snapshot_color(const std::string& text);
[[nodiscard]] std::string to_string(SnapshotColor color);

struct SnapshotRenderConfig {
  SnapshotColor color = SnapshotColor::sign_vx;
  int box_pixels = 800;   ///< width of the box in the image, pixels (points for SVG/PDF), >= 16
  double diameter = 1.0;  ///< disk diameter, sigma
  /// |value| at the ends of the colour map, v0; 0 takes snapshot_colour_range of the frame drawn.
  double colour_range = 0.0;
};

struct SnapshotImage {
  int width = 0;       ///< pixels: the box, plus the colour bar panel for a colour map
  int height = 0;      ///< pixels: the box and the strip of keys below it
  int box_height = 0;  ///< pixels: the box, box_pixels * Ly / Lx
  double pixels_per_sigma = 0.0;
  double colour_range = 0.0;  ///< |value| at the ends of the colour map, v0 (0 for sign-vx)
  double scale_bar = 0.0;     ///< length of the scale bar, sigma
};

/// The pixel size of the picture of a box, without drawing it.
[[nodiscard]] SnapshotImage snapshot_geometry(const Eigen::Vector2d& box,
                                              const SnapshotRenderConfig& options);

/// The colour map's range for `frame`: the 99th percentile of |value| over its disks, v0 (1 if
/// that is 0; 0 for sign-vx, which has no map). Throws std::invalid_argument for a frame
/// without velocities.
[[nodiscard]] double snapshot_colour_range(const formats::Frame& frame, SnapshotColor color);

/// A picture in memory: 3 bytes (R, G, B) per pixel, rows from the top, no padding.
struct SnapshotPixels {
  SnapshotImage image;
  std::vector<std::uint8_t> rgb;
};

/// Draws `frame`, the frame `frame_index` of its file (shown in the time stamp), in memory.
/// Throws std::invalid_argument for a frame without velocities or a bad option.
[[nodiscard]] SnapshotPixels draw_snapshot(const formats::Frame& frame, std::size_t frame_index,
                                           const SnapshotRenderConfig& options);

/// Draws `frame` into `path`, whose extension picks the format (.png, .svg, .pdf); any other
/// extension throws std::invalid_argument naming the path. Throws std::invalid_argument for a
/// frame without velocities, a bad option or a file that cannot be written, std::runtime_error
/// if Cairo fails otherwise.
SnapshotImage render_snapshot(const formats::Frame& frame, std::size_t frame_index,
                              const SnapshotRenderConfig& options,
                              const std::filesystem::path& path);

}  // namespace gran::analysis
