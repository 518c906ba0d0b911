// Real-data tests of M2D on the university floor maps in ../shared/data/uw-cse/: the loaded cell
// states must agree with an independent count of the PGM pixel values, done here from the raw
// bytes with the thresholds read from the YAML (ROS map_server rule: occ = (255 - v) / 255,
// occupied when occ > occupied_thresh, free when occ < free_thresh, else unknown).

#include <catch2/catch.hpp>

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "qaview/world/occupancy_map.hpp"
#include "test_support.hpp"

using namespace qaview::world;

namespace {

/// "key: value" lines of a flat YAML file (enough for these map files).
std::map<std::string, std::string> flat_yaml(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::map<std::string, std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    out[line.substr(0, colon)] = value;
  }
  return out;
}

struct RawPgm {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // top row first
};

/// Skips whitespace and '#' comment lines of a PGM header.
void skip_comments(std::istream& in) {
  in >> std::ws;
  while (in.peek() == '#') {
    std::string comment;
    std::getline(in, comment);
    in >> std::ws;
  }
}

/// A P5, maxval 255 PGM read byte by byte.
RawPgm read_pgm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maxval = 0;
  RawPgm pgm;
  in >> magic;
  skip_comments(in);
  in >> pgm.width;
  skip_comments(in);
  in >> pgm.height;
  skip_comments(in);
  in >> maxval;
  REQUIRE(magic == "P5");
  REQUIRE(maxval == 255);
  in.get();  // the single whitespace byte before the raster
  pgm.pixels.resize(static_cast<std::size_t>(pgm.width) * static_cast<std::size_t>(pgm.height));
  in.read(reinterpret_cast<char*>(pgm.pixels.data()), static_cast<std::streamsize>(pgm.pixels.size()));
  REQUIRE(in.gcount() == static_cast<std::streamsize>(pgm.pixels.size()));
  return pgm;
}

struct Counts {
  std::size_t free = 0, occupied = 0, unknown = 0;
};

void check_map(const std::string& yaml_name, int expected_width, int expected_height) {
  const auto yaml_path = qaview::test::uw_cse() / yaml_name;
  const auto keys = flat_yaml(yaml_path);
  REQUIRE(keys.at("negate") == "0");
  const double occupied_thresh = std::stod(keys.at("occupied_thresh"));
  const double free_thresh = std::stod(keys.at("free_thresh"));
  const auto pgm = read_pgm(qaview::test::uw_cse() / keys.at("image"));

  // Independent count, pixel by pixel, and the expected state of every cell (image row y is
  // map row height - 1 - y).
  Counts expected;
  std::vector<CellState> expected_state(pgm.pixels.size());
  for (int y = 0; y < pgm.height; ++y)
    for (int x = 0; x < pgm.width; ++x) {
      const int v =
          pgm.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(pgm.width) + static_cast<std::size_t>(x)];
      const double occ = (255.0 - v) / 255.0;
      CellState s = CellState::Unknown;
      if (occ > occupied_thresh)
        s = CellState::Occupied;
      else if (occ < free_thresh)
        s = CellState::Free;
      (s == CellState::Occupied ? expected.occupied : s == CellState::Free ? expected.free : expected.unknown)++;
      expected_state[static_cast<std::size_t>(pgm.height - 1 - y) * static_cast<std::size_t>(pgm.width) +
                     static_cast<std::size_t>(x)] = s;
    }

  const auto map = load_occupancy_map(yaml_path);
  CHECK(map.width() == expected_width);
  CHECK(map.height() == expected_height);
  REQUIRE(map.width() == pgm.width);
  REQUIRE(map.height() == pgm.height);
  CHECK(map.resolution() == Approx(std::stod(keys.at("resolution"))).epsilon(0));
  CHECK(map.metadata().occupied_thresh == occupied_thresh);
  CHECK(map.metadata().free_thresh == free_thresh);

  Counts got;
  std::size_t mismatched = 0;
  for (int cy = 0; cy < map.height(); ++cy)
    for (int cx = 0; cx < map.width(); ++cx) {
      const auto s = map.state(cx, cy);
      (s == CellState::Occupied ? got.occupied : s == CellState::Free ? got.free : got.unknown)++;
      if (s != expected_state[map.geometry().index(cx, cy)]) ++mismatched;
      const auto v = map.value(cx, cy);
      if (v != kFreeValue && v != kOccupiedValue && v != kUnknownValue) ++mismatched;  // trinary values only
    }
  INFO(yaml_name << ": free " << got.free << ", occupied " << got.occupied << ", unknown " << got.unknown);
  CHECK(got.free == expected.free);
  CHECK(got.occupied == expected.occupied);
  CHECK(got.unknown == expected.unknown);
  CHECK(mismatched == 0);
  // A real floor map has all three kinds in bulk.
  CHECK(expected.free > 10000);
  CHECK(expected.occupied > 1000);
  CHECK(expected.unknown > 10000);

  // Saving and reloading gives the same map.
  qaview::test::TempDir dir;
  save_occupancy_map(map, dir / "copy.yaml");
  const auto back = load_occupancy_map(dir / "copy.yaml");
  const bool same_values = back.values() == map.values();  // a bool: Catch would print 1 M values
  CHECK(same_values);
  CHECK(back.geometry().origin == map.geometry().origin);
}

}  // namespace

TEST_CASE("real-floor4: cell states match an independent count of the PGM pixels", "[real][occupancy_map]") {
  check_map("real-floor4.yaml", 898, 1101);
}

TEST_CASE("real-floor4_corridor: cell states match an independent count of the PGM pixels", "[real][occupancy_map]") {
  check_map("real-floor4_corridor.yaml", 1280, 1100);
}
