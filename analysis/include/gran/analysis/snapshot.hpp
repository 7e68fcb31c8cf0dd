#pragma once
// Pictures of one frame (paper Fig. 6): every disk drawn to scale in the periodic box (disks
// that cross an edge are drawn on both sides), coloured by its velocity relative to the frame's
// mean velocity (white-noise forcing makes the whole system drift; the picture shows the
// structure, not the drift).
//  - sign-vx (default, Fig. 6): black for v_x > 0, white with a thin black outline for v_x <= 0;
//  - vx, vy: a diverging blue-white-red map, symmetric about zero;
//  - speed: the viridis map from zero;
// with a colour bar for the maps. The map's range is the 99th percentile of |value| (values
// beyond it take the end colour), so a few freshly kicked particles do not wash out the rest.
// Rendering uses Cairo: PNG (pixels), SVG and PDF (vector; one pixel = one point).

#include <filesystem>
#include <string>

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
};

struct SnapshotImage {
  int width = 0;   ///< pixels: the box, plus the colour bar panel for a colour map
  int height = 0;  ///< pixels: the box, box_pixels * Ly / Lx
  double pixels_per_sigma = 0.0;
  double colour_range = 0.0;  ///< |value| at the ends of the colour map, v0 (0 for sign-vx)
};

/// The pixel size of the picture of a box, without drawing it.
[[nodiscard]] SnapshotImage snapshot_geometry(const Eigen::Vector2d& box,
                                              const SnapshotRenderConfig& options);

/// Draws `frame` into `path`, whose extension picks the format (.png, .svg, .pdf); any other
/// extension throws std::invalid_argument naming the path. Throws std::invalid_argument for a
/// frame without velocities, a bad option or a file that cannot be written, std::runtime_error
/// if Cairo fails otherwise.
SnapshotImage render_snapshot(const formats::Frame& frame, const SnapshotRenderConfig& options,
                              const std::filesystem::path& path);

}  // namespace gran::analysis
