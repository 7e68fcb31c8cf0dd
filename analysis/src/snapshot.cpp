#include "gran/analysis/snapshot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "number_text.hpp"
#include "snapshot_drawing.hpp"

namespace gran::analysis {

namespace detail {

// Nine evenly spaced samples of matplotlib's maps (linear interpolation between them is
// indistinguishable by eye).
constexpr ColourMap viridis{{{0.267, 0.005, 0.329},
                             {0.279, 0.175, 0.483},
                             {0.230, 0.322, 0.546},
                             {0.173, 0.449, 0.558},
                             {0.128, 0.567, 0.551},
                             {0.158, 0.684, 0.502},
                             {0.369, 0.789, 0.383},
                             {0.678, 0.864, 0.190},
                             {0.993, 0.906, 0.144}}};
constexpr ColourMap coolwarm{{{0.230, 0.299, 0.754},
                              {0.384, 0.510, 0.918},
                              {0.554, 0.690, 0.996},
                              {0.724, 0.815, 0.976},
                              {0.867, 0.864, 0.863},
                              {0.960, 0.767, 0.674},
                              {0.957, 0.598, 0.477},
                              {0.865, 0.371, 0.296},
                              {0.706, 0.016, 0.150}}};

const ColourMap& map_of(SnapshotColor color) {
  return color == SnapshotColor::speed ? viridis : coolwarm;
}

}  // namespace detail

namespace {

using detail::has_colour_bar;
using detail::Rgb;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

/// Colour at `t` in [0, 1] (clamped).
Rgb sample(const detail::ColourMap& map, double t) {
  const double x = std::clamp(t, 0.0, 1.0) * static_cast<double>(map.size() - 1);
  const auto lo = std::min(map.size() - 2, static_cast<std::size_t>(x));
  const double f = x - static_cast<double>(lo);
  return {map[lo].r + f * (map[lo + 1].r - map[lo].r), map[lo].g + f * (map[lo + 1].g - map[lo].g),
          map[lo].b + f * (map[lo + 1].b - map[lo].b)};
}

enum class Kind { png, svg, pdf };

Kind kind_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return Kind::png;
  if (ext == ".svg") return Kind::svg;
  if (ext == ".pdf") return Kind::pdf;
  throw std::invalid_argument("-o " + path.string() +
                              ": expected a .png, .svg or .pdf file name, found extension '" + ext +
                              "'");
}

/// Cairo reports a file it cannot create or write through the surface status; that is a bad
/// -o path (std::invalid_argument), anything else an internal failure.
void check(cairo_status_t status, const std::filesystem::path& path) {
  if (status == CAIRO_STATUS_SUCCESS) return;
  const std::string what = cairo_status_to_string(status);
  if (status == CAIRO_STATUS_WRITE_ERROR || status == CAIRO_STATUS_FILE_NOT_FOUND) {
    throw std::invalid_argument("-o " + path.string() + ": cannot write the image (" + what + ")");
  }
  throw std::runtime_error(path.string() + ": cannot draw the snapshot: " + what);
}

double value_of(SnapshotColor color, const Eigen::Vector2d& v) {
  switch (color) {
    case SnapshotColor::vx:
    case SnapshotColor::sign_vx:
      return v.x();
    case SnapshotColor::vy:
      return v.y();
    case SnapshotColor::speed:
      return v.norm();
  }
  return 0.0;
}

/// The coloured quantity of every disk, from its velocity relative to the frame's mean, v0.
std::vector<double> disk_values(const formats::Frame& frame, SnapshotColor color) {
  if (frame.velocity.size() != frame.size()) {
    throw std::invalid_argument("snapshot: the frame has no velocities to colour the disks by");
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) mean += v;
  if (frame.size() > 0) mean /= static_cast<double>(frame.size());
  std::vector<double> values(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    values[i] = value_of(color, frame.velocity[i] - mean);
  }
  return values;
}

double percentile_99_of_magnitude(std::vector<double> values) {
  if (values.empty()) return 1.0;
  for (double& v : values) v = std::abs(v);
  const auto k = static_cast<std::size_t>(0.99 * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k] > 0.0 ? values[k] : 1.0;
}

/// The disks of `frame` (coloured by `values`) in the box at the top of the picture.
void draw_disks(cairo_t* cr, const formats::Frame& frame, const std::vector<double>& values,
                const SnapshotRenderConfig& options, const SnapshotImage& image) {
  const double scale = image.pixels_per_sigma;
  const double height = image.box_height;
  const double radius = 0.5 * options.diameter * scale;
  const double outline = std::max(0.6, 0.05 * scale);
  cairo_save(cr);
  cairo_rectangle(cr, 0.0, 0.0, frame.box.x() * scale, height);
  cairo_clip(cr);
  cairo_set_line_width(cr, outline);
  const auto& map = detail::map_of(options.color);
  const bool diverging = options.color != SnapshotColor::speed;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    Eigen::Vector2d p = frame.position[i];
    p.x() -= frame.box.x() * std::floor(p.x() / frame.box.x());
    p.y() -= frame.box.y() * std::floor(p.y() / frame.box.y());
    const bool white = options.color == SnapshotColor::sign_vx && !(values[i] > 0.0);
    Rgb colour{0.0, 0.0, 0.0};
    if (white) colour = {1.0, 1.0, 1.0};
    if (has_colour_bar(options.color)) {
      const double t =
          diverging ? 0.5 + 0.5 * values[i] / image.colour_range : values[i] / image.colour_range;
      colour = sample(map, t);
    }
    // The disk and, near an edge, its periodic images on the other side.
    const double reach = 0.5 * options.diameter;
    for (int sy = -1; sy <= 1; ++sy) {
      const double y = p.y() + sy * frame.box.y();
      if (y + reach < 0.0 || y - reach > frame.box.y()) continue;
      for (int sx = -1; sx <= 1; ++sx) {
        const double x = p.x() + sx * frame.box.x();
        if (x + reach < 0.0 || x - reach > frame.box.x()) continue;
        const double cx = x * scale;
        const double cy = height - y * scale;
        cairo_new_path(cr);
        if (white) {
          // Outline inside the disk's edge, so every disk keeps its true diameter.
          cairo_arc(cr, cx, cy, std::max(0.0, radius - 0.5 * outline), 0.0, 2.0 * std::numbers::pi);
          cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
          cairo_fill_preserve(cr);
          cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
          cairo_stroke(cr);
        } else {
          cairo_arc(cr, cx, cy, radius, 0.0, 2.0 * std::numbers::pi);
          cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
          cairo_fill(cr);
        }
      }
    }
  }
  cairo_restore(cr);
}

