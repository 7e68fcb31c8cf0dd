// gran-analyze snapshot's renderer (snapshot.hpp): image size and pixel colours at known disk
// centres, the keys below the box (time stamp, scale bar, legend), read back from the PNG with
// Cairo; the in-memory picture of gran-analyze movie against the PNG.

#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/temp_dir.hpp"
#include "gran/analysis/snapshot.hpp"

namespace gran::analysis {
namespace {

namespace fs = std::filesystem;

using gran::test_support::TempDir;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

/// A PNG read back into memory; pixel(x, y) gives 0-255 RGB, y counted from the top.
class Png {
 public:
  explicit Png(const fs::path& path)
      : surface_(cairo_image_surface_create_from_png(path.string().c_str())) {
    if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path.string() + ": not a readable PNG");
    }
    cairo_surface_flush(surface_.get());
  }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(surface_.get()); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(surface_.get()); }
  [[nodiscard]] std::array<int, 3> pixel(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    std::uint32_t word = 0;
    std::memcpy(&word, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
    return {static_cast<int>((word >> 16) & 0xff), static_cast<int>((word >> 8) & 0xff),
            static_cast<int>(word & 0xff)};
  }

 private:
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
};

/// Pixel of a point given in sigma (y up in the box, down in the image).
std::array<int, 3> at(const Png& png, const SnapshotImage& image, double x, double y) {
  return png.pixel(static_cast<int>(x * image.pixels_per_sigma),
                   static_cast<int>(image.box_height - y * image.pixels_per_sigma));
}

/// Each channel of `pixel` within 2 of `expected` (the map's end colour, rounded to 0..255).
void expect_colour(const std::array<int, 3>& pixel, const std::array<int, 3>& expected) {
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(pixel[c], expected[c], 2) << "channel " << c;
}

formats::Frame four_disks() {
  formats::Frame frame;
  frame.box = {20.0, 10.0};
  // Mean velocity is zero, so signs survive the mean subtraction.
  frame.position = {{5.0, 5.0}, {12.0, 3.0}, {19.8, 7.0}, {8.0, 8.0}};
  frame.velocity = {{1.0, 0.0}, {-1.0, 0.5}, {0.5, -0.5}, {-0.5, 0.0}};
  return frame;
}

TEST(Snapshot, SignOfVxIsBlackOrWhiteAtTheDiskCentres) {
  TempDir dir;
  const fs::path out = dir.path() / "frame.png";
  const SnapshotRenderConfig options{.color = SnapshotColor::sign_vx, .box_pixels = 400};
  const SnapshotImage image = render_snapshot(four_disks(), 0, options, out);
  const Png png(out);
  EXPECT_EQ(png.width(), 400);        // the box only: no colour bar
  EXPECT_EQ(image.box_height, 200);   // Ly / Lx of the box
  EXPECT_EQ(png.height(), 200 + 29);  // and the strip of keys, 3.2 x the 9 px font
  EXPECT_EQ(image.width, 400);
  EXPECT_DOUBLE_EQ(image.pixels_per_sigma, 20.0);
  const std::array<int, 3> black{0, 0, 0};
  const std::array<int, 3> white{255, 255, 255};
  EXPECT_EQ(at(png, image, 5.0, 5.0), black);   // v_x > 0
  EXPECT_EQ(at(png, image, 12.0, 3.0), white);  // v_x < 0
  EXPECT_EQ(at(png, image, 8.0, 8.0), white);
  EXPECT_EQ(at(png, image, 19.8, 7.0), black);
  // The disk at x = 19.8 crosses the right edge: its image at x = -0.2 reaches 0.3 sigma in.
  EXPECT_EQ(at(png, image, 0.15, 7.0), black);
  EXPECT_EQ(at(png, image, 0.45, 7.0), white);  // beyond it: background
  // Drawn to scale: the pixel spanning 0.45-0.50 sigma from a black centre is inside (up to
  // anti-aliasing of the edge, hence the margin), the one at 0.55-0.60 outside.
  EXPECT_LT(at(png, image, 5.45, 5.0)[0], 40);
  EXPECT_EQ(at(png, image, 5.55, 5.0), white);
  // A white disk has a dark outline just inside its edge (pixel centre 0.475 sigma out).
  const auto rim = at(png, image, 12.0 + 0.475, 3.0);
  EXPECT_LT(rim[0], 128) << "no outline on the white disk";
}

