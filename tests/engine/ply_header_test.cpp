// The PLY header check that runs before assimp: assimp hangs on some
// malformed headers and allocates whatever the counts declare.
#include "engine/ply_header.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace penumbra {
namespace {

const SourceLocation kWhere{"scene.json", 3, 5};

std::string errorOf(const std::string& contents) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("penumbra-ply-" + std::to_string(::getpid()) + ".ply");
  std::ofstream(file, std::ios::binary) << contents;
  std::string message;
  try {
    checkPlyHeader(file, "m.ply", kWhere);
  } catch (const InputError& e) {
    message = e.what();
  }
  std::filesystem::remove(file);
  return message;
}

const std::string kTriangle =
    "ply\nformat ascii 1.0\ncomment one triangle\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(PlyHeader, AWellFormedHeaderPasses) { EXPECT_EQ(errorOf(kTriangle), ""); }

TEST(PlyHeader, NotPlyIsLeftToTheImporter) { EXPECT_EQ(errorOf("o cube\nv 0 0 0\n"), ""); }

// Found by fuzzing: assimp never returned from this header.
TEST(PlyHeader, AnElementCountThatIsNotANumberIsRefused) {
  std::string ply = kTriangle;
  ply.replace(ply.find("face 1"), 6, "face /4");
  const std::string m = errorOf(ply);
  EXPECT_NE(m.find("scene.json:3:5"), std::string::npos) << m;
  EXPECT_NE(m.find("m.ply: PLY header line 8"), std::string::npos) << m;
  EXPECT_NE(m.find("element face /4"), std::string::npos) << m;
}

TEST(PlyHeader, AnUnknownLineIsRefused) {
  std::string ply = kTriangle;
  ply.replace(ply.find("end_header"), 10, "end_headervertex");
  const std::string m = errorOf(ply);
  EXPECT_NE(m.find("\"end_headervertex\" is not a PLY header line"), std::string::npos) << m;
}

TEST(PlyHeader, AHeaderThatNeverEndsIsRefused) {
  const std::string m = errorOf("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  EXPECT_NE(m.find("no end_header"), std::string::npos) << m;
}

TEST(PlyHeader, CountsBeyondTheFileAreRefusedBeforeAnythingIsAllocated) {
  std::string ply = kTriangle;
  ply.replace(ply.find("vertex 3"), 8, "vertex 4000000000");
  const std::string m = errorOf(ply);
  EXPECT_NE(m.find("declares 4000000000 vertex elements, more than the 26 bytes"), std::string::npos) << m;
}

TEST(PlyHeader, ACountNearTwoToTheSixtyFourDoesNotWrap) {
  std::string ply = kTriangle;
  ply.replace(ply.find("vertex 3"), 8, "vertex 6148914691236517206");  // 2^64 / 3, rounded up
  const std::string m = errorOf(ply);
  EXPECT_NE(m.find("declares 6148914691236517206 vertex"), std::string::npos) << m;
}

TEST(PlyHeader, BinaryCountsAreCheckedByTheirTypesSizes) {
  // 3 vertices of 3 floats need 36 bytes; 35 follow.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  EXPECT_NE(errorOf(header + std::string(35, '\0')).find("declares 3 vertex elements"), std::string::npos);
  EXPECT_EQ(errorOf(header + std::string(36, '\0')), "");
}

}  // namespace
}  // namespace penumbra
