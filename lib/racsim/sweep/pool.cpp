#include "racsim/sweep/pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace racsim::sweep {

const char* run_status_name(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::failed: return "failed";
    case RunStatus::timed_out: return "timed_out";
  }
  return "failed";
}

RunStatus run_status_from_name(const std::string& s) {
  for (auto st : {RunStatus::completed, RunStatus::diverged, RunStatus::failed, RunStatus::timed_out})
    if (s == run_status_name(st)) return st;
  throw std::invalid_argument("unknown run status: " + s);
}

namespace {

using Clock = std::chrono::steady_clock;

// The result as it crosses the pipe (same binary on both ends; < PIPE_BUF, so one write).
struct Wire {
  int status;
  double diverged_time;
  double m[11];  // max_abs_e 2, rms_e 2, max_abs_u 2, peak, integrator error, drift, wall, (spare)
  std::uint64_t seed;
  char reason[256];
};
static_assert(sizeof(Wire) < PIPE_BUF, "one atomic pipe write");

Wire to_wire(const RunOutcome& o) {
  Wire w{};
  w.status = static_cast<int>(o.status);
  w.diverged_time = o.diverged_time;
  const auto& m = o.metrics;
  const double v[] = {m.max_abs_e(0), m.max_abs_e(1), m.rms_e(0), m.rms_e(1), m.max_abs_u(0), m.max_abs_u(1),
                      m.peak_xbar_norm, m.max_integrator_error, m.drift, o.wall_time, 0};
  std::memcpy(w.m, v, sizeof v);
  w.seed = o.seed;
  std::snprintf(w.reason, sizeof w.reason, "%s", o.reason.c_str());
  return w;
}

RunOutcome from_wire(const Wire& w) {
  RunOutcome o;
  o.status = static_cast<RunStatus>(w.status);
  o.diverged_time = w.diverged_time;
  auto& m = o.metrics;
  m.max_abs_e = Vec2(w.m[0], w.m[1]);
  m.rms_e = Vec2(w.m[2], w.m[3]);
  m.max_abs_u = Vec2(w.m[4], w.m[5]);
  m.peak_xbar_norm = w.m[6];
  m.max_integrator_error = w.m[7];
  m.drift = w.m[8];
  o.wall_time = w.m[9];
  o.seed = w.seed;
  o.reason = w.reason;
  return o;
}

struct Child {
  pid_t pid;
  int fd;
  std::size_t slot;  // position in indices
  Clock::time_point start;
};

[[noreturn]] void child_main(int fd, const JobFn& fn, std::size_t index) {
  RunOutcome o;
  try {
    o = fn(index);
  } catch (const std::exception& e) {
    o = RunOutcome{};
    o.status = RunStatus::failed;
    o.reason = std::string("error: ") + e.what();
  }
  const Wire w = to_wire(o);
  const ssize_t n = ::write(fd, &w, sizeof w);
  ::_exit(n == static_cast<ssize_t>(sizeof w) ? 0 : 1);
}

}  // namespace

std::vector<RunOutcome> run_pool(const std::vector<std::size_t>& indices, const JobFn& fn, const PoolOptions& opt) {
  std::vector<RunOutcome> out(indices.size());
  std::vector<Child> running;
  std::size_t next = 0;
  Progress pr;
  pr.total = indices.size();
  const auto t0 = Clock::now();
  const int jobs = opt.jobs < 1 ? 1 : opt.jobs;
  auto report = [&] {
    pr.running = running.size();
    pr.elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (opt.on_progress) opt.on_progress(pr);
  };
  auto finish = [&](const Child& c, RunOutcome o) {
    out[c.slot] = std::move(o);
    ++pr.done;
    if (out[c.slot].status == RunStatus::failed || out[c.slot].status == RunStatus::timed_out) ++pr.failed;
    if (opt.on_done) opt.on_done(indices[c.slot], out[c.slot]);
  };
  std::fflush(nullptr);  // nothing buffered may be written twice by the children

  while (next < indices.size() || !running.empty()) {
    // Start jobs up to the limit.
    while (next < indices.size() && static_cast<int>(running.size()) < jobs) {
      int p[2];
      if (::pipe(p) != 0) throw std::runtime_error("sweep: pipe failed");
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("sweep: fork failed");
      if (pid == 0) {
        ::close(p[0]);
        for (const auto& c : running) ::close(c.fd);
        child_main(p[1], fn, indices[next]);
      }
      ::close(p[1]);
      running.push_back({pid, p[0], next, Clock::now()});
      ++next;
    }
    report();
    // Wait for a result or the nearest timeout.
    std::vector<pollfd> fds;
    for (const auto& c : running) fds.push_back({c.fd, POLLIN, 0});
    int wait_ms = 1000;
    if (opt.timeout > 0) {
      for (const auto& c : running) {
        const double left = opt.timeout - std::chrono::duration<double>(Clock::now() - c.start).count();
        wait_ms = std::min(wait_ms, std::max(0, static_cast<int>(left * 1000) + 1));
      }
    }
    ::poll(fds.data(), fds.size(), wait_ms);
    // Collect what finished; kill what overran.
    for (std::size_t k = 0; k < running.size();) {
      Child& c = running[k];
      const bool ready = fds[k].revents != 0;
      const double age = std::chrono::duration<double>(Clock::now() - c.start).count();
      if (!ready && !(opt.timeout > 0 && age > opt.timeout)) {
        ++k;
        continue;
      }
      RunOutcome o;
      if (ready) {
        Wire w{};
        const ssize_t n = ::read(c.fd, &w, sizeof w);
        int st = 0;
        ::waitpid(c.pid, &st, 0);
        if (n == static_cast<ssize_t>(sizeof w)) {
          o = from_wire(w);
        } else {
          o.status = RunStatus::failed;
          o.reason = WIFSIGNALED(st) ? "crashed: signal " + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")"
                                     : "exited with status " + std::to_string(WEXITSTATUS(st)) + " without a result";
        }
      } else {
        ::kill(c.pid, SIGKILL);
        ::waitpid(c.pid, nullptr, 0);
        o.status = RunStatus::timed_out;
        o.reason = "killed after the timeout of " + std::to_string(opt.timeout) + " s";
        o.wall_time = age;
      }
      ::close(c.fd);
      finish(c, std::move(o));
      running.erase(running.begin() + static_cast<long>(k));
      fds.erase(fds.begin() + static_cast<long>(k));
    }
  }
  report();
  return out;
}

}  // namespace racsim::sweep
