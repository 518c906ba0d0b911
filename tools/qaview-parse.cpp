// qaview-parse: a question → ranked descriptors z = (l, t), or the evaluation of a labelled corpus.
//   qaview-parse (--world W.yaml | --kb KB.sqlite | --csv DIR) [--json] [--asker NAME] "QUESTION"
//   qaview-parse (--world W.yaml | --kb KB.sqlite | --csv DIR) --eval CORPUS.json [--misses]
// Exit codes: 0 valid question (or evaluation done), 3 not a valid single-viewpoint question,
// 1 error, 2 bad usage.
#include <iomanip>
#include <iostream>
#include <optional>

#include "qaview/core/error.hpp"
#include "qaview/language/corpus.hpp"
#include "qaview/language/question_parser.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/world.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

int main(int argc, char** argv) {
  return tools::run("qaview-parse", [&]() -> int {
    po::options_description opts("qaview-parse: parse a question into descriptors z = (location, target)");
    opts.add_options()("help,h", "show this help")("world", po::value<std::string>(),
                                                   "world manifest (its knowledge base is used)")(
        "kb", po::value<std::string>(), "knowledge base (SQLite, see qaview-kb)")(
        "csv", po::value<std::string>(), "folder with people.csv, locations.csv, targets.csv")(
        "json", po::bool_switch(), "print the result as JSON")("asker", po::value<std::string>()->default_value(""),
                                                               "who asks (a person of the knowledge base): 'my …'")(
        "eval", po::value<std::string>(), "evaluate a labelled corpus (JSON) and print the metrics")(
        "misses", po::bool_switch(), "with --eval: also list the questions got wrong")(
        "question", po::value<std::string>(), "the question (positional)");
    po::positional_options_description pos;
    pos.add("question", 1);
    po::variables_map vm;
    if (!tools::parse_command_line(argc, argv, opts, vm, &pos)) return tools::kOk;
    const int sources = static_cast<int>(vm.count("world") + vm.count("kb") + vm.count("csv"));
    if (sources != 1) throw po::error("give exactly one of --world, --kb, --csv");
    if (vm.count("eval") == vm.count("question")) throw po::error("give either a QUESTION or --eval CORPUS.json");

    std::optional<world::KnowledgeBase> kb;
    if (vm.count("world")) {
      kb.emplace(world::KnowledgeBase::open(world::load_world_manifest(vm["world"].as<std::string>()).knowledge));
    } else if (vm.count("kb")) {
      kb.emplace(world::KnowledgeBase::open(vm["kb"].as<std::string>()));
    } else {
      const std::filesystem::path dir = vm["csv"].as<std::string>();
      kb.emplace(world::KnowledgeBase::from_contents(
          world::read_knowledge_base_csv(dir / "people.csv", dir / "locations.csv", dir / "targets.csv")));
    }
    const language::QuestionParser parser(*kb);

    if (vm.count("eval")) {
      const auto corpus = language::read_question_corpus(vm["eval"].as<std::string>());
      const auto ev = language::evaluate_corpus(parser, corpus);
      std::cout << language::format_evaluation(ev);
      if (vm["misses"].as<bool>())
        for (const auto& m : ev.misses)
          std::cout << "  [" << m.index << "] " << m.question << "  →  " << m.what << "\n";
      return tools::kOk;
    }
    const auto r = parser.parse(vm["question"].as<std::string>(), vm["asker"].as<std::string>());
    if (vm["json"].as<bool>()) {
      std::cout << language::to_json(r) << "\n";
    } else {
      std::cout << (r.valid ? "valid" : "not valid: " + std::string(language::to_string(r.verdict)) + ": " + r.reason)
                << "\n"
                << "tense: " << language::to_string(r.tense) << (r.retrospective() ? " (retrospective)" : "") << "\n"
                << "relation: " << (r.relation.empty() ? "-" : r.relation) << "\n"
                << "tree: " << r.tree << "\n";
      for (const auto& d : r.descriptors)
        std::cout << "  " << std::fixed << std::setprecision(3) << d.score << "  (" << d.location << ", " << d.target
                  << ")\n";
    }
    return r.valid ? tools::kOk : tools::kNotAQuestion;
  });
}
