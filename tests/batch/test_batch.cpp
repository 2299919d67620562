// lintel batch / batch-merge through the lintel program (docs/batch.md): a corrupt dataset
// fails alone; a re-run resumes (skips complete items, redoes damaged ones); kill -9 in the
// middle of a batch and a re-run give exactly the results of an uninterrupted run; SIGINT
// stops cleanly; --jobs 1 and --jobs 2 and shards 0/2 + 1/2 (merged) give identical files;
// a changed pipeline is refused; bad arguments give clear errors. The pipeline is the
// wheelchair depth pipeline over short simulated sequences.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "tests/batch/batch_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing::batch {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> batch_args(const fs::path& inputs, const fs::path& out, int jobs) {
  return {"batch",      pipeline(), "--inputs",           inputs.string(), "--out",
          out.string(), "--jobs",   std::to_string(jobs), "--quiet"};
}

// Output files must never be left looking complete outside OUT/.tmp.
void expect_no_partial_outside_tmp(const fs::path& out) {
  for (auto it = fs::recursive_directory_iterator(out); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->path().filename() == ".tmp") {
      it.disable_recursion_pending();
      continue;
    }
    EXPECT_EQ(it->path().string().find(".partial"), std::string::npos) << it->path();
  }
}

TEST(Batch, CorruptItemFailsAloneAndOthersFinish) {
  TempDir dir;
  const fs::path inputs = datasets(3, /*corrupt=*/true);
  const fs::path out = dir.path() / "out";
  const Result r = lintel(batch_args(inputs, out, 2));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("FAILED seq_bad"), std::string::npos) << r.err;

  const auto manifest = read_json(out / "manifest.json");
  ASSERT_EQ(manifest["items"].size(), 4u);
  for (const auto& item : manifest["items"]) {
    if (item["name"] == "seq_bad") {
      EXPECT_EQ(item["status"], "failed");
      // The error names the broken file.
      EXPECT_NE(item["error"].get<std::string>().find("sensor.yaml"), std::string::npos)
          << item["error"];
      EXPECT_FALSE(fs::exists(out / "seq_bad")) << "a failed item must not leave an output folder";
    } else {
      EXPECT_EQ(item["status"], "ok") << item.dump();
      EXPECT_EQ(item["frames"], kFrames);
      ASSERT_EQ(item["outputs"].size(), 1u);
      EXPECT_EQ(item["outputs"][0]["path"], item["name"].get<std::string>() + "/results.jsonl");
      EXPECT_EQ(read_lines(out / item["outputs"][0]["path"].get<std::string>()).size(),
                static_cast<std::size_t>(kFrames));
      EXPECT_EQ(item["outputs"][0]["bytes"],
                fs::file_size(out / item["outputs"][0]["path"].get<std::string>()));
    }
  }
  expect_no_partial_outside_tmp(out);
}

TEST(Batch, ResumeSkipsCompleteItemsAndRedoesDamagedOnes) {
  TempDir dir;
  const fs::path inputs = datasets(3, /*corrupt=*/false);
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(lintel(batch_args(inputs, out, 2)).exit_code, 0);
  const auto first = results(out);

  // Nothing to do: every item is skipped, the files are untouched.
  Result again = lintel(batch_args(inputs, out, 2));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 ok, 3 already done"), std::string::npos) << again.err;
  for (const auto& [name, status] : statuses(out / "manifest.json"))
    EXPECT_EQ(status, "skipped") << name;
  EXPECT_EQ(results(out), first);

  // A damaged file (one byte appended) and a deleted one: only those two items are redone.
  std::ofstream(out / "seq_1" / "results.jsonl", std::ios::app) << "x";
  fs::remove(out / "seq_2" / "results.jsonl");
  again = lintel(batch_args(inputs, out, 1));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const auto status = statuses(out / "manifest.json");
  EXPECT_EQ(status.at("seq_0"), "skipped");
  EXPECT_EQ(status.at("seq_1"), "ok");
  EXPECT_EQ(status.at("seq_2"), "ok");
  EXPECT_EQ(results(out), first);
}

TEST(Batch, KillNineMidBatchThenRerunGivesTheUninterruptedResults) {
  TempDir dir;
  const fs::path inputs = datasets(6, /*corrupt=*/false);
  const fs::path reference = dir.path() / "reference";
  ASSERT_EQ(lintel(batch_args(inputs, reference, 1)).exit_code, 0);

  const fs::path out = dir.path() / "killed";
  const pid_t child = spawn_lintel(batch_args(inputs, out, 1), dir.path() / "killed.err");
  // Wait until the manifest shows at least one item done but not all, then kill -9.
  bool killed_midway = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::size_t ok = 0, total = 0;
    try {
      for (const auto& [name, s] : statuses(out / "manifest.json")) {
        ++total;
        ok += s == "ok";
      }
    } catch (const std::exception&) {
      continue;  // not written yet
    }
    if (ok >= 1 && ok < total) {
      ::kill(child, SIGKILL);
      killed_midway = true;
      break;
    }
    if (total > 0 && ok == total) break;
  }
  const int code = wait_child(child);
  ASSERT_TRUE(killed_midway) << "the batch finished before it could be killed";
  EXPECT_EQ(code, -SIGKILL);
  std::size_t ok_before = 0;
  for (const auto& [name, s] : statuses(out / "manifest.json")) ok_before += s == "ok";
  EXPECT_GE(ok_before, 1u);
  EXPECT_LT(ok_before, 6u);

  const Result rerun = lintel(batch_args(inputs, out, 1));
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  std::size_t skipped = 0;
  for (const auto& [name, s] : statuses(out / "manifest.json")) {
    EXPECT_TRUE(s == "ok" || s == "skipped") << name << ": " << s;
    skipped += s == "skipped";
  }
  EXPECT_EQ(skipped, ok_before) << "the items finished before the kill are not redone";
  EXPECT_EQ(results(out), results(reference));  // byte for byte, every item
  expect_no_partial_outside_tmp(out);
}

