// pipelines/image_doors.yaml gives the same boxes for the same photo at any resolution: each
// photo is resized with OpenCV (as a camera of another resolution would see it), every size
// runs through the real pipeline (graph::Executor, in process), and the boxes, mapped to a
// common scale, must match at IoU >= 0.9.
//   - synthetic door scenes (tests/image/synthetic_images.hpp) at 0.4x, 0.5x, 1x, 2x, 3x of
//     640x480 (and portrait), drawn once at the largest size and shrunk with INTER_AREA;
//   - real photos of DoorDetect dev (../shared/data/doordetect-dev/images; skipped when not
//     there) at 0.5x (INTER_AREA) and 2x (INTER_CUBIC) of their own size, and with sigma-1
//     noise; the fractions that agree are printed (docs/image.md), and at least 0.4 of the
//     door boxes must agree at half and double size; through the learned detector
//     (pipelines/image_doors_learned.yaml, docs/learn.md) 0.6 at half size (smaller than its input)
//     and 0.85 at double size. LINTEL_SCALE_PHOTOS=all runs
//     every photo, a number N every N-th (default 4: 30 of the 120).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/executor.hpp"
#include "graph/pipeline.hpp"
#include "graph/validator.hpp"
#include "nodes/common/results.hpp"
#include "synthetic_images.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::image {
namespace {

namespace fs = std::filesystem;

// One results line per photo, keyed by `source` (the file name).
std::map<std::string, Boxes> run_image_doors(const fs::path& photos, const fs::path& results,
                                             const std::map<std::string, std::string>& vars = {},
                                             const std::string& pipeline = "image_doors") {
  graph::LoadOptions options;
  options.vars = vars;
  options.outputs_sink_type = "io.jsonl_sink";
  const graph::Loc loc{"test", 0, 0};
  options.outputs_params.push_back({"path", YAML::Node(results.string()), loc, loc});
  options.overrides.push_back({"", "path", YAML::Node(photos.string()), loc});
  graph::Diagnostics diagnostics;
  const auto doc = graph::load_pipeline(
      std::string(LINTEL_SOURCE_DIR) + "/pipelines/" + pipeline + ".yaml", options, diagnostics);
  const auto plan = graph::validate(doc, lintel::testing::node_registry(), diagnostics);
  if (!plan || diagnostics.has_errors()) {
    ADD_FAILURE() << diagnostics.format();
    return {};
  }
  graph::Executor executor(*plan, {});
  const graph::RunReport report = executor.run();
  EXPECT_TRUE(report.ok()) << report.failed_frames << " failed frames";
  std::map<std::string, Boxes> out;
  for (const std::string& line : lintel::testing::read_lines(results)) {
    const auto json = nlohmann::json::parse(line);
    Boxes& boxes = out[json.at("source").get<std::string>()];
    for (const auto& b : json.at("boxes")) {
      const auto& xyxy = b.at("xyxy");
      boxes.push_back({b.at("class").get<std::string>(), xyxy[0].get<double>(),
                       xyxy[1].get<double>(), xyxy[2].get<double>(), xyxy[3].get<double>(),
                       b.at("score").get<double>()});
    }
  }
  return out;
}

// Boxes of an image of size `from` at the scale of an image of size `to` (per axis).
Boxes scaled(const Boxes& boxes, cv::Size from, cv::Size to) {
  const double sx = static_cast<double>(to.width) / from.width;
  const double sy = static_cast<double>(to.height) / from.height;
  Boxes out = boxes;
  for (Box& b : out) b.x0 *= sx, b.y0 *= sy, b.x1 *= sx, b.y1 *= sy;
  return out;
}

// Boxes of one class in `a` and `b` that pair up at IoU >= min_iou (greedy, best IoU first).
struct Agreement {
  int a = 0, b = 0, matched = 0;
  bool all() const { return a == b && matched == a; }
};
Agreement agree(const Boxes& a, const Boxes& b, const std::string& class_name, double min_iou) {
  Agreement out;
  std::vector<const Box*> left, right;
  for (const Box& x : a)
    if (x.class_name == class_name) left.push_back(&x);
  for (const Box& x : b)
    if (x.class_name == class_name) right.push_back(&x);
  out.a = static_cast<int>(left.size()), out.b = static_cast<int>(right.size());
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < left.size(); ++i)
    for (std::size_t j = 0; j < right.size(); ++j)
      if (const double v = iou(*left[i], *right[j]); v >= min_iou) pairs.emplace_back(v, i, j);
  std::sort(pairs.rbegin(), pairs.rend());
  std::vector<bool> used_a(left.size()), used_b(right.size());
  for (const auto& [v, i, j] : pairs) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    ++out.matched;
  }
  return out;
}

