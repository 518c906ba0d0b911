// The `.labels` sidecar file: writing and strict parsing (docs/formats/truth-labels.md).
#include <charconv>
#include <cmath>
#include <sstream>
#include <unordered_set>

#include "core/detail/text_input.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/sim/truth_labels.hpp"
#include "sim/detail/label_names.hpp"

namespace qaview::sim {
namespace {

constexpr std::string_view kMagic = "qaview-truth-labels";
constexpr int kVersion = 1;
/// Largest grid accepted (columns), so that a few bytes cannot ask for gigabytes.
constexpr std::uint64_t kMaxColumns = std::uint64_t{1} << 27;
/// Largest number of profiles and of runs accepted.
constexpr std::uint64_t kMaxProfiles = 10'000'000;
constexpr std::uint64_t kMaxRuns = 100'000'000;

/// Reads the text line by line and splits lines into fields, with the line number for errors.
class Reader {
public:
  Reader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  /// The next line (without its end); throws at the end of the text.
  std::string_view line(std::string_view expecting) {
    if (at_ >= text_.size()) {
      ++line_;  // the line that is missing
      fail(expecting, "unexpected end of file");
    }
    const std::size_t end = text_.find('\n', at_);
    std::string_view l = text_.substr(at_, end == std::string_view::npos ? std::string_view::npos : end - at_);
    at_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  }

  bool at_end() const { return at_ >= text_.size(); }

  [[noreturn]] void fail(std::string_view field, const std::string& what) const {
    throw FormatError(source_, "line " + std::to_string(line_) + ": " + std::string(field), what);
  }

private:
  std::string_view text_;
  const std::string& source_;
  std::size_t at_ = 0;
  std::size_t line_ = 0;
};

/// Splits off the next space-separated token of `rest` (empty when none).
std::string_view token(std::string_view& rest) {
  std::size_t i = 0;
  while (i < rest.size() && rest[i] == ' ') ++i;
  std::size_t j = i;
  while (j < rest.size() && rest[j] != ' ') ++j;
  const std::string_view t = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return t;
}

/// The next token as an unsigned integer no larger than `max`.
std::uint64_t number(Reader& r, std::string_view& rest, std::string_view field, std::uint64_t max) {
  const std::string_view t = token(rest);
  if (t.empty()) r.fail(field, "missing number");
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    r.fail(field, "'" + std::string(t) + "' is not a non-negative integer");
  if (v > max) r.fail(field, std::to_string(v) + " is larger than " + std::to_string(max));
  return v;
}

void expect_done(Reader& r, std::string_view rest, std::string_view field) {
  if (!token(rest).empty()) r.fail(field, "unexpected text at the end of the line");
}

/// A line `keyword N` (a section header): returns N.
std::uint64_t section(Reader& r, std::string_view keyword, std::uint64_t max) {
  std::string_view rest = r.line(keyword);
  if (token(rest) != keyword) r.fail(keyword, "expected '" + std::string(keyword) + " N'");
  const auto n = number(r, rest, keyword, max);
  expect_done(r, rest, keyword);
  return n;
}

}  // namespace

std::string TruthLabels::format() const {
  std::string out;
  out.reserve(runs_.size() * 16 + column_profile_.size() / 4 + 4096);
  char buf[64];
  auto num = [&](std::uint64_t v) {
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, end);
  };
  out += std::string(kMagic) + " " + std::to_string(kVersion) + "\n";
  {
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, resolution_);  // shortest round trip
    out += "resolution " + std::string(buf, end) + "\n";
  }
  out += "grid ";
  num(kx0_), out += ' ', num(ky0_), out += ' ', num(nx_), out += ' ', num(ny_), out += '\n';
  out += "classes ", num(classes_.size() - 1), out += '\n';
  for (std::size_t i = 1; i < classes_.size(); ++i) num(i), out += ' ', out += classes_[i], out += '\n';
  out += "instances ", num(instances_.size() - 1), out += '\n';
  for (std::size_t i = 1; i < instances_.size(); ++i)
    num(i), out += ' ', num(instances_[i].class_id), out += ' ', out += instances_[i].name, out += '\n';
  const std::size_t profiles = profile_start_.size() - 2;  // profile 0 is implicit
  out += "profiles ", num(profiles), out += '\n';
  for (std::size_t p = 1; p <= profiles; ++p) {
    num(p), out += ' ', num(profile_start_[p + 1] - profile_start_[p]);
    for (std::uint32_t i = profile_start_[p]; i < profile_start_[p + 1]; ++i)
      out += ' ', num(runs_[i].z0), out += ' ', num(runs_[i].z1 - runs_[i].z0), out += ' ', num(runs_[i].instance);
    out += '\n';
  }
  out += "rows ", num(ny_), out += '\n';
  for (std::uint32_t y = 0; y < ny_; ++y) {
    const std::uint32_t* row = column_profile_.data() + static_cast<std::size_t>(y) * nx_;
    bool first = true;
    for (std::uint32_t x = 0; x < nx_;) {
      std::uint32_t n = 1;
      while (x + n < nx_ && row[x + n] == row[x]) ++n;
      if (!first) out += ' ';
      first = false;
      num(n), out += ' ', num(row[x]);
      x += n;
    }
    out += '\n';
  }
  out += "end\n";
  return out;
}

