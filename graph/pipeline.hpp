// A pipeline as written: the YAML after `${var}` substitution, includes, robot profile
// and `--set` overrides, with the location of every value. Nothing here is checked
// against node specs yet; graph/validator.hpp does that.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graph/diagnostics.hpp"

namespace lintel::graph {

struct ParamDecl {
  std::string name;
  YAML::Node value;
  Loc loc;      // the value
  Loc key_loc;  // the name (same as loc for command-line overrides)
};

struct InputDecl {
  std::string port;  // input port of the consuming node
  std::string node;  // producing node id
  std::string output;
  Loc loc;
};

struct NodeDecl {
  std::string id;
  std::string type;
  Loc loc;       // the node's entry
  Loc type_loc;  // its `type:` value
  std::vector<ParamDecl> params;
  std::vector<InputDecl> inputs;
  bool is_source = false;
};

enum class OnError { Skip, Abort };

struct PipelineDoc {
  std::string file;
  std::string name;
  std::string doc;
  std::int64_t max_in_flight = 8;
  OnError on_error = OnError::Skip;
  double node_timeout_s = 0;    // watchdog: longest one node may take on one frame; 0 = no limit
  std::vector<NodeDecl> nodes;  // the source first
  // Every file pulled in with `include:`, in the order first read (each once): with `file` and
  // the robot profile, all the text the pipeline came from (lintel batch fingerprints them).
  std::vector<std::string> included_files;
  // The robot profile's `ros:` section: parameters of the ros.* source that replaces the
  // source when the input is a ROS bag or a live topic (topics, base_frame, ...; docs/ros.md).
  // Not applied otherwise.
  std::vector<ParamDecl> ros_source_params;
};

// One `--set node.param=value`, or a value the application supplies (--input, --output).
struct Override {
  std::string node;  // node id; empty means the source, whatever its id
  std::string param;
  YAML::Node value;
  Loc loc;
};

struct LoadOptions {
  std::map<std::string, std::string> vars;  // --var name=value (highest priority)
  // Variables the application defines before the pipeline's own `vars:` are read, so their
  // defaults may use them: the CLI sets `input` to the --input path, "." without one (e.g.
  // `labels: ${input}/labels` finds a dataset's labels/ wherever it is run from).
  std::map<std::string, std::string> builtin_vars;
  std::vector<Override> overrides;  // applied after the robot profile
  std::string robot_profile;        // path of pipelines/robots/NAME.yaml, or empty
  // `outputs:` becomes a node of this type with id `outputs_node_id`, its inputs the
  // listed fields (the application decides the sink, e.g. io.jsonl_sink).
  std::string outputs_sink_type;
  std::string outputs_node_id = "results";
  std::vector<ParamDecl> outputs_params;  // parameters of that node (e.g. path from --output)
};

// "voxel.leaf_m=0.02" -> Override; the value is parsed as YAML (so lists work).
std::optional<Override> parse_set(const std::string& text, Diagnostics& diagnostics);

// Loads, substitutes, includes and overrides. Problems go to `diagnostics`; the returned
// document is meaningful only when no errors were added.
PipelineDoc load_pipeline(const std::string& path, const LoadOptions& options,
                          Diagnostics& diagnostics);

// The pipeline named by a robot profile (its `pipeline:` key, resolved relative to the
// profile), or empty when the profile does not name one.
std::string profile_pipeline(const std::string& profile_path, Diagnostics& diagnostics);

}  // namespace lintel::graph
