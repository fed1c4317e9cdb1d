// The executable's promise (docs/cli.md --seed): separate runs of the same command with the same
// seed, with 1 and with 2 threads, write the same image bit for bit (the EXRs differ only in their
// capDate). The scene has AmbOcc textures in nested blend masks (scenes/cornell/cornell_ao_blend.xml),
// whose rays were once keyed by the texture's address: then every run (ASLR) gave another image.
#include "cli_util.h"

namespace hf::test {
namespace {

struct CliDeterminism : CliTest {};

TEST_F(CliDeterminism, SeparateRunsWithOneAndTwoThreadsWriteTheSameImage) {
  const std::string scene = quote(kSrc + "/scenes/cornell/cornell_ao_blend.xml");
  const std::string common = "-in " + scene + " -width 32 -height 32 -spp 2 --quiet";
  for (const char* run1 : {"a1", "b2", "c1"}) {
    const std::string threads(1, run1[1]);
    Result r = run(common + " --seed 5 --threads " + threads + " -out " + run1 + ".exr");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (const char* other : {"b2.exr", "c1.exr"}) {
    Result c = run(std::string("compare a1.exr ") + other + " --exact");
    EXPECT_EQ(c.status, 0) << other << ": " << c.out << c.err;
  }
  // The comparison can fail: another seed is another image.
  ASSERT_EQ(run(common + " --seed 6 --threads 2 -out d2.exr").status, 0);
  EXPECT_EQ(run("compare a1.exr d2.exr --exact").status, 1);
}

}  // namespace
}  // namespace hf::test
