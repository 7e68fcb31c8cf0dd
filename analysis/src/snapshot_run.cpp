#include "gran/analysis/snapshot_run.hpp"

#include <ostream>
#include <stdexcept>

#include "gran/analysis/frame_range.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

SnapshotImage run_snapshot(const SnapshotConfig& config, std::ostream& summary) {
  SnapshotRenderConfig options;
  options.color = parse_snapshot_color(config.color);
  options.box_pixels = config.width;
  if (config.frame.find(':') != std::string::npos) {
    throw std::invalid_argument("--frame: expected one frame index, found '" + config.frame + "'");
  }
  const FrameRange range = [&config] {
    try {
      return FrameRange::parse(config.frame);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("--frame: expected an integer frame index, found '" +
                                  config.frame + "'");
    }
  }();

  const formats::TrajectoryReader reader(config.input);
  const formats::TrajectoryInfo& info = reader.info();
  if (!info.has_velocity) {
    throw formats::FormatError(config.input.string(), info.particles_group + "/velocity",
                               "expected velocities to colour the disks by, found none");
  }
  if (reader.frame_count() == 0) {
    throw formats::FormatError(config.input.string(), info.particles_group + "/position",
                               "expected at least one frame, found 0");
  }
  const std::vector<std::size_t> index = [&] {
    try {
      return range.indices(reader.frame_count());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(config.input.string() + ": --frame " + config.frame + ": " +
                                  e.what());
    }
  }();
  const formats::Frame frame = reader.read_frame(index.front());
  options.diameter = info.diameter;
  const SnapshotImage image = render_snapshot(frame, index.front(), options, config.output);
  summary << "gran-analyze snapshot: " << config.input.string() << ": frame " << index.front()
          << " (t = " << frame.time << " sigma/v0, N = " << frame.size() << ", colour "
          << to_string(options.color) << ") -> " << config.output.string() << " (" << image.width
          << " x " << image.height << " px)\n";
  return image;
}

}  // namespace gran::analysis