/// The geometry of `frame`'s picture with its colour range (the given one, or the frame's).
SnapshotImage frame_geometry(const formats::Frame& frame, const std::vector<double>& values,
                             const SnapshotRenderConfig& options) {
  SnapshotImage image = snapshot_geometry(frame.box, options);
  if (has_colour_bar(options.color)) {
    if (options.colour_range < 0.0 || !std::isfinite(options.colour_range)) {
      throw std::invalid_argument("snapshot: the colour range must be positive and finite, found " +
                                  detail::number_text(options.colour_range));
    }
    image.colour_range =
        options.colour_range > 0.0 ? options.colour_range : percentile_99_of_magnitude(values);
  }
  return image;
}

/// The whole picture onto `cr`, whose surface is image.width x image.height.
void draw(cairo_t* cr, const formats::Frame& frame, std::size_t frame_index,
          const std::vector<double>& values, const SnapshotRenderConfig& options,
          const SnapshotImage& image) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  draw_disks(cr, frame, values, options, image);
  detail::draw_keys(cr, frame.time, frame_index, options, image);
}

/// The picture on an RGB24 image surface.
Surface draw_on_image(const formats::Frame& frame, std::size_t frame_index,
                      const std::vector<double>& values, const SnapshotRenderConfig& options,
                      const SnapshotImage& image, const std::filesystem::path& path) {
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
  check(cairo_surface_status(surface.get()), path);
  Context context(cairo_create(surface.get()));
  draw(context.get(), frame, frame_index, values, options, image);
  check(cairo_status(context.get()), path);
  cairo_surface_flush(surface.get());
  return surface;
}

