#include "pair_split.hpp"

#include <algorithm>

namespace shearcell {

void PairSplit::split(NeighbourList& list, std::uint8_t* live,
                      const std::vector<std::size_t>& cut) {
  if (cut == cut_ && list.rebuilds() == built_) return;
  cut_ = cut;
  built_ = list.rebuilds();
  const std::size_t threads = cut.size() - 1;
  begin_.assign(threads + 1, list.pair_count());
  shared_end_.assign(threads, 0);
  begin_[0] = 0;
  for (std::size_t t = 1; t < threads; ++t)
    begin_[t] = std::max(begin_[t - 1], std::min(list.pairs_from(cut[t]), list.pair_count()));
  const std::uint32_t* pi = list.pair_i().data();
  const std::uint32_t* pj = list.pair_j().data();
  for (std::size_t t = 0; t < threads; ++t) {
    shared_end_[t] = begin_[t];
    if (threads == 1) continue;
    const std::size_t from = cut[t], to = t + 1 == threads ? SIZE_MAX : cut[t + 1];
    const auto own = [&](std::uint32_t slot) { return slot >= from && slot < to; };
    first_.resize(begin_[t + 1] - begin_[t]);
    for (std::size_t p = begin_[t]; p < begin_[t + 1]; ++p)
      first_[p - begin_[t]] = own(pi[p]) && own(pj[p]) ? 0 : 1;
    shared_end_[t] = list.partition_pairs(live, begin_[t], begin_[t + 1], first_, moves_);
  }
}

}  // namespace shearcell
