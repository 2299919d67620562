// ResultsBagWriter (ros/results_bag.hpp): C++17, the side that includes rosbag.
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <sstream>
#include <system_error>

#include "ros/frames.hpp"
#include "ros/markers.hpp"
#include "ros/results_bag.hpp"
#include "ros/results_msg.hpp"

namespace lintel::ros1 {
namespace {

namespace fs = std::filesystem;

rosbag::compression::CompressionType compression_of(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "lz4") return rosbag::compression::LZ4;
  if (name == "bz2") return rosbag::compression::BZ2;
  std::ostringstream message;
  message << "unknown bag compression '" << name << "' (none, lz4 or bz2)";
  throw RosError(message.str());
}

// rosbag refuses a record time before ros::TIME_MIN (1 ns): a frame at t = 0 is recorded at
// 1 ns (its messages' header stamps stay 0).
ros::Time record_time(const ros::Time& stamp) {
  return stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp;
}

}  // namespace

struct ResultsBagWriter::Impl {
  ResultsBagOptions options;
  rosbag::Bag bag;
  bool open = false;
  std::size_t copied = 0;
  PublishCounts counts;
};

ResultsBagWriter::ResultsBagWriter(const ResultsBagOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  if (options.path.empty()) throw RosError("no output bag: pass the sink's `path`");
  const fs::path partial = partial_path();
  std::error_code ec;
  if (options.path.has_parent_path()) fs::create_directories(options.path.parent_path(), ec);
  // A finished-looking bag from an earlier run must not survive this run's abort.
  fs::remove(options.path, ec);
  try {
    impl_->bag.open(partial.string(), rosbag::bagmode::Write);
    impl_->open = true;
    impl_->bag.setCompression(compression_of(options.compression));
  } catch (const rosbag::BagException& e) {
    std::ostringstream message;
    message << "cannot write bag " << partial.string() << ": " << e.what();
    throw RosError(message.str());
  }
  if (options.input_bag.empty()) return;
  try {
    rosbag::Bag input(options.input_bag, rosbag::bagmode::Read);
    rosbag::View view(input);
    for (const rosbag::MessageInstance& message : view) {
      impl_->bag.write(message.getTopic(), message.getTime(), message,
                       message.getConnectionHeader());
      ++impl_->copied;
    }
  } catch (const rosbag::BagException& e) {
    std::ostringstream message;
    message << "cannot copy input bag " << options.input_bag << " into " << partial.string() << ": "
            << e.what();
    throw RosError(message.str());
  }
}

ResultsBagWriter::~ResultsBagWriter() {
  // Not finished (an exception unwound the sink): keep the .partial file, closed.
  if (impl_ && impl_->open) {
    try {
      impl_->bag.close();
    } catch (const rosbag::BagException&) {
      // Nothing more to do: the .partial file says the run did not finish.
    }
  }
}

fs::path ResultsBagWriter::partial_path() const {
  fs::path partial = impl_->options.path;
  partial += ".partial";
  return partial;
}

std::size_t ResultsBagWriter::copied_messages() const {
  return impl_->copied;
}

void ResultsBagWriter::write(const FrameResults& results) {
  const ResultsBagOptions& options = impl_->options;
  const lintel_msgs::Results message = to_results_msg(results, options.frames);
  const visualization_msgs::MarkerArray markers = results_markers(results, options.frames);
  const ros::Time time = record_time(message.header.stamp);
  try {
    if (!options.topics.results.empty()) {
      impl_->bag.write(options.topics.results, time, message);
      ++impl_->counts.results;
      if (!message.error.empty()) ++impl_->counts.failed_frames;
    }
    if (!options.topics.markers.empty()) {
      impl_->bag.write(options.topics.markers, time, markers);
      ++impl_->counts.marker_arrays;
      impl_->counts.markers += markers.markers.size();
    }
  } catch (const rosbag::BagException& e) {
    std::ostringstream text;
    text << "cannot write frame " << results.frame.frame << " to " << partial_path().string()
         << ": " << e.what();
    throw RosError(text.str());
  }
}

const PublishCounts& ResultsBagWriter::counts() const {
  return impl_->counts;
}

void ResultsBagWriter::finish(bool complete) {
  if (!impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const rosbag::BagException& e) {
    std::ostringstream message;
    message << "cannot close bag " << partial_path().string() << ": " << e.what();
    throw RosError(message.str());
  }
  if (!complete) return;
  std::error_code ec;
  fs::rename(partial_path(), impl_->options.path, ec);
  if (ec) {
    std::ostringstream message;
    message << "cannot rename " << partial_path().string() << " to " << impl_->options.path.string()
            << ": " << ec.message();
    throw RosError(message.str());
  }
}

}  // namespace lintel::ros1
