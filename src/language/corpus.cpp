#include "qaview/language/corpus.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"

namespace qaview::language {

std::vector<CorpusEntry> parse_question_corpus(const std::string& text, const std::string& name) {
  const nlohmann::json j = qaview::detail::parse_json(text, name);
  if (!j.is_array()) throw FormatError(name, "top level", "must be a list of questions");
  std::vector<CorpusEntry> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    std::string at = "[";  // (appends: GCC 12 warns falsely on "[" + to_string(i))
    at.append(std::to_string(i)).append("]");
    if (!e.is_object()) throw FormatError(name, at, "must be an object");
    for (auto it = e.begin(); it != e.end(); ++it)
      if (it.key() != "q" && it.key() != "valid" && it.key() != "expect" && it.key() != "tense" && it.key() != "note" &&
          it.key() != "asker")
        throw FormatError(name, at + "." + it.key(), "unknown key");
    CorpusEntry entry;
    if (!e.contains("q") || !e["q"].is_string()) throw FormatError(name, at + ".q", "must be a string");
    entry.question = e["q"].get<std::string>();
    if (e.contains("asker")) {
      if (!e["asker"].is_string()) throw FormatError(name, at + ".asker", "must be a string (a person's name)");
      entry.asker = e["asker"].get<std::string>();
    }
    if (!e.contains("valid") || !e["valid"].is_boolean())
      throw FormatError(name, at + ".valid", "must be true or false");
    entry.valid = e["valid"].get<bool>();
    if (e.contains("expect")) {
      const auto& x = e["expect"];
      if (!x.is_array()) throw FormatError(name, at + ".expect", "must be a list of [location, target]");
      for (std::size_t k = 0; k < x.size(); ++k) {
        const auto& p = x[k];
        if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
          throw FormatError(name, at + ".expect[" + std::to_string(k) + "]", "must be [location, target]");
        entry.expect.push_back(world::Descriptor{p[0].get<std::string>(), p[1].get<std::string>()});
      }
    }
    if (entry.valid && entry.expect.empty())
      throw FormatError(name, at + ".expect", "a valid question needs at least one descriptor");
    if (e.contains("tense") && !e["tense"].is_null()) {
      if (!e["tense"].is_string()) throw FormatError(name, at + ".tense", "must be \"present\", \"past\" or null");
      const auto t = e["tense"].get<std::string>();
      if (t == "present")
        entry.tense = Tense::Present;
      else if (t == "past")
        entry.tense = Tense::Past;
      else
        throw FormatError(name, at + ".tense", "must be \"present\", \"past\" or null (got '" + t + "')");
    }
    out.push_back(std::move(entry));
  }
  return out;
}

std::vector<CorpusEntry> read_question_corpus(const std::filesystem::path& path) {
  return parse_question_corpus(qaview::detail::read_text_file(path), path.string());  // a FIFO: "not a regular file"
}

double CorpusEvaluation::accuracy() const noexcept {
  return questions ? static_cast<double>(true_positives + true_negatives) / static_cast<double>(questions) : 0.0;
}
double CorpusEvaluation::precision() const noexcept {
  const auto d = true_positives + false_positives;
  return d ? static_cast<double>(true_positives) / static_cast<double>(d) : 0.0;
}
double CorpusEvaluation::recall() const noexcept {
  const auto d = true_positives + false_negatives;
  return d ? static_cast<double>(true_positives) / static_cast<double>(d) : 0.0;
}
double CorpusEvaluation::descriptor_accuracy() const noexcept {
  return true_positives ? static_cast<double>(descriptor_correct) / static_cast<double>(true_positives) : 0.0;
}
double CorpusEvaluation::tense_accuracy() const noexcept {
  return tense_labelled ? static_cast<double>(tense_correct) / static_cast<double>(tense_labelled) : 0.0;
}

CorpusEvaluation evaluate_corpus(const QuestionParser& parser, const std::vector<CorpusEntry>& corpus) {
  CorpusEvaluation ev;
  ev.questions = corpus.size();
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    const auto& e = corpus[i];
    const Stopwatch timer;
    const ParseResult r = parser.parse(e.question, e.asker);
    ev.seconds += timer.seconds();
    auto miss = [&](std::string what) { ev.misses.push_back({i, e.question, std::move(what)}); };
    if (e.valid && r.valid) {
      ++ev.true_positives;
      const auto& top = r.descriptors.front().descriptor();
      if (std::find(e.expect.begin(), e.expect.end(), top) != e.expect.end())
        ++ev.descriptor_correct;
      else
        miss("descriptor (" + top.location + ", " + top.target + "), expected (" + e.expect.front().location + ", " +
             e.expect.front().target + ")");
      if (e.tense) {
        ++ev.tense_labelled;
        if (*e.tense == r.tense)
          ++ev.tense_correct;
        else
          miss("tense " + std::string(to_string(r.tense)));
      }
    } else if (!e.valid && !r.valid) {
      ++ev.true_negatives;
    } else if (!e.valid && r.valid) {
      ++ev.false_positives;
      const auto& top = r.descriptors.front();
      miss("false positive (" + top.location + ", " + top.target + ") via " + r.relation);
    } else {
      ++ev.false_negatives;
      miss("false negative: " + std::string(to_string(r.verdict)) + ": " + r.reason);
    }
  }
  return ev;
}

std::string format_evaluation(const CorpusEvaluation& ev) {
  // A rate over no cases is shown as such, not as 0.0 %.
  const auto rate = [](double value, std::size_t cases) {
    if (cases == 0) return std::string("n/a (no cases)");
    char b[32];
    std::snprintf(b, sizeof b, "%.1f %%", 100.0 * value);
    return std::string(b);
  };
  const std::size_t valid = ev.true_positives + ev.false_negatives, invalid = ev.true_negatives + ev.false_positives;
  std::string per_question = "n/a (no questions)";
  if (ev.questions > 0) {
    char b[48];
    std::snprintf(b, sizeof b, "%.3f ms/question", 1000.0 * ev.seconds / static_cast<double>(ev.questions));
    per_question = b;
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "questions: %zu (valid %zu, not valid %zu)\n"
                "valid-question accuracy: %s\n"
                "precision: %s\n"
                "recall: %s\n"
                "TP %zu  TN %zu  FP %zu  FN %zu\n"
                "descriptor accuracy (top-1, on the %zu correctly detected valid questions): %s (%zu/%zu)\n"
                "tense accuracy: %s (%zu/%zu)\n"
                "parse time: %s\n",
                ev.questions, valid, invalid, rate(ev.accuracy(), ev.questions).c_str(),
                rate(ev.precision(), ev.true_positives + ev.false_positives).c_str(), rate(ev.recall(), valid).c_str(),
                ev.true_positives, ev.true_negatives, ev.false_positives, ev.false_negatives, ev.true_positives,
                rate(ev.descriptor_accuracy(), ev.true_positives).c_str(), ev.descriptor_correct, ev.true_positives,
                rate(ev.tense_accuracy(), ev.tense_labelled).c_str(), ev.tense_correct, ev.tense_labelled,
                per_question.c_str());
  return buf;
}

}  // namespace qaview::language
