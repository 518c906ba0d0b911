// JSON output of a ParseResult (nlohmann_json stays private to the library).
#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/language/question_parser.hpp"

namespace qaview::language {

std::string to_json(const ParseResult& r) {
  nlohmann::ordered_json j;
  j["valid"] = r.valid;
  j["verdict"] = std::string(to_string(r.verdict));
  j["reason"] = r.reason;
  j["tense"] = std::string(to_string(r.tense));
  j["retrospective"] = r.retrospective();
  j["relation"] = r.relation;
  nlohmann::ordered_json ds = nlohmann::ordered_json::array();
  for (const auto& d : r.descriptors)
    ds.push_back(
        {{"location", d.location},
         {"target", d.target},
         {"score", d.score},
         {"matched_via",
          {{"location", std::string(to_string(d.location_via))}, {"target", std::string(to_string(d.target_via))}}}});
  j["descriptors"] = ds;
  j["modifiers"] = r.modifiers;
  nlohmann::ordered_json qs = nlohmann::ordered_json::array();
  for (const auto& q : r.qualifiers) qs.push_back({{"text", q.text}, {"verified", q.verified}});
  j["qualifiers"] = qs;
  j["part"] = r.part;
  j["asker"] = r.asker;
  j["asker_error"] = r.asker_error;
  nlohmann::ordered_json ts = nlohmann::ordered_json::array();
  for (const auto& t : r.tokens) ts.push_back({{"text", t.text}, {"tag", t.tag}});
  j["tokens"] = ts;
  j["tree"] = r.tree;
  // Invalid UTF-8 cannot reach here (normalisation replaced it), but never throw on output.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

namespace {

/// The enumerator of E in [0, last] whose to_string() is `name`.
template <typename E>
E enum_named(const std::string& name, E last, const char* key) {
  for (int k = 0; k <= static_cast<int>(last); ++k)
    if (to_string(static_cast<E>(k)) == name) return static_cast<E>(k);
  throw FormatError("parse", std::string("key '") + key + "'", "unknown value '" + name + "'");
}

}  // namespace

ParseResult parse_result_from_json(std::string_view text) {
  using nlohmann::json;
  ParseResult r;
  try {
    const json j = qaview::detail::parse_json(text, "parse");
    r.valid = j.at("valid").get<bool>();
    r.verdict = enum_named(j.at("verdict").get<std::string>(), Verdict::UnknownAsker, "verdict");
    r.reason = j.at("reason").get<std::string>();
    r.tense = enum_named(j.at("tense").get<std::string>(), Tense::Past, "tense");
    r.relation = j.at("relation").get<std::string>();
    for (const json& d : j.at("descriptors")) {
      ScoredDescriptor sd;
      sd.location = d.at("location").get<std::string>();
      sd.target = d.at("target").get<std::string>();
      sd.score = d.at("score").get<double>();
      const json& via = d.at("matched_via");
      sd.location_via = enum_named(via.at("location").get<std::string>(), MatchedVia::Implied, "matched_via");
      sd.target_via = enum_named(via.at("target").get<std::string>(), MatchedVia::Implied, "matched_via");
      r.descriptors.push_back(std::move(sd));
    }
    r.modifiers = j.at("modifiers").get<std::vector<std::string>>();
    for (const json& q : j.at("qualifiers"))
      r.qualifiers.push_back({q.at("text").get<std::string>(), q.at("verified").get<bool>()});
    r.part = j.at("part").get<std::string>();
    r.asker = j.at("asker").get<std::string>();
    r.asker_error = j.at("asker_error").get<std::string>();
    for (const json& t : j.at("tokens")) {
      Token token;  // to_json() keeps a token's text and tag only
      token.text = t.at("text").get<std::string>();
      token.tag = t.at("tag").get<std::string>();
      r.tokens.push_back(std::move(token));
    }
    r.tree = j.at("tree").get<std::string>();
  } catch (const json::exception& e) {
    throw FormatError("parse", "document", std::string("not a parse written by language::to_json: ") + e.what());
  }
  return r;
}

}  // namespace qaview::language
