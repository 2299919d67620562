// Pipeline YAML loader: vars, includes, robot profiles and overrides (docs/architecture.md).
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>

#include "graph/pipeline.hpp"

namespace lintel::graph {
namespace {

namespace fs = std::filesystem;
using VarScope = std::map<std::string, YAML::Node>;

Loc loc_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return Loc{file, 0, 0};
  return Loc{file, mark.line + 1, mark.column + 1};
}

bool valid_id(const std::string& id) {
  static const std::regex pattern("[A-Za-z_][A-Za-z0-9_]*");
  return std::regex_match(id, pattern);
}

// Loads a YAML file, reporting unreadable files and syntax errors with their position.
std::optional<YAML::Node> read_yaml(const std::string& path, const Loc& from,
                                    Diagnostics& diagnostics) {
  if (!fs::exists(path)) {
    diagnostics.error(from, "file not found: " + path);
    return std::nullopt;
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    diagnostics.error(Loc{path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    diagnostics.error(from, "cannot read " + path + ": " + e.what());
  }
  return std::nullopt;
}

// Every mapping key must be known; unknown keys are errors, never ignored.
// Returns false when `node` is not a mapping.
bool check_keys(const YAML::Node& node, const std::vector<std::string>& allowed,
                const std::string& file, const std::string& what, Diagnostics& diagnostics) {
  if (!node.IsMap()) {
    diagnostics.error(loc_of(node, file), what + " must be a mapping");
    return false;
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const Loc loc = loc_of(it->first, file);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      diagnostics.error(loc, "unknown key '" + key + "' in " + what + did_you_mean(key, allowed));
    if (!seen.insert(key).second) diagnostics.error(loc, "duplicate key '" + key + "' in " + what);
  }
  return true;
}

class Loader {
 public:
  Loader(const LoadOptions& options, Diagnostics& diagnostics)
      : options_(options), diagnostics_(diagnostics) {}

  PipelineDoc load(const std::string& path) {
    doc_.file = path;
    std::vector<Override> profile_overrides;
    VarScope profile_vars;
    std::optional<YAML::Node> sensors;
    std::optional<YAML::Node> sensor_choice;
    std::string profile_file;
    if (!options_.robot_profile.empty()) {
      profile_file = options_.robot_profile;
      if (auto profile = read_yaml(profile_file, Loc{"--robot", 0, 0}, diagnostics_)) {
        read_profile(*profile, profile_file, profile_vars, profile_overrides, sensors);
        if (const YAML::Node chosen = (*profile)["sensor"]) sensor_choice = chosen;
      }
    }
    const auto loaded = read_yaml(path, Loc{path, 0, 0}, diagnostics_);
    if (!loaded) return doc_;
    const YAML::Node& root = *loaded;
    if (!check_keys(root,
                    {"version", "name", "doc", "vars", "max_in_flight", "on_error",
                     "node_timeout_s", "source", "nodes", "outputs"},
                    path, "pipeline", diagnostics_))
      return doc_;
    read_header(root, path);

    VarScope builtins;
    // ${pipeline_dir}: the folder of this pipeline file, so a pipeline can name files shipped
    // beside it (models/) whatever the working folder.
    builtins["pipeline_dir"] = YAML::Node(std::filesystem::absolute(std::filesystem::path(path))
                                              .parent_path()
                                              .lexically_normal()
                                              .string());
    for (const auto& [name, text] : options_.builtin_vars) builtins[name] = YAML::Node(text);
    VarScope vars = read_vars(root["vars"], path, builtins);
    for (auto& [name, value] : profile_vars) vars[name] = value;
    for (const auto& [name, text] : options_.vars) vars[name] = YAML::Load(text);

    if (const YAML::Node source = root["source"]) {
      read_node(source, path, vars, /*is_source=*/true);
    } else {
      diagnostics_.error(Loc{path, 1, 1}, "pipeline has no 'source:'");
    }
    if (const YAML::Node nodes = root["nodes"]) {
      std::vector<std::string> include_stack{fs::weakly_canonical(path).string()};
      read_node_list(nodes, path, vars, include_stack);
    }
    if (const YAML::Node outputs = root["outputs"]) read_outputs(outputs, path, vars);

    if (sensors) apply_sensors(*sensors, sensor_choice, profile_file);
    for (const auto& o : profile_overrides) apply(o);
    for (const auto& o : options_.overrides) apply(o);
    return doc_;
  }

 private:
  void read_header(const YAML::Node& root, const std::string& file) {
    if (const auto version = root["version"]) {
      if (!version.IsScalar() || version.Scalar() != "1")
        diagnostics_.error(loc_of(version, file), "unsupported pipeline version '" +
                                                      version.Scalar() + "' (this build reads 1)");
    }
    if (const auto name = root["name"]) doc_.name = name.Scalar();
    if (const auto doc = root["doc"]) doc_.doc = doc.Scalar();
    if (const auto limit = root["max_in_flight"]) {
      try {
        doc_.max_in_flight = limit.as<std::int64_t>();
        if (doc_.max_in_flight < 1) throw YAML::Exception(limit.Mark(), "");
      } catch (const YAML::Exception&) {
        diagnostics_.error(loc_of(limit, file),
                           "max_in_flight must be an integer >= 1, got '" + limit.Scalar() + "'");
      }
    }
    if (const auto timeout = root["node_timeout_s"]) {
      bool good = false;
      try {
        const double seconds = timeout.as<double>();
        good = std::isfinite(seconds) && seconds >= 0;
        if (good) doc_.node_timeout_s = seconds;
      } catch (const YAML::Exception&) {
      }
      if (!good)
        diagnostics_.error(loc_of(timeout, file),
                           "node_timeout_s must be a number of seconds >= 0 (0: no limit), got '" +
                               timeout.Scalar() + "'");
    }
    if (const auto policy = root["on_error"]) {
      const std::string value = policy.Scalar();
      if (value == "skip") {
        doc_.on_error = OnError::Skip;
      } else if (value == "abort") {
        doc_.on_error = OnError::Abort;
      } else {
        diagnostics_.error(loc_of(policy, file),
                           "on_error must be 'skip' or 'abort', got '" + value + "'");
      }
    }
  }

  VarScope read_vars(const YAML::Node& node, const std::string& file, VarScope scope) {
    if (!node) return scope;
    if (!node.IsMap()) {
      diagnostics_.error(loc_of(node, file), "vars must be a mapping of name: value");
      return scope;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!valid_id(name))
        diagnostics_.error(loc_of(it->first, file), "invalid variable name '" + name + "'");
      scope[name] = substitute(it->second, file, scope);
    }
    return scope;
  }

  // Replaces ${name} in scalars. A scalar that is exactly ${name} takes the variable's
  // YAML value (so numbers and lists keep their type); otherwise text is spliced in.
  YAML::Node substitute(const YAML::Node& node, const std::string& file, const VarScope& vars) {
    if (node.IsScalar()) {
      const std::string& text = node.Scalar();
      if (text.find("${") == std::string::npos) return node;
      static const std::regex reference(R"(\$\{([A-Za-z_][A-Za-z0-9_]*)\})");
      std::smatch match;
      if (std::regex_match(text, match, reference)) {
        auto it = vars.find(match[1]);
        if (it != vars.end()) return YAML::Clone(it->second);
        unknown_var(match[1], node, file, vars);
        return node;
      }
      std::string out;
      auto begin = text.cbegin();
      while (std::regex_search(begin, text.cend(), match, reference)) {
        out.append(begin, match[0].first);
        auto it = vars.find(match[1]);
        if (it == vars.end()) {
          unknown_var(match[1], node, file, vars);
        } else if (!it->second.IsScalar()) {
          diagnostics_.error(loc_of(node, file), "variable '" + match[1].str() +
                                                     "' is not a scalar and cannot be spliced "
                                                     "into text");
        } else {
          out += it->second.Scalar();
        }
        begin = match[0].second;
      }
      out.append(begin, text.cend());
      return YAML::Node(out);
    }
    if (node.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& item : node) out.push_back(substitute(item, file, vars));
      return out;
    }
    if (node.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (auto it = node.begin(); it != node.end(); ++it)
        out[it->first.Scalar()] = substitute(it->second, file, vars);
      return out;
    }
    return node;
  }

  void unknown_var(const std::string& name, const YAML::Node& node, const std::string& file,
                   const VarScope& vars) {
    std::vector<std::string> names;
    for (const auto& [known, value] : vars) names.push_back(known);
    diagnostics_.error(loc_of(node, file),
                       "unknown variable '${" + name + "}'" + did_you_mean(name, names));
  }

  void read_node_list(const YAML::Node& list, const std::string& file, const VarScope& vars,
                      std::vector<std::string>& include_stack) {
    if (!list.IsSequence()) {
      diagnostics_.error(loc_of(list, file), "nodes must be a list");
      return;
    }
    for (const auto& item : list) {
      if (item.IsMap() && item["include"]) {
        read_include(item, file, vars, include_stack);
      } else {
        read_node(item, file, vars, /*is_source=*/false);
      }
    }
  }

  void read_include(const YAML::Node& item, const std::string& file, const VarScope& vars,
                    std::vector<std::string>& include_stack) {
    if (!check_keys(item, {"include", "vars"}, file, "include", diagnostics_)) return;
    const YAML::Node target = substitute(item["include"], file, vars);
    const fs::path path = fs::path(file).parent_path() / target.Scalar();
    const Loc loc = loc_of(item["include"], file);
    const std::string canonical = fs::weakly_canonical(path).string();
    if (std::find(include_stack.begin(), include_stack.end(), canonical) != include_stack.end()) {
      diagnostics_.error(loc, "include cycle: " + path.string() + " includes itself");
      return;
    }
    const auto loaded = read_yaml(path.string(), loc, diagnostics_);
    if (!loaded) return;
    const YAML::Node& sub = *loaded;
    if (!check_keys(sub, {"version", "doc", "vars", "nodes"}, path.string(), "included pipeline",
                    diagnostics_))
      return;
    // Scope: the includer's variables, then the include site's, then the file's defaults
    // for anything still unset.
    VarScope scope = read_vars(item["vars"], file, vars);
    VarScope defaults = read_vars(sub["vars"], path.string(), {});
    for (auto& [name, value] : defaults) scope.emplace(name, value);
    if (std::find(doc_.included_files.begin(), doc_.included_files.end(), path.string()) ==
        doc_.included_files.end())
      doc_.included_files.push_back(path.string());
    include_stack.push_back(canonical);
    if (const YAML::Node nodes = sub["nodes"]) {
      read_node_list(nodes, path.string(), scope, include_stack);
    }
    include_stack.pop_back();
  }

  void read_node(const YAML::Node& node, const std::string& file, const VarScope& vars,
                 bool is_source) {
    const std::string what = is_source ? "source" : "node";
    if (!check_keys(node, {"id", "type", "params", "inputs", "doc"}, file, what, diagnostics_))
      return;
    NodeDecl decl;
    decl.is_source = is_source;
    decl.loc = loc_of(node, file);
    if (const auto id = node["id"]) {
      decl.id = id.Scalar();
      if (!valid_id(decl.id))
        diagnostics_.error(loc_of(id, file),
                           "invalid node id '" + decl.id + "': use letters, digits and _ only");
    } else if (is_source) {
      decl.id = "source";
    } else {
      diagnostics_.error(decl.loc, "node has no 'id:'");
    }
    if (const auto type = node["type"]) {
      decl.type_loc = loc_of(type, file);
      if (type.IsScalar() && !type.Scalar().empty())
        decl.type = type.Scalar();
      else
        diagnostics_.error(decl.type_loc,
                           what + " '" + decl.id +
                               "': 'type:' must be a node type name, e.g. cloud.voxel_downsample");
    } else {
      diagnostics_.error(decl.loc, what + " '" + decl.id + "' has no 'type:'");
    }
    if (const auto params = node["params"]) {
      if (params.IsMap()) {
        std::set<std::string> seen;
        for (auto it = params.begin(); it != params.end(); ++it) {
          const std::string name = it->first.Scalar();
          if (!seen.insert(name).second)
            diagnostics_.error(loc_of(it->first, file), "parameter '" + name + "' given twice");
          decl.params.push_back({name, substitute(it->second, file, vars), loc_of(it->second, file),
                                 loc_of(it->first, file)});
        }
      } else if (!params.IsNull()) {
        diagnostics_.error(loc_of(params, file), "params must be a mapping of name: value");
      }
    }
    if (const auto inputs = node["inputs"]) {
      if (is_source) {
        diagnostics_.error(loc_of(inputs, file), "a source has no inputs");
      } else if (inputs.IsMap()) {
        for (auto it = inputs.begin(); it != inputs.end(); ++it)
          read_input(it->first.Scalar(), substitute(it->second, file, vars),
                     loc_of(it->second, file), decl.inputs);
      } else if (!inputs.IsNull()) {
        diagnostics_.error(loc_of(inputs, file), "inputs must be a mapping of port: node.port");
      }
    }
    doc_.nodes.push_back(std::move(decl));
  }

  void read_input(const std::string& port, const YAML::Node& ref, const Loc& loc,
                  std::vector<InputDecl>& inputs) {
    const std::string text = ref.IsScalar() ? ref.Scalar() : "";
    const auto dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
      diagnostics_.error(loc, "input '" + port + "' must name 'node.port', got '" + text + "'");
      return;
    }
    inputs.push_back({port, text.substr(0, dot), text.substr(dot + 1), loc});
  }

