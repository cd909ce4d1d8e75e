#include "sweep_plan.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace shearcell {
namespace {

constexpr std::uint32_t kNoPair = std::numeric_limits<std::uint32_t>::max();

// Row counts rounded up to an even number: two rows are three cache lines, so that each
// region of the table starts on a line and no two threads' regions share one.
std::size_t even(std::size_t rows) {
  return (rows + 1) / 2 * 2;
}

// Gives the groups `order` (by their first chunk) rows in a ring of `ring` rows from
// `base`: a group's rows are free when the one that held them last was read in an earlier
// chunk than the group's first. False when some group finds its rows still held.
bool fit_ring(const std::vector<std::uint32_t>& order, const std::uint32_t* rows,
              const std::vector<std::uint32_t>& fc, const std::vector<std::uint32_t>& lc,
              std::size_t base, std::size_t ring, std::vector<std::uint32_t>& first) {
  std::vector<std::int64_t> held_until(ring, -1);  // the chunk whose end frees each row
  std::size_t at = 0;
  for (const std::uint32_t g : order) {
    const std::size_t count = rows[g + 1] - rows[g];
    if (count > ring) return false;
    if (at + count > ring) at = 0;
    for (std::size_t r = at; r < at + count; ++r) {
      if (held_until[r] >= static_cast<std::int64_t>(fc[g])) return false;
      held_until[r] = lc[g];
    }
    first[g] = static_cast<std::uint32_t>(base + at);
    at += count;
  }
  return true;
}

}  // namespace

SweepPlan::Layout SweepPlan::packed_layout(const NeighbourList& list) const {
  const std::vector<std::uint32_t>& rows = list.sum_rows();
  Layout l;
  l.first.assign(rows.begin(), rows.end() - (rows.empty() ? 0 : 1));
  l.pair_cut = {0, list.pair_count()};
  l.free_groups = l.first.size();
  return l;
}

void SweepPlan::move_terms(NeighbourList& list, const Layout& from, const Layout& to) {
  const std::uint32_t* pi = list.pair_i().data();
  const std::uint32_t* pj = list.pair_j().data();
  std::uint32_t* at = list.sum_places();
  const auto base = [](const Layout& l, std::size_t g, std::size_t t) -> std::uint32_t {
    return g >= l.free_groups && !l.dump.empty() ? l.dump[t] : l.first[g];
  };
  std::size_t t_from = 0, t_to = 0;
  for (std::size_t p = 0; p < list.pair_count(); ++p) {
    while (p >= from.pair_cut[t_from + 1]) ++t_from;
    while (p >= to.pair_cut[t_to + 1]) ++t_to;
    for (std::size_t side = 0; side < 2; ++side) {
      const std::size_t g = (side == 0 ? pi[p] : pj[p]) / kSumLanes;
      // Unsigned arithmetic wraps: the place moves by the difference of the bases.
      at[2 * p + side] +=
          (base(to, g, t_to) - base(from, g, t_from)) * static_cast<std::uint32_t>(kSumRow);
    }
  }
}

// Each thread's pairs: those of its free disks.
std::vector<std::size_t> SweepPlan::pair_cuts(const NeighbourList& list,
                                              const std::vector<std::size_t>& cut) {
  const std::size_t threads = cut.size() - 1;
  std::vector<std::size_t> pair_cut(threads + 1, 0);
  pair_cut[threads] = list.pair_count();
  for (std::size_t t = 1; t < threads; ++t)
    pair_cut[t] = std::max(pair_cut[t - 1], list.pairs_from(cut[t]));
  return pair_cut;
}

