// Normalisation (NFC, case folding, invalid UTF-8, controls), tokenisation and string similarity.
#include <catch2/catch.hpp>

#include "qaview/language/similarity.hpp"
#include "qaview/language/text.hpp"

using namespace qaview::language;

TEST_CASE("normalize_text: NFC and case folding") {
  // "é" as e + U+0301 (NFD) and as U+00E9 (NFC) normalise to the same bytes.
  CHECK(normalize_text("Jose\xCC\x81").text == "jos\xC3\xA9");
  CHECK(normalize_text("Jos\xC3\xA9").text == "jos\xC3\xA9");
  CHECK(normalize_text("\xC3\x89LENA").text == "\xC3\xA9lena");  // ÉLENA → élena
  CHECK(normalize_text("Stra\xC3\x9F"
                       "e")
            .text == "strasse");  // full case folding of ß
  CHECK(normalize_text("IS THE LAB OPEN").text == "is the lab open");
}

TEST_CASE("normalize_text: invalid UTF-8 and control characters") {
  const NormalizedText bad = normalize_text(
      "a\xFF"
      "b\xC3");
  CHECK(bad.replaced == 2);
  CHECK(bad.text ==
        "a\xEF\xBF\xBD"
        "b\xEF\xBF\xBD");
  const NormalizedText ctl = normalize_text(
      "a\x01"
      "b\x1B"
      "c");
  CHECK(ctl.controls == 2);
  CHECK(ctl.text == "a b c");
  CHECK(normalize_text("").text.empty());
}

TEST_CASE("matching_key strips accents and maps typographic marks") {
  CHECK(matching_key("jos\xC3\xA9") == "jose");
  CHECK(matching_key("\xC3\xA1lvarez") == "alvarez");
  CHECK(matching_key("o\xE2\x80\x99"
                     "brien") == "o'brien");
}

TEST_CASE("tokenize: words, possessives, punctuation, symbols") {
  const auto t = tokenize(normalize_text("Is Mike's office open? \xF0\x9F\x98\x80").text);
  REQUIRE(t.size() == 7);
  CHECK(t[0].text == "is");
  CHECK(t[1].text == "mike");
  CHECK(t[2].text == "'s");
  CHECK(t[3].text == "office");
  CHECK(t[5].kind == TokenKind::Punctuation);
  CHECK(t[6].kind == TokenKind::Symbol);
  const auto o = tokenize(normalize_text("James O'Brien, room 101.5 e-mail students' lounge").text);
  std::vector<std::string> words;
  for (const auto& x : o) words.push_back(x.text);
  CHECK(words ==
        std::vector<std::string>{"james", "o'brien", ",", "room", "101.5", "e-mail", "students", "'s", "lounge"});
  CHECK(tokenize("").empty());
}

TEST_CASE("edit distance and similarity") {
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("teh", "the") == 1);  // adjacent swap costs 1
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("jos\xC3\xA9", "jose") == 1);  // code points, not bytes
  CHECK(string_similarity("kitchn", "kitchen") == Approx(1.0 - 1.0 / 7.0));
  CHECK(string_similarity("conferance", "conference") == Approx(0.9));
  CHECK(string_similarity("", "") == 1.0);
  CHECK(string_similarity("abc", "xyz") == 0.0);
}