  void read_outputs(const YAML::Node& outputs, const std::string& file, const VarScope& vars) {
    if (!outputs.IsMap()) {
      diagnostics_.error(loc_of(outputs, file), "outputs must be a mapping of field: node.port");
      return;
    }
    if (options_.outputs_sink_type.empty()) return;
    NodeDecl sink;
    sink.id = options_.outputs_node_id;
    sink.type = options_.outputs_sink_type;
    sink.loc = sink.type_loc = loc_of(outputs, file);
    for (auto it = outputs.begin(); it != outputs.end(); ++it)
      read_input(it->first.Scalar(), substitute(it->second, file, vars), loc_of(it->second, file),
                 sink.inputs);
    sink.params = options_.outputs_params;
    doc_.nodes.push_back(std::move(sink));
  }

  void read_profile(const YAML::Node& profile, const std::string& file, VarScope& vars,
                    std::vector<Override>& overrides, std::optional<YAML::Node>& sensors) {
    if (!check_keys(profile,
                    {"robot", "doc", "pipeline", "sensor", "sensors", "vars", "set", "ros"}, file,
                    "robot profile", diagnostics_))
      return;
    if (const auto ros = profile["ros"]) {
      if (!ros.IsMap()) {
        diagnostics_.error(loc_of(ros, file), "ros must be a mapping of param: value");
      } else {
        for (auto it = ros.begin(); it != ros.end(); ++it)
          doc_.ros_source_params.push_back(
              {it->first.Scalar(), it->second, loc_of(it->second, file), loc_of(it->first, file)});
      }
    }
    vars = read_vars(profile["vars"], file, {});
    if (const auto set = profile["set"]) {
      if (!set.IsMap()) {
        diagnostics_.error(loc_of(set, file), "set must be a mapping of node.param: value");
      } else {
        for (auto it = set.begin(); it != set.end(); ++it) {
          const std::string key = it->first.Scalar();
          const auto dot = key.find('.');
          if (dot == std::string::npos) {
            diagnostics_.error(loc_of(it->first, file),
                               "set key must be node.param, got '" + key + "'");
            continue;
          }
          overrides.push_back({key.substr(0, dot), key.substr(dot + 1),
                               substitute(it->second, file, vars), loc_of(it->second, file)});
        }
      }
    }
    if (const auto s = profile["sensors"]) {
      if (s.IsMap()) {
        sensors = s;
      } else {
        diagnostics_.error(loc_of(s, file), "sensors must be a mapping of name: pose");
      }
    }
  }

