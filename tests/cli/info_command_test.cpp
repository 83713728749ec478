// End-to-end: `penumbra info` counts every kind of object a scene holds.
#include <gtest/gtest.h>

#include "cli/cli_runner.h"

namespace penumbra::test {
namespace {

std::string objectsLine(const std::string& output) {
  const std::size_t start = output.find("objects ");
  if (start == std::string::npos) return {};
  return output.substr(start, output.find('\n', start) - start);
}

TEST(InfoCommand, CountsCsgSolidsAndTheirLeaves) {
  // scenes/csg.json: a floor quad and four solids of 2 + 2 + 5 + 6 leaves.
  CliResult r = runCli("info " + sourcePath("scenes/csg.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(objectsLine(r.output),
            "objects      1 polygons, 0 analytic shapes, 4 CSG solids of 15 leaves, 0 mesh instances of 0 meshes")
      << r.output;
}

TEST(InfoCommand, ASceneWithoutCsgSaysNone) {
  CliResult r = runCli("info " + sourcePath("scenes/cornell-box.json"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(objectsLine(r.output).find(" 0 CSG solids of 0 leaves,"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace penumbra::test
