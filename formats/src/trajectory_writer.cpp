// TrajectoryWriter: gran's H5MD 1.1 layout (data-schema/README.md has the tree).
//
// Crash safety: write_frame's flushes and their order are data-schema/on-disk.md's "Writing a
// frame"; a killed writer leaves series that may differ in length by one complete frame, and
// the reader takes the minimum.

#include "gran/formats/trajectory_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>

#include "gran/formats/version.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "ordered_write_driver.hpp"
#include "parameters_io.hpp"
#include "row_appender.hpp"
#include "trajectory_writer_layout.hpp"

namespace gran::formats {

using detail::Handle;
using writer_layout::element;

namespace {
std::string str(std::string_view s) {
  return std::string(s);
}

/// The system's reason for a refused write, as the user needs it (0: none was recorded).
std::string refusal(int error) {
  if (error == ENOSPC) return "no space left on the device (ENOSPC)";
  if (error == EDQUOT) return "the disk quota exhausted (EDQUOT)";
  if (error == 0) return "an HDF5 error";
  return std::string(std::strerror(error)) + " (errno " + std::to_string(error) + ")";
}

/// Continues a CRC-32 (zlib's) over `count` values as they are stored in the file (the host is
/// little-endian like the file types: RowAppender checks it).
template <typename T>
std::uint32_t crc_of(std::uint32_t crc, const T* values, std::size_t count) {
  return static_cast<std::uint32_t>(
      crc32_z(crc, reinterpret_cast<const Bytef*>(values), count * sizeof(T)));
}
}  // namespace

namespace {
template <typename Impl>
bool is_collision_column(const Impl& w, const typename Impl::Appender* a) {
  for (const auto* c : {&w.collision_time, &w.collision_pair, &w.collision_approach,
                        &w.collision_relative, &w.collision_restitution, &w.collision_impulse}) {
    if (c == a) return true;
  }
  return false;
}
}  // namespace

struct TrajectoryWriter::Impl {
  std::filesystem::path path;
  /// `<path>.partial`, the name the file is written under until its first frame is complete;
  /// empty once it has been moved to `path`.
  std::filesystem::path partial;
  Handle file;
  std::size_t particle_count = 0;
  std::size_t checkpoint_words = 0;
  bool collision_log = false;

  using Appender = detail::RowAppender;
  Appender step, time, position, velocity, image, edges, checkpoint;
  std::vector<Appender> observables;
  Appender collision_time, collision_pair, collision_approach, collision_relative,
      collision_restitution, collision_impulse;
  /// /checksums/frame (schema 1.3); absent in a reopened older file, which gets none.
  Appender checksums;
  std::vector<CollisionRecord> pending;
  /// Collision rows written with the frames so far (the checksum rows' third column).
  std::uint64_t collision_rows = 0;

  std::size_t frames = 0;
  double last_time = -INFINITY;
  /// Set when a write was refused (WriteError): nothing more is written, the file on disk keeps
  /// the frames completed before (ordered_write_failure).
  bool failed = false;

  [[noreturn]] void fail(const std::string& hdf5_path, const std::string& what) const {
    throw FormatError(path.string(), hdf5_path, what);
  }
  void require_open() const {
    if (!file) fail("/", "expected an open trajectory writer, found one already closed");
    if (failed) {
      throw WriteError(path.string(),
                       "expected a writer whose writes reached the disk, found one whose earlier "
                       "write was refused",
                       frames);
    }
  }
  /// The name the file is open under now.
  [[nodiscard]] const std::filesystem::path& open_name() const {
    return partial.empty() ? path : partial;
  }
  /// Throws the WriteError of `what` refused with `error` (an errno, or 0), saying what the file
  /// keeps; sets `failed`.
  [[noreturn]] void refused(const std::string& what, int error);
  /// After an error before the first frame was complete: closes everything and removes
  /// `partial`, which holds nothing a reader could use.
  void abandon() noexcept;
  /// Stages the pending collision rows; returns the CRC-32 of their columns.
  std::uint32_t flush_collisions();
  /// Flushes; throws WriteError if the system refused a write (the disk is full, ...).
  void flush(const std::string& what);
  void close_series();
  /// Renames the file from `partial` to `path` (closed for the rename, then reopened).
  void move_into_place();
  /// Every series except position and step (the extents that grow before theirs).
  std::vector<Appender*> leading_series();
  /// Opens every per-frame handle of an existing gran file (shared by create and reopen).
  void open_series();
  /// create's part after the file exists: every fixed object, flushed.
  void build(const TrajectoryHeader& header);
};

TrajectoryWriter::TrajectoryWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&&) noexcept = default;
TrajectoryWriter& TrajectoryWriter::operator=(TrajectoryWriter&&) noexcept = default;
TrajectoryWriter::~TrajectoryWriter() {
  if (impl_ && impl_->file) {
    try {
      close();
    } catch (...) {  // a destructor must not throw; close() reports errors when called directly
    }
  }
}

