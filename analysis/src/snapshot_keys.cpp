// The keys of a snapshot picture: the colour bar right of the box (colour maps), and in the
// strip below the box the time stamp, the scale bar and the legend of sign-vx's two colours.

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>

#include "number_text.hpp"
#include "snapshot_drawing.hpp"

namespace gran::analysis::detail {
namespace {

struct PatternDeleter {
  void operator()(cairo_pattern_t* pattern) const { cairo_pattern_destroy(pattern); }
};
using Pattern = std::unique_ptr<cairo_pattern_t, PatternDeleter>;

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

void set_font(cairo_t* cr, double size) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

/// Draws `text` with its baseline starting at (x, y); returns the x where it ends.
double text_at(cairo_t* cr, double x, double y, const std::string& text) {
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return x + extents.x_advance;
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

void draw_colour_bar(cairo_t* cr, const SnapshotRenderConfig& options, const SnapshotImage& image) {
  const double panel = colour_bar_pixels(options);
  const double x0 = options.box_pixels + 0.15 * panel;
  const double bar_width = std::max(8.0, 0.18 * panel);
  const double top = 0.1 * image.box_height;
  const double bottom = 0.9 * image.box_height;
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

  const double font = text_size(image.box_height);
  const double tx = x0 + bar_width + 4.0;
  const bool diverging = options.color != SnapshotColor::speed;
  text_at(cr, tx, top + 0.35 * font, format_value(image.colour_range));
  text_at(cr, tx, bottom + 0.35 * font, format_value(diverging ? -image.colour_range : 0.0));
  if (diverging) text_at(cr, tx, 0.5 * (top + bottom) + 0.35 * font, "0");
  // The label, in a smaller font if it would not fit the panel.
  const std::string label = name_of<SnapshotColor>(bar_labels, options.color);
  const double room = panel - 8.0;
  if (text_width(cr, label) > room) set_font(cr, font * room / text_width(cr, label));
  text_at(cr, options.box_pixels + 4.0, top - 0.8 * font, label);
  set_font(cr, font);
}

/// A legend disk of radius r centred at (x, y): black, or white with a black outline.
void legend_disk(cairo_t* cr, double x, double y, double r, bool white) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
  cairo_set_source_rgb(cr, white ? 1.0 : 0.0, white ? 1.0 : 0.0, white ? 1.0 : 0.0);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, std::max(1.0, 0.08 * r));
  cairo_stroke(cr);
}

/// sign-vx's two colours, right-aligned to `right` with the text baseline at `baseline`.
void draw_sign_legend(cairo_t* cr, double right, double baseline, double font) {
  const std::string positive = "v_x > 0";
  const std::string negative = "v_x <= 0";
  const double r = 0.4 * font;
  const double gap = 0.4 * font;
  const double entry = 2.0 * r + gap;
  const double width =
      entry + text_width(cr, positive) + 1.2 * font + entry + text_width(cr, negative);
  double x = right - width;
  const double centre = baseline - 0.35 * font;
  legend_disk(cr, x + r, centre, r, false);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  x = text_at(cr, x + entry, baseline, positive) + 1.2 * font;
  legend_disk(cr, x + r, centre, r, true);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  text_at(cr, x + entry, baseline, negative);
}

}  // namespace

double text_size(int box_height) {
  return std::max(9.0, box_height / 45.0);
}

int key_strip_pixels(int box_height) {
  return static_cast<int>(std::ceil(3.2 * text_size(box_height)));
}

int colour_bar_pixels(const SnapshotRenderConfig& options) {
  return has_colour_bar(options.color) ? std::max(90, options.box_pixels / 5) : 0;
}

double scale_bar_length(double box_width) {
  const double target = box_width / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  double best = decade;
  for (const double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    const double length = mantissa * decade;
    if (std::abs(std::log(length / target)) < std::abs(std::log(best / target))) best = length;
  }
  return best;
}

void draw_keys(cairo_t* cr, double time, std::size_t frame_index,
               const SnapshotRenderConfig& options, const SnapshotImage& image) {
  const double font = text_size(image.box_height);
  set_font(cr, font);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  if (has_colour_bar(options.color)) draw_colour_bar(cr, options, image);

  // A thin line between the box and the strip.
  cairo_rectangle(cr, 0.0, image.box_height, options.box_pixels, 1.0);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_fill(cr);

  // Row one: the time stamp (left) and the sign-vx legend (right, under the box).
  const double margin = 0.5 * font;
  const double first = image.box_height + 1.3 * font;
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  text_at(cr, margin, first,
          "t = " + number_text(time) + " sigma/v0, frame " + std::to_string(frame_index));
  if (options.color == SnapshotColor::sign_vx) {
    draw_sign_legend(cr, options.box_pixels - margin, first, font);
  }

  // Row two: the scale bar and its length.
  const double second = image.box_height + 2.5 * font;
  const double bar = image.scale_bar * image.pixels_per_sigma;
  cairo_rectangle(cr, margin, second - 0.6 * font, bar, 0.4 * font);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_fill(cr);
  text_at(cr, margin + bar + margin, second, number_text(image.scale_bar) + " sigma");
}

}  // namespace gran::analysis::detail
