#include "gran/analysis/movie_run.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/analysis/output_path.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "movie_encoder.hpp"
#include "number_text.hpp"

namespace gran::analysis {

MovieSummary run_movie(const MovieConfig& config, std::ostream& summary) {
  SnapshotRenderConfig options;
  options.color = parse_snapshot_color(config.color);
  options.box_pixels = config.width;
  detail::require_positive(config.fps, "--fps", "frame rate (frames per second)");
  const detail::MovieFormat format = detail::movie_format(config.output);
  check_output_directory(config.output);
  const FrameSelection selection(config.frames);
  const std::filesystem::path ffmpeg = detail::find_ffmpeg();

  const TrajectoryInput input(config.input, 0, config.progress);
  input.require_velocities("to colour the disks by");
  input.require_frames(1);
  const std::vector<std::size_t> frames = selection.indices(input);
  options.diameter = input.info().diameter;
  MovieSummary result{0, snapshot_geometry(input.info().first_box, options)};
  const SnapshotImage& image = result.image;
  // ffmpeg refuses pictures with (w + 128)(h + 128) >= INT_MAX / 8 (av_image_check_size).
  if ((static_cast<double>(image.width) + 128.0) * (static_cast<double>(image.height) + 128.0) >=
      268435455.0) {
    throw std::invalid_argument("--width " + std::to_string(config.width) + ": the picture, " +
                                std::to_string(image.width) + " x " + std::to_string(image.height) +
                                " px, is larger than ffmpeg encodes (about 16000 px a side)");
  }

  detail::MovieEncoder encoder(ffmpeg, config.output, format, image.width, image.height,
                               config.fps);
  for_each_frame(input, frames, [&](std::size_t f, FrameCache& cache) {
    const formats::Frame& frame = cache.get(f);
    if (result.frames == 0) options.colour_range = snapshot_colour_range(frame, options.color);
    const SnapshotPixels pixels = draw_snapshot(frame, f, options);
    if (pixels.image.width != image.width || pixels.image.height != image.height) {
      throw std::invalid_argument("the box is drawn " + std::to_string(pixels.image.width) + " x " +
                                  std::to_string(pixels.image.height) + " px, the first frame's " +
                                  std::to_string(image.width) + " x " +
                                  std::to_string(image.height) +
                                  " px; a movie needs one picture size");
    }
    encoder.write(pixels.rgb);
    ++result.frames;
  });
  encoder.finish();
  result.image.colour_range = options.colour_range;

  const std::vector<double>& times = input.reader().times();
  summary << "gran-analyze movie: " << input.file() << ": " << frames.size() << " frame(s) ("
          << selection.text(input) << "), t = " << detail::number_text(times[frames.front()])
          << " to " << detail::number_text(times[frames.back()]) << " sigma/v0, colour "
          << to_string(options.color);
  if (options.colour_range > 0.0) {
    summary << " (range " << detail::number_text(options.colour_range) << " v0, from frame "
            << frames.front() << ")";
  }
  summary << " -> " << config.output.string() << " (" << image.width << " x " << image.height
          << " px, " << detail::number_text(config.fps) << " frames/s, "
          << detail::number_text(static_cast<double>(frames.size()) / config.fps) << " s)\n";
  return result;
}

}  // namespace gran::analysis
