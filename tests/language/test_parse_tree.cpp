// detail::penn_tag, render_chunk, sentence_tree and fragment_tree: the tags and the bracket
// notation of the output.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "language/detail/parse_tree.hpp"
#include "stage_support.hpp"

using namespace qaview;
using language::Token;
using language::TokenKind;
using language::detail::penn_tag;
using language::detail::WordClass;
using test::chunk_question;

namespace {

Token word(const std::string& w, TokenKind kind = TokenKind::Word) {
  Token t;
  t.text = w;
  t.key = w;
  t.kind = kind;
  return t;
}

}  // namespace

TEST_CASE("Penn tags of word classes") {
  CHECK(penn_tag(word("the"), WordClass::Det, false, false, false) == "DT");
  CHECK(penn_tag(word("his"), WordClass::PossPron, false, false, false) == "PRP$");
  CHECK(penn_tag(word("is"), WordClass::Be, false, false, false) == "VBZ");
  CHECK(penn_tag(word("was"), WordClass::Be, true, false, false) == "VBD");
  CHECK(penn_tag(word("who"), WordClass::Wh, false, false, false) == "WP");
  CHECK(penn_tag(word("where"), WordClass::Wh, false, false, false) == "WRB");
  CHECK(penn_tag(word("to"), WordClass::Prep, false, false, false) == "TO");
  CHECK(penn_tag(word("in"), WordClass::LocPrep, false, false, false) == "IN");
  CHECK(penn_tag(word("checking"), WordClass::FrameVerb, false, false, false) == "VBG");
  CHECK(penn_tag(word("left"), WordClass::Verb, true, false, false) == "VBD");
  CHECK(penn_tag(word("been"), WordClass::Being, true, false, false) == "VBN");
  CHECK(penn_tag(word("101"), WordClass::Number, false, false, false) == "CD");
  CHECK(penn_tag(word("ada"), WordClass::Unknown, false, true, false) == "NNP");
  CHECK(penn_tag(word("free"), WordClass::Unknown, false, false, true) == "JJ");
  CHECK(penn_tag(word("kitchen"), WordClass::Unknown, false, false, false) == "NN");
  CHECK(penn_tag(word("'s"), WordClass::Unknown, false, false, false) == "POS");
  CHECK(penn_tag(word("?", TokenKind::Punctuation), WordClass::Unknown, false, false, false) == ".");
  CHECK(penn_tag(word(",", TokenKind::Punctuation), WordClass::Unknown, false, false, false) == ",");
  CHECK(penn_tag(word(";", TokenKind::Punctuation), WordClass::Unknown, false, false, false) == ":");
  CHECK(penn_tag(word("\xF0\x9F\x98\x80", TokenKind::Symbol), WordClass::Unknown, false, false, false) == "SYM");
}

TEST_CASE("output tags and chunks in bracket notation") {
  auto c = chunk_question("Is the lab in use at the moment?");
  language::detail::tag_for_output(c.tokens, c.tags, c.chunks, test::small_tables());
  CHECK(c.tokens[3].tag == "JJ");  // "in use" is a state: adjectives
  CHECK(c.tokens[4].tag == "JJ");
  CHECK(language::detail::render_chunk(c.chunks[1], c.tokens) == "(NP (DT the) (NN lab))");
  CHECK(language::detail::render_chunk(c.chunks[2], c.tokens) == "(ADJP (JJ in) (JJ use))");
  CHECK(language::detail::render_chunk(c.chunks[3], c.tokens) == "(ADVP (IN at) (DT the) (NN moment))");
  c = chunk_question("Is Ada in the lab or her office?");
  language::detail::tag_for_output(c.tokens, c.tags, c.chunks, test::small_tables());
  CHECK(language::detail::render_chunk(c.chunks[2], c.tokens) ==
        "(PP (IN in) (NP (DT the) (NN lab) (CC or) (PRP$ her) (NN office)))");
}

TEST_CASE("sentence and fragment trees") {
  auto c = chunk_question("Please check the lab.");
  language::detail::tag_for_output(c.tokens, c.tags, c.chunks, test::small_tables());
  std::vector<const language::detail::Chunk*> all;
  for (const auto& k : c.chunks) all.push_back(&k);
  CHECK(language::detail::sentence_tree(all, all[2], "VP", c.tokens) ==
        "(ROOT (VP (RB please) (VB check) (VP (NP (DT the) (NN lab)) (. .))))");
  CHECK(language::detail::sentence_tree(all, all[0], "S", c.tokens) ==
        "(ROOT (S (RB please) (VB check) (NP (DT the) (NN lab)) (. .)))");
  CHECK(language::detail::fragment_tree(c.chunks, c.tokens) ==
        "(ROOT (FRAG (RB please) (VB check) (NP (DT the) (NN lab)) (. .)))");
}
