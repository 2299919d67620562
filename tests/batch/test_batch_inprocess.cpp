// lintel_batch in process (sanitizer subset, docs/batch.md): run_batch and merge over items
// of hand-written PCD files with a reader-only pipeline (io.pcd_source -> io.jsonl_sink), so
// the runner, its thread arena, the manifest and the merge run under ASan + UBSan without the
// detection families. The same behaviours through the lintel program, with the wheelchair
// pipeline on simulated data, are in test_batch.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/lintel/batch.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

// An ASCII PCD of `n` points on a line, offset by `offset` (so every item's results differ).
std::string pcd_text(int n, double offset) {
  std::string text = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  text += "COUNT 1 1 1\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\n";
  text += "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA ascii\n";
  for (int i = 0; i < n; ++i)
    text += std::to_string(offset + 0.01 * i) + " " + std::to_string(0.5 * offset) + " 1\n";
  return text;
}

const char* kPipeline = R"(version: 1
name: batch_io
source:
  id: input
  type: io.pcd_source
  params: {point_type: xyz}
outputs:
  cloud: input.cloud
)";

// Items a..d, three frames each; item c's second frame is truncated when `corrupt`.
fs::path make_inputs(const TempDir& dir, bool corrupt) {
  const fs::path inputs = dir.path() / "inputs";
  int item = 0;
  for (const char* name : {"a", "b", "c", "d"}) {
    fs::create_directories(inputs / name);
    for (int frame = 0; frame < 3; ++frame) {
      std::string text = pcd_text(20 + 5 * frame, item + 0.1 * frame);
      if (corrupt && std::string(name) == "c" && frame == 1) text.resize(text.size() / 2);
      std::ofstream(inputs / name / ("00000" + std::to_string(frame) + ".pcd")) << text;
    }
    ++item;
  }
  return inputs;
}

batch::Options options(const TempDir& dir, const fs::path& inputs, const std::string& out,
                       int jobs) {
  batch::Options o;
  o.pipeline = dir.write("pipeline.yaml", kPipeline).string();
  o.inputs = inputs.string();
  o.out = (dir.path() / out).string();
  o.jobs = jobs;
  o.version = "test";
  return o;
}

std::vector<std::string> statuses(const fs::path& manifest) {
  const auto m = batch::read_manifest(manifest);
  std::vector<std::string> out;
  if (m)
    for (const auto& item : m->items) out.push_back(item.name + ":" + item.status);
  return out;
}

TEST(BatchInProcess, CorruptFrameFailsItsItemAloneAndTheOthersFinish) {
  TempDir dir;
  const auto inputs = make_inputs(dir, /*corrupt=*/true);
  const auto opts = options(dir, inputs, "out", 2);
  const batch::Summary summary = batch::run_batch(io_registry(), opts, {});
  EXPECT_EQ(summary.total, 4u);
  EXPECT_EQ(summary.ok, 3u);
  EXPECT_EQ(summary.failed, 1u);
  EXPECT_FALSE(summary.all_ok());
  ASSERT_EQ(summary.failures.size(), 1u);
  EXPECT_EQ(summary.failures[0].name, "c");
  EXPECT_NE(summary.failures[0].error.find("000001.pcd"), std::string::npos)
      << summary.failures[0].error;
  EXPECT_EQ(statuses(summary.manifest),
            (std::vector<std::string>{"a:ok", "b:ok", "c:failed", "d:ok"}));
  // A complete item has one results line per frame; the failed one is not presented as done.
  EXPECT_EQ(read_lines(fs::path(opts.out) / "a" / "results.jsonl").size(), 3u);
  EXPECT_FALSE(fs::exists(fs::path(opts.out) / "c" / "results.jsonl"));
}

TEST(BatchInProcess, RerunSkipsCompleteItemsAndRedoesDamagedOnes) {
  TempDir dir;
  const auto inputs = make_inputs(dir, false);
  const auto opts = options(dir, inputs, "out", 1);
  ASSERT_TRUE(batch::run_batch(io_registry(), opts, {}).all_ok());
  const fs::path damaged = fs::path(opts.out) / "b" / "results.jsonl";
  const std::string good = read_text(damaged);
  std::ofstream(damaged, std::ios::trunc) << "{\"frame\":0}\n";

  const batch::Summary again = batch::run_batch(io_registry(), opts, {});
  EXPECT_TRUE(again.all_ok());
  EXPECT_EQ(again.skipped, 3u);
  EXPECT_EQ(again.ok, 1u);
  EXPECT_EQ(read_text(damaged), good);
  EXPECT_EQ(statuses(again.manifest),
            (std::vector<std::string>{"a:skipped", "b:ok", "c:skipped", "d:skipped"}));
}

