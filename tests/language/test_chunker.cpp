// detail::tag_tokens and detail::chunk_tokens: word classes, typo correction of function words,
// titles, noun phrases with possessors, locative PPs with coordination, states, time phrases.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "stage_support.hpp"

using namespace qaview;
using language::detail::ChunkType;
using language::detail::NounPhrase;
using language::detail::WordClass;
using test::chunk_question;

TEST_CASE("tagging: closed-class words, numbers, content words") {
  const auto c = chunk_question("Is there food in room 10?");
  REQUIRE(c.tokens.size() == 7);
  const std::vector<WordClass> expected = {WordClass::Be,      WordClass::There,   WordClass::Unknown,
                                           WordClass::LocPrep, WordClass::Unknown, WordClass::Number};
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(c.tags.word_class[i] == expected[i]);
  CHECK_FALSE(c.tags.past[0]);
  CHECK(chunk_question("Was Ada in?").tags.past[0]);
}

TEST_CASE("tagging corrects misspelt function words but not names of D") {
  auto c = chunk_question("Is teh kitchen free?");
  CHECK(c.tokens[1].key == "the");
  CHECK(c.tags.word_class[1] == WordClass::Det);
  c = chunk_question("Is ther food?");
  CHECK(c.tokens[1].key == "there");
  c = chunk_question("Is Bru in?");  // a name of D, not a typo of "by"
  CHECK(c.tokens[1].key == "bru");
  CHECK(c.tags.word_class[1] == WordClass::Unknown);
}

TEST_CASE("a title before a name is a determiner and its period a symbol") {
  const auto c = chunk_question("Is Dr. Quist in?");
  CHECK(c.tags.word_class[1] == WordClass::Det);
  CHECK(c.tokens[2].kind == language::TokenKind::Symbol);
  REQUIRE(c.chunks.size() >= 3);
  CHECK(c.chunks[1].type == ChunkType::Other);  // the title alone, then the name
  CHECK(c.chunks[2].type == ChunkType::NP);
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"quist"});
}

TEST_CASE("chunks of an existential question") {
  const auto c = chunk_question("Is there food in the kitchen?");
  CHECK(c.types() ==
        std::vector<ChunkType>{ChunkType::Be, ChunkType::There, ChunkType::NP, ChunkType::LocPP, ChunkType::Punct});
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"food"});
  CHECK(c.chunks[3].word == "in");
  CHECK(c.chunks[3].np.head == std::vector<std::string>{"kitchen"});
  CHECK(c.chunks[3].np.determiner);
  CHECK(c.chunks[3].begin == 3);
  CHECK(c.chunks[3].end == 6);
}

TEST_CASE("noun phrases: possessive pronoun, X's, the office of X, at X's, pronouns") {
  auto c = chunk_question("Is Ada in her office?");
  REQUIRE(c.chunks.size() == 4);
  CHECK(c.chunks[2].type == ChunkType::LocPP);
  CHECK(c.chunks[2].np.poss_pronoun == "her");
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"office"});
  c = chunk_question("Is Ada in Bruno's office?");
  CHECK(c.chunks[2].np.possessor == std::vector<std::string>{"bruno"});
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"office"});
  c = chunk_question("Is Bru in the office of Ada?");
  CHECK(c.chunks[2].np.possessor == std::vector<std::string>{"ada"});
  c = chunk_question("Is there food at Cleo's?");
  CHECK(c.chunks[3].np.possessive_only);
  CHECK(c.chunks[3].np.possessor == std::vector<std::string>{"cleo"});
  c = chunk_question("Is he in the lab?");
  CHECK(c.chunks[1].np.kind == NounPhrase::Kind::Pron);
  CHECK(c.chunks[1].np.pron == "he");
  c = chunk_question("Is anyone in the lab?");
  CHECK(c.chunks[1].np.kind == NounPhrase::Kind::PersonPron);
  c = chunk_question("Is there something to eat in the lab?");
  CHECK(c.chunks[2].np.kind == NounPhrase::Kind::Content);
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"something", "to", "eat"});
}

TEST_CASE("locative PPs keep coordinated objects, a bare preposition is a particle") {
  auto c = chunk_question("Is Ada in the lab or in her office?");
  REQUIRE(c.chunks[2].type == ChunkType::LocPP);
  REQUIRE(c.chunks[2].alternatives.size() == 1);
  CHECK(c.chunks[2].alternatives[0].poss_pronoun == "her");
  c = chunk_question("Is Ada in?");
  CHECK(c.chunks[2].type == ChunkType::Particle);
}

TEST_CASE("state phrases, 'being' + participle, and time phrases") {
  auto c = chunk_question("Is the boardroom in use?");
  REQUIRE(c.chunks.size() == 4);
  CHECK(c.chunks[2].type == ChunkType::State);
  CHECK(c.chunks[2].state == std::vector<std::string>{"in", "use"});
  c = chunk_question("Is the kitchen ocupied?");  // misspelt state word
  CHECK(c.chunks[2].type == ChunkType::State);
  c = chunk_question("Is the stapler being delivered?");
  CHECK(c.chunks[2].type == ChunkType::State);
  CHECK(c.chunks[2].state == std::vector<std::string>{"being", "delivered"});
  c = chunk_question("Is there a free stapler in the lab?");  // attributive: part of the NP
  CHECK(c.chunks[2].type == ChunkType::NP);
  CHECK(c.chunks[2].np.head == std::vector<std::string>{"free", "stapler"});
  c = chunk_question("Is anyone in the lab at the moment?");
  REQUIRE(c.chunks.size() == 5);
  CHECK(c.chunks[3].type == ChunkType::Adverb);
  CHECK(chunk_question("Was anyone in the lab last night?").chunks[3].type == ChunkType::Adverb);
}

TEST_CASE("match_state_phrase: longest state phrase of D at a position") {
  const auto c = chunk_question("the lab is in use now");
  CHECK(language::detail::match_state_phrase(c.tokens, 3, test::small_tables()) == 2);
  CHECK(language::detail::match_state_phrase(c.tokens, 1, test::small_tables()) == 0);
  CHECK(language::detail::match_state_phrase(c.tokens, 5, test::small_tables()) == 0);
}

TEST_CASE("symbols are dropped, punctuation kept") {
  const auto c = chunk_question("Is Ada in? \xF0\x9F\x98\x80");
  CHECK(c.types() == std::vector<ChunkType>{ChunkType::Be, ChunkType::NP, ChunkType::Particle, ChunkType::Punct});
}
