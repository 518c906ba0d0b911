// Parsing throughput of QuestionParser on the development corpus (one thread, after
// construction), with and without the WordNet step, compared in the same run with CMU
// link-grammar on the same questions; construction and the WordNet load are timed apart, and
// the quality with and without WordNet is measured on all three corpora.
// Prints figures and writes JSON (--json OUT.json, default bench_parse.json); --corpus FILE
// times another question file on the example building's D (e.g. an older corpus, to compare).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "qaview/core/atomic_file.hpp"
#include "qaview/language/corpus.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/world/knowledge_base.hpp"

#ifdef QAVIEW_HAVE_LINK_GRAMMAR
#include <link-grammar/link-includes.h>
#endif

using Clock = std::chrono::steady_clock;
using namespace qaview;

namespace {

/// CPU time of this thread, ms: the figure "on one core" even when the machine is shared.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

#ifdef QAVIEW_HAVE_LINK_GRAMMAR
void quiet(lg_errinfo*, void*) {}

struct LinkGrammarFigures {
  double construct_ms = 0, ms_per_question = 0;
  std::size_t complete = 0, with_linkage = 0, guessed = 0, questions = 0;
};

LinkGrammarFigures run_link_grammar(const std::vector<std::string>& qs, int repeats) {
  LinkGrammarFigures f;
  lg_error_set_handler(quiet, nullptr);
  auto t0 = Clock::now();
  Dictionary dict = dictionary_create_lang("en");
  Parse_Options po = parse_options_create();
  parse_options_set_verbosity(po, 0);
  parse_options_set_max_parse_time(po, 1);
  f.construct_ms = ms_since(t0);
  if (!dict) return f;
  const double c0 = thread_cpu_ms();
  for (int r = 0; r < repeats; ++r)
    for (const auto& q : qs) {
      // link-grammar 5.12 traps (SIGILL) on a sentence without words: count it as no linkage.
      if (std::none_of(q.begin(), q.end(), [](unsigned char ch) { return std::isalnum(ch) != 0; })) {
        if (r == 0) ++f.questions;
        continue;
      }
      Sentence s = sentence_create(q.c_str(), dict);
      sentence_split(s, po);
      const int n = sentence_parse(s, po);
      if (r == 0) {
        ++f.questions;
        if (n > 0) {
          ++f.with_linkage;
          if (sentence_null_count(s) == 0) ++f.complete;
          Linkage l = linkage_create(0, s, po);
          if (l) {
            for (std::size_t w = 0; w < linkage_get_num_words(l); ++w) {
              const char* word = linkage_get_word(l, w);
              if (word && (std::strstr(word, "[~]") || std::strstr(word, "{~}") || std::strstr(word, "[?]") ||
                           std::strstr(word, "{?}"))) {
                ++f.guessed;
                break;
              }
            }
            linkage_delete(l);
          }
        }
      }
      sentence_delete(s);
    }
  f.ms_per_question = (thread_cpu_ms() - c0) / static_cast<double>(qs.size() * static_cast<std::size_t>(repeats));
  parse_options_delete(po);
  dictionary_delete(dict);
  return f;
}
#endif

/// Timing of one parser over the questions (after a warm-up pass).
struct Timing {
  double ms_per_question = 0, best_pass = 0, wall_ms_per_question = 0, p50 = 0, p95 = 0, max = 0;
};

Timing time_parser(const language::QuestionParser& parser, const std::vector<language::CorpusEntry>& qs, int repeats) {
  // Warm-up, then timed passes over the corpus: per pass the mean time per question; the
  // median pass is the headline (robust to other jobs on a shared machine), the best is shown too.
  for (const auto& q : qs) (void)parser.parse(q.question, q.asker);
  std::vector<double> per_q(qs.size(), 1e300);
  std::vector<double> passes, wall_passes;
  for (int r = 0; r < repeats; ++r) {
    const auto p0 = Clock::now();
    const double c0 = thread_cpu_ms();
    for (std::size_t i = 0; i < qs.size(); ++i) {
      const auto q0 = Clock::now();
      (void)parser.parse(qs[i].question, qs[i].asker);
      per_q[i] = std::min(per_q[i], ms_since(q0));
    }
    passes.push_back((thread_cpu_ms() - c0) / static_cast<double>(qs.size()));
    wall_passes.push_back(ms_since(p0) / static_cast<double>(qs.size()));
  }
  return {percentile(passes, 0.5), percentile(passes, 0.0), percentile(wall_passes, 0.5),
          percentile(per_q, 0.5),  percentile(per_q, 0.95), percentile(per_q, 1.0)};
}

world::KnowledgeBase read_kb(const std::string& dir) {
  return world::KnowledgeBase::from_contents(
      world::read_knowledge_base_csv(dir + "/people.csv", dir + "/locations.csv", dir + "/targets.csv"));
}

nlohmann::ordered_json quality(const language::CorpusEvaluation& ev) {
  return {{"accuracy", ev.accuracy()},
          {"precision", ev.precision()},
          {"recall", ev.recall()},
          {"descriptor_accuracy", ev.descriptor_accuracy()},
          {"tense_accuracy", ev.tense_accuracy()}};
}

void print_quality(const char* what, const language::CorpusEvaluation& ev) {
  std::printf("    %-34s accuracy %5.1f %%, precision %5.1f %%, recall %5.1f %%, descriptor accuracy %5.1f %%\n", what,
              100 * ev.accuracy(), 100 * ev.precision(), 100 * ev.recall(), 100 * ev.descriptor_accuracy());
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20;
  std::string out = "bench_parse.json";
  std::string corpus_file = QAVIEW_CORPUS;  // timed questions (on the example building's D)
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--repeats")
      repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (std::string(argv[i]) == "--json")
      out = argv[i + 1];
    else if (std::string(argv[i]) == "--corpus")
      corpus_file = argv[i + 1];
  }
  const std::string data = QAVIEW_EXAMPLE_DATA_DIR;
  const auto corpus = language::read_question_corpus(corpus_file);
  std::vector<std::string> qs;
  for (const auto& e : corpus) qs.push_back(e.question);

