// Pipeline loading: substitution, includes, overrides, robot profiles, unknown keys.
#include <gtest/gtest.h>

#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using graph::Diagnostics;
using graph::LoadOptions;

const graph::PlanNode& node(const graph::Plan& plan, const std::string& id) {
  for (const auto& n : plan.nodes)
    if (n.id == id) return n;
  throw std::runtime_error("no node " + id);
}

constexpr const char* kChain = R"(version: 1
name: chain
vars:
  step: 3
  label: run
source: {type: probe.counter, params: {count: 4}}
nodes:
  - id: add
    type: probe.add
    params: {constant: "${step}"}
    inputs: {value: source.value}
  - id: collect
    type: probe.collect
    params: {name: "${label}_chain"}
    inputs: {value: add.value}
)";

TEST(Loader, ParsesNodesParamsAndInputs) {
  TempDir dir;
  auto loaded = load_text(dir, kChain);
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  const auto& plan = *loaded.plan;
  ASSERT_EQ(plan.nodes.size(), 3u);
  EXPECT_EQ(plan.nodes[0].id, "source");
  EXPECT_EQ(plan.name, "chain");
  EXPECT_EQ(node(plan, "add").params.get_int("constant"), 3);
  EXPECT_EQ(node(plan, "collect").params.get_string("name"), "run_chain");
  ASSERT_TRUE(node(plan, "add").inputs[0]);
  EXPECT_EQ(node(plan, "add").inputs[0]->node, 0u);
  EXPECT_FALSE(node(plan, "add").inputs[1]);  // optional b left unconnected
}

TEST(Loader, CommandLineVarsAndSetOverrideFileValues) {
  TempDir dir;
  LoadOptions options;
  options.vars["step"] = "10";
  Diagnostics d;
  auto set = graph::parse_set("add.constant=-2", d);
  ASSERT_TRUE(set);
  options.overrides.push_back(*set);
  auto loaded = load_text(dir, kChain, options);
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  EXPECT_EQ(node(*loaded.plan, "add").params.get_int("constant"), -2);  // --set beats --var
  options.overrides.clear();
  loaded = load_text(dir, kChain, options);
  ASSERT_TRUE(loaded.plan);
  EXPECT_EQ(node(*loaded.plan, "add").params.get_int("constant"), 10);
}

TEST(Loader, SetWithUnknownNodeOrBadSyntaxIsAnError) {
  Diagnostics d;
  EXPECT_FALSE(graph::parse_set("constant=2", d));
  EXPECT_FALSE(graph::parse_set("add.constant", d));
  EXPECT_EQ(d.error_count(), 2u);
  TempDir dir;
  LoadOptions options;
  options.overrides.push_back(*graph::parse_set("ad.constant=2", d));
  auto loaded = load_text(dir, kChain, options);
  EXPECT_FALSE(loaded.plan);
  EXPECT_NE(loaded.diagnostics.format().find("no node 'ad'"), std::string::npos);
  EXPECT_NE(loaded.diagnostics.format().find("did you mean 'add'"), std::string::npos);
}

// Found by fuzz/fuzz_pipeline: a map as `type:` used to pass validation with no node spec and
// crash the executor.
TEST(Loader, TypeThatIsNotANameIsAnError) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {id: c, type: probe.counter, params: {count: 2}}
nodes:
  - {id: a, type: {value: a.value, b: c.value}}
)");
  EXPECT_FALSE(loaded.plan);
  const std::string text = loaded.diagnostics.format();
  EXPECT_NE(text.find("pipeline.yaml:3:"), std::string::npos) << text;
  EXPECT_NE(text.find("'type:' must be a node type name"), std::string::npos) << text;
}

TEST(Loader, UnknownVariableIsReportedWithPosition) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - id: add
    type: probe.add
    params: {constant: "${stp}"}
    inputs: {value: source.value}
vars: {step: 1}
)");
  EXPECT_FALSE(loaded.plan);
  const std::string text = loaded.diagnostics.format();
  EXPECT_NE(
      text.find("pipeline.yaml:5:24: error: unknown variable '${stp}' (did you mean 'step'?)"),
      std::string::npos)
      << text;
}

