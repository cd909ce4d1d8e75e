#include "neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "bit_classes.hpp"
#include "sum_table.hpp"

namespace shearcell {

bool NeighbourList::needs_rebuild(const DiskProperties& props, const DiskState& disks) const {
  const std::size_t n = disks.size();
  bool moved = false;
  for (std::size_t d = 0; d < n; ++d)
    moved |= is_mobile(props.kind[d]) ? moved_far(d, disks.x[d], disks.y[d])
                                      : wall_moved_far(d, disks.x[d], disks.y[d]);
  return moved;
}

void NeighbourList::begin_build(const DiskProperties& props, const DiskState& disks,
                                std::size_t parts, const std::uint32_t* id) {
  id_ = id;
  anchor_x_ = disks.x;
  anchor_y_ = disks.y;
  ++rebuilds_;
  // The radii by class when few (first seen first: the order changes no value); else a
  // copy by slot.
  const DiskDoubles& radius = props.radius_m;
  std::vector<std::array<double, 1>> distinct;
  radius_table_.clear();
  radius_.clear();
  if (classes_by_bits<1>(
          radius.size(), PairRadii::kClasses,
          [&](std::size_t d) { return std::array<double, 1>{radius[d]}; }, distinct,
          radius_class_)) {
    for (const auto& r : distinct) radius_table_.push_back(r[0]);
    // Padded to every class a pair's byte can name: the AVX-512 pass loads all of them.
    radius_table_.resize(PairRadii::kClasses, 0.0);
  } else
    radius_ = radius;
  parts_.resize(parts);
  sort_into_cells(props, disks);
}

void NeighbourList::sort_into_cells(const DiskProperties& props, const DiskState& disks) {
  const std::size_t n = disks.size();
  if (n == 0) return;

  double max_radius = 0.0;
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  for (std::size_t d = 0; d < n; ++d) {
    max_radius = std::max(max_radius, props.radius_m[d]);
    xmin = std::min(xmin, disks.x[d]);
    xmax = std::max(xmax, disks.x[d]);
    ymin = std::min(ymin, disks.y[d]);
    ymax = std::max(ymax, disks.y[d]);
  }
  // Cells at least the largest reach; never more than about 4 per disk, so that a disk
  // flung far away (an unstable run) cannot make the grid huge.
  const double extent = std::max(xmax - xmin, ymax - ymin);
  const double cell =
      std::max(2.0 * max_radius + std::max(skin_m_, mixed_skin_m()),
               extent / std::sqrt(4.0 * static_cast<double>(n) + 64.0));
  const auto cells_along = [cell](double length) {
    return static_cast<std::size_t>(std::floor(length / cell)) + 1;
  };
  nx_ = cells_along(xmax - xmin);
  ny_ = cells_along(ymax - ymin);
  const auto cell_coord = [cell](double v, double v0, std::size_t count) {
    auto c = static_cast<std::size_t>((v - v0) / cell);
    return std::min(c, count - 1);
  };

  // Counting sort of disks into cells; within a cell, ascending id.
  cell_start_.assign(nx_ * ny_ + 1, 0);
  cell_of_.resize(n);
  for (std::size_t d = 0; d < n; ++d) {
    const std::size_t c =
        cell_coord(disks.y[d], ymin, ny_) * nx_ + cell_coord(disks.x[d], xmin, nx_);
    cell_of_[d] = static_cast<std::uint32_t>(c);
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < nx_ * ny_; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_disks_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  place_.resize(n);
  for (std::size_t d = 0; d < n; ++d) {
    place_[d] = fill[cell_of_[d]]++;
    cell_disks_[place_[d]] = static_cast<std::uint32_t>(d);
  }
}

std::vector<std::uint32_t> NeighbourList::cell_order(const DiskProperties& props,
                                                     const DiskState& disks, std::size_t prefix) {
  sort_into_cells(props, disks);
  std::vector<std::uint32_t> order;
  order.reserve(prefix);
  for (const std::uint32_t d : cell_disks_)
    if (d < prefix) order.push_back(d);
  return order;
}

// Each pair once, from the disk that owns it: for two disks in one cell, the one first in
// the cell's list; otherwise the one whose cell comes first, so that every disk looks at
// the rest of its own cell and at the four cells after it (east, and the row above),
// with no test of which of the two saw the pair first.
void NeighbourList::scan(const DiskProperties& props, const DiskState& disks, std::size_t part,
                         std::size_t parts) {
  const std::size_t n = disks.size();
  std::vector<std::uint32_t>& out_i = parts_[part].i;
  std::vector<std::uint32_t>& out_j = parts_[part].j;
  std::vector<std::uint8_t>& out_touch = parts_[part].touch;
  std::vector<std::uint32_t>& out_key = parts_[part].key;
  out_i.clear();
  out_j.clear();
  out_touch.clear();
  out_key.clear();
  std::vector<std::uint32_t> partners;
  const std::size_t nx = nx_, ny = ny_;
  const double* __restrict x = disks.x.data();
  const double* __restrict y = disks.y.data();
  const double* __restrict radius = props.radius_m.data();
  const DiskKind* __restrict kind = props.kind.data();
  const double mixed_skin = mixed_skin_m();
  const auto look = [&](std::size_t i, bool i_mobile, std::uint32_t from, std::uint32_t to) {
    for (std::uint32_t k = from; k < to; ++k) {
      const std::uint32_t j = cell_disks_[k];
      const bool j_mobile = is_mobile(kind[j]);
      if (!i_mobile && !j_mobile) continue;  // walls never meet walls
      const double dx = x[i] - x[j];
      const double dy = y[i] - y[j];
      const double reach = radius[i] + radius[j] + (i_mobile && j_mobile ? skin_m_ : mixed_skin);
      if (dx * dx + dy * dy < reach * reach) partners.push_back(j);
    }
  };
  for (std::size_t i = n * part / parts; i < n * (part + 1) / parts; ++i) {
    partners.clear();
    const bool i_mobile = is_mobile(kind[i]);
    const std::size_t c = cell_of_[i], cx = c % nx, cy = c / nx;
    look(i, i_mobile, place_[i] + 1, cell_start_[c + 1]);
    if (cx + 1 < nx) look(i, i_mobile, cell_start_[c + 1], cell_start_[c + 2]);
    if (cy + 1 < ny) {
      const std::size_t above = c + nx;
      const std::size_t first = cx == 0 ? above : above - 1, last = cx + 1 < nx ? above + 1 : above;
      look(i, i_mobile, cell_start_[first], cell_start_[last + 1]);  // a run of cells in a row
    }
    // The partners in the order their cells were looked at, a function of the positions
    // alone: no thread count changes it, and no sum depends on it (the gather lists sort
    // by id).
    const auto slot_i = static_cast<std::uint32_t>(i);
    for (std::uint32_t j : partners) {
      const bool i_first = id_ == nullptr ? slot_i < j : id_[i] < id_[j];
      out_i.push_back(i_first ? slot_i : j);
      out_j.push_back(i_first ? j : slot_i);
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double touch = radius[i] + radius[j];
      out_touch.push_back(dx * dx + dy * dy < touch * touch ? 1 : 0);
      out_key.push_back(i_mobile && (!is_mobile(kind[j]) || slot_i < j) ? slot_i : j);
    }
  }
}

void NeighbourList::finish_build() {
  join_parts();
  order_blocks();
  build_gather();
  lay_sum_table();
  id_ = nullptr;
}

// Every pair the threads' scans found, joined in the order of their first free slot, the
// scan's order within one (a counting sort): a wall disk's pairs, which the scan finds at
// the end, then sit next to their free disk's, so that each disk's pairs are close
// together in the list (buffers kept: a large cell's lists are megabytes).
void NeighbourList::join_parts() {
  const std::size_t n = anchor_x_.size();
  key_start_.assign(n + 1, 0);
  for (const ScanPart& part : parts_)
    for (const std::uint32_t key : part.key) ++key_start_[key + 1];
  for (std::size_t d = 0; d < n; ++d) key_start_[d + 1] += key_start_[d];
  const std::size_t total = key_start_[n];
  joined_i_.resize(total);
  joined_j_.resize(total);
  joined_touch_.resize(total);
  for (const ScanPart& part : parts_)
    for (std::size_t q = 0; q < part.i.size(); ++q) {
      const std::uint32_t at = key_start_[part.key[q]]++;
      joined_i_[at] = part.i[q];
      joined_j_[at] = part.j[q];
      joined_touch_[at] = part.touch[q];
    }
}

// Within each block of kPairBlock pairs, those touching now come first (stably): the pair
// pass computes four pairs at a time and skips a group of four that does not touch, and
// touching lasts, so groups are then mostly all-touching or all-apart. The gather lists
// still walk partners in ascending id, so no sum changes order. slot_[p]: the list's
// index of the joined pair p.
void NeighbourList::order_blocks() {
  const std::vector<std::uint32_t>& si = joined_i_;
  const std::vector<std::uint32_t>& sj = joined_j_;
  const std::vector<std::uint8_t>& touch = joined_touch_;
  const std::size_t np = si.size();
  touching_at_build_ = static_cast<std::size_t>(std::count(touch.begin(), touch.end(), 1));
  slot_.resize(np);
  pair_i_.resize(np);
  pair_j_.resize(np);
  pair_class_.resize(radius_table_.empty() ? 0 : np);
  // Each pair's place at once, without a branch on its flag (which follows no pattern): the
  // touching pairs from the block's start, the others after them, each in their order.
  const bool classes = !radius_table_.empty();
  for (std::size_t b = 0; b < np; b += kPairBlock) {
    const std::size_t e = std::min(b + kPairBlock, np);
    std::size_t touching = 0;
    for (std::size_t p = b; p < e; ++p) touching += touch[p];
    std::size_t next[2] = {b + touching, b};  // by the flag: apart, touching
    for (std::size_t p = b; p < e; ++p) {
      const std::size_t at = next[touch[p]]++;
      slot_[p] = static_cast<std::uint32_t>(at);
      pair_i_[at] = si[p];
      pair_j_[at] = sj[p];
      if (classes)
        pair_class_[at] =
            static_cast<std::uint8_t>(radius_class_[si[p]] | radius_class_[sj[p]] << 4);
    }
  }
}

// Each disk's terms: its pairs' entries (2 p + side, side 0 when it is the pair's i),
// sorted by partner id, each with its sort key, the partner's id, looked up once.
void NeighbourList::build_gather() {
  const std::size_t n = anchor_x_.size(), np = joined_i_.size();
  const std::vector<std::uint32_t>& si = joined_i_;
  const std::vector<std::uint32_t>& sj = joined_j_;
  gather_offset_.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    ++gather_offset_[si[p] + 1];
    ++gather_offset_[sj[p] + 1];
  }
  for (std::size_t d = 0; d < n; ++d) gather_offset_[d + 1] += gather_offset_[d];
  gather_entry_.resize(gather_offset_[n]);
  gather_key_.resize(gather_offset_[n]);
  std::vector<std::uint32_t> fill(gather_offset_.begin(), gather_offset_.end() - 1);
  const auto id_of = [&](std::uint32_t slot_d) { return id_ == nullptr ? slot_d : id_[slot_d]; };
  for (std::size_t p = 0; p < np; ++p) {
    const auto e = 2 * slot_[p];
    const std::uint32_t at_i = fill[si[p]]++, at_j = fill[sj[p]]++;
    gather_entry_[at_i] = e;
    gather_key_[at_i] = id_of(sj[p]);
    gather_entry_[at_j] = e + 1;
    gather_key_[at_j] = id_of(si[p]);
  }
  for (std::size_t d = 0; d < n; ++d)
    sort_by_key(gather_entry_.data() + gather_offset_[d], gather_key_.data() + gather_offset_[d],
                gather_offset_[d + 1] - gather_offset_[d]);
}

// A disk's entries in ascending key (partner ids: unique). A few each: each entry goes
// straight to its rank, the number of smaller keys, counted without a branch (an insertion
// sort's branches follow no pattern); more than kRankedMost by insertion.
void NeighbourList::sort_by_key(std::uint32_t* entry, std::uint32_t* key, std::size_t count) {
  constexpr std::size_t kRankedMost = 16;
  if (count <= kRankedMost) {
    std::uint32_t e[kRankedMost], k[kRankedMost];
    std::copy(entry, entry + count, e);
    std::copy(key, key + count, k);
    for (std::size_t a = 0; a < count; ++a) {
      std::size_t rank = 0;
      for (std::size_t b = 0; b < count; ++b) rank += k[b] < k[a] ? 1 : 0;
      entry[rank] = e[a];
      key[rank] = k[a];
    }
    return;
  }
  for (std::size_t a = 1; a < count; ++a) {
    const std::uint32_t e = entry[a], k = key[a];
    std::size_t b = a;
    for (; b > 0 && key[b - 1] > k; --b) {
      entry[b] = entry[b - 1];
      key[b] = key[b - 1];
    }
    entry[b] = e;
    key[b] = k;
  }
}

// The sum table: as many rows per group as its disk with the most terms; the k-th term of
// disk d in row k of its group, in its lane.
void NeighbourList::lay_sum_table() {
  const std::size_t n = anchor_x_.size(), np = joined_i_.size();
  const std::size_t groups = (n + kSumLanes - 1) / kSumLanes;
  sum_rows_.assign(groups + 1, 0);
  for (std::size_t g = 0; g < groups; ++g) {
    std::uint32_t rows = 0;
    for (std::size_t d = g * kSumLanes; d < std::min(n, (g + 1) * kSumLanes); ++d)
      rows = std::max(rows, gather_offset_[d + 1] - gather_offset_[d]);
    sum_rows_[g + 1] = sum_rows_[g] + rows;
  }
  sum_at_.resize(2 * np);
  for (std::size_t d = 0; d < n; ++d) {
    const std::size_t g = d / kSumLanes, lane = d % kSumLanes;
    for (std::uint32_t k = gather_offset_[d]; k < gather_offset_[d + 1]; ++k)
      sum_at_[gather_entry_[k]] = static_cast<std::uint32_t>(
          (sum_rows_[g] + (k - gather_offset_[d])) * kSumRow + lane * kSumTerm);
  }
}

std::size_t NeighbourList::sum_table_size() const {
  return sum_rows_.empty() ? 0 : sum_rows_.back() * kSumRow;
}

void NeighbourList::sort_blocks(std::uint8_t* live, std::size_t begin, std::size_t end) {
  constexpr std::size_t kBlock = kPairBlock;
  std::uint32_t from[kBlock], pi[kBlock], pj[kBlock], at[2 * kBlock];
  std::uint8_t cls[kBlock], flags[kBlock];
  const PairScratch scratch{pi, pj, at, cls, flags};
  for (std::size_t b = (begin + kBlock - 1) / kBlock * kBlock; b + kBlock <= end; b += kBlock) {
    std::size_t q = b;
    while (q < b + kBlock && live[q] != 0) ++q;
    while (q < b + kBlock && live[q] == 0) ++q;
    if (q == b + kBlock) continue;  // in order already
    std::size_t n = 0;
    for (int pass = 1; pass >= 0; --pass)
      for (std::size_t p = b; p < b + kBlock; ++p)
        if (live[p] == pass) from[n++] = static_cast<std::uint32_t>(p);
    move_pairs(live, b, from, kBlock, scratch);
  }
}

void NeighbourList::move_pairs(std::uint8_t* live, std::size_t begin, const std::uint32_t* from,
                               std::size_t n, const PairScratch& s) {
  const bool classes = !pair_class_.empty();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = from[k];
    s.i[k] = pair_i_[p];
    s.j[k] = pair_j_[p];
    s.at[2 * k] = sum_at_[2 * p];
    s.at[2 * k + 1] = sum_at_[2 * p + 1];
    if (classes) s.cls[k] = pair_class_[p];
    s.live[k] = live[p];
  }
  const auto to = static_cast<std::ptrdiff_t>(begin);
  std::copy(s.i, s.i + n, pair_i_.begin() + to);
  std::copy(s.j, s.j + n, pair_j_.begin() + to);
  std::copy(s.at, s.at + 2 * n, sum_at_.begin() + 2 * to);
  if (classes) std::copy(s.cls, s.cls + n, pair_class_.begin() + to);
  std::copy(s.live, s.live + n, live + begin);
}

std::size_t NeighbourList::partition_pairs(std::uint8_t* live, std::size_t begin, std::size_t end,
                                           const std::vector<std::uint8_t>& first, PairMoves& m) {
  m.from.clear();
  std::size_t split = begin;
  for (int pass = 1; pass >= 0; --pass) {
    for (std::size_t p = begin; p < end; ++p)
      if (first[p - begin] == pass) m.from.push_back(static_cast<std::uint32_t>(p));
    if (pass == 1) split += m.from.size();
  }
  const std::size_t n = end - begin;
  m.i.resize(n);
  m.j.resize(n);
  m.at.resize(2 * n);
  m.cls.resize(n);
  m.live.resize(n);
  move_pairs(live, begin, m.from.data(), n,
             {m.i.data(), m.j.data(), m.at.data(), m.cls.data(), m.live.data()});
  return split;
}

}  // namespace shearcell
