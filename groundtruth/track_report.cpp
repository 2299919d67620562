// Tracking metric, Markdown tables and SVG plots (scoring and JSON: track_eval.cpp).
#include <algorithm>
#include <cctype>
#include <cmath>

#include "groundtruth/geometry.hpp"
#include "groundtruth/report.hpp"
#include "groundtruth/svg_plot.hpp"
#include "groundtruth/track_eval.hpp"

namespace lintel::groundtruth {

namespace {

const char* const kStatuses[] = {"init", "updated", "predicted", "suspended", "lost"};

std::string meets(double value, double target) {
  if (!std::isfinite(target)) return "";
  if (!std::isfinite(value)) return "–";
  return std::abs(value) <= target + kToleranceSlack ? "yes" : "**no**";
}

std::string target_text(double target) {
  return std::isfinite(target) ? "≤ " + fixed(target, 2) : "";
}

// Digits by unit: millimetres for metres, tenths for degrees.
int digits(const TrackMetric& m) {
  return std::string(m.key).find("_deg") != std::string::npos ? 1 : 3;
}

// The k-th frames with a target shown in the convergence table: 1, 5, 10, 20, 50, 100, 200,
// 500, ... and the last.
std::vector<int> convergence_steps(int n) {
  std::vector<int> steps;
  for (int scale = 1; scale <= n; scale *= 10)
    for (int k : {1, 2, 5})
      if (k * scale <= n && !(scale == 1 && k == 2)) steps.push_back(k * scale);
  if (n > 0 && (steps.empty() || steps.back() != n)) steps.push_back(n);
  return steps;
}

std::string heading(const TrackResult& r) {
  std::string out = "## Tracking (Kalman thesis, sections 3.5.2, 3.5.3, 3.7)";
  if (!r.label.empty()) out += " — " + r.label;
  return out + "\n\n";
}

std::string file_label(const std::string& label) {
  if (label.empty()) return "";
  std::string out = "_";
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return out;
}

}  // namespace

std::string tracking_markdown(const TrackResult& r) {
  std::string out = heading(r);
  if (r.target.empty()) return out + "No ground-truth doors: nothing to track.\n\n";
  out += "Target `" + r.target + "`: " + r.target_reason + ". ";
  out += std::to_string(r.frames.size()) + " frames scored, " + std::to_string(r.with_target) +
         " with a target estimate (results `doors[0]`), " + std::to_string(r.with_track) +
         " with the `track` extension";
  if (!r.strategy.empty()) out += ", strategy " + r.strategy;
  out += ".\n\n";
  out += "**Target switches** (frames whose estimate is nearer another ground-truth door than `" +
         r.target + "`): " + std::to_string(r.switches);
  if (r.switches > 0) {
    out += " — frames ";
    int shown = 0;
    for (const TrackFrame& f : r.frames) {
      if (!f.switched) continue;
      if (shown == 10) {
        out += ", ...";
        break;
      }
      out += (shown++ ? ", " : "") + std::to_string(f.frame) + " (" + f.nearest + ")";
    }
  }
  out += ".\n\n";
  if (r.with_track > 0) {
    MarkdownTable statuses({"init", "updated", "predicted", "suspended", "lost", "no status",
                            "updated (init + updated)", "mean IoU with validation box",
                            "frames with IoU"});
    std::vector<std::string> cells;
    int with_status = 0;
    for (const char* s : kStatuses) {
      const auto it = r.statuses.find(s);
      const int n = it == r.statuses.end() ? 0 : it->second;
      with_status += n;
      cells.push_back(std::to_string(n));
    }
    cells.push_back(std::to_string(r.with_target - with_status));
    cells.push_back(std::to_string(r.updated()));
    int iou_frames = 0;
    cells.push_back(fixed(r.mean_iou(iou_frames), 3));
    cells.push_back(std::to_string(iou_frames));
    statuses.row(cells);
    out += "Frames with a target by `track.status`:\n\n" + statuses.str() + "\n";
  }
  if (r.with_target == 0) return out + "No frame has a target estimate.\n\n";

  const TrackFrame* last = r.last_target();
  const TrackFrame* last_handle = r.last_handle();
  out +=
      "### Errors over frames\n\nAbsolute errors over the frames with a target (handle: frames "
      "with a handle estimate); final = signed error (estimate − truth) of the last frame (" +
      std::to_string(last->frame) +
      "); handle axes in the ground-truth door frame (lateral "
      "along the width, vertical, along the normal).\n\n";
  MarkdownTable errors(
      {"error", "frames", "mean", "median", "max", "final", "target", "final meets target"});
  for (const TrackMetric& m : track_metrics()) {
    std::vector<double> values;
    for (const TrackFrame& f : r.frames)
      if (f.has_target && (!m.handle || f.has_handle)) values.push_back(std::abs(m.value(f)));
    const Summary s = summarize(values);
    const TrackFrame* from = m.handle ? last_handle : last;
    const double final = from ? m.value(*from) : std::nan("");
    const int d = digits(m);
    errors.row({m.name, std::to_string(s.count), fixed(s.mean, d), fixed(s.median, d),
                fixed(s.max, d), fixed(final, d), target_text(m.target), meets(final, m.target)});
  }
  out += errors.str() + "\n";

  int recent = 0;
  const Eigen::Vector3d h = r.recent_handle_abs(recent);
  out += "### Handle per axis (thesis section 3.5.3: ≤ 2 cm per axis)\n\n";
  if (last_handle == nullptr) {
    out += r.target_has_handle ? "No frame has a handle estimate.\n\n"
                               : "The target door has no handle in the ground truth.\n\n";
  } else {
    out += "Final = last frame with a handle estimate (" + std::to_string(last_handle->frame) +
           "); mean |error| over the last " + std::to_string(recent) +
           " such frames (--last-frames " + std::to_string(r.last_frames) + ").\n\n";
    MarkdownTable handle({"axis", "final (m)", "mean |error| last frames (m)", "target (m)",
                          "final meets target", "mean meets target"});
    const char* axes[] = {"lateral", "vertical", "normal"};
    for (int i = 0; i < 3; ++i)
      handle.row({axes[i], fixed(last_handle->handle_error[i], 3), fixed(h[i], 3),
                  target_text(kTrackHandleTargetM),
                  meets(last_handle->handle_error[i], kTrackHandleTargetM),
                  meets(h[i], kTrackHandleTargetM)});
    out += handle.str() + "\n";
    std::int64_t jump_frame = -1;
    const double jump = r.max_handle_jump(jump_frame);
    if (std::isfinite(jump))
      out += "Largest frame-to-frame move of the handle estimate: " + fixed(jump, 3) +
             " m (frame " + std::to_string(jump_frame) + "; target for a static door ≤ " +
             fixed(kTrackHandleJumpM, 2) + " m: " + meets(jump, kTrackHandleJumpM) + ").\n\n";
  }

  out += "### Convergence (signed errors at the k-th frame with a target)\n\n";
  MarkdownTable steps({"k", "frame", "status", "measurements", "width (m)", "height (m)",
                       "centre (m)", "normal (deg)", "handle lateral (m)", "handle vertical (m)",
                       "handle normal (m)"});
  std::vector<const TrackFrame*> targets;
  for (const TrackFrame& f : r.frames)
    if (f.has_target) targets.push_back(&f);
  for (int k : convergence_steps(static_cast<int>(targets.size()))) {
    const TrackFrame& f = *targets[k - 1];
    auto handle_cell = [&](int i) { return f.has_handle ? fixed(f.handle_error[i], 3) : "–"; };
    steps.row({std::to_string(k), std::to_string(f.frame), f.status.empty() ? "–" : f.status,
               f.measurements ? std::to_string(*f.measurements) : "–", fixed(f.width_error, 3),
               fixed(f.height_error, 3), fixed(f.center_error, 3), fixed(f.normal_error_deg, 1),
               handle_cell(0), handle_cell(1), handle_cell(2)});
  }
  return out + steps.str() + "\n";
}

void add_tracking_plots(const TrackResult& r, std::vector<NamedPlot>& plots) {
  if (r.with_target == 0) return;
  const std::string suffix = file_label(r.label);
  const std::string of = r.label.empty() ? "" : " (" + r.label + ")";
  Plot errors{"Tracked door errors per frame" + of, "frame", "absolute error (m)", {}};
  Plot handle{"Tracked handle error per axis" + of, "frame", "error, door frame (m)", {}};
  PlotSeries width{"width", {}, {}, true}, height{"height", {}, {}, true},
      centre{"centre", {}, {}, true}, h3d{"handle 3D", {}, {}, true};
  PlotSeries lateral{"lateral", {}, {}, true}, vertical{"vertical", {}, {}, true},
      normal{"normal", {}, {}, true};
  for (const TrackFrame& f : r.frames) {
    if (!f.has_target) continue;
    const double x = static_cast<double>(f.frame);
    for (auto [s, v] :
         {std::pair{&width, std::abs(f.width_error)}, std::pair{&height, std::abs(f.height_error)},
          std::pair{&centre, f.center_error}}) {
      s->x.push_back(x);
      s->y.push_back(v);
    }
    if (!f.has_handle) continue;
    h3d.x.push_back(x);
    h3d.y.push_back(f.handle_error_3d);
    PlotSeries* axes[] = {&lateral, &vertical, &normal};
    for (int i = 0; i < 3; ++i) {
      axes[i]->x.push_back(x);
      axes[i]->y.push_back(f.handle_error[i]);
    }
  }
  for (PlotSeries* s : {&width, &height, &centre, &h3d})
    if (!s->x.empty()) errors.series.push_back(*s);
  for (PlotSeries* s : {&lateral, &vertical, &normal})
    if (!s->x.empty()) handle.series.push_back(*s);
  plots.push_back({"tracking_errors_vs_frame" + suffix + ".svg", errors.title, render_svg(errors)});
  if (!handle.series.empty())
    plots.push_back(
        {"tracking_handle_vs_frame" + suffix + ".svg", handle.title, render_svg(handle)});
}

std::string tracking_comparison_markdown(const std::vector<TrackResult>& runs) {
  std::string out = "## Re-projection strategies (Kalman thesis, section 3.7.2, Fig. 3.24)\n\n";
  out +=
      "One row per results file. Mean IoU of the selected box with the re-projected "
      "validation box over the frames whose `track.iou` is not null (the thesis plots 0 for "
      "the dummy strategy, which has no validation box); frames updated = status init or "
      "updated; final = signed error of the last frame with a target (handle: with a handle "
      "estimate).\n\n";
  MarkdownTable table({"run", "strategy", "target", "frames with target", "frames updated",
                       "measurements", "mean IoU", "switches", "width (m)", "height (m)",
                       "centre (m)", "normal (deg)", "handle lateral (m)", "handle vertical (m)",
                       "handle normal (m)"});
  MarkdownTable recent({"run", "frames", "handle lateral (m)", "handle vertical (m)",
                        "handle normal (m)", "max handle jump (m)"});
  for (const TrackResult& r : runs) {
    const TrackFrame* last = r.last_target();
    const TrackFrame* last_handle = r.last_handle();
    auto final_of = [&](const TrackFrame* f, auto value, int d) {
      return f ? fixed(value(*f), d) : std::string("–");
    };
    int iou_frames = 0;
    const double iou = r.mean_iou(iou_frames);
    table.row({r.label, r.strategy.empty() ? "–" : r.strategy, r.target.empty() ? "–" : r.target,
               std::to_string(r.with_target), std::to_string(r.updated()),
               last && last->measurements ? std::to_string(*last->measurements) : "–",
               fixed(iou, 3), std::to_string(r.switches),
               final_of(
                   last, [](const TrackFrame& f) { return f.width_error; }, 3),
               final_of(
                   last, [](const TrackFrame& f) { return f.height_error; }, 3),
               final_of(
                   last, [](const TrackFrame& f) { return f.center_error; }, 3),
               final_of(
                   last, [](const TrackFrame& f) { return f.normal_error_deg; }, 1),
               final_of(
                   last_handle, [](const TrackFrame& f) { return f.handle_error.x(); }, 3),
               final_of(
                   last_handle, [](const TrackFrame& f) { return f.handle_error.y(); }, 3),
               final_of(
                   last_handle, [](const TrackFrame& f) { return f.handle_error.z(); }, 3)});
    int n = 0;
    const Eigen::Vector3d h = r.recent_handle_abs(n);
    std::int64_t jump_frame = -1;
    recent.row({r.label, std::to_string(n), fixed(h.x(), 3), fixed(h.y(), 3), fixed(h.z(), 3),
                fixed(r.max_handle_jump(jump_frame), 3)});
  }
  out += table.str() + "\n";
  const int last_frames = runs.empty() ? 0 : runs.front().last_frames;
  out += "Handle, mean |error| over the last " + std::to_string(last_frames) +
         " frames with a handle estimate (target ≤ " + fixed(kTrackHandleTargetM, 2) +
         " m per axis):\n\n" + recent.str() + "\n";
  return out;
}

}  // namespace lintel::groundtruth
