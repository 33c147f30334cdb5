#include "ris/language/command.h"

#include <gtest/gtest.h>

#include "support/test_util.h"

namespace ris::language {

// Failures print the trees as text.
void PrintTo(const NounPhrase& n, std::ostream* os) { *os << n.text(); }
void PrintTo(const Action& a, std::ostream* os) { *os << a.text(); }

namespace {

using Words = std::vector<std::string>;

Grammar token_grammar() {
  Lexicon l;
  l.words = {"red", "black", "yellow", "white", "green", "blue", "large", "small", "circle", "square"};
  return Grammar(l);
}

NounPhrase the(Words w) { return NounPhrase{std::move(w), false, false, true, {}}; }
NounPhrase a(Words w) { return NounPhrase{std::move(w), false, false, false, {}}; }
NounPhrase the_plural(Words w, bool all = false) { return NounPhrase{std::move(w), true, all, true, {}}; }
Target target(NounPhrase np, Manner m = Manner::normal) { return Target{std::move(np), m}; }

Action touch(std::vector<Target> t, Connective c = Connective::all_of) {
  Action x;
  x.verb = Verb::touch;
  x.targets = std::move(t);
  x.connective = c;
  return x;
}

Action put(NounPhrase what, RelationWord r, std::vector<NounPhrase> refs) {
  Action x;
  x.verb = Verb::put;
  x.targets = {target(std::move(what))};
  x.relation = std::move(r);
  x.references = std::move(refs);
  return x;
}

Order order_of(const Grammar& g, const std::string& text) {
  const ParsedCommand c = parse(g, text);
  EXPECT_EQ(c.type, CommandType::order) << text << ": " << c.error;
  return c.order;
}

TEST(Command, TheTokenTestsFirstPartsAreTouches) {
  const Grammar g = token_grammar();
  EXPECT_EQ(order_of(g, "touch a circle").actions, std::vector<Action>{touch({target(a({"circle"}))})});
  EXPECT_EQ(order_of(g, "touch a yellow token").actions, std::vector<Action>{touch({target(a({"yellow"}))})});
  EXPECT_EQ(order_of(g, "touch a red one").actions, std::vector<Action>{touch({target(a({"red"}))})});
  EXPECT_EQ(order_of(g, "Touch the large white circle and the small green square.").actions,
            std::vector<Action>{touch({target(the({"large", "white", "circle"})), target(the({"small", "green", "square"}))})});
}

// Items 24 to 36 of the Shortened Token Test, each as the tree it means.
TEST(Command, TheTokenTestsPartSix) {
  const Grammar g = token_grammar();
  const RelationWord on{"on", 1}, next_to{"next to", 1}, away{"away from", 1}, between{"between", 2};

  EXPECT_EQ(order_of(g, "Put the red circle on the green square").actions,
            std::vector<Action>{put(the({"red", "circle"}), on, {the({"green", "square"})})});

  Action with = touch({target(the({"black", "circle"}))});
  with.instrument = the({"red", "square"});
  EXPECT_EQ(order_of(g, "Touch the black circle with the red square").actions, std::vector<Action>{with});

  EXPECT_EQ(order_of(g, "Touch the black circle and the red square").actions,
            std::vector<Action>{touch({target(the({"black", "circle"})), target(the({"red", "square"}))})});
  EXPECT_EQ(order_of(g, "Touch the black circle or the red square").actions,
            std::vector<Action>{touch({target(the({"black", "circle"})), target(the({"red", "square"}))}, Connective::any_of)});

  EXPECT_EQ(order_of(g, "Put the green square away from the yellow square").actions,
            std::vector<Action>{put(the({"green", "square"}), away, {the({"yellow", "square"})})});

  Order o = order_of(g, "If there is a blue circle, touch the red square");
  EXPECT_EQ(o.condition, a({"blue", "circle"}));
  EXPECT_EQ(o.actions, std::vector<Action>{touch({target(the({"red", "square"}))})});

  EXPECT_EQ(order_of(g, "Put the green square next to the red circle").actions,
            std::vector<Action>{put(the({"green", "square"}), next_to, {the({"red", "circle"})})});

  EXPECT_EQ(order_of(g, "Touch the squares slowly and the circles quickly").actions,
            std::vector<Action>{touch({target(the_plural({"square"}), Manner::slowly),
                                       target(the_plural({"circle"}), Manner::quickly)})});

  EXPECT_EQ(order_of(g, "Put the red circle between the yellow square and the green square").actions,
            std::vector<Action>{put(the({"red", "circle"}), between, {the({"yellow", "square"}), the({"green", "square"})})});

  NounPhrase circles = the_plural({"circle"}, true);
  circles.except = {the({"green", "circle"})};
  EXPECT_EQ(order_of(g, "Touch all the circles, except the green one").actions, std::vector<Action>{touch({target(circles)})});

  o = order_of(g, "Touch the red circle - no - the white square");
  EXPECT_EQ(o.actions, std::vector<Action>{touch({target(the({"white", "square"}))})});
  ASSERT_TRUE(o.correction.has_value());
  EXPECT_EQ(o.correction->said, the({"red", "circle"}));
  EXPECT_EQ(o.correction->meant, the({"white", "square"}));

  o = order_of(g, "Instead of the white square, touch the yellow circle");
  EXPECT_EQ(o.instead_of, std::vector<NounPhrase>{the({"white", "square"})});
  EXPECT_EQ(o.actions, std::vector<Action>{touch({target(the({"yellow", "circle"}))})});

  o = order_of(g, "In addition to touching the yellow circle, touch the black circle");
  EXPECT_EQ(o.actions, (std::vector<Action>{touch({target(the({"yellow", "circle"}))}), touch({target(the({"black", "circle"}))})}));
}

// Other tokens in every slot, other orders, and the forms beside the test's own.
TEST(Command, NewCombinationsOfTheSameTemplates) {
  const Grammar g = token_grammar();
  Action quick = put(the({"small", "yellow", "square"}), {"on", 1}, {the({"large", "white", "circle"})});
  quick.targets[0].manner = Manner::quickly;
  EXPECT_EQ(order_of(g, "put the small yellow square quickly on the large white circle").actions, std::vector<Action>{quick});
  EXPECT_EQ(order_of(g, "touch all the squares").actions, std::vector<Action>{touch({target(the_plural({"square"}, true))})});
  // A plural takes "the": without it a word heard for "the" would make a plural of any description.
  EXPECT_EQ(parse(g, "touch all squares").type, CommandType::unknown);
  EXPECT_EQ(parse(g, "touch red squares").type, CommandType::unknown);
  EXPECT_EQ(order_of(g, "if there are any red circles touch the red square").condition, the_plural({"red", "circle"}));
  EXPECT_EQ(order_of(g, "touch the red squares quickly or all the tokens slowly").actions,
            std::vector<Action>{touch({target(the_plural({"red", "square"}), Manner::quickly),
                                       target(the_plural({}, true), Manner::slowly)}, Connective::any_of)});
  Order o = order_of(g, "if there are red circles put the white square next to the black circle");
  EXPECT_EQ(o.condition, the_plural({"red", "circle"}));
  EXPECT_EQ(o.actions[0].verb, Verb::put);
  o = order_of(g, "instead of touching the green circle and the red square touch the white circle");
  EXPECT_EQ(o.instead_of, (std::vector<NounPhrase>{the({"green", "circle"}), the({"red", "square"})}));
  o = order_of(g, "in addition to putting the red circle on the black square touch the white circle with the green one");
  ASSERT_EQ(o.actions.size(), 2u);
  EXPECT_EQ(o.actions[0], put(the({"red", "circle"}), {"on", 1}, {the({"black", "square"})}));
  ASSERT_TRUE(o.actions[1].instrument.has_value());
  EXPECT_EQ(*o.actions[1].instrument, the({"green"}));
  // A correction replaces the last noun phrase said.
  o = order_of(g, "put the red circle between the yellow square and the green square no the white square");
  EXPECT_EQ(o.actions[0].references, (std::vector<NounPhrase>{the({"yellow", "square"}), the({"white", "square"})}));
  NounPhrase squares = the_plural({"small", "square"});
  squares.except = {the({"red", "small", "square"})};
  EXPECT_EQ(order_of(g, "touch the small squares except the red one").actions, std::vector<Action>{touch({target(squares)})});
}

TEST(Command, TeachingWordsAndRelationsAndImagining) {
  const Grammar g = token_grammar();
  ParsedCommand c = parse(g, "this is a small black circle");
  EXPECT_EQ(c.type, CommandType::teach);
  EXPECT_EQ(c.object, a({"small", "black", "circle"}));
  c = parse(g, "this is between the red square and the green circle");
  EXPECT_EQ(c.type, CommandType::teach_relation);
  EXPECT_EQ(c.relation, (RelationWord{"between", 2}));
  EXPECT_EQ(c.references, (std::vector<NounPhrase>{the({"red", "square"}), the({"green", "circle"})}));
  c = parse(g, "this is next to the white circle");
  EXPECT_EQ(c.type, CommandType::teach_relation);
  EXPECT_EQ(c.relation.words, "next to");
  EXPECT_EQ(parse(g, "imagine a large blue square").type, CommandType::imagine);
  EXPECT_EQ(parse(g, "yes").type, CommandType::yes);
  EXPECT_EQ(parse(g, "No.").type, CommandType::no);
}

TEST(Command, WhatIsNoCommandSaysWhy) {
  const Grammar g = token_grammar();
  ParsedCommand c = parse(g, "touch the purple circle");
  EXPECT_EQ(c.type, CommandType::unknown);
  EXPECT_NE(c.error.find("'purple'"), std::string::npos) << c.error;
  c = parse(g, "circle the touch red");
  EXPECT_EQ(c.type, CommandType::unknown);
  EXPECT_NE(c.error.find("not a command of them in this order"), std::string::npos) << c.error;
  c = parse(g, "touch the red circle and the green circle or the white square");
  EXPECT_EQ(c.type, CommandType::unknown);
  EXPECT_NE(c.error.find("'and' and 'or'"), std::string::npos) << c.error;
  c = parse(g, "touch the red circle and the green circle with the white square");
  EXPECT_EQ(c.type, CommandType::unknown);
  EXPECT_NE(c.error.find("one object to touch"), std::string::npos) << c.error;
  // "a token" alone names no property.
  for (const char* bad : {"", "touch", "touch red circle", "this is a token", "touch a token", "touch the", "put the red circle", "put the circles on the red square",
                          "this is", "imagine", "yes no", "touch the red circle and", "if there is a red circle",
                          "touch the red circle except the green one", "\xff\xfe"}) {
    c = parse(g, bad);
    EXPECT_EQ(c.type, CommandType::unknown) << "'" << bad << "'";
    EXPECT_FALSE(c.error.empty()) << "'" << bad << "'";
  }
}

TEST(Command, TheTreeSaysItselfBack) {
  const Grammar g = token_grammar();
  for (const char* text : {"touch the squares slowly and the circles quickly",
                           "put the red circle between the yellow square and the green square",
                           "touch all the circles except the green circle", "touch the black circle with the red square",
                           "touch a red circle or the green square"}) {
    const ParsedCommand c = parse(g, text);
    ASSERT_EQ(c.type, CommandType::order) << text << ": " << c.error;
    EXPECT_EQ(c.order.text(), text);
    // And what it says parses to the same tree.
    EXPECT_EQ(parse(g, c.order.text()).order, c.order);
  }
}

}  // namespace
}  // namespace ris::language
