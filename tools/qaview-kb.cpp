// qaview-kb: build a knowledge base (D) from CSV files, or list one.
//
//   qaview-kb import --people people.csv --locations locations.csv --targets targets.csv --out kb.sqlite
//   qaview-kb list --kb kb.sqlite
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "qaview/core/output_set.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview::world;

namespace {

constexpr const char* kUsage =
    "usage: qaview-kb import --people people.csv --locations locations.csv --targets targets.csv --out kb.sqlite\n"
    "       qaview-kb list --kb kb.sqlite\n"
    "(qaview-kb <command> --help for the options of a command)";

int import_command(int argc, char** argv) {
  po::options_description options("qaview-kb import: build a knowledge base from CSV files");
  std::string people, locations, targets, out;
  options.add_options()("help,h", "show this help")("people", po::value(&people)->required(),
                                                    "people.csv: name,aliases,office (aliases separated by ';')")(
      "locations", po::value(&locations)->required(), "locations.csv: symbol,category,names (names separated by ';')")(
      "targets", po::value(&targets)->required(),
      "targets.csv: symbol,kind,names (kind person|object|state, names separated by ';')")(
      "out", po::value(&out)->required(), "the knowledge base to write (SQLite), replaced atomically");
  po::variables_map vm;
  if (!qaview::tools::parse_command_line(argc, argv, options, vm)) return qaview::tools::kOk;
  qaview::OutputSet outputs;
  std::optional<KnowledgeBaseContents> contents;
  outputs.add_inputs({people, locations, targets});
  outputs.add(out, [&](const std::filesystem::path& p) { write_knowledge_base(*contents, p); });
  outputs.check();  // before reading: the knowledge base is none of the CSV files
  contents.emplace(read_knowledge_base_csv(people, locations, targets));
  outputs.commit();
  std::cout << "wrote " << out << ": " << contents->locations.size() << " locations, " << contents->targets.size()
            << " targets, " << contents->people.size() << " people\n";
  return qaview::tools::kOk;
}

int list_command(int argc, char** argv) {
  po::options_description options("qaview-kb list: print a knowledge base");
  std::string path;
  options.add_options()("help,h", "show this help")("kb", po::value(&path)->required(), "the knowledge base (SQLite)");
  po::positional_options_description positional;
  positional.add("kb", 1);
  po::variables_map vm;
  if (!qaview::tools::parse_command_line(argc, argv, options, vm, &positional)) return qaview::tools::kOk;
  const KnowledgeBase kb = KnowledgeBase::open(path);
  std::cout << "locations (" << kb.locations().size() << "):\n";
  for (const auto& l : kb.locations())
    std::cout << "  " << l.symbol << "  [" << l.category << "]  " << qaview::join(l.names, "; ") << "\n";
  std::cout << "targets (" << kb.targets().size() << "):\n";
  for (const auto& t : kb.targets())
    std::cout << "  " << t.symbol << "  [" << to_string(t.kind) << "]  " << qaview::join(t.names, "; ") << "\n";
  std::cout << "people (" << kb.people().size() << "):\n";
  for (const auto& p : kb.people()) {
    std::cout << "  " << p.name << "  aliases: " << (p.aliases.empty() ? "-" : qaview::join(p.aliases, "; "))
              << "  office: " << p.office.value_or("-") << "\n";
  }
  return qaview::tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return qaview::tools::run("qaview-kb", [&]() -> int {
    const std::string command = argc > 1 ? argv[1] : "";
    if (command == "-h" || command == "--help") {
      std::cout << kUsage << "\n";
      return qaview::tools::kOk;
    }
    // The command's own options follow it; argv[1] stands in for the program name.
    if (command == "import") return import_command(argc - 1, argv + 1);
    if (command == "list") return list_command(argc - 1, argv + 1);
    throw po::error(command.empty() ? std::string("a command is required: import or list")
                                    : "unknown command '" + command + "' (expected import or list)");
  });
}