  // The robot profile's sensor pose becomes the source's `sensor_pose` parameter
  // [x, y, z, roll_deg, pitch_deg, yaw_deg]. The entry is the one a source's own `sensor`
  // parameter names (where the source type has one), else the profile's `sensor:` key, else
  // the profile's only sensor.
  void apply_sensors(const YAML::Node& sensors, const std::optional<YAML::Node>& choice,
                     const std::string& file) {
    if (doc_.nodes.empty() || !doc_.nodes.front().is_source) return;
    NodeDecl& source = doc_.nodes.front();
    std::vector<std::string> names;
    for (auto it = sensors.begin(); it != sensors.end(); ++it) names.push_back(it->first.Scalar());
    std::string wanted;
    for (const auto& p : source.params)  // io.pcd_source's and io.stereo_source's `sensor`
      if (p.name == "sensor" && p.value.IsScalar()) wanted = p.value.Scalar();
    if (wanted.empty() && choice) {
      if (!choice->IsScalar() || choice->Scalar().empty()) {
        diagnostics_.error(loc_of(*choice, file), "sensor must name one of the profile's sensors");
        return;
      }
      wanted = choice->Scalar();
    }
    if (wanted.empty() && names.size() == 1) wanted = names.front();
    if (wanted.empty()) {
      std::string listed;
      for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
      diagnostics_.error(loc_of(sensors, file),
                         "the robot profile lists several sensors (" + listed +
                             "); add 'sensor: NAME' to the profile to name the one the source '" +
                             source.id + "' reads");
      return;
    }
    const YAML::Node pose = sensors[wanted];
    if (!pose) {
      diagnostics_.error(choice ? loc_of(*choice, file) : source.loc,
                         "robot profile " + file + " has no sensor '" + wanted + "'" +
                             did_you_mean(wanted, names));
      return;
    }
    if (!check_keys(pose, {"xyz", "rpy_deg", "doc"}, file, "sensor pose", diagnostics_)) return;
    YAML::Node list(YAML::NodeType::Sequence);
    for (const char* key : {"xyz", "rpy_deg"}) {
      const YAML::Node part = pose[key];
      if (!part || !part.IsSequence() || part.size() != 3) {
        diagnostics_.error(loc_of(pose, file),
                           std::string("sensor '") + wanted + "' needs " + key + ": [a, b, c]");
        return;
      }
      for (const auto& v : part) list.push_back(v);
    }
    apply(Override{source.id, "sensor_pose", list, loc_of(pose, file)});
  }

