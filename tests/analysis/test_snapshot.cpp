// gran-analyze snapshot's renderer (snapshot.hpp): image size and pixel colours at known disk
// centres, read back from the PNG with Cairo.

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
                   static_cast<int>(image.height - y * image.pixels_per_sigma));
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
  const SnapshotImage image = render_snapshot(four_disks(), options, out);
  const Png png(out);
  EXPECT_EQ(png.width(), 400);   // the box only: no colour bar
  EXPECT_EQ(png.height(), 200);  // Ly / Lx of the box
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
  const SnapshotImage image = render_snapshot(frame, options, out);
  const Png png(out);
  EXPECT_EQ(png.width(), 400 + 90);  // colour bar panel max(90, 400 / 5)
  EXPECT_EQ(png.height(), 200);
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
      render_snapshot(frame, {.color = SnapshotColor::speed, .box_pixels = 200}, out);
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
    render_snapshot(four_disks(), {.color = SnapshotColor::vy, .box_pixels = 300}, out);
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

TEST(Snapshot, RejectsBadInputWithClearMessages) {
  TempDir dir;
  try {
    render_snapshot(four_disks(), {}, dir.path() / "frame.jpg");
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
  EXPECT_THROW(render_snapshot(no_velocity, {}, dir.path() / "x.png"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
  for (const char* name : {"no/such/dir/x.png", "no/such/dir/x.svg", "no/such/dir/x.pdf"}) {
    try {
      render_snapshot(four_disks(), {}, dir.path() / name);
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