TrajectoryWriter TrajectoryWriter::create(const std::filesystem::path& path,
                                          const TrajectoryHeader& header) {
  if (header.particle_count == 0) {
    throw FormatError(path.string(), str(layout::primary),
                      "expected at least one particle, found particle_count = 0");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  // Built under a temporary name and renamed once its first frame is complete, so a writer
  // killed before then never leaves under `path` a file without frames, which some readers
  // (MDAnalysis) cannot open.
  impl->partial = path;
  impl->partial += ".partial";
  try {
    impl->file = detail::create_file(impl->partial);
  } catch (const FormatError&) {
    throw FormatError(path.string(), "/",
                      "expected a writable location, found that the file cannot be created");
  }
  try {
    impl->build(header);
  } catch (...) {
    impl->abandon();
    throw;
  }
  return TrajectoryWriter(std::move(impl));
}

void TrajectoryWriter::Impl::build(const TrajectoryHeader& header) {
  const hid_t id = file.get();

  writer_layout::write_h5md_metadata(id, header);
  // /particles tracks creation order so that MDAnalysis, which opens the first listed group,
  // finds the 3D view; the view's datasets need the primary ones to exist, so create the
  // view group first and fill it afterwards.
  {
    Handle particles = detail::create_group(id, str(layout::particles_root), true);
    Handle view = detail::create_group(id, str(layout::view));
    writer_layout::write_box_group(view.get(), 3);
  }
  writer_layout::create_primary(id, header);
  writer_layout::create_view(id, header.particle_count);
  writer_layout::create_observables(id, header.observables);
  if (header.collision_log) writer_layout::create_collision_table(id);
  {
    Handle series = detail::create_series(
        id, str(layout::frame_checksums),
        {H5T_STD_U64LE, {layout::checksum_columns}, layout::series_chunk_rows, {}, false});
    detail::write_string_attribute(
        series.get(), "description",
        "per frame: CRC-32 of its step, time, box edges and observables rows; CRC-32 of its "
        "position, velocity and image rows; collision rows up to this frame; CRC-32 of the "
        "collision rows of this frame");
  }
  if (header.checkpoint_words > 0) {
    Handle state = detail::create_series(
        id, str(layout::checkpoint_state),
        {H5T_STD_U64LE, {header.checkpoint_words}, 1, {header.checkpoint_words}, true});
    detail::write_string_attribute(
        state.get(), "description",
        "opaque producer state per frame for exact resume (not for analysis)");
  }
  Handle group = detail::create_group(id, str(layout::parameters));
  detail::write_parameters(group.get(), header.parameters);

  group.reset();
  flush("the file metadata");
  open_series();
}

void TrajectoryWriter::Impl::open_series() {
  Impl& impl = *this;
  const hid_t f = impl.file.get();
  const auto open = [f](const std::string& name) {
    return Appender(detail::open_dataset(f, name));
  };
  impl.step = open(element("position/step"));
  impl.time = open(element("position/time"));
  impl.position = open(element("position/value"));
  impl.velocity = open(element("velocity/value"));
  impl.image = open(element("image/value"));
  impl.edges = open(element("box/edges/value"));
  impl.particle_count = static_cast<std::size_t>(detail::shape_of(impl.position.get()).at(1));
  impl.observables.clear();
  Handle obs = detail::open_group(f, str(layout::observables));
  for (const std::string& name : detail::children(obs.get())) {
    impl.observables.emplace_back(detail::open_dataset(obs.get(), name + "/value"));
  }
  impl.collision_log = detail::exists(f, str(layout::collisions));
  if (impl.collision_log) {
    const auto column = [&](std::string_view name) {
      return open(detail::join(str(layout::collisions), str(name)));
    };
    impl.collision_time = column(layout::collision_time);
    impl.collision_pair = column(layout::collision_pair);
    impl.collision_approach = column(layout::collision_approach_speed);
    impl.collision_relative = column(layout::collision_relative_speed);
    impl.collision_restitution = column(layout::collision_restitution);
    impl.collision_impulse = column(layout::collision_impulse);
  }
  impl.checksums.reset();
  if (detail::exists(f, str(layout::frame_checksums))) {
    impl.checksums = open(str(layout::frame_checksums));
  }
  impl.checkpoint_words = 0;
  if (detail::exists(f, str(layout::checkpoint_state))) {
    impl.checkpoint = open(str(layout::checkpoint_state));
    impl.checkpoint_words = static_cast<std::size_t>(detail::shape_of(impl.checkpoint.get()).at(1));
  }
}

void TrajectoryWriter::add_parameters(const Parameters& parameters) {
  Impl& w = *impl_;
  w.require_open();
  Handle group = detail::open_group(w.file.get(), str(layout::parameters));
  for (const auto& entry : parameters) {
    if (detail::exists(group.get(), entry.first)) {
      w.fail(detail::join(str(layout::parameters), entry.first),
             "expected a new parameter, found one already");
    }
  }
  detail::write_parameters(group.get(), parameters);
  group.reset();
  w.flush("the new parameters");
}

std::uint32_t TrajectoryWriter::Impl::flush_collisions() {
  std::uint32_t crc = static_cast<std::uint32_t>(crc32_z(0, Z_NULL, 0));
  if (pending.empty()) return crc;
  const std::size_t m = pending.size();
  std::vector<double> t(m), approach(m), relative(m), restitution(m), impulse(m);
  std::vector<std::int32_t> pair(2 * m);
  for (std::size_t k = 0; k < m; ++k) {
    const CollisionRecord& r = pending[k];
    t[k] = r.time;
    pair[2 * k] = r.i;
    pair[2 * k + 1] = r.j;
    approach[k] = r.approach_speed;
    relative[k] = r.relative_speed;
    restitution[k] = r.restitution;
    impulse[k] = r.impulse;
  }
  const auto rows = static_cast<hsize_t>(m);
  collision_time.stage(t.data(), rows);
  collision_pair.stage(pair.data(), rows);
  collision_approach.stage(approach.data(), rows);
  collision_relative.stage(relative.data(), rows);
  collision_restitution.stage(restitution.data(), rows);
  collision_impulse.stage(impulse.data(), rows);
  pending.clear();
  collision_rows += m;
  // Column by column, in the order of data-schema/on-disk.md ("Checksums").
  crc = crc_of(crc, t.data(), m);
  crc = crc_of(crc, pair.data(), pair.size());
  crc = crc_of(crc, approach.data(), m);
  crc = crc_of(crc, relative.data(), m);
  crc = crc_of(crc, restitution.data(), m);
  return crc_of(crc, impulse.data(), m);
}

void TrajectoryWriter::Impl::flush(const std::string& what) {
  const bool flushed = H5Fflush(file.get(), H5F_SCOPE_GLOBAL) >= 0;
  const int error = detail::ordered_write_failure(open_name().string());
  if (!flushed || error != 0) refused(what, error);
}

void TrajectoryWriter::Impl::refused(const std::string& what, int error) {
  failed = true;
  const std::string kept = frames == 0 ? "no frame was complete, so no file is kept"
                                       : "the file keeps the " + std::to_string(frames) +
                                             " frames completed before it (0 to " +
                                             std::to_string(frames - 1) + ")";
  throw WriteError(path.string(),
                   "expected to write " + what + " to disk, found " + refusal(error) + "; " + kept,
                   frames);
}

void TrajectoryWriter::Impl::abandon() noexcept {
  close_series();
  file.reset();
  if (partial.empty()) return;
  std::error_code ec;
  std::filesystem::remove(partial, ec);
}

void TrajectoryWriter::Impl::move_into_place() {
  close_series();
  const bool closed = file.reset();
  const int error = detail::ordered_write_failure(partial.string());
  if (!closed || error != 0) refused("frame 0 (closing " + partial.string() + ")", error);
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) fail("/", "expected to move " + partial.string() + " into place, found " + ec.message());
  partial.clear();
  file = detail::open_file(path, true);
  open_series();
  flush("the file moved into place");  // nothing to write; marks the first frame complete
}

