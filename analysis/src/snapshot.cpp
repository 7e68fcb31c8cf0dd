#include "gran/analysis/snapshot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};
struct PatternDeleter {
  void operator()(cairo_pattern_t* pattern) const { cairo_pattern_destroy(pattern); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;
using Pattern = std::unique_ptr<cairo_pattern_t, PatternDeleter>;

struct Rgb {
  double r, g, b;
};

// Nine evenly spaced samples of matplotlib's maps (linear interpolation between them is
// indistinguishable by eye).
constexpr std::array<Rgb, 9> viridis{{{0.267, 0.005, 0.329},
                                      {0.279, 0.175, 0.483},
                                      {0.230, 0.322, 0.546},
                                      {0.173, 0.449, 0.558},
                                      {0.128, 0.567, 0.551},
                                      {0.158, 0.684, 0.502},
                                      {0.369, 0.789, 0.383},
                                      {0.678, 0.864, 0.190},
                                      {0.993, 0.906, 0.144}}};
constexpr std::array<Rgb, 9> coolwarm{{{0.230, 0.299, 0.754},
                                       {0.384, 0.510, 0.918},
                                       {0.554, 0.690, 0.996},
                                       {0.724, 0.815, 0.976},
                                       {0.867, 0.864, 0.863},
                                       {0.960, 0.767, 0.674},
                                       {0.957, 0.598, 0.477},
                                       {0.865, 0.371, 0.296},
                                       {0.706, 0.016, 0.150}}};

const std::array<Rgb, 9>& map_of(SnapshotColor color) {
  return color == SnapshotColor::speed ? viridis : coolwarm;
}

/// Colour at `t` in [0, 1] (clamped).
Rgb sample(const std::array<Rgb, 9>& map, double t) {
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

bool has_colour_bar(SnapshotColor color) {
  return color != SnapshotColor::sign_vx;
}

int colour_bar_pixels(const SnapshotRenderConfig& options) {
  return has_colour_bar(options.color) ? std::max(90, options.box_pixels / 5) : 0;
}

/// The colour bar's label; sign_vx has no bar and no label.
constexpr std::pair<SnapshotColor, std::string_view> bar_labels[] = {
    {SnapshotColor::vx, "v_x - <v_x> [v0]"},
    {SnapshotColor::vy, "v_y - <v_y> [v0]"},
    {SnapshotColor::speed, "|v - <v>| [v0]"}};

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

void draw_colour_bar(cairo_t* cr, const SnapshotRenderConfig& options, const SnapshotImage& image) {
  const double panel = colour_bar_pixels(options);
  const double x0 = options.box_pixels + 0.15 * panel;
  const double bar_width = std::max(8.0, 0.18 * panel);
  const double top = 0.1 * image.height;
  const double bottom = 0.9 * image.height;
  const auto& map = map_of(options.color);
  Pattern gradient(cairo_pattern_create_linear(0.0, bottom, 0.0, top));
  for (std::size_t k = 0; k < map.size(); ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(map.size() - 1);
    cairo_pattern_add_color_stop_rgb(gradient.get(), t, map[k].r, map[k].g, map[k].b);
  }
  cairo_rectangle(cr, x0, top, bar_width, bottom - top);
  cairo_set_source(cr, gradient.get());
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);

  const double font = std::max(9.0, image.height / 45.0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font);
  const auto text_at = [cr](double x, double y, const std::string& text) {
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, text.c_str());
  };
  const double tx = x0 + bar_width + 4.0;
  const bool diverging = options.color != SnapshotColor::speed;
  text_at(tx, top + 0.35 * font, format_value(image.colour_range));
  text_at(tx, bottom + 0.35 * font, format_value(diverging ? -image.colour_range : 0.0));
  if (diverging) text_at(tx, 0.5 * (top + bottom) + 0.35 * font, "0");
  text_at(options.box_pixels + 4.0, top - 0.8 * font,
          detail::name_of<SnapshotColor>(bar_labels, options.color));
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

}  // namespace

namespace {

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
  image.height = std::max(1, static_cast<int>(std::lround(box.y() * image.pixels_per_sigma)));
  image.width = options.box_pixels + colour_bar_pixels(options);
  return image;
}

SnapshotImage render_snapshot(const formats::Frame& frame, const SnapshotRenderConfig& options,
                              const std::filesystem::path& path) {
  const Kind kind = kind_of(path);
  SnapshotImage image = snapshot_geometry(frame.box, options);
  if (frame.velocity.size() != frame.size()) {
    throw std::invalid_argument("snapshot: the frame has no velocities to colour the disks by");
  }

  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) mean += v;
  if (frame.size() > 0) mean /= static_cast<double>(frame.size());
  std::vector<double> values(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    values[i] = value_of(options.color, frame.velocity[i] - mean);
  }
  if (has_colour_bar(options.color) && !values.empty()) {
    std::vector<double> magnitude(values.size());
    std::transform(values.begin(), values.end(), magnitude.begin(),
                   [](double v) { return std::abs(v); });
    const auto k = static_cast<std::size_t>(0.99 * static_cast<double>(magnitude.size() - 1));
    std::nth_element(magnitude.begin(), magnitude.begin() + static_cast<std::ptrdiff_t>(k),
                     magnitude.end());
    image.colour_range = magnitude[k] > 0.0 ? magnitude[k] : 1.0;
  }

  Surface surface;
  const std::string name = path.string();
  switch (kind) {
    case Kind::png:
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
      break;
    case Kind::svg:
      surface.reset(cairo_svg_surface_create(name.c_str(), image.width, image.height));
      break;
    case Kind::pdf:
      surface.reset(cairo_pdf_surface_create(name.c_str(), image.width, image.height));
      break;
  }
  check(cairo_surface_status(surface.get()), path);
  Context context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  check(cairo_status(cr), path);

  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);

  const double scale = image.pixels_per_sigma;
  const double height = image.height;
  const double radius = 0.5 * options.diameter * scale;
  const double outline = std::max(0.6, 0.05 * scale);
  const double box_w = frame.box.x() * scale;
  const double box_h = frame.box.y() * scale;
  cairo_save(cr);
  cairo_rectangle(cr, 0.0, height - box_h, box_w, box_h);
  cairo_clip(cr);
  cairo_set_line_width(cr, outline);
  const auto& map = map_of(options.color);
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
  if (has_colour_bar(options.color)) draw_colour_bar(cr, options, image);
  check(cairo_status(cr), path);

  if (kind == Kind::png) {
    check(cairo_surface_write_to_png(surface.get(), name.c_str()), path);
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), path);
  return image;
}

}  // namespace gran::analysis