// The best-scoring box of `class_name` (none when there is none).
Boxes best_of(const Boxes& boxes, const std::string& class_name) {
  const Box* best = nullptr;
  for (const Box& b : boxes)
    if (b.class_name == class_name && (!best || b.score > best->score)) best = &b;
  return best ? Boxes{*best} : Boxes{};
}

std::string describe(const Boxes& boxes) {
  std::string text;
  for (const Box& b : boxes) {
    char line[160];
    std::snprintf(line, sizeof line, " %s [%.0f %.0f %.0f %.0f] %.2f;", b.class_name.c_str(), b.x0,
                  b.y0, b.x1, b.y1, b.score);
    text += line;
  }
  return text.empty() ? " none" : text;
}

// The same drawn scene at 0.4x, 0.5x, 1x, 2x and 3x of `common`; per size the door boxes mapped
// to `common` and whether they match the 1x boxes at IoU >= 0.9.
struct ScaleCase {
  cv::Size largest;  // drawn at this size, then shrunk with INTER_AREA
  cv::Size common;   // 1x: boxes compared at this scale
  double left_frac;  // door position
  unsigned seed;
  testing::SceneLook look;
};
struct ScaleRun {
  Boxes reference;                     // 1x
  Box truth;                           // the drawn door at 1x
  std::map<std::string, Boxes> boxes;  // size name -> boxes at 1x scale
  std::map<std::string, bool> agrees;  // size name -> door boxes match 1x
};
ScaleRun run_scales(const ScaleCase& c, const fs::path& dir,
                    const std::map<std::string, std::string>& vars) {
  const testing::DoorScene drawn =
      testing::door_scene(c.largest.width, c.largest.height, c.left_frac, c.seed, c.look);
  std::map<std::string, cv::Size> sizes;  // file -> its size
  const fs::path photos = dir / ("photos_" + std::to_string(c.seed));
  fs::remove_all(photos);
  fs::create_directories(photos);
  for (const double f : {0.4, 0.5, 1.0, 2.0, 3.0}) {
    const cv::Size size(static_cast<int>(std::lround(c.common.width * f)),
                        static_cast<int>(std::lround(c.common.height * f)));
    const std::string name =
        std::to_string(size.width) + "x" + std::to_string(size.height) + ".bmp";
    EXPECT_TRUE(cv::imwrite((photos / name).string(), testing::resized(drawn, size).bgr));
    sizes[name] = size;
  }
  const auto results = run_image_doors(photos, dir / "r.jsonl", vars);
  ScaleRun run;
  if (results.size() != sizes.size()) {
    ADD_FAILURE() << results.size() << " results for " << sizes.size() << " photos";
    return run;
  }
  const std::string reference =
      std::to_string(c.common.width) + "x" + std::to_string(c.common.height) + ".bmp";
  run.reference = results.at(reference);
  const testing::DoorScene at_common = testing::resized(drawn, c.common);
  run.truth = {"door",
               at_common.door.x,
               at_common.door.y,
               at_common.door.x + at_common.door.width,
               at_common.door.y + at_common.door.height,
               1};
  for (const auto& [name, size] : sizes) {
    run.boxes[name] = scaled(results.at(name), size, c.common);
    run.agrees[name] = agree(run.reference, run.boxes[name], "door", 0.9).all();
  }
  return run;
}

