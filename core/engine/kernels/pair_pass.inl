// The pair pass kWidth pairs at a time, written once over a width W (pair_pass_avx.cpp:
// four lanes, pair_pass_avx512.cpp: eight): the law is lanes/law.inl's; what W gives is
// how its lanes are loaded from the disks' hot lines and stored into the sum table:
//   V, Live, kWidth      the lane type, the live flags of kWidth pairs as one word
//   load, radii          two disks' fields and radii, one pair a lane
//   live_bytes           the flags of the touching lanes (mask bits) as bytes
//   no_overlap, raise,   the deepest overlap of the touching lanes (out.deepest)
//     largest
//   store                each lane's (fx, fy) and torque to its place in the table
//   tail                 the last pairs, fewer than kWidth, by a narrower pass
// No include guard: each width's file includes it once, in its target region, after
// `namespace law = lanes::<width>;`.

template <class W, bool kClampAttraction, bool kCount>
void pass_lanes(const ContactLaw& contact, const HotDisk* __restrict hot,
                const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
                const std::uint32_t* __restrict at, PairRadii radii, std::size_t begin,
                std::size_t end, SumTerms out) {
  using V = typename W::V;
  using Live = typename W::Live;
  constexpr std::size_t kWidth = W::kWidth;
  const typename W::RadiusLanes radius_lanes = W::radius_lanes(radii);
  double* __restrict table = out.value;
  const law::LawLanes<V> lanes = law::law_lanes<V>(contact);
  typename W::Deepest deepest = W::no_overlap();
  std::size_t p = begin;
  for (; p + kWidth <= end; p += kWidth) {
    if constexpr (kCount) prefetch_positions<kWidth>(out, at, p, end);
    typename W::Disks a = W::load(hot, pi + p), b = W::load(hot, pj + p);
    W::radii(radii, radius_lanes, pi, pj, p, a, b);
    const law::Gap<V> g = law::gap<V>(a.x, a.y, a.radius, b.x, b.y, b.radius);
    const auto touch = law::gap_touches(g);
    const int touching = touch.bits();
    if (touching == 0) {
      Live live;  // the pairs' flags at once
      std::memcpy(&live, out.live + p, sizeof live);
      if (live != 0)
        for (std::size_t q = 0; q < kWidth; ++q) store_apart<kCount>(out, pi, pj, at, p + q);
      continue;
    }
    const Live now = W::live_bytes(touching);
    Live was;
    std::memcpy(&was, out.live + p, sizeof was);
    if (kCount && was != now) count_changes(out, pi, pj, p, was, now);
    std::memcpy(out.live + p, &now, sizeof now);
    const law::Terms<V> t = law::contact_terms<kClampAttraction, V>(
        lanes, g, a.vx, a.vy, a.spin, a.radius, b.vx, b.vy, b.spin, b.radius);
    W::raise(deepest, touch, t.overlap);
    // +0.0 where the disks do not touch; each lane's terms to its two places in the table,
    // straight from the registers (j's force is the exact negation: the sign flipped).
    const V fx = zero_unless(touch, t.fx), fy = zero_unless(touch, t.fy);
    W::store(table, at + 2 * p, fx, fy, zero_unless(touch, t.torque_i));
    W::store(table, at + 2 * p + 1, negate(fx), negate(fy), zero_unless(touch, t.torque_j));
  }
  if (out.deepest != nullptr) *out.deepest = std::max(*out.deepest, W::largest(deepest));
  (*W::template tail<kClampAttraction, kCount>)(contact, hot, pi, pj, at, radii, p, end, out);
}

// The width's exported pass (force_kernel.hpp declares it) and its four instances.
#define SHEARCELL_PAIR_PASS_DEFINE(name, W)                                                       \
  template <bool kClampAttraction, bool kCount>                                                   \
  void name(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,                   \
            const std::uint32_t* pj, const std::uint32_t* at, PairRadii radii, std::size_t begin, \
            std::size_t end, SumTerms out) {                                                      \
    pass_lanes<W, kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end, out);        \
  }                                                                                               \
  SHEARCELL_PAIR_PASS_INSTANCES(name)
