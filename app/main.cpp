#include <malloc.h>

#include "cli.h"

int main(int argc, char** argv) {
  // zlib allocates and frees its ~256 KB deflate state for every compressed
  // chunk on the HDF5 I/O thread. With glibc's default trim threshold that
  // thread's arena hands the pages back (madvise) and faults them in again each
  // time: over half of a default run's wall time. Keep freed memory (docs/performance.md).
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return racsim::app::main_cli(argc, argv);
}
