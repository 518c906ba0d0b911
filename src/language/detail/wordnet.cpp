// WordNet 3.0 database files read directly (see wordnet.hpp).
#include "language/detail/wordnet.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"

namespace qaview::language::detail {

namespace {

std::string read_file(const std::filesystem::path& path) {
  qaview::detail::require_regular_file(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path.string(), "cannot open for reading");
  std::string text(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) throw IoError(path.string(), "read failed");
  return text;
}

std::string_view lemma_of(std::string_view text, std::size_t line) {
  const std::string_view rest = text.substr(line);
  return rest.substr(0, rest.find(' '));
}

std::string_view line_at(std::string_view text, std::size_t start) {
  const std::size_t end = text.find('\n', start);
  return text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
}

/// Splits a line at single spaces (WordNet fields never contain spaces).
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t j = line.find(' ', i);
    if (j == std::string_view::npos) {
      out.push_back(line.substr(i));
      break;
    }
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

template <class T>
bool parse_number(std::string_view s, T& value, int base = 10) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), value, base);
  return ec == std::errc() && p == s.data() + s.size();
}

bool has_upper(std::string_view s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return c >= 'A' && c <= 'Z'; });
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = static_cast<unsigned char>(a[i]), y = static_cast<unsigned char>(b[i]);
    if ((x >= 'A' && x <= 'Z' ? x + 32 : x) != (y >= 'A' && y <= 'Z' ? y + 32 : y)) return false;
  }
  return true;
}

}  // namespace

MappedFile::MappedFile(const std::filesystem::path& path) {
  qaview::detail::require_regular_file(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw IoError(path.string(), "cannot stat");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    data_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (data_ == MAP_FAILED) {
      data_ = nullptr;
      ::close(fd);
      throw IoError(path.string(), "cannot map into memory");
    }
  }
  ::close(fd);  // the mapping stays valid
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    if (data_) ::munmap(data_, size_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(data_, size_);
}

WordNetDatabase::Index WordNetDatabase::open_index(const std::filesystem::path& file) {
  Index index{MappedFile(file), 0};
  const std::string_view text = index.file.text();
  while (index.first_line < text.size() && text[index.first_line] == ' ')  // the licence header
    index.first_line = std::min(text.find('\n', index.first_line), text.size()) + 1;
  if (index.first_line >= text.size()) throw FormatError(file.string(), "top", "no lemma lines");
  return index;
}

WordNetDatabase WordNetDatabase::load(const std::filesystem::path& dir) {
  WordNetDatabase db(open_index(dir / "index.noun"), open_index(dir / "index.adj"), MappedFile(dir / "data.noun"),
                     dir / "data.noun");
  std::istringstream exceptions(read_file(dir / "noun.exc"));
  std::string line;
  while (std::getline(exceptions, line)) {
    const auto f = fields(line);
    if (f.size() < 2) continue;
    auto& bases = db.exceptions_[std::string(f[0])];
    for (std::size_t i = 1; i < f.size(); ++i) bases.emplace_back(f[i]);
  }
  return db;
}

std::optional<IndexEntry> WordNetDatabase::find(const Index& index, std::string_view lemma) {
  // Binary search over the bytes of the sorted file, as WordNet's bin_search does.
  const std::string_view text = index.file.text();
  std::size_t lo = index.first_line, hi = text.size();
  std::size_t found = std::string_view::npos;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    std::size_t start = mid == 0 ? 0 : text.rfind('\n', mid - 1);
    start = start == std::string_view::npos || start + 1 < lo ? lo : start + 1;
    const std::string_view w = lemma_of(text, start);
    if (w == lemma) {
      found = start;
      break;
    }
    if (w < lemma)
      lo = std::min(text.find('\n', start), text.size()) + 1;
    else
      hi = start;
  }
  if (found == std::string_view::npos) return std::nullopt;
  // lemma pos synset_cnt p_cnt [ptr_symbol...] sense_cnt tagsense_cnt synset_offset...
  const auto f = fields(line_at(text, found));
  std::size_t pointers = 0;
  if (f.size() < 4 || !parse_number(f[3], pointers) || f.size() < 6 + pointers) return std::nullopt;
  std::size_t senses = 0;
  IndexEntry entry;
  if (!parse_number(f[4 + pointers], senses) || !parse_number(f[5 + pointers], entry.tagged)) return std::nullopt;
  for (std::size_t k = 0; k < senses && 6 + pointers + k < f.size(); ++k) {
    std::uint32_t offset = 0;
    if (parse_number(f[6 + pointers + k], offset)) entry.synsets.push_back(offset);
  }
  return entry;
}