SweepPlan::Spans SweepPlan::group_spans(const NeighbourList& list,
                                        const std::vector<std::size_t>& cut,
                                        const std::vector<std::size_t>& pair_cut,
                                        std::size_t chunk) {
  const std::size_t threads = cut.size() - 1;
  const std::size_t free_groups = (cut[threads] + kSumLanes - 1) / kSumLanes;
  const std::uint32_t* pi = list.pair_i().data();
  const std::uint32_t* pj = list.pair_j().data();
  Spans s;
  s.owner.assign(free_groups, 0);
  s.first_chunk.assign(free_groups, kNoPair);
  s.last_chunk.assign(free_groups, 0);
  std::vector<std::uint8_t> shared(free_groups, 0);
  for (std::size_t t = 0; t < threads; ++t)
    for (std::size_t g = cut[t] / kSumLanes;
         g < std::min(free_groups, (cut[t + 1] + kSumLanes - 1) / kSumLanes); ++g)
      s.owner[g] = static_cast<std::uint32_t>(t);
  for (std::size_t t = 0; t < threads; ++t)
    for (std::size_t p = pair_cut[t]; p < pair_cut[t + 1]; ++p)
      for (const std::uint32_t d : {pi[p], pj[p]}) {
        const std::size_t g = d / kSumLanes;
        if (g >= free_groups) continue;
        shared[g] = static_cast<std::uint8_t>(shared[g] | (s.owner[g] != t ? 1u : 0u));
        const auto c = static_cast<std::uint32_t>(p / chunk);
        s.first_chunk[g] = std::min(s.first_chunk[g], c);
        s.last_chunk[g] = std::max(s.last_chunk[g], c);
      }
  s.kind.resize(free_groups);
  for (std::size_t g = 0; g < free_groups; ++g)
    s.kind[g] = shared[g] || s.first_chunk[g] == kNoPair     ? after
                : s.last_chunk[g] - s.first_chunk[g] > kSpan ? own
                                                             : ring;
  return s;
}

bool SweepPlan::lay_rows(const NeighbourList& list, const Spans& spans, std::size_t threads,
                         Layout& to, std::vector<std::uint32_t>& end, std::size_t& rows_total,
                         Counts& counts) {
  const std::size_t free_groups = spans.kind.size(), groups = list.sum_groups();
  const std::uint32_t* rows = list.sum_rows().data();
  to.first.assign(groups, 0);
  to.free_groups = free_groups;
  end.assign(groups, 0);
  std::size_t next = 0;
  counts = {0, 0, 0};
  for (std::size_t g = 0; g < free_groups; ++g)
    if (spans.kind[g] != ring) {
      to.first[g] = static_cast<std::uint32_t>(next);
      next += rows[g + 1] - rows[g];
      ++counts.own_groups;
    }
  next = even(next);
  for (std::size_t t = 0; t < threads; ++t) {
    std::vector<std::uint32_t> order;
    for (std::size_t g = 0; g < free_groups; ++g)
      if (spans.owner[g] == t && spans.kind[g] == ring)
        order.push_back(static_cast<std::uint32_t>(g));
    const std::vector<std::uint32_t>& fc = spans.first_chunk;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return fc[a] < fc[b]; });
    std::size_t ring_rows = 64;
    while (!fit_ring(order, rows, fc, spans.last_chunk, next, ring_rows, to.first))
      if ((ring_rows *= 2) > kMaxRingRows) return false;
    next += ring_rows;
    counts.ring_groups += order.size();
    counts.ring_rows += ring_rows;
  }
  std::size_t wall_rows = 0;
  for (std::size_t g = free_groups; g < groups; ++g)
    wall_rows = std::max<std::size_t>(wall_rows, rows[g + 1] - rows[g]);
  for (std::size_t t = 0; t < threads; ++t) {
    to.dump.push_back(static_cast<std::uint32_t>(next));
    next = even(next + wall_rows);
  }
  for (std::size_t g = 0; g < free_groups; ++g) end[g] = to.first[g] + rows[g + 1] - rows[g];
  rows_total = next;
  return true;
}

// A group's one pass comes after the chunk of its last pair, or after the threads meet.
SweepPlan::Runs SweepPlan::group_runs(const Spans& spans, const Layout& to,
                                      const std::vector<std::size_t>& cut, std::size_t chunk) {
  const std::size_t threads = cut.size() - 1, free_groups = spans.kind.size();
  Runs r;
  r.at.resize(threads);
  r.after.resize(threads);
  const auto add = [&](std::vector<Run>& to_runs, std::size_t g) {
    const auto b = static_cast<std::uint32_t>(g * kSumLanes);
    const auto e = static_cast<std::uint32_t>(std::min((g + 1) * kSumLanes, cut[threads]));
    if (!to_runs.empty() && to_runs.back().end == b)
      to_runs.back().end = e;
    else
      to_runs.push_back({b, e});
  };
  for (std::size_t t = 0; t < threads; ++t) {
    const std::size_t c0 = to.pair_cut[t] / chunk, c1 = (to.pair_cut[t + 1] + chunk - 1) / chunk;
    std::vector<std::vector<std::uint32_t>> by_chunk(c1 - c0);
    for (std::size_t g = cut[t] / kSumLanes; g < free_groups && g * kSumLanes < cut[t + 1]; ++g) {
      if (spans.kind[g] == after)
        add(r.after[t], g);
      else
        by_chunk[spans.last_chunk[g] - c0].push_back(static_cast<std::uint32_t>(g));
    }
    r.at[t].push_back(static_cast<std::uint32_t>(r.all.size()));
    for (const auto& groups_done : by_chunk) {
      std::vector<Run> chunk_runs;
      for (const std::uint32_t g : groups_done) add(chunk_runs, g);
      r.all.insert(r.all.end(), chunk_runs.begin(), chunk_runs.end());
      r.at[t].push_back(static_cast<std::uint32_t>(r.all.size()));
    }
  }
  return r;
}

