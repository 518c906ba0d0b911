// The map identity of a memory and its time stamps (ISO 8601 / UNIX seconds).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <regex>

#include "memory/detail/sha256.hpp"
#include "qaview/memory/image_memory.hpp"

namespace qaview::memory {

MapIdentity map_identity(const base::Scene& scene) {
  detail::Sha256 sha;
  const auto& g = scene.map.geometry();
  const auto add_double = [&](double v) { sha.update(&v, sizeof v); };
  const auto add_int = [&](std::int64_t v) { sha.update(&v, sizeof v); };
  add_int(g.width);
  add_int(g.height);
  add_double(g.resolution);
  add_double(g.origin.x());
  add_double(g.origin.y());
  add_double(g.yaw);
  const auto& cells = scene.map.values();
  sha.update(cells.data(), cells.size());
  for (const auto& v : scene.topomap.viewpoints()) {
    add_int(v.id);
    add_int(v.place_id);
    add_double(v.x);
    add_double(v.y);
    add_double(v.theta);
  }
  return MapIdentity{sha.hex(), scene.topomap.id};
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string iso8601(double t) {
  const double whole = std::floor(t);
  int ms = static_cast<int>(std::lround((t - whole) * 1000));
  std::time_t s = static_cast<std::time_t>(whole);
  if (ms == 1000) {
    ms = 0;
    ++s;
  }
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buffer;
}

double parse_time(const std::string& text, const std::string& parameter) {
  static const std::regex kNumber(R"(^\s*[0-9]+(\.[0-9]+)?\s*$)");
  static const std::regex kIso(
      R"(^(\d{4})-(\d{2})-(\d{2})[T ](\d{2}):(\d{2})(?::(\d{2})(\.\d+)?)?(Z|[+-]\d{2}:?\d{2})?$)");
  if (std::regex_match(text, kNumber)) return std::stod(text);
  std::smatch m;
  if (!std::regex_match(text, m, kIso))
    throw InvalidArgument(parameter, "'" + text + "' is neither ISO 8601 (2026-12-16T19:30:00Z) nor UNIX seconds");
  std::tm tm{};
  tm.tm_year = std::stoi(m[1]) - 1900;
  tm.tm_mon = std::stoi(m[2]) - 1;
  tm.tm_mday = std::stoi(m[3]);
  tm.tm_hour = std::stoi(m[4]);
  tm.tm_min = std::stoi(m[5]);
  tm.tm_sec = m[6].matched ? std::stoi(m[6]) : 0;
  if (tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_mday > 31 || tm.tm_hour > 23 || tm.tm_min > 59 || tm.tm_sec > 60)
    throw InvalidArgument(parameter, "'" + text + "' is not a valid date and time");
  double t = static_cast<double>(timegm(&tm));
  if (m[7].matched) t += std::stod(m[7].str().insert(0, 1, '0'));  // ".250" -> "0.250"
  if (m[8].matched && m[8].str() != "Z") {
    const std::string z = m[8].str();
    const int sign = z[0] == '-' ? -1 : 1;
    const std::string digits = std::regex_replace(z.substr(1), std::regex(":"), "");
    const int hours = std::stoi(digits.substr(0, 2)), minutes = std::stoi(digits.substr(2, 2));
    t -= sign * (hours * 3600.0 + minutes * 60.0);
  }
  return t;
}

}  // namespace qaview::memory
