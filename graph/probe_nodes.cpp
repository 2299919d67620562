// Probe nodes for testing the framework itself (after ecto's test cells). They carry
// Int64 values so tests can check ordering, joins, failures and back-pressure without
// any sensor data.
//
//   probe.counter        source: emits value = frame index for `count` frames
//   probe.add            a + b (b optional); stateless
//   probe.slow           sleeps, optionally longer for early frames so frames overtake
//                        each other; stateless
//   probe.throw_after    passes values through, throws for frames with index >= after
//   probe.never_concurrent  serial: throws if two threads are ever inside at once, or if
//                        frames arrive out of order
//   probe.payload        allocates `bytes` per frame and counts live payloads
//   probe.collect        serial sink: records the values it sees under a name
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "graph/probe.hpp"
#include "graph/registry.hpp"

namespace lintel::graph {
namespace {

constexpr Input<Int64Value> kIn{"value", "input value"};
constexpr Input<Int64Value> kB{"b", "second addend"};
constexpr Output<Int64Value> kOut{"value", "output value"};

class Counter final : public Source {
 public:
  explicit Counter(const Params& p) : count_(p.get_int("count")) {}
  std::optional<std::size_t> size() const override { return static_cast<std::size_t>(count_); }
  bool next(SourceContext& ctx) override {
    if (emitted_ >= count_) return false;
    ctx.frame().source = "counter/" + std::to_string(emitted_);
    ctx.set(kOut, std::make_shared<const Int64Value>(Int64Value{emitted_++}));
    return true;
  }

 private:
  std::int64_t count_;
  std::int64_t emitted_ = 0;
};

class Add final : public Node {
 public:
  explicit Add(const Params& p) : constant_(p.get_int("constant")) {}
  void process(ProcessContext& ctx) override {
    const auto a = ctx.get(kIn);
    const auto b = ctx.get(kB);
    ctx.emplace(kOut, Int64Value{a->value + (b ? b->value : 0) + constant_});
  }

 private:
  std::int64_t constant_;
};

class Slow final : public Node {
 public:
  explicit Slow(const Params& p)
      : delay_us_(p.get_int("delay_us")), reorder_(p.get_bool("reorder")) {}
  void process(ProcessContext& ctx) override {
    std::int64_t us = delay_us_;
    // Frames 0,1,2,... of every group of 4 sleep 4x,3x,2x,1x: later frames finish first.
    if (reorder_) us *= 4 - static_cast<std::int64_t>(ctx.frame().seq % 4);
    std::this_thread::sleep_for(std::chrono::microseconds(us));
    ctx.set(kOut, ctx.get(kIn));
  }

 private:
  std::int64_t delay_us_;
  bool reorder_;
};

class ThrowAfter final : public Node {
 public:
  explicit ThrowAfter(const Params& p) : after_(p.get_int("after")) {}
  void process(ProcessContext& ctx) override {
    if (static_cast<std::int64_t>(ctx.frame().seq) >= after_)
      throw NodeError("probe failure on frame " + std::to_string(ctx.frame().seq));
    ctx.set(kOut, ctx.get(kIn));
  }

 private:
  std::int64_t after_;
};

class NeverConcurrent final : public Node {
 public:
  explicit NeverConcurrent(const Params& p) : delay_us_(p.get_int("delay_us")) {}
  void process(ProcessContext& ctx) override {
    if (inside_.exchange(true)) throw NodeError("called from two threads at once");
    const std::int64_t seq = static_cast<std::int64_t>(ctx.frame().seq);
    const bool in_order = seq == last_seq_ + 1;
    last_seq_ = seq;
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us_));
    inside_.store(false);
    if (!in_order) throw NodeError("frame " + std::to_string(seq) + " arrived out of order");
    ctx.set(kOut, ctx.get(kIn));
  }

 private:
  std::int64_t delay_us_;
  std::atomic<bool> inside_{false};
  std::int64_t last_seq_ = -1;
};

std::atomic<std::int64_t> g_live_payloads{0};
std::atomic<std::int64_t> g_peak_payloads{0};

struct Payload : Int64Value {
  explicit Payload(std::int64_t value, std::size_t bytes) : Int64Value{value}, buffer(bytes, 1) {
    const auto live = g_live_payloads.fetch_add(1) + 1;
    auto peak = g_peak_payloads.load();
    while (live > peak && !g_peak_payloads.compare_exchange_weak(peak, live)) {
    }
  }
  ~Payload() { g_live_payloads.fetch_sub(1); }
  Payload(const Payload&) = delete;
  Payload& operator=(const Payload&) = delete;
  std::vector<char> buffer;
};

