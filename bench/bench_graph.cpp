// Framework overhead: a 10-node chain and a fan-out/join graph of trivial probe nodes,
// against calling the same node functions directly in a loop.
//
//   ./build/bench_graph --benchmark_counters_tabular=true
//
// Counter `us_per_node_frame` = wall time / (frames x nodes run per frame, source and
// sink included). Figures and the command that produced them: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "graph/executor.hpp"
#include "graph/registry.hpp"

namespace {

using namespace lintel;

const graph::Registry& registry() {
  static const graph::Registry r = [] {
    graph::Registry reg;
    graph::register_probe(reg);
    return reg;
  }();
  return r;
}

graph::Plan plan_from(const std::string& yaml) {
  const auto file = std::filesystem::temp_directory_path() / "lintel-bench-pipeline.yaml";
  std::ofstream(file) << yaml;
  graph::Diagnostics diagnostics;
  const auto doc = graph::load_pipeline(file.string(), {}, diagnostics);
  auto plan = graph::validate(doc, registry(), diagnostics);
  if (!plan) throw std::runtime_error(diagnostics.format());
  return *plan;
}

constexpr int kFrames = 20000;

// Plain numbers (benchmark's inverted-rate counters print with a misleading "s").
void set_per_frame_counters(benchmark::State& state, double seconds, double nodes) {
  const double frames = static_cast<double>(kFrames) * static_cast<double>(state.iterations());
  state.counters["nodes"] = nodes;
  state.counters["us_per_frame"] = seconds * 1e6 / frames;
  state.counters["us_per_node_frame"] = seconds * 1e6 / (frames * nodes);
}

std::string chain_yaml(int length) {
  std::string yaml = "max_in_flight: 16\nsource: {type: probe.counter, params: {count: " +
                     std::to_string(kFrames) + "}}\nnodes:\n";
  std::string previous = "source";
  for (int i = 0; i < length; ++i) {
    const std::string id = "add" + std::to_string(i);
    yaml += "  - {id: " + id +
            ", type: probe.add, params: {constant: 1}, inputs: {value: " + previous + ".value}}\n";
    previous = id;
  }
  return yaml;  // the last node is the terminal; no sink needed
}

// source -> 4 branches -> pairwise joins -> final join: 1 + 4 + 2 + 1 = 8 nodes
std::string fan_yaml() {
  return "max_in_flight: 16\nsource: {type: probe.counter, params: {count: " +
         std::to_string(kFrames) + R"(}}
nodes:
  - {id: b0, type: probe.add, params: {constant: 1}, inputs: {value: source.value}}
  - {id: b1, type: probe.add, params: {constant: 2}, inputs: {value: source.value}}
  - {id: b2, type: probe.add, params: {constant: 3}, inputs: {value: source.value}}
  - {id: b3, type: probe.add, params: {constant: 4}, inputs: {value: source.value}}
  - {id: j01, type: probe.add, inputs: {value: b0.value, b: b1.value}}
  - {id: j23, type: probe.add, inputs: {value: b2.value, b: b3.value}}
  - {id: all, type: probe.add, inputs: {value: j01.value, b: j23.value}}
)";
}

void run_graph(benchmark::State& state, const graph::Plan& plan) {
  graph::RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  double seconds = 0;
  for (auto _ : state) {
    const auto begin = std::chrono::steady_clock::now();
    graph::Executor executor(plan, options);
    const auto report = executor.run();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    if (!report.ok() || report.frames != kFrames) state.SkipWithError("run failed");
  }
  set_per_frame_counters(state, seconds, static_cast<double>(plan.nodes.size()));
}

void BM_Chain10_Graph(benchmark::State& state) {
  run_graph(state, plan_from(chain_yaml(10)));
}
void BM_FanOutJoin_Graph(benchmark::State& state) {
  run_graph(state, plan_from(fan_yaml()));
}

// The same node objects and process() calls, in a plain loop: what the work costs
// without the framework (it still pays one shared_ptr allocation per node output).
void BM_Chain10_Direct(benchmark::State& state) {
  const graph::Plan plan = plan_from(chain_yaml(10));
  std::vector<std::unique_ptr<graph::Node>> nodes;
  for (std::size_t i = 1; i < plan.nodes.size(); ++i)
    nodes.push_back(plan.nodes[i].spec->make_node(plan.nodes[i].params));
  const graph::NodeSpec& spec = *plan.nodes[1].spec;
  double seconds = 0;
  for (auto _ : state) {
    const auto begin = std::chrono::steady_clock::now();
    for (int f = 0; f < kFrames; ++f) {
      graph::FrameInfo frame;
      frame.seq = static_cast<std::uint64_t>(f);
      graph::Packet value{std::make_shared<const graph::Int64Value>(graph::Int64Value{f}),
                          &graph::port_type<graph::Int64Value>()};
      for (auto& node : nodes) {
        const graph::Packet* inputs[2] = {&value, nullptr};
        graph::Packet out;
        graph::ProcessContext ctx(spec, frame, inputs, &out, nullptr);
        node->process(ctx);
        value = std::move(out);
      }
      benchmark::DoNotOptimize(value);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  }
  set_per_frame_counters(state, seconds, static_cast<double>(plan.nodes.size()));
}

BENCHMARK(BM_Chain10_Direct)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Chain10_Graph)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FanOutJoin_Graph)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
