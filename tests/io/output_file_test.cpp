// Output files (io/output_file.h): what -o may name, the temporary file and its rename,
// and which stale temporary files are removed.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <filesystem>
#include <fstream>

#include "racsim/core/error.h"
#include "racsim/io/output_file.h"

namespace racsim::io {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("racsim_out_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
  std::string operator/(const std::string& name) const { return (p / name).string(); }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string host() {
  char b[HOST_NAME_MAX + 1] = {};
  ::gethostname(b, sizeof b - 1);
  return b;
}

/// The pid of a process that has exited and been reaped.
pid_t dead_pid() {
  const pid_t c = ::fork();
  if (c == 0) ::_exit(0);
  ::waitpid(c, nullptr, 0);
  return c;
}

TEST(OutputFile, ASymlinkIsFollowedToTheFileItNames) {
  TempDir d;
  fs::create_directory(d.p / "sub");
  fs::create_symlink("sub/b.h5", d.p / "a.h5");  // a -> sub/b (not there yet)
  fs::create_symlink("../a.h5", d.p / "sub" / "c.h5");  // c -> a -> sub/b
  EXPECT_EQ(resolve_output("-o", d / "sub/c.h5", {}), d / "sub/b.h5");
  write_file_atomically(resolve_output("-o", d / "a.h5", {}), "content");
  EXPECT_TRUE(fs::is_symlink(d.p / "a.h5"));  // the link stays, its file is written
  EXPECT_EQ(slurp(d / "sub/b.h5"), "content");
}

TEST(OutputFile, ALinkIsReadAgainstItsRealFolderNotItsSpelling) {
  // L -> real/c/d; real/c/d/lnk -> ../../out.h5, which names real/out.h5 (not ./out.h5 beside L).
  TempDir d;
  fs::create_directories(d.p / "real/c/d");
  fs::create_directory_symlink("real/c/d", d.p / "L");
  fs::create_symlink("../../out.h5", d.p / "real/c/d/lnk");
  EXPECT_EQ(resolve_output("-o", d / "L/lnk", {}), d / "real/out.h5");
}

TEST(OutputFile, ATemporaryNameTakenByAPlantedLinkIsNotFollowed) {
  TempDir d;
  std::ofstream(d / "victim.txt") << "precious";
  fs::create_symlink("victim.txt", d.p / ("x.h5.racsim-tmp." + std::to_string(::getpid()) + "@" + host()));
  {
    AtomicFile f(d / "x.h5");
    EXPECT_FALSE(fs::is_symlink(f.temp_path())) << f.temp_path();
    f.write("new");
    f.commit();
  }
  EXPECT_EQ(slurp(d / "victim.txt"), "precious");
  EXPECT_FALSE(fs::is_symlink(d.p / "x.h5"));
  EXPECT_EQ(slurp(d / "x.h5"), "new");
}

TEST(OutputFile, ALockedTemporaryFileIsKeptEvenWhenItsPidLooksGone) {
  // A writer in another pid namespace: its pid is not ours to see, but it holds the lock.
  TempDir d;
  const std::string path = d / ("a.h5.racsim-tmp." + std::to_string(dead_pid()) + "@" + host());
  std::ofstream(path) << "x";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t holder = ::fork();
  if (holder == 0) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    ::flock(fd, LOCK_EX);
    (void)!::write(ready[1], "1", 1);
    ::pause();
    ::_exit(0);
  }
  char c;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(remove_stale_temps(d.p.string()), 0u);
  EXPECT_TRUE(fs::exists(path));
  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  EXPECT_EQ(remove_stale_temps(d.p.string()), 1u);  // its lock died with it
  EXPECT_FALSE(fs::exists(path));
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(OutputFile, RefusesWhatIsNotARegularFileOrIsAnInput) {
  TempDir d;
  std::ofstream(d / "in.yaml") << "name: x\n";
  fs::create_symlink("in.yaml", d.p / "link.h5");
  auto refused = [&](const std::string& path, const std::vector<std::string>& inputs, const std::string& says) {
    try {
      resolve_output("-o", path, inputs);
      ADD_FAILURE() << path << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused(d.p.string(), {}, "is a folder; racsim writes only regular files");
  refused("/dev/null", {}, "is a character device");
  refused(d / "in.yaml", {d / "in.yaml"}, "that is the input");
  refused(d / "link.h5", {d / "in.yaml"}, "that is the input");  // through the link
  refused(d / "no/such/x.h5", {}, "does not exist");
  EXPECT_NO_THROW(resolve_output("-o", d / "in.yaml", {}));  // an existing regular file that is not an input
}

TEST(OutputFile, TheTargetAppearsOnlyWhenCommitted) {
  TempDir d;
  std::ofstream(d / "t.csv") << "old\n";
  {
    AtomicFile f(d / "t.csv");
    EXPECT_TRUE(fs::exists(f.temp_path()));
    EXPECT_EQ(fs::path(f.temp_path()).parent_path(), d.p);  // beside the target: the rename stays on its file system
    f.write("new\n");
    EXPECT_EQ(slurp(d / "t.csv"), "old\n");
    f.commit();
    EXPECT_FALSE(fs::exists(f.temp_path()));
  }
  EXPECT_EQ(slurp(d / "t.csv"), "new\n");
  std::string temp;
  {
    AtomicFile f(d / "u.csv");
    temp = f.temp_path();
    f.write("abandoned");
  }  // not committed: nothing
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(d / "u.csv"));
}

TEST(OutputFile, ALongNameGetsATemporaryNameThatFits) {
  TempDir d;
  const std::string name(NAME_MAX - 3, 'x');
  AtomicFile f(d / (name + ".h5"));
  EXPECT_LE(fs::path(f.temp_path()).filename().string().size(), static_cast<std::size_t>(NAME_MAX));
  f.commit();
  EXPECT_TRUE(fs::exists(d / (name + ".h5")));
}

TEST(OutputFile, OnlyTheTemporaryFilesOfDeadProcessesOfThisHostAreRemoved) {
  TempDir d;
  const std::string h = host();
  const std::string dead = d / ("a.h5.racsim-tmp." + std::to_string(dead_pid()) + "@" + h);
  const std::string alive = d / ("b.h5.racsim-tmp." + std::to_string(::getppid()) + "@" + h);
  const std::string mine = d / ("c.h5.racsim-tmp." + std::to_string(::getpid()) + "@" + h);
  const std::string elsewhere = d / ("d.h5.racsim-tmp." + std::to_string(dead_pid()) + "@not-" + h);
  const std::string other = d / ("e.h5.tmp." + std::to_string(dead_pid()));
  for (const auto& p : {dead, alive, mine, elsewhere, other}) std::ofstream(p) << "x";
  fs::create_directory(d.p / ("f.h5.racsim-tmp." + std::to_string(dead_pid()) + "@" + h));  // not a file
  EXPECT_EQ(remove_stale_temps(d.p.string()), 1u);
  EXPECT_FALSE(fs::exists(dead));
  for (const auto& p : {alive, mine, elsewhere, other}) EXPECT_TRUE(fs::exists(p)) << p;
}

TEST(OutputFile, AnUnwritableFolderFailsWithTheSystemsReason) {
  TempDir d;
  try {
    probe_writable(d / (std::string(NAME_MAX + 10, 'y') + ".h5"));
    ADD_FAILURE() << "an over-long name was accepted";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("File name too long"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace racsim::io

namespace racsim::io {
namespace {

// A zombie (a worker killed with its sweep, not yet reaped) runs nothing: its temporary file is
// stale (issue 20: in 11 of 32 group kills a zombie's file survived the resume).
TEST(OutputFile, AZombiesTemporaryFileIsStale) {
  TempDir d;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  // Not reaped yet: a zombie, which kill(pid, 0) still finds.
  for (int k = 0; k < 200 && ::kill(child, 0) == 0; ++k) {
    std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
    std::string text;
    std::getline(stat, text);
    if (text.find(") Z") != std::string::npos) break;
    ::usleep(10000);
  }
  ASSERT_EQ(::kill(child, 0), 0) << "the child is a zombie until it is reaped";
  const std::string zombie = d / ("z.h5.racsim-tmp." + std::to_string(child) + "@" + host());
  std::ofstream(zombie) << "x";
  EXPECT_EQ(remove_stale_temps(d.p.string()), 1u);
  EXPECT_FALSE(fs::exists(zombie));
  ::waitpid(child, nullptr, 0);
}

}  // namespace
}  // namespace racsim::io