TEST(Batch, InterruptStopsCleanlyAndTellsHowToResume) {
  TempDir dir;
  const fs::path inputs = datasets(6, /*corrupt=*/false);
  const fs::path out = dir.path() / "out";
  const fs::path err = dir.path() / "err";
  const pid_t child = spawn_lintel(batch_args(inputs, out, 1), err);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    try {
      if (!statuses(out / "manifest.json").empty()) break;
    } catch (const std::exception&) {
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(child, SIGINT);
  const int code = wait_child(child);
  const std::string text = read_text(err);
  if (code == 0) GTEST_SKIP() << "the batch finished before SIGINT arrived";
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("interrupted"), std::string::npos) << text;
  EXPECT_NE(text.find("resume with the same command"), std::string::npos) << text;
  std::size_t pending = 0;
  for (const auto& [name, s] : statuses(out / "manifest.json")) pending += s == "pending";
  EXPECT_GE(pending, 1u);
  const Result rerun = lintel(batch_args(inputs, out, 2));
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  for (const auto& [name, s] : statuses(out / "manifest.json"))
    EXPECT_TRUE(s == "ok" || s == "skipped") << name;
}

TEST(Batch, JobsOneAndTwoGiveIdenticalFiles) {
  TempDir dir;
  const fs::path inputs = datasets(4, /*corrupt=*/false);
  ASSERT_EQ(lintel(batch_args(inputs, dir.path() / "j1", 1)).exit_code, 0);
  ASSERT_EQ(lintel(batch_args(inputs, dir.path() / "j2", 2)).exit_code, 0);
  const auto one = results(dir.path() / "j1");
  EXPECT_EQ(one.size(), 4u);
  EXPECT_EQ(one, results(dir.path() / "j2"));
  // An item's results are exactly those of `lintel run` on the same dataset.
  const fs::path single = dir.path() / "single.jsonl";
  const Result run = lintel({"run", pipeline(), "--input", (inputs / "seq_2").string(), "--output",
                             single.string(), "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(single), one.at("seq_2/results.jsonl"));
  // No wall-clock field in the results: every line has exactly the schema's keys.
  for (const auto& line : read_lines(dir.path() / "j1" / "seq_0" / "results.jsonl")) {
    const auto record = nlohmann::json::parse(line);
    for (const auto& [key, value] : record.items())
      EXPECT_TRUE(key == "frame" || key == "t" || key == "source" || key == "frame_id" ||
                  key == "doors" || key == "doorways" || key == "handles" || key == "boxes" ||
                  key == "cloud")
          << key;
  }
}

TEST(Batch, ShardsMergedEqualTheUnshardedRun) {
  TempDir dir;
  const fs::path inputs = datasets(5, /*corrupt=*/false);
  ASSERT_EQ(lintel(batch_args(inputs, dir.path() / "all", 2)).exit_code, 0);
  // Two shards into separate folders (as on nodes without a shared folder).
  for (int i = 0; i < 2; ++i) {
    auto args = batch_args(inputs, dir.path() / ("shard" + std::to_string(i)), 1);
    args.push_back("--shard");
    args.push_back(std::to_string(i) + "/2");
    ASSERT_EQ(lintel(args).exit_code, 0);
  }
  // Shard 0 has items 0, 2, 4; shard 1 has 1, 3.
  EXPECT_EQ(statuses(dir.path() / "shard0" / "manifest.shard-0-of-2.json").size(), 3u);
  EXPECT_EQ(statuses(dir.path() / "shard1" / "manifest.shard-1-of-2.json").size(), 2u);
  EXPECT_TRUE(statuses(dir.path() / "shard1" / "manifest.shard-1-of-2.json").count("seq_3"));

  // Merging only one shard is refused, naming the missing one.
  Result partial = lintel(
      {"batch-merge", (dir.path() / "shard0").string(), "--out", (dir.path() / "m").string()});
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("shard(s) 1/2"), std::string::npos) << partial.err;

  const fs::path merged = dir.path() / "merged";
  const Result m = lintel({"batch-merge", (dir.path() / "shard0").string(),
                           (dir.path() / "shard1").string(), "--out", merged.string()});
  EXPECT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(results(merged), results(dir.path() / "all"));
  const auto manifest = read_json(merged / "manifest.json");
  EXPECT_EQ(manifest["items"].size(), 5u);
  EXPECT_EQ(manifest["fingerprint"],
            read_json(dir.path() / "all" / "manifest.json")["fingerprint"]);
  // The merged folder is a complete run: resuming it does nothing.
  const Result resume = lintel(batch_args(inputs, merged, 2));
  EXPECT_EQ(resume.exit_code, 0) << resume.err;
  EXPECT_NE(resume.err.find("0 ok, 5 already done"), std::string::npos) << resume.err;
}

TEST(Batch, ChangedParametersAreRefusedUnlessForced) {
  TempDir dir;
  const fs::path inputs = datasets(3, /*corrupt=*/false);
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(lintel(batch_args(inputs, out, 2)).exit_code, 0);
  auto changed = batch_args(inputs, out, 2);
  changed.push_back("--var");
  changed.push_back("min_width_m=0.7");
  const Result refused = lintel(changed);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("different pipeline, parameters"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("min_width_m=0.7"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  for (const auto& [name, s] : statuses(out / "manifest.json"))
    EXPECT_EQ(s, "ok") << "left untouched";

  changed.push_back("--force");
  const Result forced = lintel(changed);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  for (const auto& [name, s] : statuses(out / "manifest.json"))
    EXPECT_EQ(s, "ok") << "redone, not skipped";
}

// Included pipeline files are part of the fingerprint: editing one is a different pipeline,
// even though the top-level file is unchanged.
TEST(Batch, ChangedIncludedFileIsRefused) {
  TempDir dir;
  const fs::path inputs = datasets(3, /*corrupt=*/false);
  const fs::path main =
      dir.write("main.yaml",
                "version: 1\nsource:\n  id: input\n  type: io.pcd_source\n"
                "  params: {point_type: xyz}\nnodes:\n"
                "  - id: to_base\n    type: cloud.transform\n"
                "    inputs: {cloud: input.cloud, transform: input.T_base_sensor}\n"
                "  - include: detect.yaml\n"
                "outputs:\n  doorways: detect.doorways\n");
  const std::string detect =
      "version: 1\nnodes:\n  - id: detect\n    type: doorway.detect\n"
      "    params: {min_width_m: 0.82}\n"
      "    inputs: {cloud: to_base.cloud, T_base_sensor: input.T_base_sensor}\n";
  dir.write("detect.yaml", detect);
  const fs::path out = dir.path() / "out";
  const std::vector<std::string> args = {"batch", main.string(), "--inputs", inputs.string(),
                                         "--out", out.string(),  "--quiet"};
  const Result first = lintel(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const Result again = lintel(args);
  EXPECT_EQ(again.exit_code, 0) << "unchanged: resumes, skipping everything\n" << again.err;

  std::string edited = detect;
  edited.replace(edited.find("0.82"), 4, "0.70");
  dir.write("detect.yaml", edited);
  const Result refused = lintel(args);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("different pipeline, parameters"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("includes"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("detect.yaml"), std::string::npos) << refused.err;
}

TEST(Batch, BadArgumentsGiveClearErrors) {
  TempDir dir;
  const fs::path inputs = datasets(3, /*corrupt=*/false);
  auto args = batch_args(inputs, dir.path() / "out", 1);
  args.push_back("--shard");
  args.push_back("3/2");
  Result r = lintel(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard 3/2: I must be in 0..1"), std::string::npos) << r.err;

  args.back() = "1of2";
  r = lintel(args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("expected I/N"), std::string::npos) << r.err;

  r = lintel(batch_args(dir.path() / "missing", dir.path() / "out", 1));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing: no such file or folder"), std::string::npos) << r.err;

  fs::create_directories(dir.path() / "empty");
  r = lintel(batch_args(dir.path() / "empty", dir.path() / "out", 1));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no items"), std::string::npos) << r.err;

  // A list file: relative paths resolve against its folder; two items with one name clash.
  const fs::path list = dir.write("list.txt", "# two datasets\n" + (inputs / "seq_0").string() +
                                                  "\n" + (inputs / "seq_1").string() + "\n\n");
  r = lintel(batch_args(list, dir.path() / "from_list", 2));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(statuses(dir.path() / "from_list" / "manifest.json").size(), 2u);
  const fs::path twice = dir.write(
      "twice.txt", (inputs / "seq_0").string() + "\n" + (inputs / "seq_0").string() + "\n");
  r = lintel(batch_args(twice, dir.path() / "twice", 1));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("two items are named 'seq_0'"), std::string::npos) << r.err;

  // A pipeline mistake is reported once, before any item runs.
  auto bad = batch_args(inputs, dir.path() / "bad", 1);
  bad.push_back("--set");
  bad.push_back("detect.no_such_param=1");
  r = lintel(bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_param"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "bad" / "manifest.json"));
}

}  // namespace
}  // namespace lintel::testing::batch
