#include "graph/executor.hpp"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <list>
#include <mutex>
#include <thread>

namespace lintel::graph {
namespace {

namespace flow = tbb::flow;
using Clock = std::chrono::steady_clock;

struct Failure {
  std::string text;  // "node 'crop' (cloud.crop_box): message"
};

// Everything one node (or a join of several) emits for one frame.
struct Bundle {
  std::uint64_t seq = 0;
  std::shared_ptr<const FrameInfo> frame;
  std::shared_ptr<const Failure> failure;
  std::vector<Packet> packets;
};
using Msg = std::shared_ptr<const Bundle>;
using MsgSender = flow::sender<Msg>;
using JoinNode = flow::join_node<std::tuple<Msg, Msg>, flow::key_matching<std::uint64_t>>;

std::uint64_t key_of(const Msg& msg) {
  return msg->seq;
}

// Sample store for one node's latencies.
struct Timing {
  std::mutex mutex;
  std::vector<double> ms;
};

// One node call in progress, watched by the watchdog (only when a node timeout is set).
struct ActiveCall {
  std::size_t node = 0;
  std::uint64_t seq = 0;
  std::int64_t frame = 0;
  std::string source;
  Clock::time_point begin;
  bool timed_out = false;  // set by the watchdog, under Impl::active_mutex
  Clock::time_point timed_out_at;
  std::shared_ptr<const Failure> failure;  // the timeout failure, once timed out
};

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s);
  return text;
}

}  // namespace

struct Executor::Impl {
  Plan plan;
  RunOptions options;
  std::int64_t max_in_flight = 8;
  OnError on_error = OnError::Skip;
  std::unique_ptr<Source> source;
  std::vector<std::unique_ptr<Node>> nodes;  // nodes[0] is null (the source)
  std::vector<Timing> timings;

  std::atomic<bool> stop{false};
  bool stopped_early = false;  // source thread only: stop was seen before the end
  std::atomic<bool> aborted{false};
  // on_error: abort: the earliest failed frame. Frames before it still run (they may be in
  // flight already), frames after it are discarded, so which frames made it into the
  // results does not depend on thread timing.
  std::atomic<std::uint64_t> abort_seq{std::numeric_limits<std::uint64_t>::max()};
  std::atomic<std::int64_t> in_flight{0};
  std::atomic<std::int64_t> peak_in_flight{0};
  std::uint64_t next_seq = 0;  // source thread only

  std::mutex failures_mutex;
  std::vector<FrameFailure> failures;
  std::shared_ptr<const Failure> abort_failure;

  // Watchdog (node_timeout_s > 0): calls in progress, and the thread that checks them.
  double node_timeout_s = 0;
  std::atomic<bool> timed_out{false};
  std::mutex active_mutex;
  std::list<ActiveCall> active;
  std::mutex watch_mutex;
  std::condition_variable watch_cv;
  bool watch_done = false;

  // Registers a call with the watchdog for its lifetime; end() says whether it timed out.
  class CallWatch {
   public:
    CallWatch(Impl& impl, std::size_t node, const FrameInfo& frame) : impl_(impl) {
      if (impl_.node_timeout_s <= 0) return;
      std::lock_guard lock(impl_.active_mutex);
      it_ = impl_.active.insert(
          impl_.active.end(),
          ActiveCall{node, frame.seq, frame.frame, frame.source, Clock::now(), false, {}, nullptr});
      on_ = true;
    }
    ~CallWatch() { end(); }
    CallWatch(const CallWatch&) = delete;
    CallWatch& operator=(const CallWatch&) = delete;
    // The timeout failure when the watchdog fired for this call, else null.
    std::shared_ptr<const Failure> end() {
      if (!on_) return failure_;
      std::lock_guard lock(impl_.active_mutex);
      if (it_->timed_out) failure_ = it_->failure;
      impl_.active.erase(it_);
      on_ = false;
      return failure_;
    }

   private:
    Impl& impl_;
    std::list<ActiveCall>::iterator it_;
    bool on_ = false;
    std::shared_ptr<const Failure> failure_;
  };

  // Final stage state (serial node).
  std::size_t frames_done = 0;
  std::size_t frames_failed = 0;
  Clock::time_point started;
  Clock::time_point last_progress;

