// A libFuzzer target: compiled once per reader with HF_FUZZ_TARGET="<name>" (fuzz/CMakeLists.txt),
// it feeds each input to that reader's entry in fuzz_entries.h. A crash, a sanitizer report, an
// exception other than hf::Error or a broken contract (the entry's `violation`) is a finding.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_entries.h"
#include "hydra_core/shading/spectral_texture.h"

namespace {
const hf::fuzz::Target* gTarget = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  gTarget = hf::fuzz::findTarget(HF_FUZZ_TARGET);
  if (!gTarget) {
    std::fprintf(stderr, "fuzz target '%s' is not in fuzz_entries.h\n", HF_FUZZ_TARGET);
    std::abort();
  }
  OIIO::attribute("threads", 1);          // deterministic, no thread pool per input
  OIIO::attribute("exr_threads", 1);
  hf::setTextureMemoryLog(nullptr);
  if (std::string(HF_FUZZ_TARGET) == "scene_xml") hf::fuzz::detail::sceneFiles();  // load once, before fuzzing
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  hf::fuzz::Outcome o = gTarget->run(bytes);  // any exception but hf::Error escapes: a finding
  if (!o.violation.empty()) {
    std::fprintf(stderr, "CONTRACT VIOLATION (%s): %s\n", HF_FUZZ_TARGET, o.violation.c_str());
    std::abort();
  }
  return 0;
}
