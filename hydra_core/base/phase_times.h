// Where a run's time goes (docs/cli.md#output-and-summary): seconds per named phase ("load",
// "textures", "acceleration", "prepare", "render", "write", ...), one process-wide record.
//
//   { PhaseScope p("textures"); decode(); }     // adds the block's time to "textures"
//
// Scopes nest exclusively: a scope entered inside another (on the same thread) adds its time to its
// own name and that time is subtracted from the enclosing scope, so the phases never count a second
// twice and their sum is the wall time the scopes covered. Scopes are meant for serial call sites
// (a few per run, not per pixel or per parallel task): entering and leaving one takes a mutex.
//
// Progress: with a sink installed (setProgressSink), a phase that has run for more than a second
// gets one line "NAME ... (1.0 s)" and, when it ends, "NAME done in 3.4 s". Consecutive scopes of
// one name inside the same enclosing scope (a texture after a texture, with the scene reading
// between them) count as one run of that phase, which ends when a scope of another name starts
// beside it or the enclosing scope ends; a top-level run ends with its scope. A watcher thread,
// started with the first sink and stopped when the sink is removed or at exit, prints the first
// line; it sleeps until the earliest moment a running phase could reach a second.
#pragma once
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace hf {

namespace detail {
struct PhaseRun;
struct PhaseState;
}

class PhaseTimes {
 public:
  // The record every PhaseScope adds to.
  static PhaseTimes& global();

  // Adds `s` seconds to phase `name` (a new name goes after the ones already seen).
  void add(const std::string& name, double s);
  // The phases in the order their names were first seen, with their seconds.
  std::vector<std::pair<std::string, double>> entries() const;
  // Forgets every phase (scopes still open add to the new record when they end).
  void reset();

  // Where progress lines go (without the program's name); an empty function (the default) turns
  // progress off and stops the watcher thread. The sink is called from the watcher thread and from
  // the thread ending a scope, one call at a time; it must not enter a PhaseScope itself.
  static void setProgressSink(std::function<void(const std::string&)> sink);
  // The sink installed now (empty when none).
  static std::function<void(const std::string&)> progressSink();

  // The clock of the scopes, in seconds: `now` replaces the steady clock (nullptr restores it).
  // For tests, which then drive the progress lines with pollProgress().
  static void setClock(double (*now)());
  static double now();
  // What the watcher thread does when it wakes: the first line of every phase that has run for a
  // second and was not announced yet. Returns after those lines reached the sink.
  static void pollProgress();

 private:
  PhaseTimes() = default;
  friend struct detail::PhaseState;
  mutable std::mutex m_;
  std::vector<std::pair<std::string, double>> phases_;
};

// Times the enclosing block and adds it to PhaseTimes::global() under `name` (a string literal or
// another string that outlives the scope), less the time of the scopes nested inside it.
class PhaseScope {
 public:
  explicit PhaseScope(const char* name);
  ~PhaseScope();
  PhaseScope(const PhaseScope&) = delete;
  PhaseScope& operator=(const PhaseScope&) = delete;

 private:
  friend struct detail::PhaseState;
  const char* name_;
  double start_ = 0;
  double children_ = 0;     // seconds of the nested scopes that ended
  double childStart_ = -1;  // when the nested scope open now started (-1: none)
  PhaseScope* parent_ = nullptr;
  detail::PhaseRun* run_ = nullptr;       // the run of this phase this scope belongs to
  detail::PhaseRun* childRun_ = nullptr;  // the run of the scopes nested in this one
};

}  // namespace hf