std::optional<IndexEntry> WordNetDatabase::noun(std::string_view lemma) const {
  return find(nouns_, lemma);
}

std::optional<IndexEntry> WordNetDatabase::adjective(std::string_view lemma) const {
  return find(adjectives_, lemma);
}

std::vector<std::string> WordNetDatabase::noun_base_forms(std::string_view word) const {
  std::vector<std::string> out;
  auto add = [&](std::string base) {
    if (std::find(out.begin(), out.end(), base) == out.end() && noun(base)) out.push_back(std::move(base));
  };
  add(std::string(word));
  if (const auto it = exceptions_.find(std::string(word)); it != exceptions_.end())
    for (const auto& base : it->second) add(base);
  static constexpr std::pair<std::string_view, std::string_view> kRules[] = {
      {"s", ""},      {"ses", "s"},   {"xes", "x"},   {"zes", "z"},
      {"ches", "ch"}, {"shes", "sh"}, {"men", "man"}, {"ies", "y"}};
  for (const auto& [suffix, replacement] : kRules)
    if (word.size() > suffix.size() && word.ends_with(suffix))
      add(std::string(word.substr(0, word.size() - suffix.size())) + std::string(replacement));
  return out;
}

Synset WordNetDatabase::synset(std::uint32_t offset) const {
  // offset lex_filenum ss_type w_cnt word lex_id [word lex_id...] p_cnt [ptr...] [frames] | gloss
  const auto bad = [&](const char* what) {
    return FormatError(data_path_.string(), "byte " + std::to_string(offset), what);
  };
  const std::string_view data = data_.text();
  if (offset >= data.size() || (offset > 0 && data[offset - 1] != '\n')) throw bad("no synset starts here");
  std::string_view line = line_at(data, offset);
  line = line.substr(0, line.find(" | "));
  const auto f = fields(line);
  Synset s;
  std::size_t words = 0;
  if (f.size() < 4 || !parse_number(f[0], s.offset) || s.offset != offset || !parse_number(f[1], s.lexfile) ||
      !parse_number(f[3], words, 16))
    throw bad("malformed synset line");
  std::size_t i = 4;
  for (std::size_t w = 0; w < words; ++w, i += 2) {
    if (i >= f.size()) throw bad("fewer words than w_cnt");
    s.words.emplace_back(f[i]);
  }
  std::size_t pointers = 0;
  if (i >= f.size() || !parse_number(f[i], pointers)) throw bad("no pointer count");
  ++i;
  for (std::size_t p = 0; p < pointers; ++p, i += 4) {
    if (i + 3 >= f.size()) throw bad("fewer pointers than p_cnt");
    std::uint32_t target = 0;
    if (f[i] == "@" && f[i + 2] == "n" && parse_number(f[i + 1], target)) s.hypernyms.push_back(target);
  }
  return s;
}

bool WordNetDatabase::proper_for(const Synset& synset, std::string_view lemma) {
  bool named = false;
  for (const auto& w : synset.words) {
    if (!equal_ignoring_case(w, lemma)) continue;
    if (!has_upper(w)) return false;
    named = true;
  }
  return named;
}

}  // namespace qaview::language::detail
