// `ctxsar run --repl` driven through a pseudo-terminal and `ctxsar run --listen` through
// sockets, as a user would: queries answer on the live robot, Ctrl-C stops a query and not the
// mission, halt. from a client ends only that client, a client vanishing mid-query leaves the
// mission running, the server binds loopback only, a broken edit of the rules is refused while
// the mission runs. No timed assertion: every wait is for a condition, with a generous limit.

#include "support/sanitizers.hpp"
#include "support/small_world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace ctxsar;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const fs::path kSource = CTXSAR_SOURCE_DIR;
const fs::path kBinary = CTXSAR_BINARY;
/// The limit of every wait: generous, for a loaded 2-core machine. Never an expectation.
constexpr auto kPatience = std::chrono::seconds(120);

/// Reads from a file descriptor until a pattern shows up (or the limit / end of file).
class Reader {
 public:
  explicit Reader(int fd) : fd_(fd) {}
  /// Waits for `pattern` in the output after the last match; true when seen.
  bool expect(const std::string& pattern, std::smatch* match = nullptr,
              Clock::duration patience = kPatience) {
    const std::regex re(pattern);
    const auto deadline = Clock::now() + patience;
    for (;;) {
      std::smatch m;
      const std::string rest = seen_.substr(consumed_);
      if (std::regex_search(rest, m, re)) {
        consumed_ += static_cast<std::size_t>(m.position(0) + m.length(0));
        if (match) {
          static thread_local std::string keep;
          keep = rest;
          std::regex_search(keep, *match, re);
        }
        return true;
      }
      if (Clock::now() > deadline || !readSome(deadline)) return false;
    }
  }
  /// Waits until the peer closes (read returns 0 or an error); true when it did.
  bool expectEof() {
    const auto deadline = Clock::now() + kPatience;
    while (Clock::now() < deadline)
      if (!readSome(deadline)) return true;
    return false;
  }
  const std::string& all() const { return seen_; }

 private:
  bool readSome(Clock::time_point deadline) {
    pollfd p{fd_, POLLIN, 0};
    const int ms = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count());
    if (::poll(&p, 1, std::max(ms, 1)) <= 0) return Clock::now() < deadline;
    char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return false;
    seen_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  int fd_;
  std::string seen_;
  std::size_t consumed_ = 0;
};

void sendAll(int fd, const std::string& text) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n <= 0) return;
    off += static_cast<std::size_t>(n);
  }
}

/// Waits for a condition, polling; true when it held within the limit.
bool eventually(const std::function<bool()>& condition) {
  const auto deadline = Clock::now() + kPatience;
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return condition();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class LiveProcessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::signal(SIGPIPE, SIG_IGN);
    root_ = test::makeSmallWorldFolder("live_process_test");
  }
  static void TearDownTestSuite() { test::removeTestFolder(root_); }
  void TearDown() override {
    if (pid_ > 0) {  // a failed test must not leave a robot running
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  std::vector<std::string> runArgs(const std::string& out, const fs::path& rules) const {
    return {kBinary.string(), "run",
            "--world",        (root_ / "world").string(),
            "--rules",        rules.string(),
            "--duration",     "900",
            "--seed",         "3",
            "--out",          (root_ / out).string()};
  }

  static void exec(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }

  /// Starts the command on a pseudo-terminal (its stdin, stdout and stderr); returns the master.
  int startOnPty(const std::vector<std::string>& args) {
    int master = -1;
    pid_ = ::forkpty(&master, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      ::setenv("TERM", "xterm", 1);
      exec(args);
    }
    return master;
  }

  /// Starts the command with stderr on a pipe (stdin /dev/null); returns the pipe's read end.
  int startWithStderrPipe(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) return -1;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDERR_FILENO);
      const int null = ::open("/dev/null", O_RDWR);
      ::dup2(null, STDIN_FILENO);
      ::dup2(null, STDOUT_FILENO);
      ::close(fds[0]);
      exec(args);
    }
    ::close(fds[1]);
    return fds[0];
  }

  bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

  /// Waits for the child to exit; its exit status, or -1 if it did not within the limit.
  int waitExit() {
    const auto deadline = Clock::now() + kPatience;
    int status = 0;
    while (Clock::now() < deadline) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }

  static int connectTo(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      return -1;
    }
    return fd;
  }

  /// The local address a TCP socket listens on, from /proc/net/tcp ("0100007F" is 127.0.0.1).
  static std::string listeningAddress(int port) {
    std::ifstream in("/proc/net/tcp");
    std::string line;
    char want[8];
    std::snprintf(want, sizeof want, ":%04X", port);
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::string slot, local, remote, state;
      s >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() > 5 && local.substr(local.size() - 5) == want)
        return local.substr(0, local.size() - 5);
    }
    return "";
  }

  static double timeOf(Reader& r, const std::string& var) {
    std::smatch m;
    if (!r.expect(var + " = ([0-9.]+)", &m)) return -1.0;
    return std::stod(m[1].str());
  }

  pid_t pid_ = -1;
  static fs::path root_;
};
fs::path LiveProcessTest::root_;