TEST(Loader, IncludeBringsNodesWithScopedVars) {
  TempDir dir;
  dir.write("parts/adder.yaml", R"(doc: adds a constant
vars: {amount: 1}
nodes:
  - id: inner_add
    type: probe.add
    params: {constant: "${amount}"}
    inputs: {value: source.value}
)");
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - include: parts/adder.yaml
    vars: {amount: 7}
  - id: collect
    type: probe.collect
    inputs: {value: inner_add.value}
)");
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  EXPECT_EQ(node(*loaded.plan, "inner_add").params.get_int("constant"), 7);
}

TEST(Loader, IncludeCycleAndErrorsInsideIncludedFilesNameThatFile) {
  TempDir dir;
  dir.write("a.yaml", "nodes:\n  - include: b.yaml\n");
  dir.write("b.yaml",
            "nodes:\n  - include: a.yaml\n  - id: x\n    type: probe.add\n    bogus: 1\n");
  auto loaded = load_text(dir, "source: {type: probe.counter}\nnodes:\n  - include: a.yaml\n");
  EXPECT_FALSE(loaded.plan);
  const std::string text = loaded.diagnostics.format();
  EXPECT_NE(text.find("include cycle"), std::string::npos) << text;
  EXPECT_NE(text.find("b.yaml:5:5: error: unknown key 'bogus' in node"), std::string::npos) << text;
}