TEST(BatchInProcess, JobsOneAndTwoAndMergedShardsGiveIdenticalFiles) {
  TempDir dir;
  const auto inputs = make_inputs(dir, false);
  ASSERT_TRUE(batch::run_batch(io_registry(), options(dir, inputs, "one", 1), {}).all_ok());
  ASSERT_TRUE(batch::run_batch(io_registry(), options(dir, inputs, "two", 2), {}).all_ok());
  for (int i = 0; i < 2; ++i) {
    auto shard = options(dir, inputs, "shards", 2);
    shard.shard = batch::parse_shard(std::to_string(i) + "/2");
    const batch::Summary s = batch::run_batch(io_registry(), shard, {});
    EXPECT_TRUE(s.all_ok());
    EXPECT_EQ(s.total, 2u);
  }
  const batch::Summary merged =
      batch::merge({(dir.path() / "shards").string()}, (dir.path() / "shards").string());
  EXPECT_TRUE(merged.all_ok());
  EXPECT_EQ(merged.ok + merged.skipped, 4u);
  for (const char* item : {"a", "b", "c", "d"}) {
    const std::string one = read_text(dir.path() / "one" / item / "results.jsonl");
    EXPECT_EQ(read_lines(dir.path() / "one" / item / "results.jsonl").size(), 3u) << item;
    EXPECT_EQ(read_text(dir.path() / "two" / item / "results.jsonl"), one) << item;
    EXPECT_EQ(read_text(dir.path() / "shards" / item / "results.jsonl"), one) << item;
  }
}

TEST(BatchInProcess, ChangedPipelineIsRefusedUnlessForced) {
  TempDir dir;
  const auto inputs = make_inputs(dir, false);
  auto opts = options(dir, inputs, "out", 1);
  ASSERT_TRUE(batch::run_batch(io_registry(), opts, {}).all_ok());
  opts.sets = {"input.point_type=xyzi"};
  try {
    batch::run_batch(io_registry(), opts, {});
    FAIL() << "a changed --set was accepted";
  } catch (const batch::BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  opts.force = true;
  EXPECT_EQ(batch::run_batch(io_registry(), opts, {}).failed, 4u);  // xyzi: these have no i
}

TEST(BatchInProcess, StopRequestLeavesPendingItemsAndNoCompleteLookingFiles) {
  TempDir dir;
  const auto inputs = make_inputs(dir, false);
  const auto opts = options(dir, inputs, "out", 1);
  batch::Hooks hooks;
  hooks.should_stop = [] { return true; };
  const batch::Summary summary = batch::run_batch(io_registry(), opts, hooks);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_FALSE(summary.all_ok());
  EXPECT_EQ(summary.ok, 0u);
  EXPECT_EQ(summary.pending, 4u);
  EXPECT_EQ(summary.pending_items, (std::vector<std::string>{"a", "b", "c", "d"}));
  for (const auto& name : summary.pending_items)
    EXPECT_FALSE(fs::exists(fs::path(opts.out) / name)) << name;
  // The next run resumes: every item is done then.
  EXPECT_TRUE(batch::run_batch(io_registry(), opts, {}).all_ok());
}

TEST(BatchInProcess, BadInputsAndShardsGiveClearErrors) {
  TempDir dir;
  auto opts = options(dir, dir.path() / "missing", "out", 1);
  EXPECT_THROW(batch::run_batch(io_registry(), opts, {}), batch::BatchError);
  EXPECT_THROW(batch::parse_shard("2/2"), batch::BatchError);
  EXPECT_THROW(batch::parse_shard("x"), batch::BatchError);
  EXPECT_THROW(batch::merge({(dir.path() / "nothing").string()}, dir.path().string()),
               batch::BatchError);
}

}  // namespace
}  // namespace lintel::testing
