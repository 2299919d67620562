// The Node API: a node type declares its spec once (ports, params, concurrency) and
// implements `process`. Sources implement `next` instead.
//
//   class AddOne final : public graph::Node {
//    public:
//     static constexpr graph::Input<Int64Value> kIn{"value", "number to increment"};
//     static constexpr graph::Output<Int64Value> kOut{"value", "value + 1"};
//     static graph::NodeSpec spec();           // declares kIn, kOut and params
//     void process(graph::ProcessContext& ctx) const override;
//   };
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "graph/params.hpp"
#include "graph/types.hpp"

namespace lintel::graph {

template <class T>
struct Input {
  std::string_view name;
  std::string_view doc;
};

template <class T>
struct Output {
  std::string_view name;
  std::string_view doc;
};

// Stateless nodes may run on many frames at once (process must be thread-safe);
// serial nodes see one frame at a time, in frame order.
enum class Concurrency { Stateless, Serial };

struct PortSpec {
  std::string name;
  const PortType* type = nullptr;
  std::string doc;
  bool optional = false;  // inputs only: may be left unconnected
  std::string same_as;    // outputs only: concrete type copied from this input port
  // outputs only: concrete type chosen by a parameter value (e.g. point_type: xyzi)
  std::function<const PortType*(const Params&)> type_from_params;
};

class Node;
class Source;

struct NodeSpec {
  std::string type;  // dotted: family.name
  std::string doc;   // one line
  std::string example;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  Concurrency concurrency = Concurrency::Stateless;
  bool sees_failed_frames = false;  // sinks: process() is also called for failed frames
  std::function<std::unique_ptr<Node>(const Params&)> make_node;
  std::function<std::unique_ptr<Source>(const Params&)> make_source;

  bool is_source() const { return static_cast<bool>(make_source); }
  const PortSpec* find_input(std::string_view name) const;
  const PortSpec* find_output(std::string_view name) const;
  const ParamSpec* find_param(std::string_view name) const;
};

// Fluent construction of a NodeSpec; `make<T>()` / `make_source<T>()` set the factory.
class SpecBuilder {
 public:
  SpecBuilder(std::string type, std::string doc);

  template <class T>
  SpecBuilder& input(const Input<T>& port, bool optional = false) {
    spec_.inputs.push_back(
        {std::string(port.name), &port_type<T>(), std::string(port.doc), optional, {}, {}});
    return *this;
  }
  template <class T>
  SpecBuilder& output(const Output<T>& port, std::string same_as = {}) {
    spec_.outputs.push_back({std::string(port.name),
                             &port_type<T>(),
                             std::string(port.doc),
                             false,
                             std::move(same_as),
                             {}});
    return *this;
  }
  template <class T>
  SpecBuilder& output(const Output<T>& port,
                      std::function<const PortType*(const Params&)> type_from_params) {
    spec_.outputs.push_back({std::string(port.name),
                             &port_type<T>(),
                             std::string(port.doc),
                             false,
                             {},
                             std::move(type_from_params)});
    return *this;
  }

  SpecBuilder& param_bool(std::string name, bool def, std::string doc);
  SpecBuilder& param_int(std::string name, std::optional<std::int64_t> def, std::string unit,
                         std::optional<double> min, std::optional<double> max, std::string doc);
  SpecBuilder& param_double(std::string name, std::optional<double> def, std::string unit,
                            std::optional<double> min, std::optional<double> max, std::string doc);
  SpecBuilder& param_string(std::string name, std::optional<std::string> def, std::string doc);
  SpecBuilder& param_enum(std::string name, std::string def, std::vector<std::string> choices,
                          std::string doc);
  SpecBuilder& param_list(std::string name, std::optional<std::vector<double>> def,
                          std::size_t size, std::string unit, std::string doc,
                          std::optional<double> min = {}, std::optional<double> max = {});

  SpecBuilder& serial() {
    spec_.concurrency = Concurrency::Serial;
    return *this;
  }
  SpecBuilder& sees_failed_frames() {
    spec_.sees_failed_frames = true;
    return *this;
  }
  SpecBuilder& example(std::string yaml) {
    spec_.example = std::move(yaml);
    return *this;
  }

