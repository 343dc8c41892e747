// The local process pool: each run a child process of its own (its own
// process group, so a timeout or Ctrl-C kills it and nothing it started),
// its exit status written to its status file when it ends.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>

#include "tools/sweep/sweep.h"

namespace coalesce::sweep {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_stop = 0;
// Self-pipe: SIGCHLD (and a stop signal) write a byte, the pool sleeps in
// poll() on the read end until a child ends or a timeout is due.
int g_wake[2] = {-1, -1};
void Wake() {
  const char c = 0;
  [[maybe_unused]] const ssize_t n = write(g_wake[1], &c, 1);
}
void OnStop(int) {
  g_stop = 1;
  Wake();
}
void OnChild(int) { Wake(); }

// Sleeps until a child ends, a signal stops the pool or `ms` pass; drains
// the pipe.
void WaitForEvent(int ms) {
  pollfd p{g_wake[0], POLLIN, 0};
  if (poll(&p, 1, ms) > 0) {
    char buf[64];
    while (read(g_wake[0], buf, sizeof buf) > 0) {
    }
  }
}

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Child {
  int index = 0;
  pid_t pid = 0;
  double started = 0;  // Unix time
  std::chrono::steady_clock::time_point start;
  bool killed_for_timeout = false;
};

pid_t Spawn(const std::string& coalesce, const Plan& plan, const RunSpec& run) {
  std::vector<std::string> argv = {coalesce};
  argv.insert(argv.end(), run.args.begin(), run.args.end());
  argv.push_back("--out");
  argv.push_back(RunDir(plan, run));
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const std::string log = LogFile(plan, run);
  fs::create_directories(fs::path(log).parent_path());
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The child: a process group of its own (the terminal's Ctrl-C goes to
    // the sweep, which decides), the default signal dispositions, output
    // into the run's log.
    setpgid(0, 0);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(cargv[0], cargv.data());
    std::fprintf(stderr, "coalesce sweep: cannot exec %s: %s\n", cargv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also here: no race with the child's own call
  return pid;
}

void WriteStatus(const Plan& plan, const RunSpec& run, int wstatus, bool timed_out, double started,
                 double wall, double cpu) {
  char buf[512];
  const int code = !timed_out && WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  const int sig = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
  std::snprintf(buf, sizeof buf,
                "{\"run\": \"%s\", \"hash\": \"%s\", \"exit_code\": %d, \"signal\": %d, \"timed_out\": %s, "
                "\"wall_seconds\": %.6f, \"cpu_seconds\": %.6f, \"started_at\": %.3f}\n",
                run.id.c_str(), run.hash.c_str(), code, sig, timed_out ? "true" : "false", wall, cpu, started);
  WriteFileAtomic(StatusFile(plan, run), buf);
}

// A killed `coalesce run` leaves its staging folder (OUT.partial-PID):
// removed, so only complete runs stay behind.
void RemovePartials(const Plan& plan, const RunSpec& r) {
  std::error_code ec;
  const fs::path runs = fs::path(RunDir(plan, r)).parent_path();
  if (!fs::exists(runs, ec)) return;
  for (const auto& entry : fs::directory_iterator(runs, ec)) {
    if (entry.path().filename().string().rfind(r.id + ".partial-", 0) == 0) fs::remove_all(entry.path(), ec);
  }
}

std::string Clock(double s) {
  char buf[32];
  const long t = std::lround(std::max(0.0, s));
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

}  // namespace

RunStatus ReadStatus(const std::string& file) {
  RunStatus s;
  std::error_code ec;
  if (!fs::exists(file, ec)) return s;
  try {
    const YAML::Node n = YAML::LoadFile(file);  // JSON is YAML
    s.hash = n["hash"].as<std::string>();
    s.exit_code = n["exit_code"].as<int>();
    s.signal = n["signal"].as<int>();
    s.timed_out = n["timed_out"].as<bool>();
    s.wall_seconds = n["wall_seconds"].as<double>();
    s.started_at = n["started_at"].as<double>();
    s.present = true;
  } catch (const std::exception&) {
    s.present = false;  // a torn or foreign file: the run counts as not done
  }
  return s;
}

int RunPool(const Plan& plan, const std::vector<int>& which, const PoolOptions& opt, cli::Io& io) {
  std::vector<int> todo;
  int skipped = 0;
  for (int i : which) {
    const RunSpec& r = plan.runs[i];
    if (opt.resume) {
      const RunStatus s = ReadStatus(StatusFile(plan, r));
      if (s.present && s.hash == r.hash) {
        ++skipped;
        continue;
      }
    }
    // A run about to be (re)done: its old status and outputs go first, so a
    // stale result can never be collected as this run's.
    std::error_code ec;
    fs::remove(StatusFile(plan, r), ec);
    fs::remove_all(RunDir(plan, r), ec);
    todo.push_back(i);
  }
  if (skipped > 0) io.err << "coalesce sweep: --resume: " << skipped << " run(s) already done\n";

  g_stop = 0;
  if (pipe2(g_wake, O_NONBLOCK | O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  struct sigaction sa {}, old_int {}, old_term {}, chld {}, old_chld {};
  sa.sa_handler = OnStop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  chld.sa_handler = OnChild;
  chld.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  sigemptyset(&chld.sa_mask);
  sigaction(SIGCHLD, &chld, &old_chld);

  std::map<pid_t, Child> running;
  size_t next = 0;
  int done = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double last_shown = -1;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto show = [&](bool final) {
    const double e = elapsed();
    if (!final && e - last_shown < 0.5) return;
    last_shown = e;
    const int total = static_cast<int>(todo.size());
    const double eta = done > 0 ? e / done * (total - done) : 0;
    char buf[200];
    const int width = 30;
    const int filled = total > 0 ? width * done / total : width;
    std::snprintf(buf, sizeof buf, "\r[%-*s] %d/%d runs  %d running  %d not ok  elapsed %s  ETA %s ", width,
                  std::string(filled, '#').c_str(), done, total, static_cast<int>(running.size()), failed,
                  Clock(e).c_str(), done > 0 ? Clock(eta).c_str() : "?");
    io.err << buf << (final ? "\n" : "") << std::flush;
  };

  while ((next < todo.size() || !running.empty())) {
    if (g_stop) break;
    while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, opt.jobs)) {
      const RunSpec& r = plan.runs[todo[next++]];
      Child c;
      c.index = r.index;
      c.started = Now();
      c.start = std::chrono::steady_clock::now();
      c.pid = Spawn(opt.coalesce, plan, r);
      running[c.pid] = c;
    }
    int wstatus = 0;
    // wait4: the run's own CPU time too (status cpu_seconds), which the
    // overhead benchmark sets against the sweep's, whatever the machine's load.
    struct rusage usage {};
    const pid_t pid = wait4(-1, &wstatus, WNOHANG, &usage);
    if (pid > 0 && running.count(pid)) {
      const Child c = running[pid];
      running.erase(pid);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
      if (c.killed_for_timeout || WIFSIGNALED(wstatus)) RemovePartials(plan, plan.runs[c.index]);
      const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      WriteStatus(plan, plan.runs[c.index], wstatus, c.killed_for_timeout, c.started, wall, cpu);
      ++done;
      if (c.killed_for_timeout || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) > 1) ++failed;
      if (opt.progress) show(false);
      continue;
    }
    if (opt.run_timeout > 0) {
      for (auto& [p, c] : running) {
        const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
        if (!c.killed_for_timeout && age > opt.run_timeout) {
          c.killed_for_timeout = true;
          kill(-p, SIGKILL);
        }
      }
    }
    if (opt.progress) show(false);
    // Woken by the child's end (SIGCHLD), not by a clock: the 2 ms polling
    // this replaces cost a tenth of a 10-run sweep's own CPU. 100 ms bounds
    // how late a timeout or the progress bar can be.
    WaitForEvent(100);
  }

  int rc = 0;
  if (g_stop) {
    // Interrupted: the unfinished runs are killed and leave nothing (no
    // status file, no output, no partial folder), so what is left behind
    // is complete runs only and --resume redoes exactly the rest.
    for (const auto& [p, c] : running) kill(-p, SIGKILL);
    for (const auto& [p, c] : running) {
      int ws = 0;
      waitpid(p, &ws, 0);
      const RunSpec& r = plan.runs[c.index];
      std::error_code ec;
      fs::remove_all(RunDir(plan, r), ec);
      RemovePartials(plan, r);
    }
    io.err << "\ncoalesce sweep: interrupted: " << done << " run(s) complete, " << running.size()
           << " stopped and removed; --resume continues\n";
    rc = 130;
  } else if (opt.progress) {
    show(true);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGCHLD, &old_chld, nullptr);
  close(g_wake[0]);
  close(g_wake[1]);
  g_wake[0] = g_wake[1] = -1;
  return rc;
}

}  // namespace coalesce::sweep