TEST(Snapshot, ColourMapsAddAColourBarAndUseTheMapEnds) {
  TempDir dir;
  const fs::path out = dir.path() / "speed.png";
  formats::Frame frame = four_disks();
  const SnapshotRenderConfig options{.color = SnapshotColor::vx, .box_pixels = 400};
  const SnapshotImage image = render_snapshot(frame, 0, options, out);
  const Png png(out);
  EXPECT_EQ(png.width(), 400 + 90);  // colour bar panel max(90, 400 / 5)
  EXPECT_EQ(png.height(), 200 + 29);
  // 99th percentile of |v_x| over four disks is the largest, 1: the ends of the map.
  EXPECT_DOUBLE_EQ(image.colour_range, 1.0);
  const auto red = at(png, image, 5.0, 5.0);    // v_x = +1: coolwarm's red end (180, 4, 38)
  const auto blue = at(png, image, 12.0, 3.0);  // v_x = -1: blue end (59, 76, 192)
  expect_colour(red, {180, 4, 38});
  expect_colour(blue, {59, 76, 192});
}

TEST(Snapshot, SpeedUsesViridisFromZero) {
  TempDir dir;
  const fs::path out = dir.path() / "speed.png";
  formats::Frame frame;
  frame.box = {10.0, 10.0};
  frame.position = {{3.0, 3.0}, {7.0, 7.0}};
  frame.velocity = {{2.0, 0.0}, {-2.0, 0.0}};  // both speed 2 relative to the zero mean
  frame.position.push_back({5.0, 8.0});
  frame.velocity.push_back({0.0, 0.0});
  const SnapshotImage image =
      render_snapshot(frame, 0, {.color = SnapshotColor::speed, .box_pixels = 200}, out);
  const Png png(out);
  EXPECT_DOUBLE_EQ(image.colour_range, 2.0);
  const auto top = at(png, image, 3.0, 3.0);   // viridis end (253, 231, 37)
  const auto zero = at(png, image, 5.0, 8.0);  // viridis start (68, 1, 84)
  expect_colour(top, {253, 231, 37});
  expect_colour(zero, {68, 1, 84});
}

TEST(Snapshot, WritesSvgAndPdf) {
  TempDir dir;
  for (const char* name : {"frame.svg", "frame.pdf"}) {
    const fs::path out = dir.path() / name;
    render_snapshot(four_disks(), 0, {.color = SnapshotColor::vy, .box_pixels = 300}, out);
    std::ifstream in(out, std::ios::binary);
    std::string head(5, '\0');
    in.read(head.data(), 5);
    if (out.extension() == ".pdf") {
      EXPECT_EQ(head, "%PDF-");
    } else {
      EXPECT_TRUE(head == "<?xml" || head.starts_with("<svg")) << head;
    }
    EXPECT_GT(fs::file_size(out), 500u);
  }
}

/// Pixels of the rectangle [x0, x1) x [y0, y1) of `png` that differ from white.
int ink(const Png& png, int x0, int x1, int y0, int y1) {
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) count += png.pixel(x, y) != std::array<int, 3>{255, 255, 255};
  }
  return count;
}

TEST(Snapshot, ScaleBarIsARoundLengthNearAFifthOfTheBox) {
  const auto bar = [](double lx) {
    return snapshot_geometry({lx, 10.0}, {.box_pixels = 400}).scale_bar;
  };
  EXPECT_DOUBLE_EQ(bar(20.0), 5.0);      // a fifth is 4: 5 is nearer than 2 on a log scale
  EXPECT_DOUBLE_EQ(bar(52.0), 10.0);     // 10.4
  EXPECT_DOUBLE_EQ(bar(7.0), 1.0);       // 1.4
  EXPECT_DOUBLE_EQ(bar(1000.0), 200.0);  // 200
  EXPECT_DOUBLE_EQ(bar(30.0), 5.0);      // 6
}

TEST(Snapshot, KeyStripHoldsTheScaleBarTimeStampAndLegend) {
  TempDir dir;
  const fs::path out = dir.path() / "keys.png";
  formats::Frame frame = four_disks();
  frame.time = 12.5;
  const SnapshotImage image =
      render_snapshot(frame, 7, {.color = SnapshotColor::sign_vx, .box_pixels = 400}, out);
  const Png png(out);
  ASSERT_DOUBLE_EQ(image.scale_bar, 5.0);  // 100 px at 20 px per sigma
  // The bar: 4.5 px from the left, 100 px long, rows box + 2.5 font - 0.6 font to + 0.4 font
  // (font 9 px): full rows 218 and 219 are black along it, white between its end and its label.
  for (int x : {6, 50, 102}) EXPECT_EQ(png.pixel(x, 219), (std::array<int, 3>{0, 0, 0})) << x;
  EXPECT_EQ(png.pixel(106, 219), (std::array<int, 3>{255, 255, 255}));
  EXPECT_GT(ink(png, 109, 160, 212, 224), 20) << "no label after the scale bar";
  // Row one: text at the left (the time stamp) and the legend's black and white disks at the
  // right under the box.
  const int row_top = image.box_height + 2;
  const int row_bottom = image.box_height + 14;
  EXPECT_GT(ink(png, 0, 150, row_top, row_bottom), 50) << "no time stamp";
  EXPECT_GT(ink(png, 250, 400, row_top, row_bottom), 50) << "no legend";

  // The stamp shows the frame's own time and index: either changed, the stamp changes.
  const auto stamp = [&](double time, std::size_t index) {
    frame.time = time;
    const SnapshotPixels pixels =
        draw_snapshot(frame, index, {.color = SnapshotColor::sign_vx, .box_pixels = 400});
    std::vector<std::uint8_t> left;
    for (int y = row_top; y < row_bottom; ++y) {
      const auto row = pixels.rgb.begin() + 3 * y * static_cast<std::ptrdiff_t>(pixels.image.width);
      left.insert(left.end(), row, row + 3 * 200);
    }
    return left;
  };
  EXPECT_NE(stamp(12.5, 7), stamp(13.5, 7));
  EXPECT_NE(stamp(12.5, 7), stamp(12.5, 8));
  EXPECT_EQ(stamp(12.5, 7), stamp(12.5, 7));
}

