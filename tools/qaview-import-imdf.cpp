// qaview-import-imdf: one level of an IMDF archive (OGC 20-094) as qaview's semantic map in the
// map frame, and the location rows of the knowledge base.
//
//   qaview-import-imdf --imdf DIR --level ID --anchor ANCHOR.yaml --out floor.geojson [--kb-out DIR]
//
// Writes floor.geojson (and DIR/locations.csv) all or none. Exit codes: 0 = written, 1 = error
// (nothing written), 2 = bad usage. Formats: docs/formats/imdf-import.md.
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"
#include "qaview/world/imdf.hpp"
#include "tool_support.hpp"

namespace po = boost::program_options;
using namespace qaview;

namespace {

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw IoError(path.string(), "cannot write");
}

int import_main(int argc, char** argv) {
  po::options_description options("qaview-import-imdf: convert one level of an IMDF archive into a semantic map");
  std::string imdf, level, anchor, out, kb_out;
  // clang-format off
  options.add_options()
      ("help,h", "show this help")
      ("imdf", po::value(&imdf)->required(), "the IMDF archive, unpacked (level.geojson, unit.geojson, ...)")
      ("level", po::value(&level)->required(), "the id of the level to convert (a feature id of level.geojson)")
      ("anchor", po::value(&anchor)->required(), "anchor YAML: map <-> WGS84 pairs, or a georeference origin")
      ("out", po::value(&out)->required(), "the semantic map to write (GeoJSON, map frame)")
      ("kb-out", po::value(&kb_out), "folder to write locations.csv into (knowledge-base location rows; made when absent)");
  // clang-format on
  po::variables_map vm;
  if (!tools::parse_command_line(argc, argv, options, vm)) return tools::kOk;

  // The outputs are checked against the inputs and the output policy before any work.
  namespace fs = std::filesystem;
  std::optional<world::ImdfImport> r;
  OutputSet outputs;
  outputs.add_input(anchor);
  if (fs::is_directory(imdf))
    for (const auto& entry : fs::directory_iterator(imdf)) outputs.add_input(entry.path());
  std::string geojson;  // formatted before the commit (cancellable), written by it
  outputs.add(out, [&](const fs::path& tmp) { write_file(tmp, geojson); }, {".geojson", ".json"});
  // --kb-out is a folder, made when absent (as qaview-ask's --images) once the import succeeded.
  const fs::path kb_file = kb_out.empty() ? fs::path() : fs::path(kb_out) / "locations.csv";
  const auto add_kb = [&] {
    outputs.add(kb_file, [&](const fs::path& tmp) { write_file(tmp, world::format_locations_csv(r->locations)); });
  };
  std::vector<fs::path> made;  // the folders of --kb-out this run made, deepest last
  if (!kb_out.empty()) {
    std::error_code ec;
    const fs::file_status st = fs::status(kb_out, ec);
    if (fs::exists(st) && !fs::is_directory(st)) throw IoError(kb_out, "exists and is not a folder");
    if (fs::exists(st)) {
      add_kb();
    } else {
      for (fs::path p = fs::absolute(kb_out).lexically_normal(); !p.empty() && !fs::exists(p, ec);
           p = p.parent_path()) {
        made.insert(made.begin(), p);
        if (p == p.parent_path()) break;
      }
      const fs::path existing = made.empty() ? fs::path(kb_out) : made.front().parent_path();
      if (!fs::is_directory(existing, ec)) throw IoError(kb_out, "'" + existing.string() + "' is not a folder");
    }
  }
  outputs.check();
  const Progress progress = tools::tool_progress(false);
  r.emplace(world::import_imdf(imdf, level, world::load_imdf_anchor(anchor), progress));
  geojson = world::format_semantic_map(r->map, progress);
  progress.throw_if_cancelled();
  try {
    if (!made.empty()) {
      for (const fs::path& p : made)
        if (std::error_code ec; !fs::create_directory(p, ec) && ec)
          throw IoError(p.string(), "cannot create the folder: " + ec.message());
      add_kb();
    }
    outputs.commit();
  } catch (...) {
    for (auto p = made.rbegin(); p != made.rend(); ++p) {
      std::error_code ec;
      fs::remove(*p, ec);  // only when empty: nothing else is touched
    }
    throw;
  }
  std::cout << "wrote " << out << ": " << r->stats.units << " locations (" << r->stats.unnamed_units << " unnamed), "
            << r->stats.openings << " doors, " << r->stats.fixtures << " fixtures; " << r->stats.other_levels
            << " features of other levels skipped";
  if (r->stats.dropped_names) std::cout << ", " << r->stats.dropped_names << " repeated names dropped";
  std::cout << "\nanchor: scale " << r->fit.scale << ", rotation " << r->fit.rotation_rad << " rad, residual "
            << r->fit.max_residual_m << " m max, " << r->fit.rms_residual_m << " m rms\n";
  if (!kb_out.empty()) std::cout << "wrote " << kb_file.string() << "\n";
  return tools::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run("qaview-import-imdf", [&] { return import_main(argc, argv); });
}
