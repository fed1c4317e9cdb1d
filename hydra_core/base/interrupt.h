// Interrupt-safe rendering (docs/cli.md, "Progressive rendering, interrupts, time limits, checkpoints"):
//  * the first SIGINT/SIGTERM only sets a stop request: the render finishes the pass in flight,
//    writes what it has (marked partial) and exits with status kExitInterrupted;
//  * a second one exits at once with status 128 + signal, after removing the temporary files of
//    writes in progress (registered below), so any previous output file is left untouched.
// Everything a handler does is async-signal-safe (atomics, write, unlink, _exit).
#pragma once
#include <string>

namespace hf::interrupt {

constexpr int kExitInterrupted = 3;  // stopped by a signal; the partial image was written

// Installs the handlers for SIGINT and SIGTERM (idempotent). `program` prefixes the messages.
void installHandlers(const char* program);
// Restores the default actions.
void uninstallHandlers();
// The signal number of the first stop request (0: none).
int stopSignal();
inline bool stopRequested() { return stopSignal() != 0; }
// For tests and for callers that stop for their own reasons: as if `sig` had arrived once.
void requestStop(int sig);
void clearStop();

// Temporary files of writes in progress: removed by the immediate exit. Returns a slot (-1 when all
// slots are taken; the file is then simply not removed).
int registerTempFile(const std::string& path);
void unregisterTempFile(int slot);

}  // namespace hf::interrupt
