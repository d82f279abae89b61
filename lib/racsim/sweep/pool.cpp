#include "racsim/sweep/pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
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
  int joints;  // of the per-joint metrics
  int contact;  // the contact metrics follow the arm's
  double diverged_time;
  double m[7 * kMaxJoints + 4 + 6 + 1];  // the metrics in their table order (sim::for_each_metric), wall time
  double margin[3];  // lambda_star, resolution, rho_max
  std::uint64_t seed;
  char reason[256];
};
static_assert(sizeof(Wire) < PIPE_BUF, "one atomic pipe write");

Wire to_wire(const RunOutcome& o) {
  Wire w{};
  w.status = static_cast<int>(o.status);
  w.diverged_time = o.diverged_time;
  w.joints = o.metrics.dof;
  w.contact = o.metrics.contact;
  std::size_t k = 0;
  sim::for_each_metric(o.metrics, [&](const char*, int width, bool, const char*, const double* v) {
    for (int j = 0; j < width; ++j) w.m[k++] = v[j];
  });
  w.m[k] = o.wall_time;
  w.margin[0] = o.lambda_star, w.margin[1] = o.resolution, w.margin[2] = o.rho_max;
  w.seed = o.seed;
  std::snprintf(w.reason, sizeof w.reason, "%s", o.reason.c_str());
  return w;
}

RunOutcome from_wire(const Wire& w) {
  RunOutcome o;
  o.status = static_cast<RunStatus>(w.status);
  o.diverged_time = w.diverged_time;
  o.metrics = sim::Metrics(w.joints, w.contact != 0);
  std::size_t k = 0;
  sim::for_each_metric(o.metrics, [&](const char*, int width, bool, const char*, double* v) {
    for (int j = 0; j < width; ++j) v[j] = w.m[k++];
  });
  o.wall_time = w.m[k];
  o.lambda_star = w.margin[0], o.resolution = w.margin[1], o.rho_max = w.margin[2];
  o.seed = w.seed;
  o.reason = w.reason;
  return o;
}

// A worker process: reads job indices from `in`, runs them, writes one Wire
// per job to `out`; exits at end of input.
struct Worker {
  pid_t pid = -1;
  int in = -1, out = -1;   // the parent's ends
  bool busy = false;
  std::size_t slot = 0;    // position in indices of its current job
  Clock::time_point start;
};

[[noreturn]] void worker_main(int in, int out, const JobFn& fn) {
  std::size_t index;
  while (::read(in, &index, sizeof index) == static_cast<ssize_t>(sizeof index)) {
    RunOutcome o;
    try {
      o = fn(index);
    } catch (const std::exception& e) {
      o = RunOutcome{};
      o.status = RunStatus::failed;
      o.reason = std::string("error: ") + e.what();
    }
    const Wire w = to_wire(o);
    if (::write(out, &w, sizeof w) != static_cast<ssize_t>(sizeof w)) ::_exit(1);
  }
  ::_exit(0);
}

}  // namespace

