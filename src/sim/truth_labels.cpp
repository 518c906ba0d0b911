// TruthLabels: lookups, and the builder that resolves painted boxes into per-column runs,
// de-duplicated into profiles (most columns share one: floor only, floor + wall ...).
#include "qaview/sim/truth_labels.hpp"

#include <algorithm>
#include <cmath>

#include "qaview/core/error.hpp"
#include "sim/detail/label_names.hpp"

namespace qaview::sim {
namespace {

const std::string kUnlabelled = "unlabelled";

/// One op of the builder restricted to one column.
struct ColumnOp {
  std::uint32_t column;  // (ky << 16) | kx: row-major order
  std::uint32_t seq;     // op order
  std::uint32_t z0, z1;
  InstanceId instance;  // 0 = erase
  Paint mode;
};

/// Removes [z0, z1) from sorted, disjoint runs.
void cut(std::vector<LabelRun>& runs, std::uint32_t z0, std::uint32_t z1) {
  std::vector<LabelRun> out;
  out.reserve(runs.size() + 1);
  for (const LabelRun& r : runs) {
    if (r.z1 <= z0 || r.z0 >= z1) {
      out.push_back(r);
      continue;
    }
    if (r.z0 < z0) out.push_back({r.z0, z0, r.instance});
    if (r.z1 > z1) out.push_back({z1, r.z1, r.instance});
  }
  runs.swap(out);
}

/// Adds `run` to sorted, disjoint runs that do not overlap it.
void insert(std::vector<LabelRun>& runs, const LabelRun& run) {
  runs.insert(
      std::upper_bound(runs.begin(), runs.end(), run, [](const LabelRun& a, const LabelRun& b) { return a.z0 < b.z0; }),
      run);
}

void apply_op(std::vector<LabelRun>& runs, const ColumnOp& op) {
  if (op.instance == 0) {
    cut(runs, op.z0, op.z1);
  } else if (op.mode == Paint::Over) {
    cut(runs, op.z0, op.z1);
    insert(runs, {op.z0, op.z1, op.instance});
  } else {
    // Under: fill the gaps of [z0, z1) only.
    std::uint32_t at = op.z0;
    std::vector<LabelRun> gaps;
    for (const LabelRun& r : runs) {
      if (r.z1 <= at) continue;
      if (r.z0 >= op.z1) break;
      if (r.z0 > at) gaps.push_back({at, r.z0, op.instance});
      at = std::max(at, r.z1);
    }
    if (at < op.z1) gaps.push_back({at, op.z1, op.instance});
    for (const auto& g : gaps) insert(runs, g);
  }
}

/// Merges touching runs of the same instance.
void merge(std::vector<LabelRun>& runs) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (n > 0 && runs[n - 1].z1 == runs[i].z0 && runs[n - 1].instance == runs[i].instance)
      runs[n - 1].z1 = runs[i].z1;
    else
      runs[n++] = runs[i];
  }
  runs.resize(n);
}

