// Numbers as text with round-trip precision (%.9g): what messages print and what the scene writer
// (scene_io/scene_description.h) writes and the readers parse back to the same float.
#pragma once
#include <string>

namespace hf {

std::string formatFloat(float v);
std::string formatFloats(const float* v, int n);  // space-separated

}  // namespace hf
