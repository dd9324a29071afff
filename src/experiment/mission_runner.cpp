// Running missions as child processes, up to J at once (docs/experiments.md, "How the missions
// run").

#include <ctxsar/experiment/mission_runner.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/parent_pid.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string readTail(const fs::path& file, std::size_t max_lines = 15,
                     std::size_t max_chars = 2000) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  std::size_t pos = s.size();
  for (std::size_t k = 0; k < max_lines && pos > 0; ++k) {
    const std::size_t nl = s.rfind('\n', pos - 1);
    if (nl == std::string::npos) {
      pos = 0;
      break;
    }
    pos = nl;
  }
  std::string tail = s.substr(pos == 0 ? 0 : pos + 1);
  if (tail.size() > max_chars) tail = "…" + tail.substr(tail.size() - max_chars);
  return tail;
}

struct Child {
  pid_t pid = -1;
  std::size_t job = 0;  // index into the jobs
};

/// Starts `argv` with stdout and stderr into files of `dir`. Returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& dir) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string out = (dir / "stdout.log").string();
  const std::string err = (dir / "stderr.log").string();
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  // Each child leads its own process group, so that a stop reaches whatever it started too
  // (kill(-pid)), and a terminal's Ctrl-C reaches only the experiment, which then stops them.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The environment, and kParentPidVariable: a ctxsar child dies with this process, so that an
  // experiment killed outright (SIGKILL, a node lost) leaves no mission writing into a folder a
  // resume will run again (src/app/main.cpp).
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, kParentPidVariable, std::strlen(kParentPidVariable)) != 0 ||
        (*e)[std::strlen(kParentPidVariable)] != '=')
      env_text.emplace_back(*e);
  }
  env_text.push_back(std::string(kParentPidVariable) + "=" + std::to_string(getpid()));
  std::vector<char*> envp;
  for (const std::string& e : env_text) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw InputError(args[0], 0, std::string("cannot start: ") + std::strerror(rc));
  return pid;
}

}  // namespace

std::string exactNumber(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::vector<std::string> keyValueArgs(const std::string& flag,
                                      const std::map<std::string, double>& overrides) {
  std::vector<std::string> args;
  for (const auto& [key, v] : overrides) {
    args.push_back(flag);
    args.push_back(key + "=" + exactNumber(v));
  }
  return args;
}

bool runFinished(const fs::path& dir) {
  if (!fs::exists(dir / "summary.json")) return false;
  try {
    readRunSummary(dir / "summary.json");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

MissionBatch runMissions(const std::vector<MissionJob>& jobs, const MissionRunnerOptions& o,
                         const std::atomic<bool>& stop,
                         const std::function<void(const Progress&)>& on_progress) {
  const auto t0 = Clock::now();
  MissionBatch result;
  result.finished.assign(jobs.size(), false);
  std::vector<std::size_t> to_launch;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (runFinished(jobs[k].dir)) {
      result.finished[k] = true;
      ++result.skipped;
    } else {
      to_launch.push_back(k);
    }
  }
  std::map<std::size_t, FailedRun>& failures = result.failures;
  std::vector<Child> running;
  std::size_t next = 0, done_now = 0;
  std::error_code ec;
  auto last_report = Clock::now();
  const auto report = [&] {
    last_report = Clock::now();
    if (!on_progress) return;
    Progress p;
    p.done = result.skipped + done_now;
    p.failed = failures.size();
    p.running = running.size();
    p.total = jobs.size();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::size_t ended = done_now + failures.size();
    if (ended > 0) {
      p.eta_s =
          elapsed / static_cast<double>(ended) * static_cast<double>(p.total - p.done - p.failed);
    }
    on_progress(p);
  };
  report();

  const std::size_t width = std::max<std::size_t>(1, o.jobs);
  while (true) {
    while (!stop && running.size() < width && next < to_launch.size()) {
      const std::size_t k = to_launch[next++];
      const MissionJob& job = jobs[k];
      fs::remove_all(job.dir, ec);  // an unfinished folder of an earlier attempt
      fs::create_directories(job.dir, ec);
      if (ec) {
        throw InputError(job.dir.string(), 0, "cannot create the run folder: " + ec.message());
      }
      std::vector<std::string> args{o.executable.string()};
      args.insert(args.end(), o.executable_prefix_args.begin(), o.executable_prefix_args.end());
      args.insert(args.end(), job.args.begin(), job.args.end());
      args.push_back("--out");
      args.push_back(job.dir.string());
      running.push_back({spawn(args, job.dir), k});
      ++result.spawned;
      report();
    }
    if (running.empty()) break;
    if (stop) {
      for (const Child& c : running) kill(-c.pid, SIGTERM);
      for (const Child& c : running) {
        int status = 0;
        while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
        }
        // A child that finished its summary before the signal still counts.
        if (runFinished(jobs[c.job].dir)) {
          result.finished[c.job] = true;
          ++done_now;
        }
      }
      running.clear();
      break;
    }
    bool changed = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t w = waitpid(it->pid, &status, WNOHANG);
      if (w == 0 || (w < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      const MissionJob& job = jobs[it->job];
      const bool ok = w > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (ok && runFinished(job.dir)) {
        result.finished[it->job] = true;
        ++done_now;
      } else if (stop && !(w > 0 && WIFEXITED(status))) {
        // Killed by the same Ctrl-C: unfinished, not failed.
      } else {
        FailedRun f{job.label, job.seed, -1, 0, readTail(job.dir / "stderr.log")};
        if (w > 0 && WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
        if (w > 0 && WIFSIGNALED(status)) f.signal = WTERMSIG(status);
        if (ok) f.stderr_tail += "\n(exit 0 but no readable summary.json)";
        failures[it->job] = f;
      }
      it = running.erase(it);
      changed = true;
    }
    if (changed || Clock::now() - last_report > std::chrono::seconds(1)) {
      report();  // at least once a second, so that the ETA moves
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  const auto ended = std::count(result.finished.begin(), result.finished.end(), true) +
                     static_cast<long>(failures.size());
  result.interrupted = stop && ended < static_cast<long>(jobs.size());
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  report();
  return result;
}

}  // namespace ctxsar::experiment