struct RunsHash {
  std::size_t operator()(const std::vector<LabelRun>& runs) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (const auto& r : runs)
      for (const std::uint32_t v : {r.z0, r.z1, r.instance}) h = (h ^ v) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

std::size_t LabelImage::count(InstanceId id) const {
  return static_cast<std::size_t>(std::count(instance.begin(), instance.end(), id));
}

std::map<InstanceId, std::size_t> LabelImage::counts() const {
  std::map<InstanceId, std::size_t> n;
  for (const InstanceId id : instance) ++n[id];
  return n;
}

TruthLabels::TruthLabels(double resolution) : resolution_(resolution), classes_{kUnlabelled}, instances_{{"", 0}} {
  if (!(std::isfinite(resolution) && resolution > 0))
    throw InvalidArgument("TruthLabels::resolution", "must be finite and > 0 metres");
  profile_start_ = {0, 0};  // profile 0: no runs
}

std::optional<ClassId> TruthLabels::find_class(std::string_view name) const {
  for (std::size_t i = 0; i < classes_.size(); ++i)
    if (classes_[i] == name) return static_cast<ClassId>(i);
  return std::nullopt;
}

std::optional<InstanceId> TruthLabels::find_instance(std::string_view name) const {
  if (name.empty()) return std::nullopt;
  for (std::size_t i = 1; i < instances_.size(); ++i)
    if (instances_[i].name == name) return static_cast<InstanceId>(i);
  return std::nullopt;
}

const std::string& TruthLabels::class_name_of(InstanceId id) const noexcept {
  if (id >= instances_.size()) return classes_[0];
  return classes_[instances_[id].class_id];
}

std::span<const LabelRun> TruthLabels::column(std::uint16_t kx, std::uint16_t ky) const noexcept {
  const std::uint32_t x = static_cast<std::uint32_t>(kx) - kx0_, y = static_cast<std::uint32_t>(ky) - ky0_;
  if (x >= nx_ || y >= ny_) return {};
  const std::uint32_t p = column_profile_[static_cast<std::size_t>(y) * nx_ + x];
  return {runs_.data() + profile_start_[p], runs_.data() + profile_start_[p + 1]};
}

InstanceId TruthLabels::instance_at(const octomap::OcTreeKey& key) const noexcept {
  for (const LabelRun& r : column(key[0], key[1])) {
    if (key[2] < r.z0) break;
    if (key[2] < r.z1) return r.instance;
  }
  return 0;
}

std::size_t TruthLabels::labelled_voxels() const noexcept {
  std::vector<std::size_t> per_profile(profile_start_.size() - 1, 0);
  for (std::size_t p = 0; p + 1 < profile_start_.size(); ++p)
    for (std::uint32_t i = profile_start_[p]; i < profile_start_[p + 1]; ++i)
      per_profile[p] += runs_[i].z1 - runs_[i].z0;
  std::size_t n = 0;
  for (const std::uint32_t p : column_profile_) n += per_profile[p];
  return n;
}

std::vector<std::size_t> TruthLabels::voxels_per_instance() const {
  std::vector<std::size_t> columns_of(profile_start_.size() - 1, 0);
  for (const std::uint32_t p : column_profile_) ++columns_of[p];
  std::vector<std::size_t> n(instances_.size(), 0);
  for (std::size_t p = 0; p + 1 < profile_start_.size(); ++p)
    for (std::uint32_t i = profile_start_[p]; i < profile_start_[p + 1]; ++i)
      n[runs_[i].instance] += static_cast<std::size_t>(runs_[i].z1 - runs_[i].z0) * columns_of[p];
  return n;
}

TruthLabelsBuilder::TruthLabelsBuilder(double resolution) : base_(resolution) {}

ClassId TruthLabelsBuilder::add_class(std::string_view name) {
  if (const auto why = detail::class_name_problem(name); !why.empty())
    throw InvalidArgument("TruthLabelsBuilder::add_class", "'" + std::string(name) + "': " + why);
  if (const auto id = base_.find_class(name)) return *id;
  if (base_.classes_.size() >= 65535) throw InvalidArgument("TruthLabelsBuilder::add_class", "more than 65534 classes");
  base_.classes_.emplace_back(name);
  return static_cast<ClassId>(base_.classes_.size() - 1);
}

InstanceId TruthLabelsBuilder::add_instance(std::string name, std::string_view class_name) {
  if (const auto why = detail::instance_name_problem(name); !why.empty())
    throw InvalidArgument("TruthLabelsBuilder::add_instance", "'" + name + "': " + why);
  if (instance_ids_.count(name))
    throw InvalidArgument("TruthLabelsBuilder::add_instance", "duplicate name '" + name + "'");
  const ClassId c = add_class(class_name);
  const auto id = static_cast<InstanceId>(base_.instances_.size());
  instance_ids_.emplace(name, id);
  base_.instances_.push_back({std::move(name), c});
  return id;
}

std::optional<InstanceId> TruthLabelsBuilder::find_instance(std::string_view name) const {
  const auto it = instance_ids_.find(std::string(name));
  if (it == instance_ids_.end()) return std::nullopt;
  return it->second;
}

void TruthLabelsBuilder::paint(const std::array<std::uint32_t, 3>& min, const std::array<std::uint32_t, 3>& max,
                               InstanceId instance, Paint mode) {
  if (instance == 0 || instance >= base_.instances_.size())
    throw InvalidArgument("TruthLabelsBuilder::paint", "unknown instance " + std::to_string(instance));
  for (int a = 0; a < 3; ++a)
    if (max[a] > 65536) throw InvalidArgument("TruthLabelsBuilder::paint", "a key beyond 65535");
  for (int a = 0; a < 3; ++a)
    if (min[a] >= max[a]) return;
  ops_.push_back({min, max, instance, mode});
}

void TruthLabelsBuilder::erase(const octomap::OcTreeKey& key) {
  ops_.push_back({{key[0], key[1], key[2]}, {key[0] + 1u, key[1] + 1u, key[2] + 1u}, 0, Paint::Over});
}

TruthLabels TruthLabelsBuilder::build() const {
  TruthLabels out = base_;
  std::vector<ColumnOp> column_ops;
  std::size_t total = 0;
  for (const Op& op : ops_) total += static_cast<std::size_t>(op.max[0] - op.min[0]) * (op.max[1] - op.min[1]);
  column_ops.reserve(total);
  for (std::size_t s = 0; s < ops_.size(); ++s) {
    const Op& op = ops_[s];
    for (std::uint32_t y = op.min[1]; y < op.max[1]; ++y)
      for (std::uint32_t x = op.min[0]; x < op.max[0]; ++x)
        column_ops.push_back({y << 16 | x, static_cast<std::uint32_t>(s), op.min[2], op.max[2], op.instance, op.mode});
  }
  std::sort(column_ops.begin(), column_ops.end(), [](const ColumnOp& a, const ColumnOp& b) {
    return a.column != b.column ? a.column < b.column : a.seq < b.seq;
  });

  // Resolve each column into a profile (de-duplicated), then lay the columns out on their box.
  std::unordered_map<std::vector<LabelRun>, std::uint32_t, RunsHash> profile_of;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> columns;  // (column, profile)
  std::vector<LabelRun> runs;
  for (std::size_t i = 0; i < column_ops.size();) {
    const std::uint32_t c = column_ops[i].column;
    runs.clear();
    for (; i < column_ops.size() && column_ops[i].column == c; ++i) apply_op(runs, column_ops[i]);
    merge(runs);
    if (runs.empty()) continue;
    auto [it, added] = profile_of.try_emplace(runs, static_cast<std::uint32_t>(out.profile_start_.size() - 1));
    if (added) {
      out.runs_.insert(out.runs_.end(), runs.begin(), runs.end());
      out.profile_start_.push_back(static_cast<std::uint32_t>(out.runs_.size()));
    }
    columns.emplace_back(c, it->second);
  }
  if (columns.empty()) return out;
  std::uint32_t x0 = 65535, x1 = 0, y0 = 65535, y1 = 0;
  for (const auto& [c, p] : columns) {
    x0 = std::min(x0, c & 0xFFFFu), x1 = std::max(x1, c & 0xFFFFu);
    y0 = std::min(y0, c >> 16), y1 = std::max(y1, c >> 16);
  }
  out.kx0_ = x0, out.ky0_ = y0, out.nx_ = x1 - x0 + 1, out.ny_ = y1 - y0 + 1;
  out.column_profile_.assign(static_cast<std::size_t>(out.nx_) * out.ny_, 0);
  for (const auto& [c, p] : columns)
    out.column_profile_[static_cast<std::size_t>((c >> 16) - y0) * out.nx_ + ((c & 0xFFFFu) - x0)] = p;
  return out;
}

}  // namespace qaview::sim