  template <class T>
  NodeSpec make() {
    spec_.make_node = [](const Params& p) -> std::unique_ptr<Node> {
      return std::make_unique<T>(p);
    };
    return std::move(spec_);
  }
  template <class T>
  NodeSpec make_source() {
    spec_.make_source = [](const Params& p) -> std::unique_ptr<Source> {
      return std::make_unique<T>(p);
    };
    return std::move(spec_);
  }

 private:
  NodeSpec spec_;
};

// Thrown by nodes for bad data or configuration; the executor adds node id and frame.
class NodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a node sees while processing one frame.
class ProcessContext {
 public:
  ProcessContext(const NodeSpec& spec, const FrameInfo& frame, const Packet* const* inputs,
                 Packet* outputs, const std::string* failure)
      : spec_(spec), frame_(frame), inputs_(inputs), outputs_(outputs), failure_(failure) {}

  const FrameInfo& frame() const { return frame_; }

  // The message of the failure that reached this frame; only sinks that declared
  // sees_failed_frames() are ever called with one. nullptr for a healthy frame.
  const std::string* failure() const { return failure_; }

  // Input value; nullptr only for an unconnected optional input or on a failed frame.
  template <class T>
  std::shared_ptr<const T> get(const Input<T>& port) const {
    const Packet* packet = inputs_[input_index(port.name)];
    if (packet == nullptr || !packet->data) return nullptr;
    if (!port_type<T>().accepts(*packet->type)) {
      throw NodeError("input '" + std::string(port.name) + "' holds " +
                      std::string(packet->type->name) + ", not " +
                      std::string(port_type<T>().name));
    }
    return std::static_pointer_cast<const T>(packet->data);
  }
  // Raw packet (for nodes that accept a family of types and dispatch on the tag).
  const Packet* packet(std::string_view input_name) const {
    return inputs_[input_index(input_name)];
  }

  template <class T>
  void set(const Output<T>& port, std::shared_ptr<const T> value) {
    set_packet(port.name, Packet{std::move(value), &port_type<T>()});
  }
  template <class T>
  void emplace(const Output<T>& port, T&& value) {
    set(port, std::shared_ptr<const T>(std::make_shared<T>(std::move(value))));
  }
  void set_packet(std::string_view output_name, Packet packet);

 private:
  std::size_t input_index(std::string_view name) const;
  const NodeSpec& spec_;
  const FrameInfo& frame_;
  const Packet* const* inputs_;
  Packet* outputs_;
  const std::string* failure_;
};

class Node {
 public:
  virtual ~Node() = default;
  virtual void process(ProcessContext& ctx) = 0;
  // Called once after the graph has drained; `complete` is false when the run aborted.
  // Sinks commit their output here (e.g. rename the temporary file).
  virtual void finish(bool complete) { (void)complete; }
};

// What a source fills in for each frame.
class SourceContext {
 public:
  SourceContext(const NodeSpec& spec, FrameInfo& frame, Packet* outputs)
      : spec_(spec), frame_(frame), outputs_(outputs) {}
  FrameInfo& frame() { return frame_; }
  template <class T>
  void set(const Output<T>& port, std::shared_ptr<const T> value) {
    set_packet(port.name, Packet{std::move(value), &port_type<T>()});
  }
  void set_packet(std::string_view output_name, Packet packet);

 private:
  const NodeSpec& spec_;
  FrameInfo& frame_;
  Packet* outputs_;
};

class Source {
 public:
  virtual ~Source() = default;
  // Number of frames, when known up front (progress and ETA).
  virtual std::optional<std::size_t> size() const { return std::nullopt; }
  // Fills the next frame; returns false at the end. Called from one thread, in order.
  // Throwing marks this frame failed (e.g. a corrupt file) and the source moves on.
  virtual bool next(SourceContext& ctx) = 0;
};

}  // namespace lintel::graph
