#pragma once
/// @file
/// Labelled question corpora and their evaluation with the paper's metrics.
///
/// A corpus is a JSON list of `{"q", "valid", "expect": [[location, target], ...], "tense"}`
/// objects, the acceptable descriptors first preferred, with an optional `"asker"` (who asks: "my
/// office" is theirs); the format and the corpora of `examples/corpus/`:
/// docs/formats/question-corpus.md.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qaview/language/question_parser.hpp"

namespace qaview::language {

/// One labelled question.
struct CorpusEntry {
  std::string question;
  bool valid = false;
  std::vector<world::Descriptor> expect;  ///< acceptable descriptors, first preferred
  std::optional<Tense> tense;             ///< nullopt = not labelled
  std::string asker;                      ///< who asks (a person of D), "" = nobody given
};

/// Reads a corpus file. Throws IoError (unreadable) or FormatError naming the entry (`[i].key`).
std::vector<CorpusEntry> read_question_corpus(const std::filesystem::path& path);
/// The same from JSON text; `name` is used in error messages.
std::vector<CorpusEntry> parse_question_corpus(const std::string& json, const std::string& name = "<string>");

/// One question the parser got wrong.
struct CorpusMiss {
  std::size_t index = 0;  ///< entry index in the corpus
  std::string question;
  std::string what;  ///< "false negative: …", "descriptor …", "tense …"
};

/// The paper's metrics over a corpus ("positive" = a valid information-checking question).
struct CorpusEvaluation {
  std::size_t questions = 0;
  std::size_t true_positives = 0, true_negatives = 0, false_positives = 0, false_negatives = 0;
  std::size_t descriptor_correct = 0;                 ///< top-1 z in `expect`, among the true positives
  std::size_t tense_labelled = 0, tense_correct = 0;  ///< among the true positives with a tense label
  double seconds = 0.0;                               ///< wall time spent in parse()
  std::vector<CorpusMiss> misses;

  double accuracy() const noexcept;             ///< (TP + TN) / questions
  double precision() const noexcept;            ///< TP / (TP + FP)
  double recall() const noexcept;               ///< TP / (TP + FN)
  double descriptor_accuracy() const noexcept;  ///< descriptor_correct / TP
  double tense_accuracy() const noexcept;       ///< tense_correct / tense_labelled
};

/// Parses every question and compares with its labels.
CorpusEvaluation evaluate_corpus(const QuestionParser& parser, const std::vector<CorpusEntry>& corpus);

/// A human-readable report of an evaluation (several lines, with the counts).
std::string format_evaluation(const CorpusEvaluation& evaluation);

}  // namespace qaview::language
