#include "racsim/io/output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <set>

#include "racsim/core/error.h"

namespace racsim::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTag = ".racsim-tmp.";

std::string host_name() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "localhost";
  for (char* c = buf; *c; ++c)
    if (*c == '/') *c = '_';
  return buf;
}

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// The temporary files being written (for the signal handler), each with the process that
// writes it: a sweep writes its summary's two while its forked workers write their runs'. A
// worker inherits its parent's entries and removes them only once the parent is gone (the
// worker's parent is then another process): a worker killed alone leaves them to the parent.
struct LiveTemp {
  const char* volatile path = nullptr;
  volatile pid_t owner = 0;
};
constexpr int kLiveTemps = 8;
LiveTemp g_live_temps[kLiveTemps];

void register_temp(const char* path) {
  for (auto& e : g_live_temps)
    if (!e.path) {
      e.owner = ::getpid();
      e.path = path;
      return;
    }
}
void unregister_temp(const char* path) {
  for (auto& e : g_live_temps)
    if (e.path == path) e.path = nullptr;
}

extern "C" void remove_temp_and_die(int sig) {
  const pid_t self = ::getpid(), parent = ::getppid();  // both async-signal-safe
  for (auto& e : g_live_temps)
    if (const char* p = e.path; p && (e.owner == self || e.owner != parent)) ::unlink(p);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// The folders this process has cleaned (a forked sweep worker inherits its parent's).
std::set<std::string>& cleaned() {
  static std::set<std::string> s;
  return s;
}

}  // namespace

void throw_output_error(const std::string& what, int err) {
  throw OutputError(what + ": " + std::strerror(err));
}

void remove_temp_files_on_signals() {
  std::signal(SIGINT, remove_temp_and_die);
  std::signal(SIGTERM, remove_temp_and_die);
  std::signal(SIGHUP, remove_temp_and_die);
}

std::string resolve_output(const std::string& flag, const std::string& path, const std::vector<std::string>& inputs) {
  const std::string where = flag + " " + path;
  if (path.empty()) throw InputError(flag + ": the output path is empty");
  if (path.back() == '/') throw InputError(where + ": names a folder; give a file name");
  // Each hop: the link's real folder (symbolic links in it resolved), then the link's target
  // read against that folder, as the kernel would.
  auto real_folder = [&](const fs::path& p) {
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) != 0)
      throw InputError(where + ": the folder " + dir.string() + " does not exist");
    if (!S_ISDIR(ds.st_mode)) throw InputError(where + ": " + dir.string() + " is not a folder");
    return fs::canonical(dir);
  };
  fs::path p = real_folder(path) / fs::path(path).filename();
  for (int hop = 0;; ++hop) {
    struct stat ls {};
    if (::lstat(p.c_str(), &ls) != 0 || !S_ISLNK(ls.st_mode)) break;
    if (hop == 40) throw InputError(where + ": too many levels of symbolic links");
    const fs::path to = fs::read_symlink(p);
    const fs::path next = to.is_absolute() ? to : p.parent_path() / to;
    if (next.filename().empty()) throw InputError(where + ": the link names a folder");
    p = real_folder(next) / next.filename();
  }
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw InputError(where + ": " + p.string() + " is " + kind_of(st.st_mode) +
                       "; racsim writes only regular files");
    for (const auto& in : inputs) {
      struct stat is {};
      if (!in.empty() && ::stat(in.c_str(), &is) == 0 && is.st_dev == st.st_dev && is.st_ino == st.st_ino)
        throw InputError(where + ": that is the input " + in + "; choose another output file");
    }
  }
  return p.string();
}

