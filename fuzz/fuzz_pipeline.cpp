// libFuzzer target: pipeline YAML loader + validator from arbitrary bytes.
//
// The bytes are written as pipeline.yaml and go through graph::load_pipeline (vars, includes,
// `outputs:`, on_error, max_in_flight) and graph::validate against the probe-node registry
// (typed int/bool parameters, optional inputs, joins, cycles). Every problem must come back as
// diagnostics or a std::exception; anything else (ASan/UBSan report, crash, stack overflow,
// uncaught non-std exception) is a finding. A valid plan is also instantiated, not run.
#include <cstdint>

#include "fuzz/fuzz_util.hpp"
#include "graph/executor.hpp"
#include "graph/registry.hpp"
#include "graph/validator.hpp"

namespace {

const lintel::graph::Registry& registry() {
  static const lintel::graph::Registry reg = [] {
    lintel::graph::Registry r;
    lintel::graph::register_probe(r);
    return r;
  }();
  return reg;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace graph = lintel::graph;
  const auto path = lintel::fuzz::write_file("pipeline.yaml", lintel::fuzz::as_text(data, size));
  graph::LoadOptions options;
  options.vars["n"] = "3";
  options.outputs_sink_type = "probe.collect";
  graph::Diagnostics diagnostics;
  try {
    const graph::PipelineDoc doc = graph::load_pipeline(path.string(), options, diagnostics);
    if (diagnostics.has_errors()) return 0;
    const auto plan = graph::validate(doc, registry(), diagnostics);
    if (!plan || diagnostics.has_errors()) return 0;
    graph::Executor executor(*plan, graph::RunOptions{});
  } catch (const std::exception&) {
    // A ConfigError or a reader's exception is a proper rejection.
  }
  return 0;
}
