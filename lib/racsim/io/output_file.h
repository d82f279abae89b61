#pragma once
// Output files, written whole or not at all (docs/reliability.md).
//
// An -o path is checked before any work starts (resolve_output): it must name
// a regular file or nothing yet, in an existing folder, and not an input of
// the run; a symbolic link is followed to the file it names, which is then
// written (the link stays). The content goes to a temporary file beside the
// target, created at once (so a read-only or full folder fails before the
// run; never through an existing name), locked while it is written, and
// renamed over the target only when complete (AtomicFile). The temporary name
// is <name>.racsim-tmp.<pid>[-k]@<host>: a file of that pattern whose pid is
// gone on this host and whose lock is free (its process is dead, in whatever
// pid namespace), owned by this user, is stale; the first AtomicFile of a
// process in a folder removes such files (remove_stale_temps).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace racsim::io {

/// The file that option `flag` (e.g. "-o") = `path` names: the end of its symbolic links,
/// absolute, each link read against its real folder. Throws InputError for a folder, a
/// device, a FIFO or socket, a missing parent folder, and for the same file as one of `inputs`.
std::string resolve_output(const std::string& flag, const std::string& path, const std::vector<std::string>& inputs);

/// Refuses (InputError) two outputs that resolve to the same file: pairs of (what, resolved path).
void check_distinct(const std::vector<std::pair<std::string, std::string>>& outputs);

/// A temporary file beside `target` that becomes `target` on commit() and is removed
/// otherwise (destructor). Environment failures throw OutputError with the errno text.
class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return temp_; }
  /// Appends bytes to the temporary file (text outputs; HDF5 opens temp_path() itself).
  void write(const std::string& bytes);
  /// Closes and renames over the target (atomic against the process dying; no fsync, so
  /// not a promise against power loss).
  void commit();

 private:
  std::string target_, temp_;
  int fd_ = -1;
  bool committed_ = false;
};

/// SIGINT, SIGTERM and SIGHUP remove the temporary files being written, then end the
/// process as the signal would (a sweep's workers inherit it: a worker removes its own, and
/// its parent's once the parent is gone).
void remove_temp_files_on_signals();

/// Writes `bytes` to `target` through an AtomicFile.
void write_file_atomically(const std::string& target, const std::string& bytes);

/// Checks that a file can be created beside `target` now (OutputError otherwise): for outputs
/// written only at the end of long work.
void probe_writable(const std::string& target);

/// Removes, in `folder`, the temporary files of racsim processes that no longer run (this
/// host, this user, unlocked, the pattern above); returns how many. Every call scans; an
/// AtomicFile scans its folder only the first time in a process (a sweep writes thousands).
std::size_t remove_stale_temps(const std::string& folder);

/// "<what>: <strerror(err)>" as an OutputError.
[[noreturn]] void throw_output_error(const std::string& what, int err);

}  // namespace racsim::io
