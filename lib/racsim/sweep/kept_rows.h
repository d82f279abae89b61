#pragma once
// The rows a `racsim sweep --resume` keeps, in index order, without holding them: the old
// summary's, read a block at a time, and the journal's, whose lines come in the order the runs
// finished (and may repeat a run): they are sorted in pieces into an unlinked temporary file
// beside the journal and merged back. A resume of 10^6 rows holds a block, a piece, a read
// buffer per piece and a bit per run (docs/scale.md), where it held every kept row as columns.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "racsim/sweep/sweep.h"

namespace racsim::sweep {

class KeptRows {
 public:
  /// Journal lines a piece holds before it is sorted and written out.
  static constexpr std::size_t kPieceLines = 16384;

  /// Reads both sources once: `summary` (none when the file does not exist) and the journal
  /// `journal` (its lines that do not parse are skipped: an interrupted write). `sweep` is the
  /// sweep being resumed (its head): a summary of another sweep is an InputError. The rows kept
  /// are the completed and diverged ones of runs below its total; a journal row wins over the
  /// summary's, a later journal line over an earlier one (each run once). The summary is read
  /// `summary_block` rows at a time (the summary writer's block, sweep.h).
  KeptRows(const SweepTable& sweep, const std::string& summary, const std::string& journal,
           std::size_t piece_lines = kPieceLines, std::size_t summary_block = kSummaryBlock);
  ~KeptRows();
  KeptRows(const KeptRows&) = delete;
  KeptRows& operator=(const KeptRows&) = delete;

  /// The rows kept (of every shard).
  std::size_t size() const { return count_; }
  /// Whether run i has a kept row.
  bool kept(std::size_t i) const { return i < bits_.size() && bits_[i]; }

  /// One pass over the kept rows in index order (each pass reads the sources again).
  class Pass {
   public:
    ~Pass();
    Pass(Pass&&) noexcept;
    Pass& operator=(Pass&&) = delete;
    /// The next row's index (SIZE_MAX after the last row).
    std::size_t index() const;
    /// The next row, then the one after it.
    SweepRow take();

   private:
    friend class KeptRows;
    struct Impl;
    explicit Pass(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
  };
  Pass pass() const;

 private:
  /// A file descriptor, closed with its holder (also when the constructor throws).
  struct Fd {
    int fd = -1;
    Fd() = default;
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd();
  };
  SweepTable head_;
  std::size_t block_;
  std::string summary_;
  bool summary_in_memory_ = false;   // a summary not in index order: held sorted (racsim writes none)
  RowColumns summary_rows_;
  Fd spill_;                         // the journal's sorted pieces, one after another
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pieces_;  // byte ranges in the spill
  std::vector<bool> bits_;           // per run: kept
  std::size_t count_ = 0;
};

}  // namespace racsim::sweep
