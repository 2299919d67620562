#include "ros/register.hpp"

#include <algorithm>
#include <map>

namespace lintel::ros1 {

graph::NodeSpec cloud_source_spec();
graph::NodeSpec rgbd_source_spec();
graph::NodeSpec image_source_spec();
graph::NodeSpec stereo_source_spec();
graph::NodeSpec publisher_spec();
graph::NodeSpec rosbag_sink_spec();

void register_ros(graph::Registry& registry) {
  registry.add(cloud_source_spec());
  registry.add(rgbd_source_spec());
  registry.add(image_source_spec());
  registry.add(stereo_source_spec());
  registry.add(publisher_spec());
  registry.add(rosbag_sink_spec());
}

std::optional<std::string> ros_source_for(const std::string& io_source_type) {
  static const std::map<std::string, std::string> kCounterpart = {
      {"io.dataset_source", "ros.cloud_source"},
      {"io.pcd_source", "ros.cloud_source"},
      {"io.rgbd_source", "ros.rgbd_source"},
      {"io.image_source", "ros.image_source"},
      {"io.stereo_source", "ros.stereo_source"}};
  const auto it = kCounterpart.find(io_source_type);
  if (it == kCounterpart.end()) return std::nullopt;
  return it->second;
}

bool use_ros_source(graph::PipelineDoc& doc, const graph::Registry& registry, bool live,
                    graph::Diagnostics& diagnostics) {
  const auto source = std::find_if(doc.nodes.begin(), doc.nodes.end(),
                                   [](const graph::NodeDecl& n) { return n.is_source; });
  if (source == doc.nodes.end()) return true;  // the validator reports a missing source
  const std::optional<std::string> type = ros_source_for(source->type);
  if (!type) {
    diagnostics.error(source->type_loc, "source '" + source->id + "' (" + source->type +
                                            ") has no ROS counterpart, so it cannot read a bag "
                                            "or a live topic (docs/ros.md lists the sources)");
    return false;
  }
  const graph::NodeSpec* spec = registry.find(*type);
  if (spec == nullptr) return true;  // the validator reports the unknown type
  std::vector<graph::ParamDecl> kept;
  for (graph::ParamDecl& param : source->params) {
    const bool known = std::any_of(spec->params.begin(), spec->params.end(),
                                   [&](const graph::ParamSpec& p) { return p.name == param.name; });
    if (known) {
      kept.push_back(std::move(param));
    } else {
      diagnostics.warning(param.key_loc, "parameter '" + param.name + "' of " + source->type +
                                             " does not apply to " + *type + ": ignored");
    }
  }
  source->params = std::move(kept);
  for (const graph::ParamDecl& param : doc.ros_source_params) {  // the profile's, unless --set
    const bool given = std::any_of(source->params.begin(), source->params.end(),
                                   [&](const graph::ParamDecl& p) { return p.name == param.name; });
    if (!given) source->params.push_back(param);
  }
  if (live) {
    const graph::Loc loc{"lintel ros", 0, 0};
    source->params.erase(std::remove_if(source->params.begin(), source->params.end(),
                                        [](const graph::ParamDecl& p) { return p.name == "live"; }),
                         source->params.end());
    source->params.push_back({"live", YAML::Node(true), loc, loc});
  }
  source->type = *type;
  return true;
}

}  // namespace lintel::ros1
