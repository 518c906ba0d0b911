// QuestionParser: normalise → tokenise → tag → chunk (NP / PP / ADJP) → relation templates →
// grounding in D by string similarity → P(z | q). This file holds the orchestration; each stage
// lives in src/language/detail/ (chunker, relation_templates, resolver, parse_tree) and reads
// the tables built once from D (parser_tables).
#include "qaview/language/question_parser.hpp"

#include <algorithm>
#include <optional>

#include "language/detail/chunker.hpp"
#include "language/detail/parse_tree.hpp"
#include "language/detail/parser_tables.hpp"
#include "language/detail/relation_templates.hpp"
#include "language/detail/resolver.hpp"
#include "language/detail/wordnet_targets.hpp"
#include "qaview/core/error.hpp"

namespace qaview::language {

using detail::Chunk;
using detail::ChunkType;
using detail::reject;

struct QuestionParser::Impl {
  ParserOptions options;
  detail::ParserTables tables;  // built once from D, read-only afterwards
  detail::LazyWordNet wordnet;  // read on first use, read-only afterwards

  Impl(const world::KnowledgeBase& knowledge, ParserOptions opts)
      : options(std::move(opts)),
        tables(knowledge, options),
        wordnet(tables, options.use_wordnet, options.wordnet_dir, options.wordnet_max_depth) {}
};

QuestionParser::QuestionParser(const world::KnowledgeBase& knowledge, ParserOptions options) {
  if (const std::string why = options.validate(); !why.empty()) throw InvalidArgument("ParserOptions", why);
  impl_ = std::make_unique<Impl>(knowledge, std::move(options));
}
QuestionParser::QuestionParser(QuestionParser&&) noexcept = default;
QuestionParser& QuestionParser::operator=(QuestionParser&&) noexcept = default;
QuestionParser::~QuestionParser() = default;

const ParserOptions& QuestionParser::options() const noexcept {
  return impl_->options;
}

bool QuestionParser::wordnet_available() const noexcept {
  return impl_->wordnet.get() != nullptr;
}

std::string QuestionParser::wordnet_status() const {
  return impl_->wordnet.status();
}

std::string ParserOptions::validate() const {
  if (!(min_location_similarity > 0.0 && min_location_similarity <= 1.0))
    return "min_location_similarity: must be in (0, 1]";
  if (!(min_target_similarity > 0.0 && min_target_similarity <= 1.0)) return "min_target_similarity: must be in (0, 1]";
  if (max_input_bytes == 0) return "max_input_bytes: must be > 0";
  if (max_descriptors == 0) return "max_descriptors: must be > 0";
  if (use_wordnet && wordnet_dir.empty()) return "wordnet_dir: must name a folder when use_wordnet is true";
  if (wordnet_max_depth < 0 || wordnet_max_depth > 20) return "wordnet_max_depth: must be in [0, 20]";
  if (!(wordnet_similarity > 0.0 && wordnet_similarity < 1.0)) return "wordnet_similarity: must be in (0, 1)";
  return {};
}

namespace {

/// The sentences of a question (split at . ! ?): the chunks the templates see (no punctuation,
/// interjections, negations, adverbs), all chunks (for the tree) and the clause starts after a
/// comma ("excuse me, is …").
struct Sentences {
  std::vector<std::vector<const Chunk*>> clauses{1};
  std::vector<std::vector<const Chunk*>> all{1};
  std::vector<std::vector<std::size_t>> restarts{1};
};

Sentences split_sentences(const std::vector<Chunk>& chunks) {
  Sentences out;
  for (const Chunk& c : chunks) {
    out.all.back().push_back(&c);
    if (c.type == ChunkType::Punct && (c.word == "?" || c.word == "." || c.word == "!")) {
      out.clauses.emplace_back();
      out.all.emplace_back();
      out.restarts.emplace_back();
      continue;
    }
    if (c.type == ChunkType::Punct && c.word == "," && !out.clauses.back().empty() && out.restarts.back().size() < 3)
      out.restarts.back().push_back(out.clauses.back().size());
    if (c.type == ChunkType::Punct || c.type == ChunkType::Intj || c.type == ChunkType::Neg ||
        c.type == ChunkType::Other || (c.type == ChunkType::Adverb))
      continue;
    out.clauses.back().push_back(&c);
  }
  return out;
}

/// How specific a failure is: the most specific one of the sentences is reported.
int failure_rank(Verdict verdict) {
  return verdict == Verdict::SeveralLocations || verdict == Verdict::WholeBuilding || verdict == Verdict::Ambiguous ? 3
         : verdict == Verdict::NotInformation                                                                       ? 1
                                                                                                                    : 2;
}

}  // namespace

ParseResult QuestionParser::parse(std::string_view text) const noexcept {
  return parse(text, {});
}

ParseResult QuestionParser::parse(std::string_view text, std::string_view asker_name) const noexcept {
  ParseResult out;
  try {
    const Impl& im = *impl_;
    const detail::ParserTables& tables = im.tables;
    const detail::Asker asker = detail::find_asker(asker_name, tables);
    if (asker.person) out.asker = tables.people[*asker.person].name;
    out.asker_error = asker.problem;
    if (text.size() > im.options.max_input_bytes) {
      reject(out, Verdict::TooLong,
             "the question is " + std::to_string(text.size()) + " bytes long; at most " +
                 std::to_string(im.options.max_input_bytes) + " are accepted");
      return out;
    }
    const NormalizedText norm = normalize_text(text);
    out.normalized = norm.text;
    out.tokens = tokenize(norm.text);
    const detail::Tags tags = detail::tag_tokens(out.tokens, tables);
    const std::vector<Chunk> chunks = detail::chunk_tokens(out.tokens, tags, tables);
    detail::tag_for_output(out.tokens, tags, chunks, tables);
    const bool any_word =
        std::any_of(out.tokens.begin(), out.tokens.end(), [](const Token& t) { return t.kind == TokenKind::Word; });
    if (!any_word) {
      reject(out, Verdict::Empty,
             norm.replaced > 0 ? "no words (only invalid UTF-8 bytes, replaced)" : "no words in the question");
      out.tree = "(ROOT)";
      return out;
    }
    if (tables.locations.empty()) {
      reject(out, Verdict::NoKnowledge, "the knowledge base has no locations");
      return out;
    }
    // Sentences: the first one that is a valid question wins, otherwise the one whose failure
    // is most specific.
    bool past_adverb = false;
    bool anywhere = false;
    for (std::size_t i = 0; i < out.tokens.size(); ++i) {
      if (out.tokens[i].kind == TokenKind::Word && tags.word_class[i] == detail::WordClass::Adverb && tags.past[i])
        past_adverb = true;
      if (out.tokens[i].key == "anywhere" || out.tokens[i].key == "somewhere" || out.tokens[i].key == "everywhere")
        anywhere = true;
    }
    Sentences sentences = split_sentences(chunks);
    std::optional<ParseResult> best_failure;
    int best_rank = -1;
    for (std::size_t s = 0; s < sentences.clauses.size(); ++s) {
      std::vector<const Chunk*>& sentence = sentences.clauses[s];
      // "… or not?": a dangling conjunction at the end carries nothing.
      while (!sentence.empty() && sentence.back()->type == ChunkType::Conj) sentence.pop_back();
      if (sentence.empty()) continue;
      if (const std::string why = detail::not_a_check(sentence, out.tokens); !why.empty()) {
        ParseResult attempt = out;  // advice, an opinion, a hypothetical
        reject(attempt, Verdict::NotInformation, why);
        if (best_rank < 1) {
          best_rank = 1;
          best_failure = std::move(attempt);
        }
        continue;
      }
      auto rel = detail::match_relation(sentence, anywhere);
      std::vector<const Chunk*> tail;
      for (std::size_t k = 0; !rel && k < sentences.restarts[s].size(); ++k) {
        tail.assign(sentence.begin() + static_cast<std::ptrdiff_t>(sentences.restarts[s][k]), sentence.end());
        if (tail.empty()) break;
        rel = detail::match_relation(tail, anywhere);
      }
      const std::vector<const Chunk*>& clause_chunks = rel && !tail.empty() ? tail : sentence;
      ParseResult attempt = out;
      if (!rel) {
        reject(attempt, Verdict::NotInformation, "not an information-checking question: no relation template fits");
        if (best_rank < 0) {
          best_rank = 0;
          best_failure = std::move(attempt);
        }
        continue;
      }
      if (past_adverb) rel->past = true;
      attempt.tense = Tense::Present;
      const detail::ResolveContext context{tables, &im.wordnet, im.options.wordnet_similarity,
                                           im.options.max_descriptors, &asker};
      detail::resolve(*rel, context, attempt);
      // Tree of this sentence: chunks before the clause as a frame, then the clause.
      const Chunk* clause_first = rel->clause_begin < clause_chunks.size() ? clause_chunks[rel->clause_begin] : nullptr;
      attempt.tree = detail::sentence_tree(sentences.all[s], clause_first, rel->clause_label, out.tokens);
      if (attempt.valid) return attempt;
      const int rank = failure_rank(attempt.verdict);
      if (rank > best_rank) {
        best_rank = rank;
        best_failure = std::move(attempt);
      }
    }
    if (best_failure) {
      if (best_failure->tree.empty()) best_failure->tree = detail::fragment_tree(chunks, out.tokens);
      return std::move(*best_failure);
    }
    reject(out, Verdict::NotInformation, "not an information-checking question: only greetings or fillers");
    out.tree = "(ROOT)";
    return out;
  } catch (const std::exception& e) {
    ParseResult err;
    reject(err, Verdict::NotInformation, std::string("could not parse: ") + e.what());
    return err;
  } catch (...) {
    ParseResult err;
    reject(err, Verdict::NotInformation, "could not parse");
    return err;
  }
}

std::string_view to_string(Tense tense) noexcept {
  return tense == Tense::Past ? "past" : "present";
}

std::string_view to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::Valid:
      return "valid";
    case Verdict::Empty:
      return "empty";
    case Verdict::TooLong:
      return "too-long";
    case Verdict::NotInformation:
      return "not-information";
    case Verdict::UnknownLocation:
      return "unknown-location";
    case Verdict::UnknownTarget:
      return "unknown-target";
    case Verdict::UnresolvedPronoun:
      return "unresolved-pronoun";
    case Verdict::NoOffice:
      return "no-office";
    case Verdict::WholeBuilding:
      return "whole-building";
    case Verdict::SeveralLocations:
      return "several-locations";
    case Verdict::NoKnowledge:
      return "no-knowledge";
    case Verdict::Ambiguous:
      return "ambiguous";
    case Verdict::UnknownAsker:
      return "unknown-asker";
  }
  return "unknown";
}

std::string_view to_string(MatchedVia via) noexcept {
  switch (via) {
    case MatchedVia::Name:
      return "name";
    case MatchedVia::Alias:
      return "alias";
    case MatchedVia::Fuzzy:
      return "fuzzy";
    case MatchedVia::WordNet:
      return "wordnet";
    case MatchedVia::Reference:
      return "reference";
    case MatchedVia::Implied:
      return "implied";
  }
  return "unknown";
}

}  // namespace qaview::language