// Scenes: the clean one of the other tests (75 grey levels of leaf contrast, little noise), and
// one that looks like a phone photo: a leaf 30 levels darker than the wall, strong per-pixel
// sensor noise (sigma 10 at 1920 px) and a fine wall grain. Noise per pixel depends on the
// resolution (shrinking averages it), so without a working resolution the automatic Canny
// thresholds, and then the edges found, differ between sizes of the same photo.
testing::SceneLook photo_look() {
  testing::SceneLook look;
  look.leaf_level = 140, look.grain_px = 1.5, look.noise_sigma = 10;
  return look;
}
const testing::SceneLook kPhotoLook = photo_look();
testing::SceneLook with_lines(testing::SceneLook look, std::vector<double> x_frac, double depth) {
  look.line_x_frac = std::move(x_frac);
  look.line_px = 1;
  look.line_depth = depth;
  return look;
}
const ScaleCase kCases[] = {
    {{1920, 1440}, {640, 480}, 0.15, 7, {}},
    {{1440, 1920}, {480, 640}, 0.35, 9, {}},
    {{1920, 1440}, {640, 480}, 0.5, 8, kPhotoLook},
    {{1440, 1920}, {480, 640}, 0.3, 10, kPhotoLook},
    {{1920, 1440}, {640, 480}, 0.5, 11, with_lines(kPhotoLook, {0.06, 0.2, 0.3, 0.8, 0.9}, 30)},
    {{1920, 1440}, {640, 480}, 0.15, 12, with_lines({}, {0.5, 0.62, 0.75, 0.9}, 30)},
};

// The tolerance: IoU 0.9 is the requirement. Between sizes the edges of the drawn door move
// by the resampling (INTER_AREA averages the leaf's border pixels, enlarging a 256 px image
// blurs its edges over ~2.5 working pixels), which shifts a Canny edge by up to ~1 working
// pixel per side: on a 141 x 298 px door that is IoU >= 0.97, well inside 0.9.
TEST(ScaleAgreement, SyntheticDoorGivesTheSameBoxesAtEverySize) {
  lintel::testing::TempDir dir;
  for (const ScaleCase& c : kCases) {
    const ScaleRun run = run_scales(c, dir.path(), {});
    ASSERT_FALSE(run.reference.empty()) << "seed " << c.seed;
    // The 1x door is the drawn one (the chain's own accuracy is tested in test_door_pairs).
    EXPECT_GT(iou(run.reference.front(), run.truth), 0.9)
        << "seed " << c.seed << describe(run.reference);
    for (const auto& [name, agrees] : run.agrees) {
      EXPECT_TRUE(agrees) << "seed " << c.seed << " " << name << ":" << describe(run.boxes.at(name))
                          << " against 1x" << describe(run.reference);
    }
  }
}

// What the test above guards against: the chain at each photo's own size (long_side_px 0, the
// pipeline before the working resolution) gives other boxes for the noisy scenes.
TEST(ScaleAgreement, WithoutTheWorkingResolutionTheBoxesDependOnTheSize) {
  lintel::testing::TempDir dir;
  int disagreeing = 0;
  for (const ScaleCase& c : kCases) {
    const ScaleRun run = run_scales(c, dir.path(), {{"working_long_side_px", "0"}});
    for (const auto& [name, agrees] : run.agrees) {
      std::printf("long_side_px 0, seed %u, %s:%s\n", c.seed, name.c_str(),
                  describe(run.boxes.at(name)).c_str());
      disagreeing += agrees ? 0 : 1;
    }
  }
  EXPECT_GT(disagreeing, 0);
}

