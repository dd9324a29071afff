// ctxsar_soak: a long live mission under reloads and client queries (issue 6, docs/reliability.md).
//
// Starts `ctxsar run --listen localhost:0 --realtime X` on a world as a child process, then, while
// the robot runs, (1) rewrites its rule file every few simulated seconds, cycling through two good
// files and two broken ones, (2) queries it from loopback clients without pause, one of which
// vanishes in the middle of a looping query, and (3) samples the child's resident memory. When the
// mission ends it checks that nothing was lost: the child exited 0 with its whole duration run,
// summary.json, snapshots.jsonl and decisions.jsonl parse line by line, every rewrite the mission
// saw is one reload line (good files accepted, broken ones refused with file:line and the last
// good rules kept), one snapshot line per context cycle, every query answered in time order, and
// resident memory bounded. Prints the figures; exit 0 when every check holds, 1 otherwise, 2 on
// bad arguments or a child that cannot start.
#include "support/sanitizers.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// The rule files the soak cycles through. Consecutive files differ in size, so that the mission's
// watcher (modification time and size) sees every rewrite even within one filesystem tick.
const std::vector<std::pair<std::string, bool>> kRuleFiles = {
    {"% soak: good file A\nif true then [max_speed = lowSpeed].\n", true},
    {"% soak: broken file (syntax)\nif true then [max_speed = ].\n", false},
    {"% soak: good file B, a little longer\nif true then [max_speed = mediumSpeed, max_jog = "
     "lowJog].\n",
     true},
    {"% soak: broken (unknown value)\nif true then [max_speed = warpSpeed].\n", false},
};

struct Options {
  std::string ctxsar;
  std::string world;
  double duration_s = 7200.0;
  double realtime = 40.0;
  double reload_every_s = 5.0;
  double rss_limit_mb = 500.0;
  std::string out;
  bool queries = true;
  bool reloads = true;
};

void writeFile(const fs::path& p, const std::string& text) {
  // Saved as most editors save: written beside, then renamed over the file, so that the mission
  // never sees a half-written file (an in-place save can be seen between its truncation and its
  // write: one extra reload, of an empty file; docs/live.md).
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
  }
  fs::rename(tmp, p);
}

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Resident set size of a process in MiB (VmRSS), or nullopt once it is gone.
std::optional<double> rssMiB(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return std::nullopt;
}

/// Follows a file that another process appends lines to.
class LineTail {
 public:
  explicit LineTail(fs::path path) : path_(std::move(path)) {}
  /// Calls f(line) for each complete line appended since the last call.
  template <class F>
  void poll(F&& f) {
    if (!in_.is_open()) {
      in_.open(path_);
      if (!in_) return;
    }
    char chunk[65536];
    for (;;) {
      in_.clear();
      in_.read(chunk, sizeof chunk);
      const std::streamsize n = in_.gcount();
      if (n <= 0) break;
      partial_.append(chunk, static_cast<std::size_t>(n));
    }
    in_.clear();
    std::size_t pos;
    while ((pos = partial_.find('\n')) != std::string::npos) {
      f(partial_.substr(0, pos));
      partial_.erase(0, pos + 1);
    }
  }

 private:
  fs::path path_;
  std::ifstream in_;
  std::string partial_;
};

