#include "hydra_core/base/phase_times.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <thread>

namespace hf {
namespace detail {

// Consecutive scopes of one name inside one enclosing scope (or one top-level scope).
struct PhaseRun {
  std::string name;
  double done = 0;             // exclusive seconds of the run's scopes that ended
  PhaseScope* open = nullptr;  // the run's scope open now
  bool announced = false;      // its "NAME ... (t s)" line went out
};

namespace {

std::atomic<double (*)()> gClock{nullptr};
thread_local PhaseScope* tTop = nullptr;  // the innermost open scope of this thread

std::string oneDecimal(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", s);
  return b;
}

}  // namespace

struct PhaseState {
  std::mutex m;  // guards the members below and the fields of every open PhaseScope
  std::vector<PhaseRun*> live;
  std::function<void(const std::string&)> sink;
  bool sinkOn = false;
  std::mutex print;  // one sink call at a time, in the order the lines were decided
  std::thread watcher;
  std::condition_variable cv;
  bool stop = false;

  static PhaseState& get() {
    static PhaseState s;
    return s;
  }
  ~PhaseState() {
    std::unique_lock<std::mutex> l(m);
    stopWatcher(l);
  }

  // Seconds a scope has added to its own phase so far (not counting its nested scopes).
  static double ownSeconds(const PhaseScope& s, double now) {
    return (now - s.start_) - s.children_ - (s.childStart_ >= 0 ? now - s.childStart_ : 0.0);
  }
  static double runSeconds(const PhaseRun& r, double now) { return r.done + (r.open ? ownSeconds(*r.open, now) : 0.0); }

  PhaseRun* newRun(const char* name) {
    auto* r = new PhaseRun;
    r->name = name;
    live.push_back(r);
    return r;
  }
  void closeRun(PhaseRun* r, std::vector<std::string>& lines) {
    live.erase(std::find(live.begin(), live.end(), r));
    if (sinkOn && (r->announced || r->done >= 1.0)) lines.push_back(r->name + " done in " + oneDecimal(r->done) + " s");
    delete r;
  }
  // The first line of every run past a second; returns the seconds until the next one could be
  // due (-1: none is running).
  double announce(double now, std::vector<std::string>& lines) {
    double wait = -1;
    for (PhaseRun* r : live) {
      if (r->announced) continue;
      const double t = runSeconds(*r, now);
      if (t >= 1.0) {
        r->announced = true;
        if (sinkOn) lines.push_back(r->name + " ... (" + oneDecimal(t) + " s)");
      } else if (r->open && r->open->childStart_ < 0) {
        wait = wait < 0 ? 1.0 - t : std::min(wait, 1.0 - t);
      }
    }
    return wait;
  }
  // Hands the lines to the sink; `l` (held) is released, the sink called outside it.
  void emit(std::unique_lock<std::mutex>& l, const std::vector<std::string>& lines, bool always = false) {
    if (lines.empty() && !always) {
      l.unlock();
      return;
    }
    std::function<void(const std::string&)> s = sink;
    std::unique_lock<std::mutex> p(print);
    l.unlock();
    if (s)
      for (const std::string& line : lines) s(line);
  }
  void loop() {
    std::unique_lock<std::mutex> l(m);
    while (!stop) {
      std::vector<std::string> lines;
      const double wait = announce(PhaseTimes::now(), lines);
      if (!lines.empty()) {
        emit(l, lines);
        l.lock();
        continue;
      }
      if (wait < 0) cv.wait(l);
      else cv.wait_for(l, std::chrono::duration<double>(wait + 1e-3));
    }
  }
  void stopWatcher(std::unique_lock<std::mutex>& l) {
    if (!watcher.joinable()) return;
    stop = true;
    cv.notify_all();
    std::thread t = std::move(watcher);
    l.unlock();
    if (t.get_id() == std::this_thread::get_id()) t.detach();  // the sink itself removed the sink
    else t.join();
    l.lock();
    stop = false;
  }
};

}  // namespace detail

using detail::PhaseState;

PhaseTimes& PhaseTimes::global() {
  static PhaseTimes t;
  return t;
}

void PhaseTimes::add(const std::string& name, double s) {
  std::lock_guard<std::mutex> l(m_);
  for (auto& [n, v] : phases_)
    if (n == name) {
      v += s;
      return;
    }
  phases_.emplace_back(name, s);
}

std::vector<std::pair<std::string, double>> PhaseTimes::entries() const {
  std::lock_guard<std::mutex> l(m_);
  return phases_;
}

void PhaseTimes::reset() {
  std::lock_guard<std::mutex> l(m_);
  phases_.clear();
}

void PhaseTimes::setProgressSink(std::function<void(const std::string&)> sink) {
  PhaseState& st = PhaseState::get();
  std::unique_lock<std::mutex> l(st.m);
  st.sink = std::move(sink);
  st.sinkOn = bool(st.sink);
  if (st.sinkOn && !st.watcher.joinable()) st.watcher = std::thread([&st] { st.loop(); });
  else if (!st.sinkOn) st.stopWatcher(l);
  else st.cv.notify_all();
}

std::function<void(const std::string&)> PhaseTimes::progressSink() {
  PhaseState& st = PhaseState::get();
  std::lock_guard<std::mutex> l(st.m);
  return st.sink;
}

void PhaseTimes::setClock(double (*now)()) { detail::gClock.store(now); }

double PhaseTimes::now() {
  if (double (*f)() = detail::gClock.load(std::memory_order_relaxed)) return f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void PhaseTimes::pollProgress() {
  PhaseState& st = PhaseState::get();
  std::unique_lock<std::mutex> l(st.m);
  std::vector<std::string> lines;
  st.announce(now(), lines);
  st.emit(l, lines, true);  // also waits for lines the watcher is handing out now
}

PhaseScope::PhaseScope(const char* name) : name_(name) {
  PhaseState& st = PhaseState::get();
  std::unique_lock<std::mutex> l(st.m);
  std::vector<std::string> lines;
  start_ = PhaseTimes::now();
  parent_ = detail::tTop;
  if (parent_) {
    parent_->childStart_ = start_;
    detail::PhaseRun* r = parent_->childRun_;
    if (r && r->name != name_) {
      st.closeRun(r, lines);
      r = nullptr;
    }
    if (!r) r = st.newRun(name_);
    parent_->childRun_ = run_ = r;
  } else {
    run_ = st.newRun(name_);
  }
  run_->open = this;
  detail::tTop = this;
  if (st.sinkOn) st.cv.notify_all();
  st.emit(l, lines);
}

PhaseScope::~PhaseScope() {
  PhaseState& st = PhaseState::get();
  std::unique_lock<std::mutex> l(st.m);
  std::vector<std::string> lines;
  const double now = PhaseTimes::now(), whole = now - start_, own = whole - children_;
  PhaseTimes::global().add(name_, own);
  if (childRun_) st.closeRun(childRun_, lines);
  run_->done += own;
  run_->open = nullptr;
  if (parent_) {
    parent_->children_ += whole;
    parent_->childStart_ = -1;
  } else {
    st.closeRun(run_, lines);
  }
  detail::tTop = parent_;
  if (st.sinkOn) st.cv.notify_all();
  st.emit(l, lines);
}

}  // namespace hf
