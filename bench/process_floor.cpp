// The operating system's part of a whole `racsim run`, with no simulation and no library:
// a process that touches PAGES fresh pages of memory (as racsim's heap, HDF5's structures and
// the log block do) and writes BYTES to a new file under a temporary name, then renames it
// (as io::AtomicFile does). On the project's virtual machine the first touch of a page costs
// 10-20 µs, so this is the floor under a whole run's time (docs/performance.md):
//
//   build/racsim_floor PAGES BYTES OUTFILE      e.g.  build/racsim_floor 550 2160344 /tmp/f.bin
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: racsim_floor PAGES BYTES OUTFILE\n");
    return 2;
  }
  const std::size_t pages = std::strtoull(argv[1], nullptr, 10), bytes = std::strtoull(argv[2], nullptr, 10);
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  std::vector<char*> touched;
  for (std::size_t i = 0; i < pages; ++i) {  // one page at a time, as a growing heap is touched
    char* p = static_cast<char*>(std::malloc(page));
    p[0] = static_cast<char>(i);
    touched.push_back(p);
  }
  const std::string out = argv[3], tmp = out + ".tmp";
  const int fd = open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
  if (fd < 0) return 1;
  std::vector<char> block(512 * 51 * sizeof(double), 1);  // one log block of the default scenario
  for (std::size_t done = 0; done < bytes; done += block.size()) {
    const std::size_t n = std::min(block.size(), bytes - done);
    if (write(fd, block.data(), n) != static_cast<ssize_t>(n)) return 1;
  }
  if (close(fd) != 0 || rename(tmp.c_str(), out.c_str()) != 0) return 1;
  long sum = 0;
  for (char* p : touched) sum += p[0];
  return sum == -1 ? 1 : 0;
}
