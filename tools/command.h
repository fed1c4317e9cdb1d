// Sub-commands of the hydra-fourier executable ("validate", "compare", "spectrum", ...): each one a
// class in its own tools/*_command.cpp, registered by name in one line,
//   HF_REGISTER_COMMAND(ValidateCommand, "validate", "one-line description");
// main() runs the command named by the first argument (docs/cli.md#sub-commands).
#pragma once
#include "hydra_core/base/registry.h"

namespace hf {

struct Command {
  virtual ~Command() = default;
  virtual int run(int argc, char** argv) = 0;  // argv[0] is the command name
};
using CommandRegistry = Registry<Command>;
#define HF_REGISTER_COMMAND(CLASS, NAME, DESC) HF_REGISTER(::hf::CommandRegistry, CLASS, NAME, DESC)

}  // namespace hf