TEST_F(LiveProcessTest, TheReplQueriesTheLiveRobotAndEndsTheMissionCleanly) {
  const int pty = startOnPty([&] {
    auto a = runArgs("repl", kSource / "prolog/rules/context.pl");
    a.push_back("--repl");
    return a;
  }());
  ASSERT_GT(pty, 0);
  Reader r(pty);
  ASSERT_TRUE(r.expect(R"(\?- )")) << r.all();
  // A rule function on the latest snapshot, and function notation.
  sendAll(pty, "now(T), M = mobility(robotPos).\n");
  ASSERT_TRUE(r.expect(R"(T = [0-9.]+,\s*M = \w+)")) << r.all();
  // The value in force, and why.
  sendAll(pty, "param(max_speed, V).\n");
  ASSERT_TRUE(r.expect(R"(V = (lowSpeed|mediumSpeed|highSpeed))")) << r.all();
  sendAll(pty, "why(max_speed).\n");
  ASSERT_TRUE(r.expect(R"(max_speed = \w+ at t = [0-9.]+ s)")) << r.all();
  ASSERT_TRUE(r.expect(R"((decided by .*context\.pl:[0-9]+|schema's default))")) << r.all();
  // Pause, step: the snapshot's time advances by one context period per step.
  sendAll(pty, "pause, now(T0).\n");
  const double t0 = timeOf(r, "T0");
  ASSERT_GE(t0, 0.0) << r.all();
  sendAll(pty, "step, now(T1).\n");
  const double t1 = timeOf(r, "T1");
  EXPECT_EQ(t1, t0 + 1.0) << r.all();
  sendAll(pty, "step(3), now(T2).\n");
  EXPECT_EQ(timeOf(r, "T2"), t1 + 3.0) << r.all();
  sendAll(pty, "resume.\n");
  ASSERT_TRUE(r.expect("running")) << r.all();
  ASSERT_TRUE(r.expect(R"(\?- )")) << r.all();
  // Ctrl-C stops a looping query, not the mission: sent until the query reports it was
  // interrupted (a Ctrl-C that arrives before the query starts only prints a hint).
  // Ctrl-C makes the terminal discard input not read yet, so it is sent only once the query
  // runs: the query prints "loop42" first (the echo of the line shows "loop~w", never "loop42").
  // Under TSan a signal reaches its handler only when the thread next enters an intercepted
  // call, which a pure Prolog loop inside (uninstrumented) libswipl never does: there the loop
  // sleeps a little on each turn. Everywhere else it is the tightest loop there is.
  const std::string loop =
      ctxsar::test::kThreadSanitizer ? "repeat, sleep(0.01), fail" : "repeat, fail";
  sendAll(pty, "X is 6*7, format(\"loop~w~n\", [X]), " + loop + ".\n");
  ASSERT_TRUE(r.expect(R"(loop42)")) << r.all();
  bool interrupted = false;
  for (int i = 0; i < 120 && !interrupted; ++i) {
    sendAll(pty, "\x03");
    interrupted = r.expect(R"(Interrupted \(Ctrl-C\))", nullptr, std::chrono::seconds(1));
  }
  ASSERT_TRUE(interrupted) << r.all();
  sendAll(pty, "status.\n");
  ASSERT_TRUE(r.expect("t = [0-9.]+ s, running")) << r.all();
  EXPECT_TRUE(running());
  // halt. alone ends the prompt, and so the mission, with every output written.
  sendAll(pty, "halt.\n");
  EXPECT_EQ(waitExit(), 0) << r.all();
  EXPECT_TRUE(fs::exists(root_ / "repl/summary.json"));
  EXPECT_TRUE(fs::exists(root_ / "repl/map.png"));
  const auto summary = nlohmann::json::parse(slurp(root_ / "repl/summary.json"));
  EXPECT_LT(summary.at("end_time_s").get<double>(), 900.0);
  ::close(pty);
}