TEST(Snapshot, ColourMapsHaveNoSignLegend) {
  TempDir dir;
  const fs::path out = dir.path() / "vx.png";
  const SnapshotImage image =
      render_snapshot(four_disks(), 0, {.color = SnapshotColor::vx, .box_pixels = 400}, out);
  const Png png(out);
  EXPECT_EQ(ink(png, 250, 400, image.box_height + 2, image.box_height + 14), 0)
      << "the colour bar is the key of a map";
}

TEST(Snapshot, PixelsInMemoryAreThePngsPixels) {
  TempDir dir;
  const fs::path out = dir.path() / "same.png";
  const SnapshotRenderConfig options{.color = SnapshotColor::speed, .box_pixels = 300};
  render_snapshot(four_disks(), 3, options, out);
  const SnapshotPixels pixels = draw_snapshot(four_disks(), 3, options);
  const Png png(out);
  ASSERT_EQ(pixels.image.width, png.width());
  ASSERT_EQ(pixels.image.height, png.height());
  ASSERT_EQ(pixels.rgb.size(), 3u * static_cast<std::size_t>(png.width() * png.height()));
  int differing = 0;
  for (int y = 0; y < png.height(); ++y) {
    for (int x = 0; x < png.width(); ++x) {
      const auto p = png.pixel(x, y);
      const auto at = 3 * static_cast<std::size_t>(y * png.width() + x);
      for (std::size_t c = 0; c < 3; ++c) differing += pixels.rgb[at + c] != p[c];
    }
  }
  EXPECT_EQ(differing, 0);
}

TEST(Snapshot, GivenColourRangeReplacesTheFramesPercentile) {
  // v_x = +1 with the range 2 sits at three quarters of coolwarm: between samples 6 and 7.
  const SnapshotPixels pixels = draw_snapshot(
      four_disks(), 0, {.color = SnapshotColor::vx, .box_pixels = 400, .colour_range = 2.0});
  EXPECT_DOUBLE_EQ(pixels.image.colour_range, 2.0);
  // The disk at (5, 5) sigma: pixel (100, box_height - 100).
  const auto at =
      3 * static_cast<std::size_t>((pixels.image.box_height - 100) * pixels.image.width + 100);
  const std::array<int, 3> pixel{pixels.rgb[at], pixels.rgb[at + 1], pixels.rgb[at + 2]};
  expect_colour(pixel, {244, 153, 122});  // coolwarm sample 6: (0.957, 0.598, 0.477)
  EXPECT_DOUBLE_EQ(snapshot_colour_range(four_disks(), SnapshotColor::vx), 1.0);
  EXPECT_DOUBLE_EQ(snapshot_colour_range(four_disks(), SnapshotColor::sign_vx), 0.0);
  EXPECT_THROW(
      (void)draw_snapshot(four_disks(), 0, {.color = SnapshotColor::vx, .colour_range = -1.0}),
      std::invalid_argument);
}

TEST(Snapshot, RejectsBadInputWithClearMessages) {
  TempDir dir;
  try {
    render_snapshot(four_disks(), 0, {}, dir.path() / "frame.jpg");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame.jpg"), std::string::npos) << e.what();
  }
  try {
    parse_snapshot_color("red");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--color"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("sign-vx"), std::string::npos);
  }
  formats::Frame no_velocity = four_disks();
  no_velocity.velocity.clear();
  EXPECT_THROW(render_snapshot(no_velocity, 0, {}, dir.path() / "x.png"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
  for (const char* name : {"no/such/dir/x.png", "no/such/dir/x.svg", "no/such/dir/x.pdf"}) {
    try {
      render_snapshot(four_disks(), 0, {}, dir.path() / name);
      FAIL() << "expected std::invalid_argument for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("no/such/dir"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_snapshot_color("speed"), SnapshotColor::speed);
  EXPECT_EQ(to_string(SnapshotColor::sign_vx), "sign-vx");
}

}  // namespace
}  // namespace gran::analysis
