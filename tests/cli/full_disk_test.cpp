// End-to-end: an output that does not fit on the disk (an image, a CSV, a
// checkpoint) ends the command with one error naming the file, and the
// previous file stays as it was. The full disk is stood in for by the
// shell's file-size limit (ulimit -f, with SIGXFSZ ignored: writes past it
// fail with EFBIG); tests/engine/atomic_file_full_disk_test.cpp fills a real
// tmpfs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "cli/cli_runner.h"

namespace penumbra::test {
namespace {

namespace fs = std::filesystem;

const std::string kCornell = sourcePath("scenes/cornell-box.json");

/// The CLI run with files limited to `kilobytes` (ulimit counts 512-byte blocks).
CliResult runWithFileSizeLimit(int kilobytes, const std::string& arguments) {
  const std::string command = "trap '' XFSZ; ulimit -f " + std::to_string(2 * kilobytes) + "; exec " +
                              std::string(PENUMBRA_CLI) + " " + arguments;
  CliResult result;
  FILE* pipe = popen(("sh -c \"" + command + "\" 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

int linesWith(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(FullDisk, AnImageThatDoesNotFitKeepsThePreviousOne) {
  TempDir dir("full-disk-image");
  for (const std::string name : {"out.pfm", "out.png", "out.exr"}) {
    const fs::path out = dir / name;
    std::ofstream(out, std::ios::binary) << "the previous image";
    // 200 x 150 pixels: 360 kB as PFM, tens of kB as PNG or EXR, past 8 kB either way.
    const CliResult r = runWithFileSizeLimit(8, "render " + kCornell + " -o " + out.string() +
                                                    " --integrator raycast --spp 1 --resolution 200x150 -q");
    EXPECT_EQ(r.exitCode, 1) << name << r.output;
    EXPECT_EQ(linesWith(r.output, "cannot write '" + out.string() + "': File too large"), 1) << r.output;
    EXPECT_EQ(readBytes(out), "the previous image") << name;
  }
}

TEST(FullDisk, ACsvOrACheckpointThatDoesNotFitKeepsThePreviousOne) {
  TempDir dir("full-disk-radiosity");
  const std::string solve = "radiosity " + kCornell +
                            " --form-factors hemicube --hemicube-resolution 32 --max-element-area 20000 -q";
  const fs::path patches = dir / "patches.csv";
  std::ofstream(patches, std::ios::binary) << "the previous patches";
  CliResult r = runWithFileSizeLimit(2, solve + " --patches " + patches.string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_EQ(linesWith(r.output, "cannot write '" + patches.string() + "': File too large"), 1) << r.output;
  EXPECT_EQ(readBytes(patches), "the previous patches");

  // Stopped at iteration 0, the report is one row and fits; the checkpoint of B does not.
  const fs::path report = dir / "report.csv", checkpoint = dir / "report.csv.penumbra-checkpoint";
  std::ofstream(checkpoint, std::ios::binary) << "the previous checkpoint";
  ::setenv("PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS", "0", 1);
  r = runWithFileSizeLimit(2, solve + " --report " + report.string());
  ::unsetenv("PENUMBRA_TEST_INTERRUPT_AFTER_ITERATIONS");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_EQ(linesWith(r.output, "cannot write '" + checkpoint.string() + "': File too large"), 1) << r.output;
  EXPECT_EQ(readBytes(checkpoint), "the previous checkpoint");
  EXPECT_NE(readBytes(report).find("iteration,residual"), std::string::npos);

  // A periodic checkpoint that does not fit: one warning, and the solve goes on to its outputs.
  fs::remove(checkpoint);
  r = runWithFileSizeLimit(2, solve + " --report " + report.string() + " --checkpoint-every 0.000001");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(linesWith(r.output, "cannot write '" + checkpoint.string() + "': File too large (the solve goes on)"), 1)
      << r.output;
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_GT(linesWith(readBytes(report), "\n"), 3);
}

}  // namespace
}  // namespace penumbra::test
