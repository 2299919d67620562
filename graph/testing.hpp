// Single-node test runner: build one node from its spec and YAML params, feed it
// packets, read its outputs. No pipeline or executor is involved.
//
//   graph::NodeHarness voxel(registry, "cloud.voxel_downsample", "{leaf_m: 0.05}");
//   voxel.feed(VoxelDownsample::kCloud, cloud);
//   voxel.run();
//   auto out = voxel.output<CloudXYZ>("cloud");
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/registry.hpp"

namespace lintel::graph {

// The value of an output packet as T; throws std::logic_error naming the port otherwise.
template <class T>
std::shared_ptr<const T> packet_as(const Packet& packet, const std::string& port) {
  if (packet.type != &port_type<T>()) {
    throw std::logic_error("output '" + port + "' holds " +
                           std::string(packet.type ? packet.type->name : "nothing") + ", not " +
                           std::string(port_type<T>().name));
  }
  return std::static_pointer_cast<const T>(packet.data);
}

// Resolves YAML params ("{leaf_m: 0.05}") against a spec; throws ConfigError on a bad one.
Params resolve_params(const NodeSpec& spec, const std::string& params_yaml);

class NodeHarness {
 public:
  NodeHarness(const Registry& registry, const std::string& type,
              const std::string& params_yaml = "{}");

  template <class T>
  NodeHarness& feed(const std::string& port, std::shared_ptr<const T> value) {
    return feed_packet(port, Packet{std::move(value), &port_type<T>()});
  }
  NodeHarness& feed_packet(const std::string& port, Packet packet);

  // Runs process() once on the fed inputs (which stay fed). Throws what the node throws.
  void run(const FrameInfo& frame = {});
  void finish(bool complete = true) { node_->finish(complete); }

  const Packet& output_packet(const std::string& port) const;
  template <class T>
  std::shared_ptr<const T> output(const std::string& port) const {
    return packet_as<T>(output_packet(port), port);
  }

 private:
  const NodeSpec* spec_;
  std::unique_ptr<Node> node_;
  std::vector<Packet> inputs_;
  std::vector<Packet> outputs_;
};

class SourceHarness {
 public:
  SourceHarness(const Registry& registry, const std::string& type,
                const std::string& params_yaml = "{}");
  // Fills the next frame; false at the end. Throws what the source throws.
  bool next();
  const FrameInfo& frame() const { return frame_; }
  std::optional<std::size_t> size() const { return source_->size(); }
  const Packet& output_packet(const std::string& port) const;
  template <class T>
  std::shared_ptr<const T> output(const std::string& port) const {
    return packet_as<T>(output_packet(port), port);
  }

 private:
  const NodeSpec* spec_;
  std::unique_ptr<Source> source_;
  FrameInfo frame_;
  std::vector<Packet> outputs_;
  std::uint64_t seq_ = 0;
};

}  // namespace lintel::graph