TEST(Loader, UnknownKeysAreErrorsEverywhere) {
  TempDir dir;
  auto loaded = load_text(dir, R"(version: 1
soruce: {type: probe.counter}
nodes:
  - id: add
    type: probe.add
    input: {value: source.value}
)");
  EXPECT_FALSE(loaded.plan);
  const std::string text = loaded.diagnostics.format();
  EXPECT_NE(text.find("2:1: error: unknown key 'soruce' in pipeline (did you mean 'source'?)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("6:5: error: unknown key 'input' in node (did you mean 'inputs'?)"),
            std::string::npos)
      << text;
}

TEST(Loader, YamlSyntaxErrorHasLineAndColumn) {
  TempDir dir;
  auto loaded = load_text(dir, "source: {type: probe.counter\nnodes: []\n");
  EXPECT_FALSE(loaded.plan);
  EXPECT_NE(loaded.diagnostics.format().find("pipeline.yaml:"), std::string::npos);
  EXPECT_NE(loaded.diagnostics.format().find("YAML syntax"), std::string::npos);
}

TEST(Loader, MissingFileIsAnError) {
  Diagnostics d;
  graph::load_pipeline("/nonexistent/pipeline.yaml", {}, d);
  EXPECT_NE(d.format().find("file not found: /nonexistent/pipeline.yaml"), std::string::npos);
}

TEST(Loader, RobotProfileSetsVarsOverridesAndSensorPose) {
  TempDir dir;
  dir.write("robots/bot.yaml", R"(robot: bot
pipeline: ../pipeline.yaml
vars: {step: 5}
set: {collect.name: from_profile}
sensors:
  front: {xyz: [0.1, 0, 1.2], rpy_deg: [0, 10, 0]}
)");
  LoadOptions options;
  options.robot_profile = (dir.path() / "robots/bot.yaml").string();
  auto loaded = load_text(dir, kChain, options);
  ASSERT_FALSE(loaded.plan);  // probe.counter has no sensor_pose parameter
  EXPECT_NE(loaded.diagnostics.format().find("unknown parameter 'sensor_pose'"), std::string::npos);
  EXPECT_NE(loaded.diagnostics.format().find("bot.yaml:6:10"), std::string::npos)
      << loaded.diagnostics.format();

  Diagnostics d;
  EXPECT_EQ(graph::profile_pipeline(options.robot_profile, d),
            (dir.path() / "pipeline.yaml").string());
}

TEST(Loader, RobotProfileWithSeveralSensorsNamesTheOneTheSourceReads) {
  TempDir dir;
  const std::string sensors = R"(sensors:
  front: {xyz: [0.1, 0, 1.2], rpy_deg: [0, 10, 0]}
  rear: {xyz: [-0.1, 0, 1.2], rpy_deg: [0, 0, 180]}
)";
  LoadOptions options;
  options.robot_profile = (dir.path() / "robots/bot.yaml").string();
  // Without `sensor:` the hint names a key that exists, and lists the choices.
  dir.write("robots/bot.yaml", "robot: bot\n" + sensors);
  auto unnamed = load_text(dir, kChain, options);
  ASSERT_FALSE(unnamed.plan);
  const std::string text = unnamed.diagnostics.format();
  EXPECT_NE(text.find("several sensors (front, rear); add 'sensor: NAME' to the profile"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("parameter"), std::string::npos) << text;
  // A misspelt choice is reported at the `sensor:` line with a suggestion.
  dir.write("robots/bot.yaml", "robot: bot\nsensor: raer\n" + sensors);
  const std::string misspelt = load_text(dir, kChain, options).diagnostics.format();
  EXPECT_NE(misspelt.find("bot.yaml:2:9: error: robot profile"), std::string::npos) << misspelt;
  EXPECT_NE(misspelt.find("did you mean 'rear'?"), std::string::npos) << misspelt;
  // With `sensor: rear` that pose goes to the source (probe.counter has no sensor_pose, so the
  // plan fails on the parameter, at the rear entry's line).
  dir.write("robots/bot.yaml", "robot: bot\nsensor: rear\n" + sensors);
  const std::string chosen = load_text(dir, kChain, options).diagnostics.format();
  EXPECT_NE(chosen.find("unknown parameter 'sensor_pose'"), std::string::npos) << chosen;
  EXPECT_NE(chosen.find("bot.yaml:5:9"), std::string::npos) << chosen;
}

TEST(Loader, RobotProfileVarsAndSetApply) {
  TempDir dir;
  dir.write("robots/bot.yaml", "robot: bot\nvars: {step: 5}\nset: {collect.name: from_profile}\n");
  LoadOptions options;
  options.robot_profile = (dir.path() / "robots/bot.yaml").string();
  auto loaded = load_text(dir, kChain, options);
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  EXPECT_EQ(node(*loaded.plan, "add").params.get_int("constant"), 5);
  EXPECT_EQ(node(*loaded.plan, "collect").params.get_string("name"), "from_profile");
}

TEST(Loader, BuiltinVarsAreVisibleToVarDefaultsAndVarsOverrideThem) {
  TempDir dir;
  const std::string pipeline = R"(vars:
  name: ${input}/labels
source: {type: probe.counter}
nodes:
  - id: collect
    type: probe.collect
    params: {name: "${name}"}
    inputs: {value: source.value}
)";
  LoadOptions options;
  options.builtin_vars["input"] = "/data/run1";
  auto loaded = load_text(dir, pipeline, options);
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  EXPECT_EQ(node(*loaded.plan, "collect").params.get_string("name"), "/data/run1/labels");
  options.vars["name"] = "elsewhere";
  auto overridden = load_text(dir, pipeline, options);
  ASSERT_TRUE(overridden.plan) << overridden.diagnostics.format();
  EXPECT_EQ(node(*overridden.plan, "collect").params.get_string("name"), "elsewhere");
}

// ${pipeline_dir} is the pipeline file's own folder, absolute, whatever the working folder.
TEST(Loader, PipelineDirIsTheAbsoluteFolderOfThePipelineFile) {
  TempDir dir;
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes:
  - id: collect
    type: probe.collect
    params: {name: "${pipeline_dir}/../models/m.onnx"}
    inputs: {value: source.value}
)");
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  const std::string expected =
      std::filesystem::absolute(dir.path()).lexically_normal().string() + "/../models/m.onnx";
  EXPECT_EQ(node(*loaded.plan, "collect").params.get_string("name"), expected);
}

TEST(Loader, OutputsBecomeASinkNode) {
  TempDir dir;
  LoadOptions options;
  options.outputs_sink_type = "probe.collect";
  auto loaded = load_text(dir, R"(source: {type: probe.counter}
nodes: []
outputs: {value: source.value}
)",
                          options);
  ASSERT_TRUE(loaded.plan) << loaded.diagnostics.format();
  EXPECT_EQ(loaded.plan->nodes.back().id, "results");
  EXPECT_EQ(loaded.plan->nodes.back().spec->type, "probe.collect");
}

}  // namespace
}  // namespace lintel::testing
