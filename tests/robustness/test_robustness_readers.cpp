// Readers on bad input, and regression tests for the inputs the fuzzers found (fuzz/,
// docs/robustness.md "Findings"). Each finding's test feeds the exact failing bytes (or
// their essence) and checks for the clean error the reader now gives.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "graph/testing.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"
#include "nodes/io/pcd_load.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {
namespace {

const graph::Registry& registry() {
  return io_registry();
}

// io.dataset_source `repeat` (the soak test's way to 100,000 frames): frame numbers continue
// past the last one, sources are marked with the pass, and size() counts every pass.
TEST(DatasetSourceRepeat, PlaysTheDatasetAgainWithContinuingFrameNumbers) {
  graph::SourceHarness source(
      registry(), "io.dataset_source",
      std::string("{path: ") + LINTEL_SOURCE_DIR + "/examples/doorway_scan, repeat: 3}");
  ASSERT_EQ(source.size(), std::optional<std::size_t>(9));
  std::vector<std::int64_t> frames;
  std::vector<std::string> sources;
  while (source.next()) {
    frames.push_back(source.frame().frame);
    sources.push_back(source.frame().source);
    EXPECT_GT(source.output<CloudXYZ>("cloud")->size(), 1000u);
  }
  EXPECT_EQ(frames, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(sources[0], "cloud/000000.pcd");
  EXPECT_EQ(sources[4], "cloud/000001.pcd#1");
  EXPECT_EQ(sources[8], "cloud/000002.pcd#2");
}

TEST(DatasetReader, ZeroFocalLengthNamesFileLineAndKey) {
  TempDir dir;
  const auto file = dir.write("sensor.yaml", R"(format: lintel-dataset
version: 1
sensors:
  color:
    frame: camera
    T_base_sensor: {xyz: [0, 0, 1], rpy_deg: [0, 0, 0]}
    intrinsics: {fx: 0, fy: 500, cx: 320, cy: 240, width: 640, height: 480}
)");
  try {
    io::read_sensor_yaml(file);
    FAIL() << "fx 0 accepted";
  } catch (const io::DatasetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sensor.yaml:7"), std::string::npos) << what;
    EXPECT_NE(what.find("fx must be > 0"), std::string::npos) << what;
  }
}

// Fuzz finding 1 (fuzz_pcd, crash-9023825e): a PCD with POINTS 0 made PCL's
// fromPCLPointCloud2 bind a reference to the null data of the empty point vector (UBSan:
// "reference binding to null pointer of type 'pcl::PointXYZ'"). It now loads as an empty cloud.
TEST(FuzzFindings, EmptyPcdLoadsAsAnEmptyCloud) {
  TempDir dir;
  const auto file = dir.write("empty.pcd",
                              "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                              "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  const graph::Packet packet = io::load_pcd(file, io::PointType::XYZ);
  const auto cloud = graph::packet_as<CloudXYZ>(packet, "cloud");
  EXPECT_EQ(cloud->size(), 0u);
  EXPECT_THROW(io::load_pcd(file, io::PointType::XYZI), graph::NodeError);  // no intensity
}

// The header of fuzz findings 2 and 3: three xyz points, binary_compressed.
const std::string kCompressedHeader =
    "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary_compressed\n";

std::string from_hex(const std::string& hex) {
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return bytes;
}

std::string load_error(const std::filesystem::path& file) {
  try {
    io::load_pcd(file, io::PointType::XYZ);
  } catch (const graph::NodeError& e) {
    return e.what();
  }
  return "";
}

// Fuzz finding 2 (fuzz_pcd, crash-cde02d77, with its VIEWPOINT line repaired: the strict header
// check of findings 6 and 7 refuses the mangled one on its own): COUNT 2 1 1 makes a point 16
// bytes, but the binary_compressed block says 36 bytes for 3 points; PCL warned ("Data
// corruption?") and went on to unpack 48 bytes from a 36-byte buffer (ASan heap-buffer-overflow
// in memcpy under PCDReader::readBodyBinary). The declared size must now match the header, and
// the LZF stream must decode to exactly that many bytes.
TEST(FuzzFindings, CompressedBlockOfTheWrongSizeIsRejected) {
  TempDir dir;
  const auto file = dir.write(
      "overflow.pcd",
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary_compressed\n" +
          from_hex("26000000240000001f00ffffffffffffffff00003f000000400000a0400000803e0000404000"
                   "00c04003000080bf"));
  const std::string error = load_error(file);
  EXPECT_NE(error.find("overflow.pcd: corrupt PCD file (binary_compressed block holds 36 bytes, "
                       "the header's 3 points need 48)"),
            std::string::npos)
      << error;
}

// An LZF back-reference before the start of the output is refused before PCL sees it.
TEST(FuzzFindings, MalformedCompressedStreamIsRejected) {
  TempDir dir;
  // 36 bytes declared; the stream starts with a back-reference (ctrl 0x40) into nothing.
  const auto file = dir.write("bad_lzf.pcd", kCompressedHeader + from_hex("0400000024000000400300"
                                                                          "0000"));
  const std::string error = load_error(file);
  EXPECT_NE(error.find("bad_lzf.pcd: corrupt PCD file (bad binary_compressed data)"),
            std::string::npos)
      << error;
}

// Fuzz finding 3 (fuzz_pcd, timeout-ca3f3ca8): the block claimed 301,989,924 bytes
// uncompressed for three points; PCL allocated and cleared that much (a timeout under ASan, a
// memory bomb in general). The declared size must now equal POINTS x the point size.
TEST(FuzzFindings, CompressedBlockSizeMustMatchTheHeader) {
  TempDir dir;
  const auto file = dir.write(
      "huge.pcd", kCompressedHeader + from_hex("26000000240000121f0000803f000080400000003f0000"
                                               "00400000a0400000803e000040400000c04003000080bf"));
  const std::string error = load_error(file);
  EXPECT_NE(error.find("huge.pcd: corrupt PCD file (binary_compressed block holds 301989924 "
                       "bytes, the header's 3 points need 36)"),
            std::string::npos)
      << error;
}

// Fuzz finding 4 (fuzz_pcd, crash-d52f76bd): `SIZE -4 4 4` made PCL's ASCII reader segfault
// (ASan SEGV in PCDReader::readBodyASCII). Field sizes must be 1, 2, 4 or 8.
TEST(FuzzFindings, NegativeFieldSizeIsRejected) {
  TempDir dir;
  const auto file = dir.write("negative.pcd",
                              "VERSION .7\nFIELDS x y z\nSIZE -4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                              "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                              "1 2 3\n0.5 -1 2\nnan nan nan\n");
  const std::string error = load_error(file);
  EXPECT_NE(error.find("negative.pcd:3: corrupt PCD header (SIZE -4: a field has 1, 2, 4 or 8 "
                       "bytes)"),
            std::string::npos)
      << error;
}

// Fuzz finding 5 (fuzz_pcd, timeout-eab4fc48), in the first version of the check above: a
// block claiming 637,534,208 compressed bytes in a 180-byte file made the check itself
// allocate that much. The block must now fit in the file before anything is allocated.
TEST(FuzzFindings, CompressedBlockLargerThanTheFileIsRejected) {
  TempDir dir;
  const auto file = dir.write(
      "long_block.pcd",
      kCompressedHeader + from_hex("00000026240000001f0000803f000080400000003f00004557500040000"
                                   "0a0400000803e0000bebfffff3fc003000080bf"));
  const std::string error = load_error(file);
  EXPECT_NE(error.find("long_block.pcd: truncated PCD file (binary_compressed block of 637534208 "
                       "bytes)"),
            std::string::npos)
      << error;
}

// Fuzz finding 6 (fuzz_pcd, crash-aacfefe8, the exact file): a field name of raw 0xff bytes
// made PCL 1.13's PCDReader::read copy from a string its readHeader had already freed (ASan
// heap-use-after-free inside libpcl_io). Field names must now be letters, digits and '_'.
TEST(FuzzFindings, FieldNameOfRawBytesIsRejected) {
  TempDir dir;
  const auto file = dir.write(
      "raw_name.pcd",
      "VERSION .7\nFIELDS x y " + std::string(15, '\xff') +
          "z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
          "POINTS 1\nDATA binary\nFIELDSxVIEWPOII" +
          from_hex("0000000000000000f03f000000000000000040000000000000000840"));
  const std::string error = load_error(file);
  EXPECT_NE(error.find("raw_name.pcd:2: corrupt PCD header (FIELDS must be 1 to 1024 names of "
                       "letters, digits and '_')"),
            std::string::npos)
      << error;
}

// Fuzz finding 7 (fuzz_pcd, crash-bb884f31, the exact file): a second, mangled SIZE line after
// WIDTH ("SIZE 4HEIG0 0 0") changed the field sizes after PCL had sized its point buffer from
// the first (ASan heap-buffer-overflow in fromPCLPointCloud2). A keyword given twice, and a
// value that is not a whole number, are now header errors with their line.
TEST(FuzzFindings, RepeatedOrMangledHeaderLinesAreRejected) {
  TempDir dir;
  const auto file =
      dir.write("twice.pcd",
                "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                "VIEWPOINT 0 0 0 1S x y z\nSIZE 4HEIG0 0 0\nPOINTS 3\nDATA ascii\n1 2 3\n0.5 -1`2\n"
                "nan nan nan\n");
  std::string error = load_error(file);
  EXPECT_NE(error.find("twice.pcd:8: corrupt PCD header (VIEWPOINT must be 7 numbers)"),
            std::string::npos)
      << error;
  const auto repeated = dir.write(
      "repeated.pcd",
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nSIZE 8 8 8\nPOINTS 3\nDATA ascii\n1 2 3\n0.5 -1 2\nnan nan nan\n");
  error = load_error(repeated);
  EXPECT_NE(error.find("repeated.pcd:9: corrupt PCD header (SIZE given twice)"), std::string::npos)
      << error;
  const auto mangled = dir.write(
      "mangled.pcd",
      "VERSION .7\nFIELDS x y z\nSIZE 4HEIG0 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3\n0.5 -1 2\nnan nan nan\n");
  error = load_error(mangled);
  EXPECT_NE(error.find("mangled.pcd:3: corrupt PCD header (SIZE value '4HEIG0' is not an "
                       "integer)"),
            std::string::npos)
      << error;
}

// Fuzz finding 8 (fuzz_pcd, crash-d720e113, the exact file): a header starting with "\r\n\r\r"
// made PCL 1.13's PCDReader::read dereference null (ASan SEGV inside libpcl_io); a single
// "\r\n" line before VERSION is enough. Blank lines other than empty ones, and lines starting
// with white space, are now header errors; CRLF line ends still load.
TEST(FuzzFindings, CarriageReturnLineIsRejected) {
  TempDir dir;
  const std::string body =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "VIEWPOINT 0 3 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n";
  std::string error = load_error(
      dir.write("found.pcd",
                "\r\n\r\rVERSION .7\nFIELDS x yQQQQ z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                "WIDTH 0\nHEIGHT 2\nVIEWPOINT 0 3 0 1 0 0 0\nPOINTS 0\nDATA ascii\n"));
  EXPECT_NE(error.find("found.pcd:1: corrupt PCD header (a line is blank or starts with white "
                       "space)"),
            std::string::npos)
      << error;
  error = load_error(dir.write("indented.pcd", " " + body));
  EXPECT_NE(error.find("indented.pcd:1: corrupt PCD header (a line is blank"), std::string::npos)
      << error;
  const auto empty_lines = dir.write("empty_lines.pcd", "\n# comment\n\n" + body);
  EXPECT_EQ(graph::packet_as<CloudXYZ>(io::load_pcd(empty_lines, io::PointType::XYZ), "c")->size(),
            1u);
  std::string crlf = body;
  for (std::size_t at = crlf.find('\n'); at != std::string::npos; at = crlf.find('\n', at + 2))
    crlf.replace(at, 1, "\r\n");
  const auto windows = dir.write("crlf.pcd", crlf);
  const auto cloud = graph::packet_as<CloudXYZ>(io::load_pcd(windows, io::PointType::XYZ), "c");
  ASSERT_EQ(cloud->size(), 1u);
  EXPECT_FLOAT_EQ((*cloud)[0].z, 3.0f);
}

// Fuzz finding 9 (fuzz_pcd, crash-3e16423d, the exact file): binary data whose first line
// starts with "FIELDS". PCL 1.13's reader does not stop at DATA; it reads on while lines look
// like header (by prefix, skipping empty lines), so the data redefined the fields (ASan
// allocation-size-too-big, and earlier heap-use-after-free, in PCDReader::read). Such data is
// now refused; binary data that does not look like header still loads.
TEST(FuzzFindings, DataThatPclWouldReadAsHeaderIsRejected) {
  TempDir dir;
  const std::string header =
      "VERSION .7\nFIELDS x y z\nSIZE 8 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary\n";
  std::string error = load_error(dir.write(
      "found.pcd",
      header + "FIELDS" +
          from_hex(
              "0000000065a5f5d9ffffffdbc43b3b4649454c532e0a204f364e494649454c44532078565f5f5f5f"
              "5f5f5f5f4445203320340000803e000040400000c04003000080bf")));
  EXPECT_NE(error.find("found.pcd: corrupt PCD file (the data after the DATA line starts with "
                       "'FIELDS', which PCL would read as more header)"),
            std::string::npos)
      << error;
  error = load_error(dir.write("after_blank.pcd", header + "\n\n  SIZE" + std::string(44, 'a')));
  EXPECT_NE(error.find("starts with 'SIZE'"), std::string::npos) << error;
  // Binary data starting with '#' (0x23, e.g. the first byte of a float) is a comment to PCL,
  // which then reads on: it loads (found by the batch benchmark on simulated clouds).
  const std::string hash_first = "#" + from_hex("0a0000000000f03f00000040000040") +
                                 from_hex("000000000000f03f0000004000004040") +
                                 from_hex("000000000000f03f0000004000004040");
  const auto commented = dir.write("hash_first.pcd", header + hash_first);
  EXPECT_EQ(graph::packet_as<CloudXYZ>(io::load_pcd(commented, io::PointType::XYZ), "c")->size(),
            3u);
  error = load_error(dir.write("hash_then_size.pcd", header + "#\nSIZE" + std::string(43, 'a')));
  EXPECT_NE(error.find("starts with 'SIZE'"), std::string::npos) << error;
  // 3 points of 16 bytes: x = 1.0 (double), y = 2, z = 3 (float), no newline in the data.
  std::string point = from_hex("000000000000f03f0000004000004040");
  const auto file = dir.write("binary.pcd", header + point + point + point);
  const auto cloud = graph::packet_as<CloudXYZ>(io::load_pcd(file, io::PointType::XYZ), "c");
  ASSERT_EQ(cloud->size(), 3u);
  EXPECT_FLOAT_EQ((*cloud)[2].x, 1.0f);
  EXPECT_FLOAT_EQ((*cloud)[2].z, 3.0f);
}

// The header's promises are checked against the file before PCL allocates for them: counts
// that do not match FIELDS, WIDTH x HEIGHT other than POINTS, a float of 2 bytes, and more
// binary points than bytes in the file.
TEST(FuzzFindings, HeaderThatDisagreesWithItselfOrTheFileIsRejected) {
  TempDir dir;
  const std::string head = "VERSION .7\nFIELDS x y z\n";
  const std::string tail = "VIEWPOINT 0 0 0 1 0 0 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "SIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       ":3: corrupt PCD header (SIZE has 2 values for 3 fields)"},
      {head + "SIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\n" + tail + "POINTS 3\nDATA ascii\n",
       ":9: corrupt PCD header (WIDTH x HEIGHT = 2 but POINTS 3)"},
      {head + "SIZE 2 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       ":7: corrupt PCD header (field 1 is TYPE F with SIZE 2, floats have 4 or 8 bytes)"},
      {head + "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1048576\nWIDTH 1000\nPOINTS 1000\nDATA "
              "binary\n0123456789",
       ": truncated PCD file (the header's 1000 points need at least 4194312000 bytes of binary "
       "data, the file has 10)"},
      {head + "SIZE 4 4 4\nTYPE F F F\nWIDTH 100\nPOINTS 100\nDATA ascii\n1 2 3\n",
       ": truncated PCD file (the header's 100 points need at least 300 bytes of ascii data, the "
       "file has 6)"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto file = dir.write("case" + std::to_string(i) + ".pcd", cases[i].first);
    const std::string error = load_error(file);
    EXPECT_NE(error.find("case" + std::to_string(i) + ".pcd" + cases[i].second), std::string::npos)
        << error;
  }
}

// A valid binary_compressed file (LZF literal runs, fields stored one after the other) still
// loads, with its values.
TEST(FuzzFindings, ValidCompressedPcdStillLoads) {
  const auto file =
      std::filesystem::path(LINTEL_SOURCE_DIR) / "fuzz/corpus/fuzz_pcd/binary_compressed_xyz.pcd";
  const auto cloud = graph::packet_as<CloudXYZ>(io::load_pcd(file, io::PointType::XYZ), "cloud");
  ASSERT_EQ(cloud->size(), 3u);
  EXPECT_FLOAT_EQ((*cloud)[1].x, 4.0f);
  EXPECT_FLOAT_EQ((*cloud)[2].z, -1.0f);
}

}  // namespace
}  // namespace lintel::testing
