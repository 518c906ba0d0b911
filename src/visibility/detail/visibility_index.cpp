#include "visibility/detail/visibility_index.hpp"

#include <algorithm>

namespace qaview::visibility::detail {
namespace {

/// Sorts parallel arrays (ids, counts) by id.
void sort_by_id(std::vector<std::uint32_t>& ids, std::vector<std::uint32_t>& c) {
  if (std::is_sorted(ids.begin(), ids.end())) return;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> z(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) z[i] = {ids[i], c[i]};
  std::sort(z.begin(), z.end());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = z[i].first, c[i] = z[i].second;
}

}  // namespace

void count_keys(std::vector<PackedKey>& keys, std::vector<PackedKey>& tmp, KeyCounts& out) {
  radix_sort(keys, tmp);
  out.keys.clear();
  out.counts.clear();
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    out.keys.push_back(keys[i]);
    out.counts.push_back(static_cast<std::uint32_t>(j - i));
    i = j;
  }
}

void VisibilityIndex::reset(std::size_t viewpoints, std::size_t expected_voxels) {
  key_to_id_ = KeyTable(expected_voxels);
  id_keys_.clear();
  lists_.assign(viewpoints, {});
  counts_.assign(viewpoints, {});
}

void VisibilityIndex::add_ids(std::vector<PackedKey>& keys) {
  sort_unique(keys);
  for (PackedKey p : keys) {
    key_to_id_.insert(p, static_cast<std::uint32_t>(id_keys_.size()));
    id_keys_.push_back(p);
  }
}

void VisibilityIndex::add_missing_ids(const std::vector<ViewKeyCounts>& fresh) {
  std::vector<PackedKey> novel;
  for (const auto& [view, hits] : fresh)
    for (PackedKey p : hits.keys)
      if (!key_to_id_.contains(p)) novel.push_back(p);
  add_ids(novel);
}

void VisibilityIndex::add_missing_ids(const std::vector<std::vector<ViewDelta>>& nets) {
  std::vector<PackedKey> novel;
  for (const auto& unit_nets : nets)
    for (const auto& [view, net] : unit_nets)
      for (const auto& [p, n] : net)
        if (n > 0 && !key_to_id_.contains(p)) novel.push_back(p);
  add_ids(novel);
}

void VisibilityIndex::store(std::size_t view, const KeyCounts& hits) {
  auto& l = lists_[view];
  auto& c = counts_[view];
  l.resize(hits.keys.size());
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = key_to_id_.find(hits.keys[i]);
  c = hits.counts;  // a copy on purpose: exact capacity (moving kept the grown one, +8 MB)
  sort_by_id(l, c);
}

bool VisibilityIndex::merge(std::size_t view, const std::vector<KeyDelta>& net) {
  std::vector<std::pair<std::uint32_t, long>> by_id;
  by_id.reserve(net.size());
  for (const auto& [p, n] : net) by_id.emplace_back(key_to_id_.find(p), n);
  std::sort(by_id.begin(), by_id.end());
  auto& l = lists_[view];
  auto& c = counts_[view];
  std::vector<std::uint32_t> nl, nc;
  nl.reserve(l.size() + by_id.size());
  nc.reserve(l.size() + by_id.size());
  std::size_t i = 0;
  for (const auto& [id, delta] : by_id) {
    for (; i < l.size() && l[i] < id; ++i) nl.push_back(l[i]), nc.push_back(c[i]);
    long n = delta;
    if (i < l.size() && l[i] == id) n += c[i++];
    if (n < 0) return false;
    if (n > 0) nl.push_back(id), nc.push_back(static_cast<std::uint32_t>(n));
  }
  for (; i < l.size(); ++i) nl.push_back(l[i]), nc.push_back(c[i]);
  l = std::move(nl);
  c = std::move(nc);
  return true;
}

void VisibilityIndex::clear(std::size_t view) noexcept {
  lists_[view].clear();
  counts_[view].clear();
}

std::vector<PackedKey> VisibilityIndex::keys(std::size_t view) const {
  std::vector<PackedKey> out;
  for (std::uint32_t id : lists_[view]) out.push_back(id_keys_[id]);
  std::sort(out.begin(), out.end());
  return out;
}

IdWeights VisibilityIndex::weights(const FieldTable& field) const {
  IdWeights out;
  std::vector<std::pair<std::uint32_t, std::int64_t>> ids;
  // Walk the field (small) rather than the index universe.
  for (std::size_t s = 0; s < field.keys.size(); ++s) {
    const std::uint32_t id = key_to_id_.find(field.keys[s]);
    if (id == KeyTable::kNone) continue;
    ids.emplace_back(id, field.fixed[s]);
    out.lo = std::min(out.lo, id);
    out.hi = std::max(out.hi, id);
  }
  if (ids.empty()) return out;
  out.w.assign(out.hi - out.lo + 1, -1);
  for (const auto& [id, fx] : ids) out.w[id - out.lo] = fx;
  return out;
}

IdSum VisibilityIndex::sum(std::size_t view, const IdWeights& w) const noexcept {
  IdSum out;
  const auto& l = lists_[view];
  for (auto it = std::lower_bound(l.begin(), l.end(), w.lo); it != l.end() && *it <= w.hi; ++it) {
    const std::int64_t x = w.w[*it - w.lo];
    if (x >= 0) {
      out.sum += x;
      ++out.voxels;
    }
  }
  return out;
}

std::size_t VisibilityIndex::entries() const noexcept {
  std::size_t n = 0;
  for (const auto& l : lists_) n += l.size();
  return n;
}

std::size_t VisibilityIndex::memory_bytes() const noexcept {
  std::size_t mem = key_to_id_.memory_bytes() + id_keys_.capacity() * sizeof(PackedKey) +
                    (lists_.capacity() + counts_.capacity()) * sizeof(lists_[0]);
  for (std::size_t i = 0; i < lists_.size(); ++i)
    mem += (lists_[i].capacity() + counts_[i].capacity()) * sizeof(std::uint32_t);
  return mem;
}

}  // namespace qaview::visibility::detail
