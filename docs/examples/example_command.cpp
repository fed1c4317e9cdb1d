// docs/examples/example_command.cpp: a sub-command, "hello" (hydra-fourier hello NAME).
#include <cstdio>

#include "tools/command.h"

namespace hf {
namespace {

struct HelloCommand : Command {
  int run(int argc, char** argv) override {  // argv[0] is "hello"
    if (argc != 2) {
      std::fprintf(stderr, "usage: hydra-fourier hello NAME\n");
      return 2;
    }
    std::printf("hello, %s\n", argv[1]);
    return 0;
  }
};

}  // namespace
HF_REGISTER_COMMAND(HelloCommand, "hello", "print a greeting (example)");
}  // namespace hf