  Impl(const Plan& p, RunOptions o) : plan(p), options(std::move(o)), timings(p.nodes.size()) {
    max_in_flight = options.max_in_flight.value_or(plan.max_in_flight);
    on_error = options.on_error.value_or(plan.on_error);
    node_timeout_s = options.node_timeout_s.value_or(plan.node_timeout_s);
    nodes.resize(plan.nodes.size());
    Diagnostics problems;
    for (std::size_t i = 0; i < plan.nodes.size(); ++i) {
      const PlanNode& node = plan.nodes[i];
      try {
        if (i == 0) {
          source = node.spec->make_source(node.params);
        } else {
          nodes[i] = node.spec->make_node(node.params);
        }
      } catch (const std::exception& e) {
        problems.error(node.loc, "node '" + node.id + "' (" + node.spec->type + "): " + e.what());
      }
    }
    if (problems.has_errors()) throw ConfigError(std::move(problems));
  }

  void record_failure(std::size_t node_index, const Bundle& in, const std::string& message,
                      std::shared_ptr<const Failure>& failure_out) {
    const PlanNode& node = plan.nodes[node_index];
    auto failure = std::make_shared<Failure>();
    failure->text = "node '" + node.id + "' (" + node.spec->type + "): " + message;
    failure_out = failure;
    std::lock_guard lock(failures_mutex);
    failures.push_back({in.seq, in.frame ? in.frame->frame : 0,
                        in.frame ? in.frame->source : std::string(), node.id, message});
    if (on_error == OnError::Abort) abort_at(in.seq, *failure);
  }

  // Under failures_mutex: frames after `seq` are discarded from now on.
  void abort_at(std::uint64_t seq, const Failure& failure) {
    if (seq >= abort_seq.load()) return;
    abort_seq.store(seq);  // only lowered
    auto reason = std::make_shared<Failure>();
    reason->text = "run aborted after " + failure.text;
    abort_failure = reason;
    aborted.store(true);
  }

  // Watchdog thread, under active_mutex: `call` just went over the limit. The run stops
  // (whatever on_error says): a node that slow is a fault, not a bad frame.
  void record_timeout(ActiveCall& call) {
    const PlanNode& node = plan.nodes[call.node];
    const std::string message =
        "exceeded the node timeout of " + seconds_text(node_timeout_s) + " s (node_timeout_s)";
    auto failure = std::make_shared<Failure>();
    failure->text = "node '" + node.id + "' (" + node.spec->type + "): " + message;
    call.failure = failure;
    std::lock_guard lock(failures_mutex);
    failures.push_back({call.seq, call.frame, call.source, node.id, message});
    timed_out.store(true);
    abort_at(call.seq, *failure);
    aborted.store(true);
  }

  void watchdog() {
    const auto limit = std::chrono::duration<double>(node_timeout_s);
    const auto grace = std::chrono::duration<double>(std::max(0.0, options.hang_grace_s));
    const auto poll = std::chrono::duration<double>(std::clamp(node_timeout_s / 10, 0.001, 0.05));
    std::unique_lock lock(watch_mutex);
    while (!watch_cv.wait_for(lock, poll, [this] { return watch_done; })) {
      const auto now = Clock::now();
      std::optional<FrameFailure> hung;
      {
        std::lock_guard active_lock(active_mutex);
        for (ActiveCall& call : active) {
          if (!call.timed_out && now - call.begin > limit) {
            call.timed_out = true;
            call.timed_out_at = now;
            record_timeout(call);
          }
          if (call.timed_out && now - call.timed_out_at > grace && !hung)
            hung = FrameFailure{call.seq, call.frame, call.source, plan.nodes[call.node].id,
                                call.failure->text};
        }
      }
      if (hung) hard_stop(*hung);
    }
  }

  // A timed-out call never returned: nothing can finish the graph, so end the process.
  [[noreturn]] void hard_stop(const FrameFailure& hung) {
    if (options.on_hang) options.on_hang(hung);
    std::string where = "frame " + std::to_string(hung.frame);
    if (!hung.source.empty()) where += " (" + hung.source + ")";
    std::fprintf(stderr,
                 "lintel: %s: %s, and has not returned %s s later; stopping the process "
                 "(outputs are not committed)\n",
                 where.c_str(), hung.message.c_str(), seconds_text(options.hang_grace_s).c_str());
    std::fflush(stderr);
    std::_Exit(1);
  }