  // Construction (D read from CSV, the parser's tables), then the WordNet data read and the
  // targets' senses computed: separately, as the parser does it lazily on the first question
  // that needs it.
  auto t0 = Clock::now();
  const auto kb = read_kb(data);
  const language::QuestionParser parser(kb);
  const double construct_ms = ms_since(t0);
  t0 = Clock::now();
  const bool wordnet = parser.wordnet_available();
  const double wordnet_ms = ms_since(t0);
  language::ParserOptions without_wordnet;
  without_wordnet.use_wordnet = false;
  const language::QuestionParser plain(kb, without_wordnet);

  const Timing with = time_parser(parser, corpus, repeats);
  const Timing off = time_parser(plain, corpus, repeats);

  std::printf("qaview-parse benchmark: %zu questions (development corpus), %d repeats, one thread\n", qs.size(),
              repeats);
  std::printf("  construction (KB from CSV + parser): %.2f ms; WordNet data and targets' senses: %.2f ms (%s)\n",
              construct_ms, wordnet_ms, wordnet ? "loaded" : parser.wordnet_status().c_str());
  std::printf(
      "  QuestionParser: %.4f ms/question, %.0f questions/s (thread CPU time, median pass; best pass %.4f ms;"
      " wall clock %.4f ms)\n",
      with.ms_per_question, 1000.0 / with.ms_per_question, with.best_pass, with.wall_ms_per_question);
  std::printf("    per question (best of the passes): p50 %.4f ms, p95 %.4f ms, max %.4f ms\n", with.p50, with.p95,
              with.max);
  std::printf("  without the WordNet step: %.4f ms/question (best pass %.4f ms); ratio with / without %.2f\n",
              off.ms_per_question, off.best_pass, with.ms_per_question / off.ms_per_question);

