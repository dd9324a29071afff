#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/live_context_source.hpp>
#include <ctxsar/mission/mission_control.hpp>

#include <deque>
#include <fstream>

namespace ctxsar::mission {

namespace {
using Clock = std::chrono::steady_clock;
/// How often a waiter checks whether it was cancelled (a Ctrl-C at the prompt).
constexpr auto kCancelPoll = std::chrono::milliseconds(50);
}  // namespace

void MissionControl::bind(const LiveContextSource* source, const context::Reasoner* reasoner,
                          std::filesystem::path decisions_log, std::string mode) {
  std::lock_guard lock(mutex_);
  source_ = source;
  reasoner_ = reasoner;
  log_ = std::move(decisions_log);
  mode_ = std::move(mode);
  in_force_.decisions = reasoner->current();
}

bool MissionControl::parkNow() {
  std::lock_guard lock(mutex_);
  if (budget_ > 0) --budget_;
  return budget_ == 0 && !stop_;
}

double MissionControl::park(double) {
  const auto start = Clock::now();
  std::unique_lock lock(mutex_);
  parked_ = true;
  ++parks_;
  cv_.notify_all();
  cv_.wait(lock, [&] { return budget_ != 0 || stop_; });
  parked_ = false;
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void MissionControl::applied(context::SnapshotPtr snapshot, const context::Decisions& decisions) {
  std::lock_guard lock(mutex_);
  in_force_.snapshot = std::move(snapshot);
  in_force_.decisions = decisions;
  ++cycles_;
}

void MissionControl::ended() {
  std::lock_guard lock(mutex_);
  ended_ = true;
  cv_.notify_all();
}

bool MissionControl::stopRequested() const { return stop_.load(std::memory_order_relaxed); }

void MissionControl::requestStop() {
  std::lock_guard lock(mutex_);
  stop_ = true;
  cv_.notify_all();
}

bool MissionControl::hasEnded() const {
  std::lock_guard lock(mutex_);
  return ended_;
}

context::SnapshotPtr MissionControl::snapshot() const {
  const LiveContextSource* source = nullptr;
  {
    std::lock_guard lock(mutex_);
    source = source_;
  }
  if (!source) throw LogicError("MissionControl: not attached to a mission");
  return source->snapshot();
}

context::InForce MissionControl::inForce() const {
  std::lock_guard lock(mutex_);
  return in_force_;
}

const context::Reasoner& MissionControl::reasoner() const {
  std::lock_guard lock(mutex_);
  if (!reasoner_) throw LogicError("MissionControl: not attached to a mission");
  return *reasoner_;
}

std::vector<std::string> MissionControl::recentEvents(std::size_t n) const {
  std::filesystem::path log;
  {
    std::lock_guard lock(mutex_);
    log = log_;
  }
  std::deque<std::string> last;
  if (log.empty()) return {};
  std::ifstream in(log);  // flushed line by line by the mission; a partial last line is skipped
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof() || line.empty()) break;
    last.push_back(line);
    if (last.size() > n) last.pop_front();
  }
  return {last.begin(), last.end()};
}

context::LiveStatus MissionControl::status() const {
  context::LiveStatus s;
  const LiveContextSource* source = nullptr;
  {
    std::lock_guard lock(mutex_);
    source = source_;
    s.paused = parked_;
    s.ended = ended_;
    s.cycles = cycles_;
    s.mode = mode_;
    if (reasoner_) {
      s.rules_file = reasoner_->rulesFile().string();
      s.rules_generation = reasoner_->generation();
    }
  }
  if (source) s.time_s = source->snapshot()->time_s;
  return s;
}

void MissionControl::waitParked(std::unique_lock<std::mutex>& lock, std::uint64_t after,
                                const std::function<bool()>& cancelled) {
  while (!ended_ && !(parked_ && parks_ > after)) {
    cv_.wait_for(lock, kCancelPoll);
    if (ended_ || (parked_ && parks_ > after)) break;
    lock.unlock();
    const bool stop = cancelled && cancelled();
    lock.lock();
    if (stop) return;
  }
}

void MissionControl::pause(const std::function<bool()>& cancelled) {
  std::unique_lock lock(mutex_);
  if (ended_ || parked_) return;
  const std::uint64_t before = parks_;
  budget_ = 0;
  waitParked(lock, before, cancelled);
}

void MissionControl::step(int cycles, const std::function<bool()>& cancelled) {
  if (cycles < 1) throw LogicError("MissionControl::step: cycles must be >= 1");
  std::unique_lock lock(mutex_);
  if (ended_) return;
  const std::uint64_t before = parks_;
  budget_ = cycles;
  cv_.notify_all();
  waitParked(lock, before, cancelled);
}

void MissionControl::resume() {
  std::lock_guard lock(mutex_);
  budget_ = -1;
  parked_ = false;  // the mission wakes up at once (park() sees the budget)
  cv_.notify_all();
}

}  // namespace ctxsar::mission
