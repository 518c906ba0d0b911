#pragma once
// WordNet 3.0 (Debian wordnet-base, /usr/share/wordnet) read directly from its database files
// (format: wndb(5WN)): the noun index, the noun synsets with their hypernyms, the noun
// exceptions for morphology, the adjective index. The index and data files are mapped into
// memory read-only (mmap) and searched and parsed on demand, as WordNet's own library does on
// the files: loading costs a few milliseconds and no copy of the 20 MB; every query is const
// and thread-safe.
//
// Why not libWN (wordnet-dev): it keeps process-wide state (open file handles, static
// buffers, a global search-result list), is not thread-safe and prints its errors.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace qaview::language::detail {

/// Lexicographer files of the noun synsets the parser uses (wnlicens: lexnames(5WN)).
enum NounLexFile : int {
  kNounTops = 3,
  kNounAnimal = 5,
  kNounArtifact = 6,
  kNounCommunication = 10,
  kNounFood = 13,
  kNounObject = 17,
  kNounPerson = 18,
  kNounPlant = 20,
  kNounPossession = 21,
  kNounSubstance = 27
};

/// One noun synset.
struct Synset {
  std::uint32_t offset = 0;              // byte offset in data.noun: the synset's id
  int lexfile = 0;                       // lexicographer file number (NounLexFile)
  std::vector<std::string> words;        // lemmas as written: proper nouns capitalised, '_' for spaces
  std::vector<std::uint32_t> hypernyms;  // '@' pointers; instance hypernyms ('@i') are left out
};

/// The senses of a lemma in an index file.
struct IndexEntry {
  std::vector<std::uint32_t> synsets;  // in sense order (most frequent first when tagged)
  int tagged = 0;                      // how many of the first senses have SemCor frequency counts
};

/// A file mapped read-only into memory (POSIX mmap), unmapped on destruction.
class MappedFile {
public:
  /// Throws IoError naming the file when it is missing or cannot be mapped.
  explicit MappedFile(const std::filesystem::path& path);
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();
  std::string_view text() const noexcept { return {static_cast<const char*>(data_), size_}; }

private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

/// The WordNet database files of one folder, mapped into memory.
class WordNetDatabase {
public:
  /// Maps index.noun, data.noun and index.adj of `dir` and reads noun.exc. Throws IoError when
  /// a file cannot be read, FormatError when an index has no lemma lines. The indexes must be
  /// sorted, as WordNet's are (the lookup is a binary search).
  static WordNetDatabase load(const std::filesystem::path& dir);

  /// The noun senses of `lemma` (lower case, '_' between words), nullopt when not a noun.
  std::optional<IndexEntry> noun(std::string_view lemma) const;
  /// The adjective senses of `lemma`, nullopt when not an adjective.
  std::optional<IndexEntry> adjective(std::string_view lemma) const;
  /// Base forms of a noun that are in the index (WordNet's morphy: the word itself, the
  /// exception list, then the detachment rules -s, -ses, -xes, -zes, -ches, -shes, -men, -ies).
  std::vector<std::string> noun_base_forms(std::string_view word) const;
  /// The synset at `offset` of data.noun. Throws FormatError when no synset line starts there.
  Synset synset(std::uint32_t offset) const;
  /// Whether `synset` names `lemma` only as a proper noun (every matching word capitalised).
  static bool proper_for(const Synset& synset, std::string_view lemma);

private:
  struct Index {
    MappedFile file;
    std::size_t first_line = 0;  // after the licence header (lines starting with a space)
  };
  WordNetDatabase(Index nouns, Index adjectives, MappedFile data, std::filesystem::path data_path)
      : nouns_(std::move(nouns)),
        adjectives_(std::move(adjectives)),
        data_(std::move(data)),
        data_path_(std::move(data_path)) {}
  static Index open_index(const std::filesystem::path& file);
  static std::optional<IndexEntry> find(const Index& index, std::string_view lemma);

  Index nouns_, adjectives_;
  MappedFile data_;  // data.noun
  std::filesystem::path data_path_;
  std::unordered_map<std::string, std::vector<std::string>> exceptions_;  // noun.exc
};

}  // namespace qaview::language::detail