  // Quality with and without WordNet, on the development corpus and the two held-out ones.
  std::printf("  quality (with WordNet / without):\n");
  nlohmann::ordered_json corpora = nlohmann::ordered_json::object();
  language::CorpusEvaluation dev_with;
  const std::pair<const char*, std::pair<std::string, std::string>> sets[] = {
      {"development", {data, corpus_file}},
      {"heldout", {QAVIEW_HELDOUT_DIR, std::string(QAVIEW_HELDOUT_DIR) + "/questions.json"}},
      {"heldout-clinic", {QAVIEW_CLINIC_DIR, std::string(QAVIEW_CLINIC_DIR) + "/questions.json"}}};
  for (const auto& [name, files] : sets) {
    const auto set_kb = read_kb(files.first);
    const auto set_corpus = language::read_question_corpus(files.second);
    const language::QuestionParser a(set_kb), b(set_kb, without_wordnet);
    const auto ev_with = language::evaluate_corpus(a, set_corpus);
    const auto ev_off = language::evaluate_corpus(b, set_corpus);
    std::printf("   %s (%zu questions)\n", name, set_corpus.size());
    print_quality("with WordNet:", ev_with);
    print_quality("without WordNet:", ev_off);
    corpora[name] = {
        {"questions", set_corpus.size()}, {"with_wordnet", quality(ev_with)}, {"without_wordnet", quality(ev_off)}};
    if (std::string(name) == "development") dev_with = ev_with;
  }
  nlohmann::ordered_json j;
  j["benchmark"] = "bench_parse";
  j["questions"] = qs.size();
  j["repeats"] = repeats;
  j["construct_ms"] = construct_ms;
  j["wordnet_load_ms"] = wordnet_ms;
  j["wordnet"] = wordnet;
  j["qaview"] = {{"ms_per_question", with.ms_per_question},
                 {"questions_per_second", 1000.0 / with.ms_per_question},
                 {"best_pass_ms_per_question", with.best_pass},
                 {"wall_ms_per_question", with.wall_ms_per_question},
                 {"p50_ms", with.p50},
                 {"p95_ms", with.p95},
                 {"max_ms", with.max},
                 {"accuracy", dev_with.accuracy()},
                 {"precision", dev_with.precision()},
                 {"recall", dev_with.recall()},
                 {"descriptor_accuracy", dev_with.descriptor_accuracy()}};
  j["qaview_without_wordnet"] = {
      {"ms_per_question", off.ms_per_question}, {"best_pass_ms_per_question", off.best_pass}, {"p95_ms", off.p95}};
  j["corpora"] = corpora;
  const double ms_per_q = with.ms_per_question;
#ifdef QAVIEW_HAVE_LINK_GRAMMAR
  const int lg_repeats = std::max(1, repeats / 10);
  const auto lg = run_link_grammar(qs, lg_repeats);
  if (lg.questions > 0) {
    const double n = static_cast<double>(lg.questions);
    std::printf("  baseline link-grammar (en): construction %.1f ms, %.4f ms/question (thread CPU), %.0f questions/s\n",
                lg.construct_ms, lg.ms_per_question, 1000.0 / lg.ms_per_question);
    std::printf("    linkage found %.1f %%, complete (no null words) %.1f %%, with a guessed/unknown word %.1f %%\n",
                100 * static_cast<double>(lg.with_linkage) / n, 100 * static_cast<double>(lg.complete) / n,
                100 * static_cast<double>(lg.guessed) / n);
    std::printf("  ratio: QuestionParser is %.1fx faster than link-grammar per question\n",
                lg.ms_per_question / ms_per_q);
    j["link_grammar"] = {{"construct_ms", lg.construct_ms},
                         {"ms_per_question", lg.ms_per_question},
                         {"questions_per_second", 1000.0 / lg.ms_per_question},
                         {"linkage_rate", static_cast<double>(lg.with_linkage) / n},
                         {"complete_rate", static_cast<double>(lg.complete) / n},
                         {"guessed_word_rate", static_cast<double>(lg.guessed) / n}};
    j["speedup_vs_link_grammar"] = lg.ms_per_question / ms_per_q;
  } else {
    std::printf("  baseline link-grammar: English dictionary not found\n");
  }
#else
  std::printf("  baseline link-grammar: not built (liblink-grammar-dev missing)\n");
#endif
  write_text_atomically(out, j.dump(2) + "\n");
  std::printf("  wrote %s\n", out.c_str());
  return 0;
}