void TruthLabels::save(const std::filesystem::path& path) const {
  write_text_atomically(path, format());
}

TruthLabels TruthLabels::load(const std::filesystem::path& path) {
  const std::string text = qaview::detail::read_text_file(path);
  return parse(text, path.string());
}

TruthLabels TruthLabels::parse(std::string_view text, const std::string& source) {
  Reader r(text, source);
  {
    std::string_view rest = r.line("header");
    if (token(rest) != kMagic)
      r.fail("header", "not a qaview truth-labels file (expected '" + std::string(kMagic) + " 1')");
    const auto v = number(r, rest, "version", 1'000'000);
    if (v != kVersion) r.fail("version", "unsupported version " + std::to_string(v) + " (this qaview reads version 1)");
    expect_done(r, rest, "header");
  }
  double resolution = 0;
  {
    std::string_view rest = r.line("resolution");
    if (token(rest) != "resolution") r.fail("resolution", "expected 'resolution METRES'");
    const std::string_view t = token(rest);
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), resolution);  // locale-independent
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(resolution) || resolution <= 0)
      r.fail("resolution", "'" + std::string(t) + "' is not a finite number > 0");
    expect_done(r, rest, "resolution");
  }
  TruthLabels out(resolution);
  {
    std::string_view rest = r.line("grid");
    if (token(rest) != "grid") r.fail("grid", "expected 'grid KX0 KY0 NX NY'");
    out.kx0_ = static_cast<std::uint32_t>(number(r, rest, "grid.kx0", 65535));
    out.ky0_ = static_cast<std::uint32_t>(number(r, rest, "grid.ky0", 65535));
    out.nx_ = static_cast<std::uint32_t>(number(r, rest, "grid.nx", 65536 - out.kx0_));
    out.ny_ = static_cast<std::uint32_t>(number(r, rest, "grid.ny", 65536 - out.ky0_));
    expect_done(r, rest, "grid");
    if ((out.nx_ == 0) != (out.ny_ == 0)) r.fail("grid", "nx and ny must both be 0 or both be > 0");
    if (static_cast<std::uint64_t>(out.nx_) * out.ny_ > kMaxColumns)
      r.fail("grid", "more than " + std::to_string(kMaxColumns) + " columns");
  }
  const auto classes = section(r, "classes", 65534);
  for (std::uint64_t i = 1; i <= classes; ++i) {
    std::string_view rest = r.line("classes");
    if (number(r, rest, "class id", 65535) != i) r.fail("class id", "expected class " + std::to_string(i));
    const std::string_view name = token(rest);
    if (const auto why = detail::class_name_problem(name); !why.empty()) r.fail("class name", why);
    expect_done(r, rest, "class name");
    for (const auto& c : out.classes_)
      if (c == name) r.fail("class name", "duplicate class '" + std::string(name) + "'");
    out.classes_.emplace_back(name);
  }
  const auto instances = section(r, "instances", 0xFFFFFFFEull);
  std::unordered_set<std::string_view> names;
  out.instances_.reserve(instances + 1);
  for (std::uint64_t i = 1; i <= instances; ++i) {
    std::string_view rest = r.line("instances");
    if (number(r, rest, "instance id", 0xFFFFFFFFull) != i)
      r.fail("instance id", "expected instance " + std::to_string(i));
    const auto c = number(r, rest, "instance class", classes);
    if (rest.empty() || rest.front() != ' ') r.fail("instance name", "missing name");
    rest.remove_prefix(1);
    if (const auto why = detail::instance_name_problem(rest); !why.empty()) r.fail("instance name", why);
    if (!names.insert(rest).second) r.fail("instance name", "duplicate instance '" + std::string(rest) + "'");
    out.instances_.push_back({std::string(rest), static_cast<ClassId>(c)});
  }
  const auto profiles = section(r, "profiles", kMaxProfiles);
  for (std::uint64_t p = 1; p <= profiles; ++p) {
    std::string_view rest = r.line("profiles");
    if (number(r, rest, "profile id", kMaxProfiles) != p) r.fail("profile id", "expected profile " + std::to_string(p));
    const auto n = number(r, rest, "profile runs", 65536);
    if (n == 0) r.fail("profile runs", "a profile has at least one run");
    if (out.runs_.size() + n > kMaxRuns) r.fail("profile runs", "more than " + std::to_string(kMaxRuns) + " runs");
    std::uint64_t above = 0;  // runs are sorted and disjoint
    for (std::uint64_t k = 0; k < n; ++k) {
      const auto z0 = number(r, rest, "run z0", 65535);
      const auto len = number(r, rest, "run length", 65536);
      const auto inst = number(r, rest, "run instance", instances);
      if (len == 0 || z0 + len > 65536) r.fail("run length", "must be >= 1 and end by key 65536");
      if (inst == 0) r.fail("run instance", "must be >= 1 (unlabelled voxels have no run)");
      if (z0 < above) r.fail("run z0", "runs must be sorted by z and must not overlap");
      above = z0 + len;
      out.runs_.push_back(
          {static_cast<std::uint32_t>(z0), static_cast<std::uint32_t>(z0 + len), static_cast<InstanceId>(inst)});
    }
    expect_done(r, rest, "profile runs");
    out.profile_start_.push_back(static_cast<std::uint32_t>(out.runs_.size()));
  }
  const auto rows = section(r, "rows", 65536);
  if (rows != out.ny_) r.fail("rows", "expected " + std::to_string(out.ny_) + " rows (grid.ny)");
  out.column_profile_.reserve(static_cast<std::size_t>(out.nx_) * out.ny_);
  for (std::uint64_t y = 0; y < rows; ++y) {
    std::string_view rest = r.line("rows");
    std::uint64_t filled = 0;
    while (rest.find_first_not_of(' ') != std::string_view::npos) {
      const auto n = number(r, rest, "row repeat", out.nx_);
      const auto p = number(r, rest, "row profile", profiles);
      if (n == 0 || filled + n > out.nx_)
        r.fail("row repeat", "repeats must be >= 1 and add up to grid.nx = " + std::to_string(out.nx_));
      filled += n;
      out.column_profile_.insert(out.column_profile_.end(), n, static_cast<std::uint32_t>(p));
    }
    if (filled != out.nx_)
      r.fail("row repeat",
             "the repeats add up to " + std::to_string(filled) + ", not grid.nx = " + std::to_string(out.nx_));
  }
  {
    std::string_view rest = r.line("end");
    if (token(rest) != "end") r.fail("end", "expected 'end'");
    expect_done(r, rest, "end");
  }
  while (!r.at_end()) {
    std::string_view rest = r.line("end");
    if (!token(rest).empty()) r.fail("end", "text after 'end'");
  }
  return out;
}

}  // namespace qaview::sim