// Real photos: about half of the door boxes agree. In clutter many line pairs score within a
// few hundredths of each other, so which three survive NMS and max_candidates changes with any
// change of the pixels: the same photo with invisible noise (sigma 1 grey level, "noise") is
// the floor (docs/image.md, "Stable candidates"). Measured on all 120 photos, door boxes
// agreeing at IoU >= 0.9, half / double / noise:
//   each photo at its own size (long_side_px 0)                    0.09 0.05 0.18
//   working resolution 640, cv::HoughLinesP                        0.24 0.29 0.26
//   + LSD segments and the mean of near-identical pairs (now)      0.46 0.57 0.61
// and on the default 30 photos (every 4th) now 0.46 / 0.59 / 0.67. The bound 0.4 for half and
// double sits below those and well above the HoughLinesP figures, so the test fails when the
// segments become order-dependent again (or boxes depend on the photo's size).
// Real photos at half and double size through `pipeline`; at least `min_half` / `min_double` of
// the door boxes must agree with the 1x boxes at IoU >= 0.9.
void real_photo_agreement(const std::string& pipeline, double min_half, double min_double) {
  const fs::path source =
      fs::path(LINTEL_SOURCE_DIR) / ".." / "shared" / "data" / "doordetect-dev" / "images";
  if (!fs::is_directory(source)) GTEST_SKIP() << source << " not found";
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(source))
    if (entry.is_regular_file()) all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  std::size_t every = 4;
  if (const char* env = std::getenv("LINTEL_SCALE_PHOTOS"))
    every = std::string(env) == "all" ? 1 : std::max<std::size_t>(1, std::stoul(env));
  lintel::testing::TempDir dir;
  // "noise": the 1x photo with Gaussian noise of sigma 1 grey level (fixed seed), invisible,
  // as a floor: how much the boxes change when nothing but the last bit of the pixels does.
  const char* scales[] = {"half", "one", "double", "noise"};
  for (const char* s : scales) fs::create_directories(dir.path() / s);
  std::vector<std::string> names;
  std::map<std::string, std::map<std::string, cv::Size>> sizes;  // scale -> file -> size
  for (std::size_t i = 0; i < all.size(); i += every) {
    const cv::Mat photo = cv::imread(all[i].string(), cv::IMREAD_COLOR);
    if (photo.empty()) continue;
    const std::string name = all[i].stem().string() + ".bmp";
    names.push_back(name);
    cv::Mat half, twice;
    cv::resize(photo, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    cv::resize(photo, twice, cv::Size(), 2.0, 2.0, cv::INTER_CUBIC);
    ASSERT_TRUE(cv::imwrite((dir.path() / "half" / name).string(), half));
    ASSERT_TRUE(cv::imwrite((dir.path() / "one" / name).string(), photo));
    ASSERT_TRUE(cv::imwrite((dir.path() / "double" / name).string(), twice));
    cv::Mat noise(photo.size(), CV_32FC3), noisy;
    cv::RNG rng(static_cast<std::uint64_t>(i) + 1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    photo.convertTo(noisy, CV_32FC3);
    noisy += noise;
    noisy.convertTo(noisy, CV_8UC3);
    ASSERT_TRUE(cv::imwrite((dir.path() / "noise" / name).string(), noisy));
    sizes["noise"][name] = photo.size();
    sizes["half"][name] = half.size(), sizes["one"][name] = photo.size();
    sizes["double"][name] = twice.size();
  }
  ASSERT_FALSE(names.empty());
  // LINTEL_SCALE_VARS="name=value,..." sets pipeline variables (e.g. working_long_side_px=0
  // for the chain at each photo's own size).
  std::map<std::string, std::string> vars;
  if (const char* env = std::getenv("LINTEL_SCALE_VARS")) {
    std::string text = env;
    for (std::size_t at = 0; at < text.size();) {
      const std::size_t end = std::min(text.find(',', at), text.size());
      const std::string item = text.substr(at, end - at);
      if (const std::size_t eq = item.find('='); eq != std::string::npos)
        vars[item.substr(0, eq)] = item.substr(eq + 1);
      at = end + 1;
    }
  }
  std::map<std::string, std::map<std::string, Boxes>> results;
  for (const char* s : scales) {
    results[s] =
        run_image_doors(dir.path() / s, dir.path() / (std::string(s) + ".jsonl"), vars, pipeline);
    ASSERT_EQ(results[s].size(), names.size()) << s;
  }
  for (const char* cls : {"door", "handle"}) {
    for (const char* other : {"half", "double", "noise"}) {
      int photos_agreeing = 0, photos_with_boxes = 0, boxes_total = 0, boxes_matched = 0;
      int top_photos = 0, top_agreeing = 0;  // the best-scoring box of the class
      for (const std::string& name : names) {
        const Boxes& ref = results["one"].at(name);
        const Boxes& raw = results[other].at(name);
        // At the photo's own size: the exact ratio of the integer sizes.
        const Agreement a =
            agree(ref, scaled(raw, sizes[other][name], sizes["one"][name]), cls, 0.9);
        if (std::getenv("LINTEL_SCALE_VERBOSE"))
          std::printf("%s %s %s:%s\n  1x:%s\n", name.c_str(), cls, other,
                      describe(scaled(raw, sizes[other][name], sizes["one"][name])).c_str(),
                      describe(ref).c_str());
        photos_agreeing += a.all() ? 1 : 0;
        const Boxes top_ref = best_of(ref, cls);
        const Boxes top_other = best_of(scaled(raw, sizes[other][name], sizes["one"][name]), cls);
        if (!top_ref.empty() || !top_other.empty()) {
          ++top_photos;
          top_agreeing += agree(top_ref, top_other, cls, 0.9).all() ? 1 : 0;
        }
        photos_with_boxes += (a.a > 0 || a.b > 0) ? 1 : 0;
        boxes_total += std::max(a.a, a.b);
        boxes_matched += a.matched;
      }
      const double photo_fraction = static_cast<double>(photos_agreeing) / names.size();
      const double box_fraction =
          boxes_total ? static_cast<double>(boxes_matched) / boxes_total : 1;
      std::printf(
          "scale agreement %s %-6s %-6s vs 1x: %d/%zu photos agree (%.2f; %d with boxes), "
          "%d/%d boxes at IoU >= 0.9 (%.2f), best box %d/%d (%.2f)\n",
          pipeline.c_str(), cls, other, photos_agreeing, names.size(), photo_fraction,
          photos_with_boxes, boxes_matched, boxes_total, box_fraction, top_agreeing, top_photos,
          top_photos ? static_cast<double>(top_agreeing) / top_photos : 1.0);
      ::testing::Test::RecordProperty(pipeline + "_" + cls + "_" + other + "_photo_fraction",
                                      std::to_string(photo_fraction));
      if (std::string(cls) == "door" && std::string(other) != "noise") {
        EXPECT_GE(box_fraction, std::string(other) == "half" ? min_half : min_double)
            << pipeline << " " << cls << " " << other;
      }
    }
  }
}

// The geometric stage: pixel thresholds are fractions of a working resolution, yet edges and
// segments still move with resampling (docs/image.md, "Scale").
TEST(ScaleAgreement, RealPhotosGiveTheSameBoxesAtHalfAndDoubleSize) {
  real_photo_agreement("image_doors", 0.4, 0.4);
}

// The learned detector (pipelines/image_doors_learned.yaml) sees every photo letterboxed to its one
// input size, so only resampling differences remain. The dev photos are at most 640 px long:
// at half size they are smaller than the network's input and are enlarged, blurred, so less
// agreement is required there (measured 0.69 of the door boxes; at double size 0.90, with
// sigma-1 noise 0.95: docs/learn.md, "Scale").
TEST(ScaleAgreement, LearnedDetectorGivesTheSameBoxesAtHalfAndDoubleSize) {
  real_photo_agreement("image_doors_learned", 0.6, 0.85);
}

}  // namespace
}  // namespace lintel::image
