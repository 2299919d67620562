// Validation: every error kind, reported together with file:line:column.
#include <gtest/gtest.h>

#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

struct TextValue {
  std::string text;
};

}  // namespace
}  // namespace lintel::testing

LINTEL_DECLARE_PORT_TYPE(lintel::testing::TextValue);
LINTEL_DEFINE_PORT_TYPE(lintel::testing::TextValue, "Text", nullptr)

namespace lintel::testing {
namespace {

class TextSink final : public graph::Node {
 public:
  static constexpr graph::Input<TextValue> kText{"text", "a string"};
  explicit TextSink(const graph::Params&) {}
  void process(graph::ProcessContext&) override {}
};

const graph::Registry& registry_with_text() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    graph::register_probe(r);
    r.add(
        graph::SpecBuilder("test.text_sink", "takes text").input(TextSink::kText).make<TextSink>());
    return r;
  }();
  return registry;
}

TEST(Validator, PortTypeMismatchNamesBothPortsAndTypes) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - id: sink
    type: test.text_sink
    inputs: {text: source.value}
)",
                          {}, registry_with_text());
  ASSERT_FALSE(loaded.plan);
  EXPECT_NE(
      loaded.diagnostics.format().find(
          "5:20: error: port type mismatch: source.value (Int64) cannot feed sink.text (Text)"),
      std::string::npos)
      << loaded.diagnostics.format();
}

std::string errors_of(const std::string& yaml) {
  TempDir dir;
  auto loaded = load_text(dir, yaml);
  EXPECT_FALSE(loaded.plan) << "expected the pipeline to be rejected";
  return loaded.diagnostics.format();
}

void expect_has(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "missing: " << needle << "\nin:\n" << text;
}

TEST(Validator, ReportsThreeDifferentMistakesAtOnce) {
  const std::string text = errors_of(R"(source: {type: probe.counter}
nodes:
  - id: add
    type: probe.ad
    inputs: {value: source.value}
  - id: slow
    type: probe.slow
    params: {delay_usec: 5}
    inputs: {value: source.value}
  - id: collect
    type: probe.collect
    inputs: {value: slow.valeu}
)");
  expect_has(text,
             "pipeline.yaml:4:11: error: unknown node type 'probe.ad' (did you mean 'probe.add'?)");
  expect_has(text,
             "pipeline.yaml:8:14: error: unknown parameter 'delay_usec' for node 'slow' "
             "(probe.slow) (did you mean 'delay_us'?)");
  expect_has(text,
             "pipeline.yaml:12:21: error: node 'slow' (probe.slow) has no output 'valeu' (did you "
             "mean 'value'?)");
}

TEST(Validator, WrongValueTypeAndRange) {
  const std::string text = errors_of(R"(source: {type: probe.counter, params: {count: -1}}
nodes:
  - id: slow
    type: probe.slow
    params: {delay_us: fast, reorder: 3}
    inputs: {value: source.value}
)");
  expect_has(
      text, "1:47: error: parameter 'count' of node 'source' = -1 is out of range [0, inf] frames");
  expect_has(text,
             "5:24: error: parameter 'delay_us' of node 'slow' expects an integer, got 'fast'");
  expect_has(text,
             "5:39: error: parameter 'reorder' of node 'slow' expects true or false, got '3'");
}

TEST(Validator, MissingAndDoublyFedInputs) {
  const std::string text = errors_of(R"(source: {type: probe.counter}
nodes:
  - id: add
    type: probe.add
    inputs: {b: source.value}
  - id: collect
    type: probe.collect
    inputs: {value: add.value, value: source.value}
)");
  expect_has(text, "3:5: error: input 'value' of node 'add' (probe.add) is not connected");
  expect_has(text, "8:39: error: input 'value' of node 'collect' is fed twice (also at ");
}

TEST(Validator, DoublyFedThroughOutputsAndSinkInputs) {
  TempDir dir;
  graph::LoadOptions options;
  options.outputs_sink_type = "probe.collect";
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes: []
outputs: {value: source.value, valu: source.value}
)",
                          options);
  ASSERT_FALSE(loaded.plan);
  expect_has(
      loaded.diagnostics.format(),
      "3:38: error: node 'results' (probe.collect) has no input 'valu' (did you mean 'value'?)");
}

TEST(Validator, UnknownReferencedNode) {
  const std::string text = errors_of(R"(source: {type: probe.counter}
nodes:
  - id: collect
    type: probe.collect
    inputs: {value: sorce.value}
)");
  expect_has(text, "5:21: error: unknown node 'sorce' in 'sorce.value' (did you mean 'source'?)");
}

TEST(Validator, CycleIsNamed) {
  const std::string text = errors_of(R"(source: {type: probe.counter}
nodes:
  - id: a
    type: probe.add
    inputs: {value: source.value, b: c.value}
  - id: b
    type: probe.add
    inputs: {value: a.value}
  - id: c
    type: probe.add
    inputs: {value: b.value}
)");
  expect_has(text, "error: cycle: ");
  EXPECT_TRUE(text.find("a -> b -> c -> a") != std::string::npos ||
              text.find("b -> c -> a -> b") != std::string::npos ||
              text.find("c -> a -> b -> c") != std::string::npos)
      << text;
}

TEST(Validator, DuplicateIdsAndMissingRequiredParts) {
  const std::string text = errors_of(R"(source: {type: probe.add}
nodes:
  - id: x
    type: probe.counter
  - id: x
    type: probe.add
    inputs: {value: x.value}
  - type: probe.add
)");
  expect_has(text, "1:16: error: 'probe.add' is not a source node type");
  expect_has(text, "4:11: error: 'probe.counter' is a source; declare it under 'source:'");
  expect_has(text, "5:5: error: duplicate node id 'x' (first defined at");
  expect_has(text, "8:5: error: node has no 'id:'");
}

TEST(Validator, MissingSourceIsAnError) {
  const std::string text = errors_of("nodes: []\n");
  expect_has(text, "pipeline has no 'source:'");
}

TEST(Validator, UnusedOutputIsAWarningOnly) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - id: add
    type: probe.add
    inputs: {value: source.value}
)");
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  expect_has(loaded.diagnostics.format(), "3:5: warning: output 'add.value' is not used");
}

TEST(Validator, NodesAreTopologicallyOrdered) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - id: last
    type: probe.collect
    inputs: {value: mid.value}
  - id: mid
    type: probe.add
    inputs: {value: first.value}
  - id: first
    type: probe.add
    inputs: {value: source.value}
)");
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  std::vector<std::string> ids;
  for (const auto& n : loaded.plan->nodes) ids.push_back(n.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"source", "first", "mid", "last"}));
}

}  // namespace
}  // namespace lintel::testing