std::vector<RunOutcome> run_pool(const RunList& indices, const JobFn& fn, const PoolOptions& opt) {
  std::vector<RunOutcome> out(opt.keep ? indices.size() : 0);
  std::vector<Worker> workers;
  std::size_t next = 0;
  Progress pr;
  pr.total = indices.size();
  const auto t0 = Clock::now();
  const std::size_t jobs = std::min<std::size_t>(opt.jobs < 1 ? 1 : static_cast<std::size_t>(opt.jobs), indices.size());
  auto busy_count = [&] {
    std::size_t n = 0;
    for (const auto& w : workers) n += w.busy ? 1 : 0;
    return n;
  };
  auto report = [&] {
    pr.running = busy_count();
    pr.elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (opt.on_progress) opt.on_progress(pr);
  };
  auto finish = [&](std::size_t slot, RunOutcome o) {
    ++pr.done;
    if (o.status == RunStatus::failed || o.status == RunStatus::timed_out) ++pr.failed;
    if (o.status == RunStatus::diverged) ++pr.diverged;
    if (opt.on_done) opt.on_done(indices[slot], o);
    if (opt.keep) out[slot] = std::move(o);
  };
  auto spawn = [&]() -> Worker {
    int to_child[2], from_child[2];
    if (::pipe(to_child) != 0 || ::pipe(from_child) != 0) throw std::runtime_error("sweep: pipe failed");
    std::fflush(nullptr);  // nothing buffered may be written twice
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("sweep: fork failed");
    if (pid == 0) {
      // The worker dies with its parent (a SIGKILL of the sweep leaves no worker writing): SIGTERM,
      // whose handler removes the worker's temporary files; and at once if the parent is gone already.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(1);
      ::close(to_child[1]);
      ::close(from_child[0]);
      for (const auto& w : workers) ::close(w.in), ::close(w.out);
      worker_main(to_child[0], from_child[1], fn);
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    Worker w;
    w.pid = pid;
    w.in = to_child[1];
    w.out = from_child[0];
    return w;
  };
  auto retire = [&](Worker& w, bool kill_it) {
    if (kill_it) ::kill(w.pid, SIGKILL);
    ::close(w.in);
    ::close(w.out);
    int st = 0;
    ::waitpid(w.pid, &st, 0);
    w.pid = -1;
    return st;
  };
  auto assign = [&](Worker& w) {
    if (next >= indices.size()) return false;
    const std::size_t index = indices[next];
    if (::write(w.in, &index, sizeof index) != static_cast<ssize_t>(sizeof index)) return false;
    w.busy = true;
    w.slot = next++;
    w.start = Clock::now();
    return true;
  };
  ::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe is reported by write, not by a signal

  for (std::size_t k = 0; k < jobs; ++k) workers.push_back(spawn());
  for (auto& w : workers) assign(w);
  while (busy_count() > 0) {
    report();
    std::vector<pollfd> fds;
    std::vector<std::size_t> who;
    int wait_ms = 1000;
    for (std::size_t k = 0; k < workers.size(); ++k) {
      if (!workers[k].busy) continue;
      fds.push_back({workers[k].out, POLLIN, 0});
      who.push_back(k);
      if (opt.timeout > 0) {
        const double left = opt.timeout - std::chrono::duration<double>(Clock::now() - workers[k].start).count();
        wait_ms = std::min(wait_ms, std::max(0, static_cast<int>(left * 1000) + 1));
      }
    }
    ::poll(fds.data(), fds.size(), wait_ms);
    for (std::size_t f = 0; f < fds.size(); ++f) {
      Worker& w = workers[who[f]];
      const double age = std::chrono::duration<double>(Clock::now() - w.start).count();
      const bool ready = fds[f].revents != 0;
      if (!ready && !(opt.timeout > 0 && age > opt.timeout)) continue;
      RunOutcome o;
      bool replace = false;
      if (ready) {
        Wire wire{};
        const ssize_t n = ::read(w.out, &wire, sizeof wire);
        if (n == static_cast<ssize_t>(sizeof wire)) {
          o = from_wire(wire);
        } else {  // the worker died during the job
          const int st = retire(w, false);
          o.status = RunStatus::failed;
          o.reason = WIFSIGNALED(st) ? "crashed: signal " + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")"
                                     : "exited with status " + std::to_string(WEXITSTATUS(st)) + " without a result";
          replace = true;
        }
      } else {
        retire(w, true);
        o.status = RunStatus::timed_out;
        o.reason = "killed after the timeout of " + std::to_string(opt.timeout) + " s";
        o.wall_time = age;
        replace = true;
      }
      w.busy = false;
      finish(w.slot, std::move(o));
      if (replace && next < indices.size()) w = spawn();
      if (w.pid > 0 && !assign(w) && next < indices.size()) {  // its pipe broke: replace it
        retire(w, true);
        w = spawn();
        assign(w);
      }
    }
  }
  // No jobs left: end of input lets every worker exit.
  for (auto& w : workers)
    if (w.pid > 0) retire(w, false);
  report();
  return out;
}

}  // namespace racsim::sweep
