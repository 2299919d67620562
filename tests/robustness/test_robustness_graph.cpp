// Robustness of the framework itself (docs/robustness.md): the node watchdog, very large and
// cyclic pipelines, pathological YAML. Probe nodes only, in process.
#include <gtest/gtest.h>

#include <string>

#include "graph/probe.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

graph::Plan plan_of(const TempDir& dir, const std::string& yaml) {
  auto loaded = load_text(dir, yaml);
  if (!loaded.plan) throw std::runtime_error(loaded.diagnostics.format());
  return *loaded.plan;
}

// A chain of `n` probe.add nodes behind a counter, ending in a collector.
std::string chain_yaml(int n, int frames) {
  std::string yaml =
      "source: {id: c, type: probe.counter, params: {count: " + std::to_string(frames) +
      "}}\nnodes:\n";
  std::string previous = "c";
  for (int i = 0; i < n; ++i) {
    std::string id = "n";
    id += std::to_string(i);
    yaml += "  - {id: ";
    yaml += id;
    yaml += ", type: probe.add, params: {constant: 1}, inputs: {value: ";
    yaml += previous;
    yaml += ".value}}\n";
    previous = id;
  }
  yaml += "  - {id: sink, type: probe.collect, params: {name: long_chain}, inputs: {value: " +
          previous + ".value}}\n";
  return yaml;
}

TEST(Watchdog, SlowNodeFailsTheRunNamingNodeAndFrame) {
  TempDir dir;
  // Every frame sleeps 0.6 s; the limit is 0.15 s: frame 0 times out, the run stops.
  const auto plan = plan_of(dir, R"(node_timeout_s: 0.15
source: {id: c, type: probe.counter, params: {count: 20}}
nodes:
  - {id: stuck, type: probe.slow, params: {delay_us: 600000}, inputs: {value: c.value}}
  - {id: sink, type: probe.collect, params: {name: watchdog}, inputs: {value: stuck.value}}
)");
  EXPECT_DOUBLE_EQ(plan.node_timeout_s, 0.15);
  const auto report = run_plan(plan);
  EXPECT_TRUE(report.timed_out);
  EXPECT_TRUE(report.aborted);
  EXPECT_FALSE(report.ok());
  ASSERT_FALSE(report.failures.empty());
  const auto& f = report.failures.front();
  EXPECT_EQ(f.node, "stuck");
  EXPECT_EQ(f.message, "exceeded the node timeout of 0.15 s (node_timeout_s)");
  // The frames that were already in flight when the run stopped, not the 20 of the source.
  EXPECT_LT(report.frames, 20u);
  const auto run = graph::collected("watchdog");
  EXPECT_TRUE(run.finished);
  EXPECT_FALSE(run.complete);       // sinks are told the run did not complete: nothing committed
  EXPECT_TRUE(run.values.empty());  // no late result of a timed-out call got through
}

TEST(Watchdog, OptionOverridesThePipelineAndZeroMeansNoLimit) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(node_timeout_s: 0.01
source: {id: c, type: probe.counter, params: {count: 3}}
nodes:
  - {id: slow, type: probe.slow, params: {delay_us: 50000}, inputs: {value: c.value}}
)");
  graph::RunOptions off;
  off.node_timeout_s = 0;
  EXPECT_TRUE(run_plan(plan, off).ok());
  graph::RunOptions tight;
  tight.node_timeout_s = 0.01;
  const auto report = run_plan(plan, tight);
  EXPECT_TRUE(report.timed_out);
}

TEST(Watchdog, FastNodesAreUnaffected) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(node_timeout_s: 5
source: {id: c, type: probe.counter, params: {count: 200}}
nodes:
  - {id: add, type: probe.add, params: {constant: 2}, inputs: {value: c.value}}
  - {id: sink, type: probe.collect, params: {name: fast}, inputs: {value: add.value}}
)");
  const auto report = run_plan(plan);
  EXPECT_TRUE(report.ok());
  EXPECT_FALSE(report.timed_out);
  EXPECT_EQ(graph::collected("fast").values.size(), 200u);
}

TEST(Watchdog, BadTimeoutValuesAreConfigErrorsWithTheirLine) {
  TempDir dir;
  for (const std::string value : {"-1", "abc", ".nan", "[1]"}) {
    const auto loaded = load_text(
        dir, "version: 1\nnode_timeout_s: " + value + "\nsource: {type: probe.counter}\n");
    EXPECT_FALSE(loaded.plan) << value;
    const std::string text = loaded.diagnostics.format();
    EXPECT_NE(text.find(":2:"), std::string::npos) << text;
    EXPECT_NE(text.find("node_timeout_s must be a number of seconds >= 0"), std::string::npos)
        << text;
  }
}

TEST(LargePipelines, TenThousandNodeChainValidatesAndRuns) {
  TempDir dir;
  const auto plan = plan_of(dir, chain_yaml(10000, 3));
  ASSERT_EQ(plan.nodes.size(), 10002u);
  const auto report = run_plan(plan);
  EXPECT_TRUE(report.ok());
  const auto run = graph::collected("long_chain");
  ASSERT_EQ(run.values.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(run.values[i], i + 10000);
}

TEST(LargePipelines, TenThousandNodeCycleIsReportedOnce) {
  TempDir dir;
  // n0 -> n1 -> ... -> n9999 -> n0, fed by the source through n0's second input.
  std::string yaml = "source: {id: c, type: probe.counter}\nnodes:\n";
  for (int i = 0; i < 10000; ++i) {
    yaml += "  - {id: n";
    yaml += std::to_string(i);
    yaml += ", type: probe.add, inputs: {value: n";
    yaml += std::to_string((i + 9999) % 10000);
    yaml += ".value";
    if (i == 0) yaml += ", b: c.value";
    yaml += "}}\n";
  }
  const auto loaded = load_text(dir, yaml);
  EXPECT_FALSE(loaded.plan);
  ASSERT_EQ(loaded.diagnostics.items().size(), 1u) << loaded.diagnostics.format();
  const std::string& message = loaded.diagnostics.items().front().message;
  EXPECT_EQ(message.rfind("cycle: ", 0), 0u) << message.substr(0, 200);
  // Long cycles are abbreviated rather than listing 10,000 ids.
  EXPECT_LT(message.size(), 400u);
  EXPECT_NE(message.find("10000 nodes"), std::string::npos) << message.substr(0, 300);
}

TEST(LargePipelines, TwoNodeCycleNamesBothNodes) {
  TempDir dir;
  const auto loaded = load_text(dir, R"(source: {id: c, type: probe.counter}
nodes:
  - {id: a, type: probe.add, inputs: {value: b.value}}
  - {id: b, type: probe.add, inputs: {value: a.value, b: c.value}}
)");
  EXPECT_FALSE(loaded.plan);
  const std::string text = loaded.diagnostics.format();
  EXPECT_NE(text.find("cycle: "), std::string::npos) << text;
  EXPECT_NE(text.find("a -> b"), std::string::npos) << text;
}

TEST(PathologicalYaml, DeepNestingIsAnErrorNotAStackOverflow) {
  TempDir dir;
  // 100,000 nested flow sequences as a parameter value.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const auto loaded =
      load_text(dir, "source: {type: probe.counter, params: {count: " + deep + "}}\n");
  EXPECT_FALSE(loaded.plan);
  EXPECT_TRUE(loaded.diagnostics.has_errors());
}

}  // namespace
}  // namespace lintel::testing