void TrajectoryWriter::Impl::close_series() {
  observables.clear();
  for (Appender* a : leading_series()) a->reset();
  position.reset();
  step.reset();
}

std::vector<TrajectoryWriter::Impl::Appender*> TrajectoryWriter::Impl::leading_series() {
  std::vector<Appender*> series{&time, &velocity, &image, &edges};
  for (Appender& a : observables) series.push_back(&a);
  for (Appender* a :
       {&checkpoint, &checksums, &collision_time, &collision_pair, &collision_approach,
        &collision_relative, &collision_restitution, &collision_impulse}) {
    if (*a) series.push_back(a);
  }
  return series;
}

void TrajectoryWriter::write_frame(const Frame& frame, std::span<const double> observable_values,
                                   std::span<const std::uint64_t> checkpoint) {
  Impl& w = *impl_;
  w.require_open();
  const std::size_t n = w.particle_count;
  const auto count = [](std::size_t k) { return std::to_string(k); };
  if (frame.position.size() != n) {
    w.fail(element("position/value"),
           "expected " + count(n) + " positions, found " + count(frame.position.size()));
  }
  if (frame.velocity.size() != n) {
    w.fail(element("velocity/value"),
           "expected " + count(n) + " velocities, found " + count(frame.velocity.size()));
  }
  if (!frame.image.empty() && frame.image.size() != n) {
    w.fail(element("image/value"), "expected " + count(n) + " image counters (or none), found " +
                                       count(frame.image.size()));
  }
  if (observable_values.size() != w.observables.size()) {
    w.fail(str(layout::observables), "expected " + count(w.observables.size()) +
                                         " observable values, found " +
                                         count(observable_values.size()));
  }
  if (checkpoint.size() != w.checkpoint_words) {
    w.fail(str(layout::checkpoint_state), "expected " + count(w.checkpoint_words) +
                                              " checkpoint words, found " +
                                              count(checkpoint.size()));
  }
  if (!std::isfinite(frame.time) || !(frame.time > w.last_time)) {
    w.fail(element("position/time"), "expected a finite time greater than " +
                                         std::to_string(w.last_time) + ", found " +
                                         std::to_string(frame.time));
  }
  if (!(frame.box.x() > 0.0) || !(frame.box.y() > 0.0) || !frame.box.allFinite()) {
    w.fail(element("box/edges/value"), "expected positive finite box edges, found (" +
                                           std::to_string(frame.box.x()) + ", " +
                                           std::to_string(frame.box.y()) + ")");
  }

  const std::uint32_t collision_crc = w.flush_collisions();
  std::uint32_t series_crc = static_cast<std::uint32_t>(crc32_z(0, Z_NULL, 0));
  std::uint32_t particle_crc = series_crc;
  std::vector<double> buffer(2 * n);
  const auto pack = [&](const std::vector<Eigen::Vector2d>& v) {
    for (std::size_t k = 0; k < n; ++k) {
      buffer[2 * k] = v[k].x();
      buffer[2 * k + 1] = v[k].y();
    }
    return buffer.data();
  };
  w.position.stage(pack(frame.position), 1);
  particle_crc = crc_of(particle_crc, buffer.data(), buffer.size());
  w.velocity.stage(pack(frame.velocity), 1);
  particle_crc = crc_of(particle_crc, buffer.data(), buffer.size());
  std::vector<std::int32_t> image(2 * n, 0);
  for (std::size_t k = 0; k < frame.image.size(); ++k) {
    image[2 * k] = frame.image[k].x();
    image[2 * k + 1] = frame.image[k].y();
  }
  w.image.stage(image.data(), 1);
  particle_crc = crc_of(particle_crc, image.data(), image.size());
  const double edges[2] = {frame.box.x(), frame.box.y()};
  w.edges.stage(edges, 1);
  for (std::size_t k = 0; k < w.observables.size(); ++k) {
    w.observables[k].stage(&observable_values[k], 1);
  }
  if (w.checkpoint) w.checkpoint.stage(checkpoint.data(), 1);
  w.step.stage(&frame.step, 1);
  w.time.stage(&frame.time, 1);
  if (w.checksums) {
    // data-schema/on-disk.md, "Checksums": step, time, edges, then the observables in order.
    series_crc = crc_of(series_crc, &frame.step, 1);
    series_crc = crc_of(series_crc, &frame.time, 1);
    series_crc = crc_of(series_crc, edges, 2);
    series_crc = crc_of(series_crc, observable_values.data(), observable_values.size());
    const std::uint64_t row[layout::checksum_columns] = {series_crc, particle_crc, w.collision_rows,
                                                         collision_crc};
    w.checksums.stage(row, 1);
  }
  // The rows are on disk, outside every extent. Then the extents grow over them; position's
  // and step's last and together: MDAnalysis takes the frame count from position's extent
  // (through the view), iterates until a step cannot be read, and reads every other series at
  // each of those frames. Their object headers share a page, which the driver rewrites with
  // one write (data-schema/on-disk.md), so a kill leaves both grown or neither.
  const std::string frame_name = "frame " + count(w.frames);
  w.flush(frame_name);
  for (Impl::Appender* a : w.leading_series()) a->commit();
  w.flush(frame_name);
  w.step.commit();
  w.position.commit();
  w.flush(frame_name);
  if (!w.partial.empty()) w.move_into_place();
  ++w.frames;
  w.last_time = frame.time;
}