constexpr std::pair<SnapshotColor, std::string_view> color_names[] = {
    {SnapshotColor::sign_vx, "sign-vx"},
    {SnapshotColor::vx, "vx"},
    {SnapshotColor::vy, "vy"},
    {SnapshotColor::speed, "speed"}};

}  // namespace

SnapshotColor parse_snapshot_color(const std::string& text) {
  return detail::parse_name<SnapshotColor>(color_names, text, "--color");
}

std::string to_string(SnapshotColor color) {
  return detail::name_of<SnapshotColor>(color_names, color);
}

SnapshotImage snapshot_geometry(const Eigen::Vector2d& box, const SnapshotRenderConfig& options) {
  if (options.box_pixels < 16 || options.box_pixels > 20000) {
    throw std::invalid_argument("snapshot: the box width must be 16 to 20000 pixels, found " +
                                std::to_string(options.box_pixels));
  }
  if (!(box.x() > 0.0) || !(box.y() > 0.0) || !std::isfinite(box.x()) || !std::isfinite(box.y())) {
    throw std::invalid_argument("snapshot: the frame's box must be positive and finite");
  }
  if (!(options.diameter > 0.0)) {
    throw std::invalid_argument("snapshot: the disk diameter must be positive");
  }
  SnapshotImage image;
  image.pixels_per_sigma = options.box_pixels / box.x();
  image.box_height = std::max(1, static_cast<int>(std::lround(box.y() * image.pixels_per_sigma)));
  image.height = image.box_height + detail::key_strip_pixels(image.box_height);
  image.width = options.box_pixels + detail::colour_bar_pixels(options);
  image.scale_bar = detail::scale_bar_length(box.x());
  return image;
}

double snapshot_colour_range(const formats::Frame& frame, SnapshotColor color) {
  const std::vector<double> values = disk_values(frame, color);
  return has_colour_bar(color) ? percentile_99_of_magnitude(values) : 0.0;
}

SnapshotPixels draw_snapshot(const formats::Frame& frame, std::size_t frame_index,
                             const SnapshotRenderConfig& options) {
  const std::vector<double> values = disk_values(frame, options.color);
  SnapshotPixels pixels{frame_geometry(frame, values, options), {}};
  const SnapshotImage& image = pixels.image;
  const Surface surface = draw_on_image(frame, frame_index, values, options, image, "snapshot");
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  pixels.rgb.resize(3 * static_cast<std::size_t>(image.width) *
                    static_cast<std::size_t>(image.height));
  std::uint8_t* out = pixels.rgb.data();
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < image.width; ++x) {
      // RGB24 keeps each pixel as a native-endian 32-bit word 0x00RRGGBB.
      std::uint32_t word = 0;
      std::memcpy(&word, row + 4 * x, 4);
      *out++ = static_cast<std::uint8_t>(word >> 16);
      *out++ = static_cast<std::uint8_t>(word >> 8);
      *out++ = static_cast<std::uint8_t>(word);
    }
  }
  return pixels;
}

SnapshotImage render_snapshot(const formats::Frame& frame, std::size_t frame_index,
                              const SnapshotRenderConfig& options,
                              const std::filesystem::path& path) {
  const Kind kind = kind_of(path);
  const std::vector<double> values = disk_values(frame, options.color);
  const SnapshotImage image = frame_geometry(frame, values, options);
  const std::string name = path.string();
  if (kind == Kind::png) {
    const Surface surface = draw_on_image(frame, frame_index, values, options, image, path);
    check(cairo_surface_write_to_png(surface.get(), name.c_str()), path);
    return image;
  }
  Surface surface(kind == Kind::svg
                      ? cairo_svg_surface_create(name.c_str(), image.width, image.height)
                      : cairo_pdf_surface_create(name.c_str(), image.width, image.height));
  check(cairo_surface_status(surface.get()), path);
  {
    Context context(cairo_create(surface.get()));
    draw(context.get(), frame, frame_index, values, options, image);
    check(cairo_status(context.get()), path);
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), path);
  return image;
}

}  // namespace gran::analysis
