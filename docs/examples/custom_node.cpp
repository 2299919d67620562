// A complete example of extending lintel: declare a node type, register it, and run a
// pipeline that uses it, from C++ only. Built and run by ctest (test `example_custom_node`)
// so it never goes stale.
//
//   ./build/docs/examples/example_custom_node
//
// The node, `example.scale`, multiplies an Int64 value by a factor. Real nodes follow the
// same shape: ports declared once as typed constants, parameters with unit, range and doc
// in one SpecBuilder chain, a constructor that reads validated Params, and process().
#include <filesystem>
#include <fstream>
#include <iostream>

#include "graph/executor.hpp"
#include "graph/probe.hpp"
#include "graph/registry.hpp"

namespace {

using namespace lintel;

class Scale final : public graph::Node {
 public:
  static constexpr graph::Input<graph::Int64Value> kIn{"value", "number to scale"};
  static constexpr graph::Output<graph::Int64Value> kOut{"value", "value x factor"};

  static graph::NodeSpec spec() {
    return graph::SpecBuilder("example.scale", "Multiplies a value by a constant factor.")
        .input(kIn)
        .output(kOut)
        .param_int("factor", 2, "", -1000, 1000, "multiplier")
        .example(
            "- {id: twice, type: example.scale, params: {factor: 2}, inputs: {value: "
            "source.value}}")
        .make<Scale>();
  }

  explicit Scale(const graph::Params& params) : factor_(params.get_int("factor")) {}

  // Stateless: may run on several frames at once, so it only reads members.
  void process(graph::ProcessContext& ctx) override {
    ctx.emplace(kOut, graph::Int64Value{ctx.get(kIn)->value * factor_});
  }

 private:
  std::int64_t factor_;
};

constexpr const char* kPipeline = R"(version: 1
name: scale_example
source: {type: probe.counter, params: {count: 5}}
nodes:
  - {id: triple, type: example.scale, params: {factor: 3}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: example}, inputs: {value: triple.value}}
)";

}  // namespace

int main() {
  graph::Registry registry;
  graph::register_probe(registry);  // a real program calls lintel::register_all
  registry.add(Scale::spec());

  const auto file = std::filesystem::temp_directory_path() / "lintel_example_pipeline.yaml";
  std::ofstream(file) << kPipeline;

  graph::Diagnostics diagnostics;
  const graph::PipelineDoc doc = graph::load_pipeline(file.string(), {}, diagnostics);
  const std::optional<graph::Plan> plan = graph::validate(doc, registry, diagnostics);
  std::cerr << diagnostics.format();
  if (!plan) return 2;

  graph::Executor executor(*plan, {});
  const graph::RunReport report = executor.run();
  const graph::CollectedRun seen = graph::collected("example");
  for (std::size_t i = 0; i < seen.values.size(); ++i)
    std::cout << "frame " << seen.seqs[i] << ": " << seen.values[i] << "\n";
  // 0, 3, 6, 9, 12: anything else is a bug in the framework or in this example.
  for (std::size_t i = 0; i < seen.values.size(); ++i)
    if (seen.values[i] != 3 * static_cast<std::int64_t>(i)) return 1;
  return report.ok() && seen.values.size() == 5 ? 0 : 1;
}