void check_distinct(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (outputs[i].second == outputs[j].second)
        throw InputError(outputs[i].first + " and " + outputs[j].first + " are the same file (" + outputs[i].second +
                         "); choose other names");
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  const fs::path t(target_);
  const std::string folder = folder_of(target_);
  if (!cleaned().count(folder)) remove_stale_temps(folder);
  std::string name = t.filename().string();
  const std::string pid = std::to_string(::getpid()), host = "@" + host_name();
  for (int k = 0;; ++k) {
    // <name>.racsim-tmp.<pid>[-k]@<host>: never through an existing name (no symlink planted
    // for a predictable pid is followed), a long target shortened to fit.
    const std::string suffix = std::string(kTag) + pid + (k ? "-" + std::to_string(k) : "") + host;
    std::string stem = name;
    if (stem.size() + suffix.size() > NAME_MAX && stem.size() <= NAME_MAX)
      stem.resize(NAME_MAX > suffix.size() ? NAME_MAX - suffix.size() : 1);
    temp_ = (t.parent_path() / (stem + suffix)).string();
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ >= 0) break;
    if (errno != EEXIST || k == 100) throw_output_error("cannot create a file beside " + target_, errno);
  }
  // The lock says "alive" to other processes' cleaners (held while this fd is open; a dead
  // process's locks are gone, whatever its pid namespace).
  ::flock(fd_, LOCK_EX | LOCK_NB);
  register_temp(temp_.c_str());
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
  unregister_temp(temp_.c_str());
  if (fd_ >= 0) ::close(fd_);
}

void AtomicFile::write(const std::string& bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw_output_error("cannot write " + target_, n < 0 ? errno : ENOSPC);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  // Checked before the rename: a text output's last write-back error shows at close.
  const int fd = fd_, lock = ::dup(fd_);  // the lock (shared by the duplicate) outlives the close
  fd_ = -1;
  const int closed = ::close(fd), close_errno = errno;
  const int renamed = closed == 0 ? std::rename(temp_.c_str(), target_.c_str()) : -1, rename_errno = errno;
  if (lock >= 0) ::close(lock);
  if (closed != 0) throw_output_error("cannot write " + target_, close_errno);
  if (renamed != 0) throw_output_error("cannot rename onto " + target_, rename_errno);
  committed_ = true;
  unregister_temp(temp_.c_str());
}

void write_file_atomically(const std::string& target, const std::string& bytes) {
  AtomicFile f(target);
  f.write(bytes);
  f.commit();
}

void probe_writable(const std::string& target) { AtomicFile probe(target); }

namespace {
// True when process `pid` runs here: it exists and is not a zombie (a worker killed with its
// sweep stays a zombie until its parent, or init, reaps it; its files are stale already).
bool running_here(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);
  const auto paren = text.rfind(')');  // "pid (comm) S ...": the comm may hold spaces and parentheses
  if (paren == std::string::npos || paren + 2 >= text.size()) return true;  // no /proc: take it as alive
  const char state = text[paren + 2];
  return state != 'Z' && state != 'X';
}
}  // namespace

std::size_t remove_stale_temps(const std::string& folder) {
  cleaned().insert(folder);
  DIR* d = ::opendir(folder.c_str());
  if (!d) return 0;
  const std::string host = "@" + host_name();
  const uid_t me = ::getuid();
  std::size_t removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    const auto tag = name.rfind(kTag);
    if (tag == std::string::npos) continue;
    const std::string rest = name.substr(tag + std::strlen(kTag));  // <pid>[-k]@<host>
    const auto at = rest.find('@');
    if (at == 0 || at == std::string::npos || rest.substr(at) != host) continue;
    const std::string id = rest.substr(0, at);
    const std::string pid_text = id.substr(0, id.find('-'));
    if (pid_text.empty() || pid_text.size() > 9 || pid_text.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid <= 0 || pid == ::getpid() || running_here(pid)) continue;  // alive here: keep
    // The pid is gone here, but its process may live in another pid namespace: only an
    // unlocked file is stale. Taken by its descriptor, so a file swapped in meanwhile is kept.
    const std::string path = folder + "/" + name;
    const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) continue;
    struct stat st {}, now {};
    const bool ours = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == me &&
                      ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::lstat(path.c_str(), &now) == 0 &&
                      now.st_ino == st.st_ino && now.st_dev == st.st_dev;
    if (ours && ::unlink(path.c_str()) == 0) ++removed;
    ::close(fd);
  }
  ::closedir(d);
  return removed;
}

}  // namespace racsim::io