class PayloadNode final : public Node {
 public:
  explicit PayloadNode(const Params& p) : bytes_(static_cast<std::size_t>(p.get_int("bytes"))) {}
  void process(ProcessContext& ctx) override {
    const auto in = ctx.get(kIn);
    ctx.set(kOut, std::shared_ptr<const Int64Value>(std::make_shared<Payload>(in->value, bytes_)));
  }

 private:
  std::size_t bytes_;
};

std::mutex g_collect_mutex;
std::map<std::string, CollectedRun> g_collected;

class Collect final : public Node {
 public:
  explicit Collect(const Params& p) : name_(p.get_string("name")) {
    std::lock_guard lock(g_collect_mutex);
    g_collected[name_] = {};
  }
  void process(ProcessContext& ctx) override {
    std::lock_guard lock(g_collect_mutex);
    CollectedRun& run = g_collected[name_];
    if (ctx.failure() != nullptr) {
      run.failed_seqs.push_back(ctx.frame().seq);
      return;
    }
    const auto value = ctx.get(kIn);
    run.seqs.push_back(ctx.frame().seq);
    run.values.push_back(value->value);
  }
  void finish(bool complete) override {
    std::lock_guard lock(g_collect_mutex);
    g_collected[name_].complete = complete;
    g_collected[name_].finished = true;
  }

 private:
  std::string name_;
};

}  // namespace

CollectedRun collected(const std::string& name) {
  std::lock_guard lock(g_collect_mutex);
  auto it = g_collected.find(name);
  return it == g_collected.end() ? CollectedRun{} : it->second;
}

std::int64_t live_payloads() {
  return g_live_payloads.load();
}
std::int64_t peak_payloads() {
  return g_peak_payloads.load();
}
void reset_peak_payloads() {
  g_peak_payloads.store(g_live_payloads.load());
}

void register_probe(Registry& registry) {
  registry.add(SpecBuilder("probe.counter", "Emits value = frame index for `count` frames.")
                   .output(kOut)
                   .param_int("count", 10, "frames", 0, {}, "number of frames to emit")
                   .example("source: {type: probe.counter, params: {count: 100}}")
                   .make_source<Counter>());
  registry.add(
      SpecBuilder("probe.add", "Adds its inputs and a constant.")
          .input(kIn)
          .input(kB, /*optional=*/true)
          .output(kOut)
          .param_int("constant", 0, "", {}, {}, "added to every value")
          .example(
              "- {id: sum, type: probe.add, params: {constant: 1}, inputs: {value: source.value}}")
          .make<Add>());
  registry.add(SpecBuilder("probe.slow", "Passes values through after a delay.")
                   .input(kIn)
                   .output(kOut)
                   .param_int("delay_us", 1000, "us", 0, 10'000'000, "sleep per frame")
                   .param_bool("reorder", false,
                               "sleep longer on early frames so later frames overtake them")
                   .example("- {id: slow, type: probe.slow, params: {delay_us: 500, reorder: "
                            "true}, inputs: {value: source.value}}")
                   .make<Slow>());
  registry.add(
      SpecBuilder("probe.throw_after", "Passes values through; throws from frame `after` on.")
          .input(kIn)
          .output(kOut)
          .param_int("after", 5, "frames", 0, {}, "first frame index that throws")
          .example("- {id: boom, type: probe.throw_after, params: {after: 5}, inputs: {value: "
                   "source.value}}")
          .make<ThrowAfter>());
  registry.add(
      SpecBuilder("probe.never_concurrent",
                  "Serial pass-through that fails if called concurrently or out of order.")
          .input(kIn)
          .output(kOut)
          .param_int("delay_us", 100, "us", 0, 10'000'000, "time spent inside per frame")
          .serial()
          .example("- {id: serial, type: probe.never_concurrent, inputs: {value: slow.value}}")
          .make<NeverConcurrent>());
  registry.add(SpecBuilder("probe.payload", "Wraps the value in a payload of `bytes` bytes.")
                   .input(kIn)
                   .output(kOut)
                   .param_int("bytes", 1 << 20, "bytes", 0, 1 << 30, "payload size")
                   .example("- {id: heavy, type: probe.payload, params: {bytes: 262144}, inputs: "
                            "{value: source.value}}")
                   .make<PayloadNode>());
  registry.add(SpecBuilder("probe.collect", "Serial sink recording the values it sees.")
                   .input(kIn)
                   .param_string("name", "default", "key under which tests read the values")
                   .serial()
                   .sees_failed_frames()
                   .example("- {id: sink, type: probe.collect, params: {name: run1}, inputs: "
                            "{value: serial.value}}")
                   .make<Collect>());
}

}  // namespace lintel::graph