/// One loopback connection to the mission's Prolog server.
class Client {
 public:
  explicit Client(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) close();
  }
  ~Client() { close(); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  bool ok() const { return fd_ >= 0; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  bool send(const std::string& s) {
    return ok() && ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  /// Reads until `pattern` matches the text received since the last match, or `timeout`;
  /// returns the match's first group (the whole match when it has none).
  std::optional<std::string> expect(const std::regex& pattern, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (ok()) {
      std::smatch m;
      if (std::regex_search(buffer_, m, pattern)) {
        std::string got = m.size() > 1 ? m[1].str() : m[0].str();
        buffer_ = m.suffix().str();
        return got;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        close();
        return std::nullopt;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
    return std::nullopt;
  }

 private:
  int fd_ = -1;
  std::string buffer_;
};

struct QueryStats {
  std::size_t connections = 0;
  std::size_t answered = 0;
  std::size_t unanswered = 0;  ///< a query that got no answer within the limit (while running)
  std::size_t out_of_order = 0;
  double last_t = -1.0;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"ctxsar_soak: a long live mission under rule reloads and client queries"};
  app.add_option("--ctxsar", o.ctxsar, "the ctxsar binary")->required()->check(CLI::ExistingFile);
  app.add_option("--world", o.world, "world folder")->required()->check(CLI::ExistingDirectory);
  app.add_option("--duration", o.duration_s, "simulated seconds")->check(CLI::PositiveNumber);
  app.add_option("--realtime", o.realtime, "simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  app.add_option("--reload-every", o.reload_every_s, "simulated seconds between rule rewrites")
      ->check(CLI::Range(2.0, 1e6));
  app.add_option("--rss-limit-mb", o.rss_limit_mb, "fail above this resident memory (MiB)");
  app.add_option("--out", o.out, "output folder (default: a fresh temporary one)");
  bool no_queries = false, no_reloads = false;
  app.add_flag("--no-queries", no_queries, "no client queries (to tell causes of growth apart)");
  app.add_flag("--no-reloads", no_reloads, "no rule rewrites (likewise)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.queries = !no_queries;
  o.reloads = !no_reloads;

  const fs::path out =
      o.out.empty() ? fs::temp_directory_path() / ("ctxsar_soak_" + std::to_string(::getpid()))
                    : fs::path(o.out);
  fs::remove_all(out);
  fs::create_directories(out / "mission");
  const fs::path rules = out / "rules.pl";
  writeFile(rules, kRuleFiles[0].first);
  const fs::path err_log = out / "stderr.log";

  // The mission, in its own process.
  std::vector<std::string> args = {o.ctxsar,     "run",
                                   "--world",    o.world,
                                   "--rules",    rules.string(),
                                   "--duration", std::to_string(o.duration_s),
                                   "--realtime", std::to_string(o.realtime),
                                   "--listen",   "localhost:0",
                                   "--out",      (out / "mission").string()};
  std::vector<char*> argvc;
  for (auto& a : args) argvc.push_back(a.data());
  argvc.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 1, (out / "stdout.log").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  if (posix_spawn(&pid, o.ctxsar.c_str(), &fa, nullptr, argvc.data(), environ) != 0) {
    std::cerr << "ctxsar_soak: cannot start " << o.ctxsar << "\n";
    return 2;
  }
  posix_spawn_file_actions_destroy(&fa);
  const auto wall_start = Clock::now();

  // The port, from "listening on 127.0.0.1:PORT".
  int port = 0;
  const std::regex listening(R"(listening on 127\.0\.0\.1:(\d+))");
  for (int i = 0; i < 600 && port == 0; ++i) {
    std::smatch m;
    const std::string e = readFile(err_log);
    if (std::regex_search(e, m, listening)) port = std::stoi(m[1]);
    int status = 0;
    if (port == 0 && ::waitpid(pid, &status, WNOHANG) == pid) {
      std::cerr << "ctxsar_soak: the mission ended before listening:\n" << e;
      return 2;
    }
    if (port == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (port == 0) {
    std::cerr << "ctxsar_soak: no 'listening on' line within 60 s\n";
    ::kill(pid, SIGKILL);
    return 2;
  }

  std::atomic<bool> done{false};
  // (3) memory.
  std::vector<double> rss;
  std::thread sampler([&] {
    while (!done) {
      if (auto r = rssMiB(pid)) rss.push_back(*r);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });
  // (1) rewrites, every reload_every_s of the mission's simulated time (read from the snapshots
  // it logs, so that a loaded machine, where the mission runs late, changes nothing), each one
  // only once the previous was answered by a reload line: then every rewrite must have its line.
  std::size_t writes = 0, good_writes = 0, unanswered_writes = 0;
  bool last_write_good = false;
  std::thread rewriter([&] {
    if (!o.reloads) return;
    LineTail snapshots(out / "mission" / "snapshots.jsonl");
    LineTail decisions(out / "mission" / "decisions.jsonl");
    double seen_t = 0.0;
    std::size_t answered = 0;
    std::size_t next = 1;
    double at = o.reload_every_s;
    auto written = Clock::now();
    while (!done) {
      snapshots.poll([&](const std::string& line) {
        try {
          seen_t = json::parse(line).at("snapshot").at("time").get<double>();
        } catch (const std::exception&) {  // counted by the checks below
        }
      });
      decisions.poll([&](const std::string& line) {
        if (line.find("\"type\":\"reload\"") != std::string::npos) ++answered;
      });
      if (answered < writes) {
        if (Clock::now() - written > std::chrono::seconds(60)) {
          ++unanswered_writes;  // a rewrite the mission did not see within a minute
          break;
        }
      } else if (seen_t >= at) {
        // The last rewrite leaves the mission a few cycles to see it before it ends.
        if (seen_t >= o.duration_s - 3.0) break;
        writeFile(rules, kRuleFiles[next].first);
        written = Clock::now();
        ++writes;
        last_write_good = kRuleFiles[next].second;
        if (last_write_good) ++good_writes;
        next = (next + 1) % kRuleFiles.size();
        at = seen_t + o.reload_every_s;
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  // (2) queries: connections of 25 queries each; the third connection vanishes mid-loop.
  QueryStats qs;
  std::thread querier([&] {
    const std::regex answer(R"(T = ([0-9]+(\.[0-9]+)?)\.)");
    while (!done && o.queries) {
      Client c(port);
      if (!c.ok()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      ++qs.connections;
      if (qs.connections == 3) {  // a client that loops, then vanishes: the robot goes on
        c.send("repeat, fail.\n");
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        c.close();
        continue;
      }
      for (int i = 0; i < 25 && !done && c.ok(); ++i) {
        if (!c.send(i % 5 == 4 ? "now(T), param(max_speed, S), why(max_speed).\n"
                               : "now(T), mobility(robotPos) = _M.\n"))
          break;
        auto m = c.expect(answer, std::chrono::seconds(30));
        if (!m) {
          // A timeout on an open connection is a failure; the server closing it is the end.
          if (c.ok() && !done) ++qs.unanswered;
          break;
        }
        const double t = std::stod(*m);
        if (t < qs.last_t) ++qs.out_of_order;
        qs.last_t = t;
        ++qs.answered;
      }
      c.send("halt.\n");
    }
  });

  int status = 0;
  ::waitpid(pid, &status, 0);
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  done = true;
  sampler.join();
  rewriter.join();
  querier.join();

  // The checks.
  std::vector<std::string> failures;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  };
  check(WIFEXITED(status) && WEXITSTATUS(status) == 0,
        "the mission process exited with " + (WIFEXITED(status)
                                                  ? "code " + std::to_string(WEXITSTATUS(status))
                                                  : "signal " + std::to_string(WTERMSIG(status))));
  json summary;
  try {
    summary = json::parse(readFile(out / "mission" / "summary.json"));
  } catch (const std::exception& e) {
    failures.push_back(std::string("summary.json does not parse: ") + e.what());
  }
  const double end_s = summary.value("end_time_s", 0.0);
  check(end_s >= o.duration_s - 1e-6 || summary.value("fate", "") != "alive",
        "the mission stopped at " + std::to_string(end_s) + " s while alive");

  std::size_t reload_ok = 0, reload_failed = 0, bad_lines = 0, change_lines = 0, snapshot_lines = 0;
  std::size_t failed_without_location = 0, speed_changes = 0, foreign_values = 0;
  {
    std::ifstream f(out / "mission" / "decisions.jsonl");
    std::string line;
    const std::string located = rules.string() + ":";
    while (std::getline(f, line)) {
      try {
        const json j = json::parse(line);
        const std::string type = j.at("type");
        if (type == "reload") {
          if (j.at("ok").get<bool>()) {
            ++reload_ok;
          } else {
            ++reload_failed;
            if (j.value("error", "").find(located) == std::string::npos) ++failed_without_location;
          }
        } else if (type == "change") {
          ++change_lines;
          // Only the good files decide: A gives lowSpeed, B mediumSpeed (and lowJog).
          if (j.at("param") == "max_speed") {
            ++speed_changes;
            const std::string v = j.at("new");
            if (v != "lowSpeed" && v != "mediumSpeed") ++foreign_values;
          }
        }
      } catch (const std::exception&) {
        ++bad_lines;
      }
    }
  }
  {
    std::ifstream f(out / "mission" / "snapshots.jsonl");
    std::string line;
    while (std::getline(f, line)) {
      try {
        const json j = json::parse(line);
        if (!j.contains("snapshot") || !j.contains("decisions")) ++bad_lines;
      } catch (const std::exception&) {
        ++bad_lines;
      }
      ++snapshot_lines;
    }
  }
  // Every rewrite has its reload line, but the last one may come too late for the mission.
  std::size_t expect_good = good_writes, expect_bad = writes - good_writes;
  if (writes > 0 && reload_ok + reload_failed + 1 == writes)
    (last_write_good ? expect_good : expect_bad) -= 1;
  check(bad_lines == 0, std::to_string(bad_lines) + " log lines do not parse or lack keys");
  check(unanswered_writes == 0, "a rewrite had no reload line within 60 s");
  check(reload_ok == expect_good && reload_failed == expect_bad,
        std::to_string(good_writes) + " good and " + std::to_string(writes - good_writes) +
            " broken rewrites, but " + std::to_string(reload_ok) + " accepted and " +
            std::to_string(reload_failed) + " refused reloads");
  check(failed_without_location == 0,
        std::to_string(failed_without_location) + " refused reloads without file:line");
  // The rules in force alternate A, B, A, ... one change of max_speed per accepted reload (and
  // the first cycle's): a refused file never changed a decision.
  check((!o.reloads || speed_changes == reload_ok + 1) && foreign_values == 0,
        std::to_string(speed_changes) + " changes of max_speed (" + std::to_string(foreign_values) +
            " to values no good file gives) for " + std::to_string(reload_ok) +
            " accepted reloads");
  check(summary.value("reloads", 0u) == reload_ok + reload_failed &&
            summary.value("failed_reloads", 0u) == reload_failed,
        "summary.json's reload counts differ from decisions.jsonl");
  check(snapshot_lines == summary.value("cycles", 0u),
        std::to_string(snapshot_lines) + " snapshot lines for " +
            std::to_string(summary.value("cycles", 0u)) + " cycles");
  check(!o.queries || (qs.answered > 0 && qs.unanswered == 0 && qs.out_of_order == 0),
        "queries: " + std::to_string(qs.answered) + " answered, " + std::to_string(qs.unanswered) +
            " unanswered, " + std::to_string(qs.out_of_order) + " out of time order");
  // Memory: bounded, and not growing: the last quarter's peak within 10 % + 16 MiB of the
  // second quarter's (the first quarter is warm-up: the map and the OctoMap fill).
  double peak = 0.0, q2 = 0.0, q4 = 0.0;
  for (std::size_t i = 0; i < rss.size(); ++i) {
    peak = std::max(peak, rss[i]);
    if (i >= rss.size() / 4 && i < rss.size() / 2) q2 = std::max(q2, rss[i]);
    if (i >= 3 * rss.size() / 4) q4 = std::max(q4, rss[i]);
  }
  check(!rss.empty() && peak <= o.rss_limit_mb,
        "peak resident memory " + std::to_string(peak) + " MiB");
  // Under ASan or TSan the mission's memory grows with the sanitizer's own bookkeeping (ASan's
  // quarantine holds up to 256 MB of freed blocks; TSan's shadow and history fill): growth
  // means nothing there, and LeakSanitizer checks leaks instead. The figures are still reported.
  constexpr bool kRssGrowthChecked =
      !ctxsar::test::kAddressSanitizer && !ctxsar::test::kThreadSanitizer;
  check(!kRssGrowthChecked || rss.size() < 8 || q4 <= 1.1 * q2 + 16.0,
        "resident memory grows: " + std::to_string(q2) + " MiB → " + std::to_string(q4) + " MiB");

  {
    std::ofstream f(out / "rss.csv");
    f << "t_wall_s,rss_mib\n";
    for (std::size_t i = 0; i < rss.size(); ++i)
      f << 0.25 * static_cast<double>(i) << "," << rss[i] << "\n";
  }
  json report = {{"simulated_s", end_s},
                 {"wall_s", wall_s},
                 {"realtime", o.realtime},
                 {"rewrites", writes},
                 {"reloads_ok", reload_ok},
                 {"reloads_refused", reload_failed},
                 {"parameter_changes", change_lines},
                 {"cycles", snapshot_lines},
                 {"skipped_cycles", summary.value("skipped_cycles", 0u)},
                 {"query_connections", qs.connections},
                 {"queries_answered", qs.answered},
                 {"rss_mib",
                  {{"peak", peak},
                   {"q2_peak", q2},
                   {"q4_peak", q4},
                   {"samples", rss.size()},
                   {"growth_checked", kRssGrowthChecked}}},
                 {"fate", summary.value("fate", "")},
                 {"out", out.string()},
                 {"failures", failures}};
  std::cout << report.dump(2) << "\n";
  return failures.empty() ? 0 : 1;
}