  std::shared_ptr<const Failure> current_abort_failure() {
    std::lock_guard lock(failures_mutex);
    return abort_failure;
  }

  void check_outputs_set(std::size_t node_index, const Bundle& out) const {
    const auto& outputs = plan.nodes[node_index].spec->outputs;
    for (std::size_t p = 0; p < outputs.size(); ++p)
      if (!out.packets[p].data)
        throw NodeError("did not set output '" + outputs[p].name +
                        "' (every node must emit a value, possibly empty, for every frame)");
  }

  Msg produce_source_frame(tbb::flow_control& fc) {
    if (stop.load() || aborted.load()) {
      stopped_early = stop.load();
      fc.stop();
      return {};
    }
    auto frame = std::make_shared<FrameInfo>();
    frame->seq = next_seq;
    frame->frame = static_cast<std::int64_t>(next_seq);
    auto out = std::make_shared<Bundle>();
    out->seq = next_seq;
    out->packets.resize(plan.nodes[0].spec->outputs.size());
    try {
      SourceContext ctx(*plan.nodes[0].spec, *frame, out->packets.data());
      const auto begin = Clock::now();
      CallWatch watch(*this, 0, *frame);
      const bool more = source->next(ctx);
      if (auto timeout = watch.end()) {  // the watchdog has recorded it and stopped the run
        out->frame = frame;
        out->packets.assign(out->packets.size(), Packet{});
        out->failure = std::move(timeout);
        frame->seq = next_seq++;
        return out;
      }
      if (!more) {
        fc.stop();
        return {};
      }
      note_timing(0, begin);
      out->frame = frame;
      check_outputs_set(0, *out);
    } catch (const std::exception& e) {
      out->frame = frame;
      out->packets.assign(out->packets.size(), Packet{});
      record_failure(0, *out, e.what(), out->failure);
    }
    frame->seq = next_seq;  // a source must not change the sequence number
    ++next_seq;
    return out;
  }

  void note_timing(std::size_t node_index, Clock::time_point begin) {
    if (!options.profile) return;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - begin).count();
    Timing& timing = timings[node_index];
    std::lock_guard lock(timing.mutex);
    timing.ms.push_back(ms);
  }

  Msg process(std::size_t node_index, const std::vector<int>& input_slots, const Msg& in) {
    const PlanNode& plan_node = plan.nodes[node_index];
    const NodeSpec& spec = *plan_node.spec;
    auto out = std::make_shared<Bundle>();
    out->seq = in->seq;
    out->frame = in->frame;
    out->packets.resize(spec.outputs.size());
    if (in->failure && !spec.sees_failed_frames) {
      out->failure = in->failure;
      return out;
    }
    if (in->seq > abort_seq.load() && !in->failure) {
      out->failure = current_abort_failure();
      if (!spec.sees_failed_frames) return out;
    }
    constexpr std::size_t kInline = 16;
    const Packet* inline_inputs[kInline];
    std::vector<const Packet*> heap_inputs;
    const Packet** inputs = inline_inputs;
    if (input_slots.size() > kInline) {
      heap_inputs.resize(input_slots.size());
      inputs = heap_inputs.data();
    }
    for (std::size_t p = 0; p < input_slots.size(); ++p)
      inputs[p] =
          input_slots[p] < 0 ? nullptr : &in->packets[static_cast<std::size_t>(input_slots[p])];
    const std::shared_ptr<const Failure> failure = out->failure ? out->failure : in->failure;
    CallWatch watch(*this, node_index, *in->frame);
    try {
      ProcessContext ctx(spec, *in->frame, inputs, out->packets.data(),
                         failure ? &failure->text : nullptr);
      const auto begin = Clock::now();
      nodes[node_index]->process(ctx);
      note_timing(node_index, begin);
      if (!failure) check_outputs_set(node_index, *out);
      out->failure = failure;
    } catch (const std::exception& e) {
      out->packets.assign(out->packets.size(), Packet{});
      if (!watch.end()) record_failure(node_index, *out, e.what(), out->failure);
    } catch (...) {
      out->packets.assign(out->packets.size(), Packet{});
      if (!watch.end()) record_failure(node_index, *out, "unknown exception", out->failure);
    }
    // Came back after the watchdog fired: the result is discarded, the failure is recorded.
    if (auto timeout = watch.end()) {
      out->packets.assign(out->packets.size(), Packet{});
      out->failure = std::move(timeout);
    }
    return out;
  }

  void finish_frame(const Msg& msg) {
    ++frames_done;
    if (msg->failure) ++frames_failed;
    in_flight.fetch_sub(1);
    if (!options.on_progress) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() < options.progress_interval_s)
      return;
    last_progress = now;
    options.on_progress(progress(now));
  }

  Progress progress(Clock::time_point now) const {
    return Progress{frames_done, frames_failed, source->size(),
                    std::chrono::duration<double>(now - started).count()};
  }

  RunReport run();
  std::vector<NodeStats> profile() const;
};