bool SweepPlan::plan(NeighbourList& list, const std::vector<std::size_t>& cut, std::size_t chunk,
                     bool several) {
  if (chunk == 0 || chunk % NeighbourList::kPairBlock != 0)
    throw std::invalid_argument("a sweep's chunk must be a multiple of the pair blocks");
  const std::size_t threads = cut.size() - 1;
  Layout to;
  to.pair_cut = pair_cuts(list, cut);
  const Spans spans = group_spans(list, cut, to.pair_cut, chunk);
  std::vector<std::uint32_t> end;
  std::size_t rows_total = 0;
  Counts counts{};
  if (!lay_rows(list, spans, threads, to, end, rows_total, counts)) return false;
  Runs runs = group_runs(spans, to, cut, chunk);

  several_ = several && threads == 1;
  if (several_)
    plan_pairs(list, cut[threads], spans.last_chunk, chunk);
  else
    ready_.clear();

  move_terms(list, active_ ? layout_ : packed_layout(list), to);
  layout_ = std::move(to);
  end_ = std::move(end);
  slot_cut_ = cut;
  rows_total_ = rows_total;
  run_at_ = std::move(runs.at);
  runs_ = std::move(runs.all);
  after_ = std::move(runs.after);
  counts_ = counts;
  chunk_ = chunk;
  active_ = true;
  return true;
}

// For each chunk, the last chunk of the disks its pairs read: of a free disk, its group's
// last (lc, as planned); of a wall disk (from free_end on), that of its own last pair.
void SweepPlan::plan_pairs(const NeighbourList& list, std::size_t free_end,
                           const std::vector<std::uint32_t>& lc, std::size_t chunk) {
  const std::size_t np = list.pair_count(), chunks = (np + chunk - 1) / chunk;
  const std::uint32_t* pi = list.pair_i().data();
  const std::uint32_t* pj = list.pair_j().data();
  const std::size_t free_groups = lc.size();
  std::vector<std::uint32_t> wall_last;
  for (std::size_t p = 0; p < np; ++p)
    for (const std::uint32_t d : {pi[p], pj[p]})
      if (d >= free_end) {
        if (d - free_end >= wall_last.size()) wall_last.resize(d - free_end + 1, kNoPair);
        wall_last[d - free_end] = static_cast<std::uint32_t>(p / chunk);
      }
  const auto last_of = [&](std::uint32_t d) -> std::size_t {
    const std::size_t g = d / kSumLanes;
    std::size_t c = g < free_groups ? lc[g] : 0;
    if (d >= free_end) c = std::max<std::size_t>(c, wall_last[d - free_end]);
    return c;
  };
  ready_.assign(chunks, 0);
  for (std::size_t p = 0; p < np; ++p) {
    std::size_t& r = ready_[p / chunk];
    r = std::max({r, last_of(pi[p]), last_of(pj[p])});
  }
  for (std::size_t c = 1; c < chunks; ++c) ready_[c] = std::max(ready_[c], ready_[c - 1]);
  // The wall disks by the chunk after which their hot lines take the second step's place
  // (the last free group's one pass passes over its wall lanes: no later write of theirs).
  std::vector<std::vector<std::uint32_t>> by_chunk(chunks);
  for (std::size_t w = 0; w < wall_last.size(); ++w)
    if (wall_last[w] != kNoPair)
      by_chunk[last_of(static_cast<std::uint32_t>(free_end + w))].push_back(
          static_cast<std::uint32_t>(free_end + w));
  walls_.clear();
  wall_at_.assign(1, 0);
  for (const auto& w : by_chunk) {
    walls_.insert(walls_.end(), w.begin(), w.end());
    wall_at_.push_back(static_cast<std::uint32_t>(walls_.size()));
  }
}

void SweepPlan::unplan(NeighbourList& list) {
  if (!active_) return;
  move_terms(list, layout_, packed_layout(list));
  active_ = false;
}

}  // namespace shearcell
