// The resource estimate of a render (docs/cli.md#memory): the memory available to the process
// (/proc/meminfo, the cgroup's limit, RLIMIT_AS/RLIMIT_DATA) and the check, before anything large
// is allocated, that the integrator's estimate and the output image fit into it.
#pragma once
#include <cstdint>
#include <string>

#include "hydra_core/render/integrator.h"
#include "hydra_core/render/scene.h"
#include "tools/render_driver.h"

namespace hf::cli {

// Bytes available to this process now: the least of MemAvailable, the cgroup's limit minus its
// usage, and RLIMIT_AS / RLIMIT_DATA minus what is mapped. `source` names the binding limit.
uint64_t availableMemory(std::string* source);
// "1.5 GiB", "320.0 MiB".
std::string formatBytes(uint64_t bytes);
// "8G", "512M", "100k", "123456" (bytes); false when malformed.
bool parseBytes(const std::string& s, uint64_t& bytes);

// Fails (hf::Error, one line per item) when the render's estimated memory (the integrator's
// estimateMemory and the output image) exceeds job.maxMemory, or the available memory without it.
void checkMemory(const Scene& scene, const Integrator& integ, const RenderOptions& opt, const RenderJob& job);

}  // namespace hf::cli
