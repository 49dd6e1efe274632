#include "core/schedule.h"

#include <bit>
#include <limits>

namespace fitconnect::detail {

namespace {
constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();
}

IndexSet::IndexSet(std::size_t n) : n_(n), words_((n + 63) / 64, 0), summary_((n + 4095) / 4096, 0) {}

void IndexSet::insert(std::uint32_t i) {
  std::uint64_t& w = words_[i >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if (w & bit) return;
  w |= bit;
  summary_[i >> 12] |= std::uint64_t{1} << ((i >> 6) & 63);
  ++count_;
}

void IndexSet::erase(std::uint32_t i) {
  std::uint64_t& w = words_[i >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (i & 63);
  if (!(w & bit)) return;
  w &= ~bit;
  if (w == 0) summary_[i >> 12] &= ~(std::uint64_t{1} << ((i >> 6) & 63));
  --count_;
}

std::uint32_t IndexSet::lower_bound(std::uint32_t i) const {
  if (i >= n_) return kNoIndex;
  std::size_t word = i >> 6;
  std::uint64_t bits = words_[word] & (~std::uint64_t{0} << (i & 63));
  if (bits) return static_cast<std::uint32_t>(word * 64 + std::countr_zero(bits));
  // Find the next non-empty word through the summary.
  std::size_t next_word = word + 1;
  std::size_t s = next_word >> 6;
  if (s >= summary_.size()) return kNoIndex;
  std::uint64_t sbits = (next_word & 63) ? summary_[s] & (~std::uint64_t{0} << (next_word & 63))
                                         : summary_[s];
  while (!sbits) {
    if (++s >= summary_.size()) return kNoIndex;
    sbits = summary_[s];
  }
  word = s * 64 + std::countr_zero(sbits);
  return static_cast<std::uint32_t>(word * 64 + std::countr_zero(words_[word]));
}

ReferenceSchedule::ReferenceSchedule(std::size_t n, std::uint64_t max_passes,
                                     std::span<const std::uint32_t> rank,
                                     std::span<const std::uint32_t> unrank)
    : pending_(n), rank_(rank), unrank_(unrank), max_passes_(max_passes) {
  for (std::uint32_t i = 0; i < n; ++i) pending_.insert(i);
}

std::uint32_t ReferenceSchedule::next() {
  std::uint32_t p = in_pass_ && successor_ != kNoIndex ? pending_.lower_bound(successor_) : kNoIndex;
  if (p == kNoIndex) {
    // The pass is over: start the next one from the smallest pending index.
    in_pass_ = false;
    if (pending_.empty()) return kNoIndex;
    if (passes_ >= max_passes_) {
      cap_hit_ = true;
      return kNoIndex;
    }
    ++passes_;
    in_pass_ = true;
    p = pending_.lower_bound(0);
  }
  successor_ = pending_.lower_bound(p + 1);
  return sample(p);
}

std::uint32_t ReferenceSchedule::peek(int ahead) const {
  std::uint32_t k = successor_;
  for (int i = 1; i < ahead && k != kNoIndex; ++i) k = pending_.lower_bound(k + 1);
  return k == kNoIndex ? kNoIndex : sample(k);
}

void ReferenceSchedule::pending_in_order(std::vector<std::uint32_t>& out) const {
  out.clear();
  out.reserve(pending_.size());
  for (std::uint32_t k = pending_.lower_bound(0); k != kNoIndex; k = pending_.lower_bound(k + 1))
    out.push_back(sample(k));
}

std::unique_ptr<VisitSchedule> make_schedule(Schedule kind, std::size_t n, std::uint64_t max_passes,
                                             std::span<const std::uint32_t> rank,
                                             std::span<const std::uint32_t> unrank) {
  // Both are REF's passes; they differ only in the keys (the caller's permutation: the work-set
  // index, or it tile by tile, spatial_order.h).
  switch (kind) {
    case Schedule::tiled:
    case Schedule::reference: break;
  }
  return std::make_unique<ReferenceSchedule>(n, max_passes, rank, unrank);
}

}  // namespace fitconnect::detail
