#include "gran/analysis/frame_range.hpp"

#include <charconv>
#include <stdexcept>

namespace gran::analysis {
namespace {

long parse_field(const std::string& field, const std::string& whole) {
  long value = 0;
  const char* first = field.data();
  const char* last = first + field.size();
  auto [end, error] = std::from_chars(first, last, value);
  if (error != std::errc{} || end != last) {
    throw std::invalid_argument("--frames: expected start:stop:step with integers, found '" +
                                whole + "'");
  }
  return value;
}

}  // namespace

FrameRange FrameRange::parse(const std::string& text) {
  FrameRange range;
  std::vector<std::string> fields{""};
  for (char c : text) {
    if (c == ':') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (fields.size() > 3) {
    throw std::invalid_argument("--frames: expected start:stop:step, found '" + text + "'");
  }
  if (fields.size() == 1) {  // a single frame
    range.start = parse_field(fields[0], text);
    range.stop = range.start == -1 ? 0 : range.start + 1;
    range.has_start = true;
    range.has_stop = range.start != -1;
    return range;
  }
  if (!fields[0].empty()) {
    range.start = parse_field(fields[0], text);
    range.has_start = true;
  }
  if (!fields[1].empty()) {
    range.stop = parse_field(fields[1], text);
    range.has_stop = true;
  }
  if (fields.size() == 3 && !fields[2].empty()) range.step = parse_field(fields[2], text);
  if (range.step <= 0) {
    throw std::invalid_argument("--frames: step must be positive, found '" + text + "'");
  }
  return range;
}

std::vector<std::size_t> FrameRange::indices(std::size_t frame_count) const {
  const long count = static_cast<long>(frame_count);
  auto resolve = [count](long value) { return value < 0 ? value + count : value; };
  const long first = has_start ? resolve(start) : 0;
  const long last = has_stop ? resolve(stop) : count;
  if (first < 0 || first >= count || last > count || last <= first) {
    throw std::invalid_argument("--frames " + to_string() +
                                ": selects no frames or frames "
                                "outside the file, which has " +
                                std::to_string(frame_count) + " frames (0.." +
                                std::to_string(count - 1) + ")");
  }
  std::vector<std::size_t> selected;
  for (long k = first; k < last; k += step) selected.push_back(static_cast<std::size_t>(k));
  return selected;
}

std::string FrameRange::to_string() const {
  return (has_start ? std::to_string(start) : std::string{}) + ":" +
         (has_stop ? std::to_string(stop) : std::string{}) + ":" + std::to_string(step);
}

}  // namespace gran::analysis