TEST_F(LiveProcessTest, TheServerServesLoopbackClientsWithoutEverStoppingTheRobot) {
  const fs::path rules = root_ / "served.pl";
  fs::copy_file(kSource / "prolog/rules/context.pl", rules, fs::copy_options::overwrite_existing);
  auto args = runArgs("served", rules);
  args.insert(args.end(), {"--listen", "localhost:0", "--realtime", "2"});
  const int err = startWithStderrPipe(args);
  Reader log(err);
  std::smatch m;
  ASSERT_TRUE(log.expect(R"(listening on 127\.0\.0\.1:([0-9]+))", &m)) << log.all();
  const int port = std::stoi(m[1].str());
  EXPECT_EQ(listeningAddress(port), "0100007F") << "the server must bind 127.0.0.1 only";

  // A client asks, then leaves with halt.: the robot runs on.
  int c = connectTo(port);
  ASSERT_GE(c, 0);
  Reader a(c);
  sendAll(c, "now(T).\n");
  const double first = timeOf(a, "T");
  ASSERT_GE(first, 0.0) << a.all();
  sendAll(c, "param(mob_weight, W).\n");
  ASSERT_TRUE(a.expect(R"(W = \w+MobWeight)")) << a.all();
  sendAll(c, "halt.\n");
  EXPECT_TRUE(a.expectEof()) << a.all();
  ::close(c);
  EXPECT_TRUE(running());

  // A client that starts a looping query and vanishes: the robot runs on.
  c = connectTo(port);
  ASSERT_GE(c, 0);
  sendAll(c, "repeat, fail.\n");
  ::close(c);
  // halt/0 inside a query is refused, and the process lives.
  c = connectTo(port);
  ASSERT_GE(c, 0);
  Reader b(c);
  sendAll(c, "X = 1, halt.\n");
  ASSERT_TRUE(b.expect("halt/0 inside a query would stop the robot")) << b.all();
  EXPECT_TRUE(running());

  // A broken edit of the rules while the mission runs: refused, logged, the old rules stay.
  std::ofstream(rules, std::ios::trunc) << "if now(T), T >= 0\nthen max_speed = = lowSpeed.\n";
  ASSERT_TRUE(log.expect(R"(served\.pl:2: )")) << log.all();
  const fs::path decisions = root_ / "served/decisions.jsonl";
  ASSERT_TRUE(
      eventually([&] { return slurp(decisions).find("\"ok\":false") != std::string::npos; }));
  sendAll(c, "status.\n");
  ASSERT_TRUE(b.expect(R"(running, [0-9]+ cycles, rules .*served\.pl \(loaded 1 time)")) << b.all();
  // A good edit takes effect: the new rule decides max_speed.
  std::ofstream(rules, std::ios::trunc) << "if now(T), T >= 0\nthen max_speed = lowSpeed.\n";
  ASSERT_TRUE(
      eventually([&] { return slurp(decisions).find("\"ok\":true") != std::string::npos; }));
  // The next cycle applies the new rule: its value in force, decided by the file's line 1.
  bool decided = false;
  for (int i = 0; i < 600 && !decided; ++i) {
    sendAll(c, "param(max_speed, V), why(max_speed, R, _).\n");
    std::smatch rm;
    ASSERT_TRUE(b.expect(R"(V = (\w+),\s*R = \"([^\"]*)\")", &rm)) << b.all();
    decided = rm[1].str() == "lowSpeed" && rm[2].str() == rules.string() + ":1";
    if (!decided) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_TRUE(decided) << b.all();

  // Time goes on: the mission was never stopped by any of the clients.
  sendAll(c, "now(T).\n");
  double later = timeOf(b, "T");
  while (later <= first && running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    sendAll(c, "now(T).\n");
    later = timeOf(b, "T");
  }
  EXPECT_GT(later, first) << b.all();
  EXPECT_TRUE(running());
  ::close(c);
  ::close(err);
}

}  // namespace
