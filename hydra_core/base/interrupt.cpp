#include "hydra_core/base/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace hf::interrupt {
namespace {

std::atomic<int> gStop{0};
std::atomic<int> gCount{0};
const char* gProgram = "hydra-fourier";
bool gInstalled = false;

constexpr int kSlots = 16;
constexpr size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 registered
  char path[kPathMax];
};
Slot gSlots[kSlots];

// One write(2) per message (messages of nested signals do not interleave); async-signal-safe.
void say(const char* a, const char* b, const char* c) {
  char buf[512];
  size_t n = 0;
  for (const char* s : {a, b, c})
    for (; *s && n < sizeof buf - 1; ++s) buf[n++] = *s;
  ssize_t r = ::write(STDERR_FILENO, buf, n);
  (void)r;
}

void handler(int sig) {
  const int n = gCount.fetch_add(1) + 1;
  if (n == 1) {
    int expected = 0;
    gStop.compare_exchange_strong(expected, sig);
    say("\n", gProgram,
        sig == SIGTERM ? ": SIGTERM: stopping after the pass in flight and writing what has been rendered (marked "
                         "partial); signal again to quit at once without writing\n"
                       : ": interrupted: stopping after the pass in flight and writing what has been rendered "
                         "(marked partial); interrupt again to quit at once without writing\n");
    return;
  }
  for (Slot& s : gSlots)
    if (s.state.load() == 2) ::unlink(s.path);
  say(gProgram, ": second signal: quitting at once; nothing written (earlier output files are untouched)\n", "");
  ::_exit(128 + sig);
}

}  // namespace

void installHandlers(const char* program) {
  if (program) gProgram = program;
  if (gInstalled) return;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  gInstalled = true;
}

void uninstallHandlers() {
  if (!gInstalled) return;
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  gInstalled = false;
}

int stopSignal() { return gStop.load(); }
void requestStop(int sig) {
  int expected = 0;
  gStop.compare_exchange_strong(expected, sig);
}
void clearStop() {
  gStop.store(0);
  gCount.store(0);
}

int registerTempFile(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (gSlots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(gSlots[i].path, path.c_str(), path.size() + 1);
      gSlots[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregisterTempFile(int slot) {
  if (slot >= 0 && slot < kSlots) gSlots[slot].state.store(0);
}

}  // namespace hf::interrupt
