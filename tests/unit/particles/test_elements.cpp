#include <gtest/gtest.h>

#include "mesopart/particles/elements.hpp"

using namespace mesopart;

TEST(Elements, SymbolsAreThePeriodicTableCaseSensitive) {
  EXPECT_TRUE(is_element_symbol("H"));
  EXPECT_TRUE(is_element_symbol("Si"));
  EXPECT_TRUE(is_element_symbol("Og"));
  EXPECT_FALSE(is_element_symbol("si"));
  EXPECT_FALSE(is_element_symbol("SI"));
  EXPECT_FALSE(is_element_symbol("A"));
  EXPECT_FALSE(is_element_symbol("grain"));
  EXPECT_FALSE(is_element_symbol(""));
}

TEST(Elements, ExplicitThenNameThenLightestFreeElementInIndexOrder) {
  SpeciesTable t;
  t.add({"A", 1, 0.5});      // not a symbol: gets the lightest free one
  t.add({"B", 1, 0.5});      // boron by its name
  Species w{"wall", 1, 0.5};
  w.element = "H";           // explicit: takes H away from "A"
  t.add(w);
  t.add({"solvent", 1, 0.5});
  EXPECT_EQ(species_elements(t), (std::vector<std::string>{"He", "B", "H", "Li"}));
}

TEST(Elements, SameTableSameSymbolsAndDistinctWhileThereAreEnough) {
  SpeciesTable t;
  for (int k = 0; k < 130; ++k) t.add({"s" + std::to_string(k), 1, 0.5});
  const auto a = species_elements(t);
  EXPECT_EQ(a, species_elements(t));
  EXPECT_EQ(a[0], "H");
  EXPECT_EQ(a[117], "Og");
  for (std::size_t i = 0; i < 118; ++i)
    for (std::size_t j = i + 1; j < 118; ++j) ASSERT_NE(a[i], a[j]) << i << " " << j;
  EXPECT_EQ(a[118], "H");  // past the table: the sequence starts again
}
