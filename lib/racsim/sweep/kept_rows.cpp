#include "racsim/sweep/kept_rows.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <queue>
#include <stdexcept>

#include "racsim/core/error.h"
#include "racsim/io/output_file.h"

namespace racsim::sweep {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
/// Bytes a reader of one sorted piece reads at a time.
constexpr std::size_t kPieceBuffer = 1 << 14;

bool keeps(RunStatus s) { return s == RunStatus::completed || s == RunStatus::diverged; }

void write_all(int fd, const std::string& bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) io::throw_output_error("cannot write " + what, n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

// Not in the anonymous namespace: KeptRows::Pass::Impl holds them.
namespace kept_rows_detail {

/// The records "<index> <journal line>\n" of one sorted piece of the spill, one at a time.
struct PieceReader {
  int fd = -1;
  std::uint64_t pos = 0, end = 0;  // the bytes of the piece not yet read
  std::string buf;
  std::size_t at = 0;
  std::uint64_t index = 0;  // the current record's
  std::string line;

  bool next() {
    for (;;) {
      const std::size_t nl = buf.find('\n', at);
      if (nl != std::string::npos) {
        const std::size_t space = buf.find(' ', at);
        if (space == std::string::npos || space > nl) throw std::runtime_error("resume: a damaged sorted piece of the journal");
        index = std::strtoull(buf.c_str() + at, nullptr, 10);
        line.assign(buf, space + 1, nl - space - 1);
        at = nl + 1;
        return true;
      }
      if (pos == end) return false;
      buf.erase(0, at);
      at = 0;
      const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(kPieceBuffer, end - pos));
      const std::size_t had = buf.size();
      buf.resize(had + want);
      const ssize_t n = ::pread(fd, &buf[had], want, static_cast<off_t>(pos));
      if (n < 0 && errno == EINTR) {
        buf.resize(had);
        continue;
      }
      if (n <= 0) throw std::runtime_error("resume: cannot read back the sorted journal");
      buf.resize(had + static_cast<std::size_t>(n));
      pos += static_cast<std::uint64_t>(n);
    }
  }
};

}  // namespace kept_rows_detail

using kept_rows_detail::PieceReader;

KeptRows::KeptRows(const SweepTable& t, const std::string& summary, const std::string& journal, std::size_t piece_lines,
                   std::size_t summary_block)
    : head_(t), block_(std::max<std::size_t>(summary_block, 1)), bits_(t.total, false) {
  head_.rows.clear();
  // The old summary: its head against this sweep's (before any row is read), then every row
  // checked (SummaryReader).
  if (std::ifstream(summary).good()) {
    SummaryReader r(summary, t.total);
    const SweepTable& old = r.head();
    if (old.id != t.id)
      throw InputError("--resume: " + summary + " holds another sweep (id " + old.id + ", this one " + t.id + ")");
    if (old.total != t.total || old.joints != t.joints || old.contact != t.contact || old.paths != t.paths ||
        old.seeds != t.seeds || old.margin != t.margin)
      throw InputError("--resume: " + summary + ": its total_runs, joints, paths or seeds are not this sweep's "
                       "(a file of this sweep's id that was not written by it)");
    RowColumns block;
    while (r.next(&block, block_))
      for (std::size_t k = 0; k < block.size(); ++k)
        if (block.index[k] < t.total && keeps(block.status[k])) bits_[block.index[k]] = true;
    summary_ = summary;
    if (!r.in_order()) {  // not a file racsim wrote: held whole, sorted, as before
      summary_in_memory_ = true;
      read_table_h5(summary, t.total, &summary_rows_);
    }
  }
  // The journal: its rows in pieces of piece_lines lines, each sorted by index (a later line of a
  // run before an earlier one) and written to the spill.
  std::ifstream in(journal);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::pair<std::uint64_t, std::string>> piece;
  std::string spill_path = journal + ".sort.XXXXXX";
  auto flush = [&] {
    if (piece.empty()) return;
    if (spill_.fd < 0) {
      spill_.fd = ::mkostemp(&spill_path[0], O_CLOEXEC);
      if (spill_.fd < 0) io::throw_output_error("cannot create a temporary file beside " + journal, errno);
      ::unlink(spill_path.c_str());  // gone with its descriptor, whatever ends the process
    }
    std::stable_sort(piece.begin(), piece.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string text;
    const std::uint64_t start = pieces_.empty() ? 0 : pieces_.back().second;
    std::uint64_t bytes = 0;
    for (std::size_t k = 0; k < piece.size(); ++k) {
      if (k + 1 < piece.size() && piece[k + 1].first == piece[k].first) continue;  // the later line wins
      text += std::to_string(piece[k].first);
      text += ' ';
      text += piece[k].second;
      text += '\n';
      if (text.size() >= (1u << 20)) write_all(spill_.fd, text, "the sorted journal"), bytes += text.size(), text.clear();
    }
    write_all(spill_.fd, text, "the sorted journal");
    bytes += text.size();
    pieces_.emplace_back(start, start + bytes);
    piece.clear();
  };
  SweepRow r;
  while (std::getline(in, line)) {
    if (!parse_csv_row(line, t.paths.size(), t.shape(), t.margin, &r)) continue;
    if (r.index >= t.total || !keeps(r.outcome.status)) continue;
    bits_[r.index] = true;
    piece.emplace_back(r.index, line);
    if (piece.size() >= std::max<std::size_t>(piece_lines, 1)) flush();
  }
  flush();
  count_ = static_cast<std::size_t>(std::count(bits_.begin(), bits_.end(), true));
}

KeptRows::~KeptRows() = default;

KeptRows::Fd::~Fd() {
  if (fd >= 0) ::close(fd);
}

struct KeptRows::Pass::Impl {
  const KeptRows* k = nullptr;
  // The summary's next kept row: the block being read and its position.
  std::unique_ptr<SummaryReader> reader;
  RowColumns block;
  const RowColumns* rows = nullptr;  // block, or the summary held in memory
  std::size_t at = 0;
  std::size_t s_index = kNone;
  // The journal's next row: the pieces' readers, a heap of (index, piece) of their records.
  std::vector<PieceReader> pieces;
  using Entry = std::pair<std::uint64_t, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  std::size_t j_index = kNone;
  std::string j_line;

  void next_summary() {
    s_index = kNone;
    if (!rows) return;
    for (;;) {
      for (; at < rows->size(); ++at)
        if (rows->index[at] < k->head_.total && keeps(rows->status[at])) {
          s_index = rows->index[at];
          return;
        }
      if (!reader || !reader->next(&block, k->block_)) return;
      at = 0;
    }
  }

  void next_journal() {
    j_index = kNone;
    if (heap.empty()) return;
    const std::uint64_t i = heap.top().first;
    // A run in several pieces: the heap gives its entries by piece, the last piece's line last.
    while (!heap.empty() && heap.top().first == i) {
      const std::size_t p = heap.top().second;
      heap.pop();
      j_line = pieces[p].line;
      if (pieces[p].next()) heap.emplace(pieces[p].index, p);
    }
    j_index = static_cast<std::size_t>(i);
  }
};

KeptRows::Pass::Pass(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KeptRows::Pass::~Pass() = default;
KeptRows::Pass::Pass(Pass&&) noexcept = default;

KeptRows::Pass KeptRows::pass() const {
  auto p = std::make_unique<Pass::Impl>();
  p->k = this;
  if (summary_in_memory_) {
    p->rows = &summary_rows_;
  } else if (!summary_.empty()) {
    p->reader = std::make_unique<SummaryReader>(summary_, head_.total);
    p->rows = &p->block;
  }
  p->next_summary();
  p->pieces.resize(pieces_.size());
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    PieceReader& r = p->pieces[k];
    r.fd = spill_.fd, r.pos = pieces_[k].first, r.end = pieces_[k].second;
    if (r.next()) p->heap.emplace(r.index, k);
  }
  p->next_journal();
  return Pass(std::move(p));
}

std::size_t KeptRows::Pass::index() const { return std::min(impl_->s_index, impl_->j_index); }

SweepRow KeptRows::Pass::take() {
  Impl& p = *impl_;
  const KeptRows& k = *p.k;
  SweepRow r;
  if (p.j_index == kNone && p.s_index == kNone) throw std::logic_error("resume: no kept row left");
  if (p.j_index <= p.s_index) {  // the journal's row wins over the summary's
    if (!parse_csv_row(p.j_line, k.head_.paths.size(), k.head_.shape(), k.head_.margin, &r))
      throw std::runtime_error("resume: a journal line read back does not parse");
    if (p.s_index == p.j_index) ++p.at, p.next_summary();
    p.next_journal();
  } else {
    r = row_of(*p.rows, p.at, k.head_.shape());
    ++p.at;
    p.next_summary();
  }
  return r;
}

}  // namespace racsim::sweep