void TrajectoryWriter::append_collisions(std::span<const CollisionRecord> records) {
  Impl& w = *impl_;
  w.require_open();
  if (!w.collision_log) {
    w.fail(str(layout::collisions),
           "expected a collision table (TrajectoryHeader::collision_log = true), found none");
  }
  w.pending.insert(w.pending.end(), records.begin(), records.end());
}

std::size_t TrajectoryWriter::frames_written() const {
  return impl_->frames;
}

const std::filesystem::path& TrajectoryWriter::path() const {
  return impl_->path;
}

void TrajectoryWriter::close() {
  Impl& w = *impl_;
  if (!w.file) w.require_open();
  if (w.failed) {
    // The refused write was reported when it happened; close what is open, write nothing.
    w.abandon();
    return;
  }
  if (w.partial.empty()) {
    w.flush_collisions();
    w.close_series();
    const bool closed = w.file.reset();
    const int error = detail::ordered_write_failure(w.path.string());
    if (!closed || error != 0) w.refused("the file's last records (closing it)", error);
  } else {
    // Closed before its first frame (a run stopped early): there is no trajectory to keep.
    w.abandon();
  }
}

TrajectoryWriter TrajectoryWriter::reopen(const std::filesystem::path& path,
                                          std::size_t keep_frames) {
  {
    // restore_view below opens the view, which decodes its virtual mappings: a damaged mapping
    // is refused first, read through the checked read driver (hdf5_io.hpp).
    const Handle check = detail::open_file(path, false);
    for (const char* series : {"/position/value", "/velocity/value", "/box/edges/value"}) {
      const std::string target = str(layout::view) + series;
      if (detail::exists(check.get(), target)) {
        detail::require_safe_virtual_layout(check.get(), target);
      }
    }
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = detail::open_file(path, true);
  const hid_t file = impl->file.get();
  if (!detail::exists(file, str(layout::module_group))) {
    impl->fail(str(layout::module_group),
               "expected a gran trajectory (written by TrajectoryWriter), found no gran module");
  }
  impl->open_series();

  // Complete frames: the shortest per-frame series (a killed writer may leave longer ones).
  std::vector<Impl::Appender*> frame_series = impl->leading_series();
  std::erase_if(frame_series, [&](const Impl::Appender* a) {
    return impl->collision_log && is_collision_column(*impl, a);
  });
  frame_series.push_back(&impl->position);
  frame_series.push_back(&impl->step);
  hsize_t complete = impl->step.rows();
  for (const Impl::Appender* a : frame_series) complete = std::min(complete, a->rows());
  // A file written before rows were staged outside the extent can end in a frame whose data
  // never reached the disk.
  while (complete > 0 &&
         !std::all_of(frame_series.begin(), frame_series.end(), [&](const Impl::Appender* a) {
           return detail::row_is_readable(a->get(), complete - 1);
         })) {
    --complete;
  }
  if (keep_frames > complete) {
    impl->fail(element("position/value"), "expected keep_frames <= " + std::to_string(complete) +
                                              " complete frames, found " +
                                              std::to_string(keep_frames));
  }
  // Nothing changes until every chunk index has been read whole: a file whose index a kill tore
  // is refused as it is, instead of being left half truncated.
  for (const Impl::Appender* a : impl->leading_series()) detail::require_chunk_index(a->get());
  detail::require_chunk_index(impl->position.get());
  detail::require_chunk_index(impl->step.get());
  if (keep_frames > 0) {
    detail::read_rows(impl->time.get(), H5T_NATIVE_DOUBLE, keep_frames - 1, 1, &impl->last_time);
  }
  hsize_t keep_rows = 0;
  if (impl->collision_log) {
    hsize_t rows = impl->collision_time.rows();
    for (const Impl::Appender* a : impl->leading_series()) {
      if (is_collision_column(*impl, a)) rows = std::min(rows, a->rows());
    }
    if (impl->checksums && keep_frames > 0) {
      // The checksum rows count the collision rows written with each frame.
      std::uint64_t row[layout::checksum_columns];
      detail::read_rows(impl->checksums.get(), H5T_NATIVE_UINT64, keep_frames - 1, 1, row);
      if (row[2] > rows) {
        impl->fail(str(layout::frame_checksums),
                   "expected at most " + std::to_string(rows) + " collision rows up to frame " +
                       std::to_string(keep_frames - 1) + ", found " + std::to_string(row[2]));
      }
      keep_rows = row[2];
    } else if (keep_frames > 0) {
      std::vector<double> t(static_cast<std::size_t>(rows));
      if (rows > 0) {
        detail::read_rows(impl->collision_time.get(), H5T_NATIVE_DOUBLE, 0, rows, t.data());
      }
      // Rows are appended in time order: keep those up to the last kept frame's time.
      keep_rows =
          static_cast<hsize_t>(std::upper_bound(t.begin(), t.end(), impl->last_time) - t.begin());
    }
  }
  impl->collision_rows = keep_rows;
  for (Impl::Appender* a : impl->leading_series()) {
    a->set_rows(is_collision_column(*impl, a) ? keep_rows : keep_frames);
  }
  impl->position.set_rows(keep_frames);
  impl->step.set_rows(keep_frames);
  impl->frames = keep_frames;
  // h5repack copies the view's virtual datasets as plain ones, which would stay at the frame
  // count of the copy while the run grows (README, "h5repack"): they are made virtual again.
  if (detail::exists(file, str(layout::view))) {
    (void)writer_layout::restore_view(file, impl->particle_count);
  }
  impl->flush("the truncated file");
  return TrajectoryWriter(std::move(impl));
}

}  // namespace gran::formats