  void apply(const Override& o) {
    for (auto& node : doc_.nodes) {
      if (o.node.empty() ? !node.is_source : node.id != o.node) continue;
      for (auto& p : node.params) {
        if (p.name == o.param) {
          p.value = o.value;
          p.loc = p.key_loc = o.loc;
          return;
        }
      }
      node.params.push_back({o.param, o.value, o.loc, o.loc});
      return;
    }
    std::vector<std::string> ids;
    for (const auto& node : doc_.nodes) ids.push_back(node.id);
    diagnostics_.error(
        o.loc, "no node '" + o.node + "' to set '" + o.param + "' on" + did_you_mean(o.node, ids));
  }

  const LoadOptions& options_;
  Diagnostics& diagnostics_;
  PipelineDoc doc_;
};

}  // namespace

std::optional<Override> parse_set(const std::string& text, Diagnostics& diagnostics) {
  const Loc loc{"--set " + text, 0, 0};
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
      dot + 1 == eq) {
    diagnostics.error(loc, "expected --set node.param=value");
    return std::nullopt;
  }
  try {
    return Override{text.substr(0, dot), text.substr(dot + 1, eq - dot - 1),
                    YAML::Load(text.substr(eq + 1)), loc};
  } catch (const YAML::Exception& e) {
    diagnostics.error(loc, std::string("value is not valid YAML: ") + e.what());
    return std::nullopt;
  }
}

PipelineDoc load_pipeline(const std::string& path, const LoadOptions& options,
                          Diagnostics& diagnostics) {
  return Loader(options, diagnostics).load(path);
}

std::string profile_pipeline(const std::string& profile_path, Diagnostics& diagnostics) {
  const auto profile = read_yaml(profile_path, Loc{"--robot", 0, 0}, diagnostics);
  if (!profile || !profile->IsMap()) return {};
  const YAML::Node pipeline = (*profile)["pipeline"];
  if (!pipeline) return {};
  return (fs::path(profile_path).parent_path() / pipeline.Scalar()).lexically_normal().string();
}

}  // namespace lintel::graph