RunReport Executor::Impl::run() {
  started = last_progress = Clock::now();
  const int threads = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  // Allows more threads than cores when asked for (TBB caps workers at the core count).
  std::optional<tbb::global_control> allow;
  if (options.threads > tbb::this_task_arena::max_concurrency())
    allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  std::thread watchdog_thread;
  if (node_timeout_s > 0) watchdog_thread = std::thread([this] { watchdog(); });
  arena.execute([this] {
    flow::graph g;  // constructed inside the arena so its tasks run there
    std::vector<std::unique_ptr<flow::graph_node>> owned;
    auto keep = [&owned](auto node) {
      auto* raw = node.get();
      owned.push_back(std::move(node));
      return raw;
    };

    auto* source_node = keep(std::make_unique<flow::input_node<Msg>>(
        g, [this](tbb::flow_control& fc) { return produce_source_frame(fc); }));
    auto* limiter =
        keep(std::make_unique<flow::limiter_node<Msg>>(g, static_cast<std::size_t>(max_in_flight)));
    // Counts frames admitted by the limiter (lightweight: runs inline, no task).
    auto* admit = keep(std::make_unique<flow::function_node<Msg, Msg, flow::lightweight>>(
        g, flow::unlimited, [this](const Msg& msg) {
          const auto now = in_flight.fetch_add(1) + 1;
          auto peak = peak_in_flight.load();
          while (now > peak && !peak_in_flight.compare_exchange_weak(peak, now)) {
          }
          return msg;
        }));
    flow::make_edge(*source_node, *limiter);
    flow::make_edge(*limiter, *admit);

    const std::size_t n = plan.nodes.size();
    std::vector<MsgSender*> senders(n, nullptr);
    std::vector<bool> consumed(n, false);
    senders[0] = admit;

    // Joins the senders pairwise (keyed on frame) into one bundle, concatenating packets.
    auto join_all = [&](const std::vector<MsgSender*>& parts) -> MsgSender* {
      MsgSender* joined = parts.front();
      for (std::size_t k = 1; k < parts.size(); ++k) {
        auto* join = keep(std::make_unique<JoinNode>(g, key_of, key_of));
        auto* merge = keep(
            std::make_unique<flow::function_node<std::tuple<Msg, Msg>, Msg, flow::lightweight>>(
                g, flow::unlimited, [](const std::tuple<Msg, Msg>& pair) {
                  const Msg& a = std::get<0>(pair);
                  const Msg& b = std::get<1>(pair);
                  auto out = std::make_shared<Bundle>();
                  out->seq = a->seq;
                  out->frame = a->frame ? a->frame : b->frame;
                  out->failure = a->failure ? a->failure : b->failure;
                  out->packets.reserve(a->packets.size() + b->packets.size());
                  out->packets.insert(out->packets.end(), a->packets.begin(), a->packets.end());
                  out->packets.insert(out->packets.end(), b->packets.begin(), b->packets.end());
                  return Msg(out);
                }));
        flow::make_edge(*joined, flow::input_port<0>(*join));
        flow::make_edge(*parts[k], flow::input_port<1>(*join));
        flow::make_edge(*join, *merge);
        joined = merge;
      }
      return joined;
    };

    for (std::size_t i = 1; i < n; ++i) {
      const PlanNode& node = plan.nodes[i];
      // Distinct producers in input order; their bundles are concatenated in that order.
      std::vector<std::size_t> producers;
      for (const auto& ref : node.inputs)
        if (ref && std::find(producers.begin(), producers.end(), ref->node) == producers.end())
          producers.push_back(ref->node);
      if (producers.empty()) producers.push_back(0);  // only the frame clock
      std::vector<std::size_t> offset(n, 0);
      std::size_t running = 0;
      std::vector<MsgSender*> parts;
      for (std::size_t producer : producers) {
        offset[producer] = running;
        running += plan.nodes[producer].spec->outputs.size();
        parts.push_back(senders[producer]);
        consumed[producer] = true;
      }
      std::vector<int> slots;
      for (const auto& ref : node.inputs)
        slots.push_back(ref ? static_cast<int>(offset[ref->node] + ref->port) : -1);

      MsgSender* entry = join_all(parts);
      const bool serial = node.spec->concurrency == Concurrency::Serial;
      if (serial) {
        auto* sequencer = keep(std::make_unique<flow::sequencer_node<Msg>>(
            g, [](const Msg& msg) { return static_cast<std::size_t>(msg->seq); }));
        flow::make_edge(*entry, *sequencer);
        entry = sequencer;
      }
      auto* body = keep(std::make_unique<flow::function_node<Msg, Msg>>(
          g, serial ? flow::serial : flow::unlimited,
          [this, i, slots](const Msg& in) { return process(i, slots, in); }));
      flow::make_edge(*entry, *body);
      senders[i] = body;
    }

    std::vector<MsgSender*> terminals;
    for (std::size_t i = 0; i < n; ++i)
      if (!consumed[i]) terminals.push_back(senders[i]);
    MsgSender* all_done = join_all(terminals);
    auto* done = keep(std::make_unique<flow::function_node<Msg, flow::continue_msg>>(
        g, flow::serial, [this](const Msg& msg) {
          finish_frame(msg);
          return flow::continue_msg();
        }));
    flow::make_edge(*all_done, *done);
    flow::make_edge(*done, limiter->decrementer());

    source_node->activate();
    g.wait_for_all();
    owned.clear();  // nodes go before the graph they belong to
  });

  if (watchdog_thread.joinable()) {
    {
      std::lock_guard lock(watch_mutex);
      watch_done = true;
    }
    watch_cv.notify_all();
    watchdog_thread.join();
  }

  RunReport report;
  report.aborted = aborted.load();
  report.timed_out = timed_out.load();
  report.interrupted = stopped_early;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    try {
      nodes[i]->finish(report.complete());
    } catch (const std::exception& e) {
      report.finish_errors.push_back("node '" + plan.nodes[i].id + "': " + e.what());
    }
  }
  report.frames = frames_done;
  report.failed_frames = frames_failed;
  report.failures = failures;
  report.peak_in_flight = static_cast<std::size_t>(peak_in_flight.load());
  report.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  if (options.on_progress) options.on_progress(progress(Clock::now()));
  if (options.profile) report.profile = profile();
  return report;
}

std::vector<NodeStats> Executor::Impl::profile() const {
  std::vector<NodeStats> stats;
  for (std::size_t i = 0; i < plan.nodes.size(); ++i) {
    std::vector<double> ms = timings[i].ms;
    NodeStats s{plan.nodes[i].id, plan.nodes[i].spec->type, ms.size(), 0, 0, 0, 0};
    if (!ms.empty()) {
      std::sort(ms.begin(), ms.end());
      double sum = 0;
      for (double v : ms) sum += v;
      auto quantile = [&ms](double q) {
        return ms[std::min(ms.size() - 1,
                           static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
      };
      s.mean_ms = sum / static_cast<double>(ms.size());
      s.p50_ms = quantile(0.5);
      s.p95_ms = quantile(0.95);
      s.max_ms = ms.back();
    }
    stats.push_back(std::move(s));
  }
  return stats;
}

Executor::Executor(const Plan& plan, RunOptions options)
    : impl_(std::make_unique<Impl>(plan, std::move(options))) {}
Executor::~Executor() = default;
RunReport Executor::run() {
  return impl_->run();
}
void Executor::request_stop() {
  impl_->stop.store(true);
}

}  // namespace lintel::graph
