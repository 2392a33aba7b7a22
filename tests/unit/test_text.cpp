#include <gtest/gtest.h>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "engine/volume/scalar_type.hpp"

using namespace vistf;

TEST(Text, ParsesWholeTokensOnly) {
    EXPECT_EQ(text::parse_int("42"), 42);
    EXPECT_EQ(text::parse_int(" +7 "), 7);
    EXPECT_FALSE(text::parse_int("42x"));
    EXPECT_FALSE(text::parse_int(""));
    EXPECT_FALSE(text::parse_int("99999999999999999999"));
    EXPECT_DOUBLE_EQ(*text::parse_double("0.75"), 0.75);
    EXPECT_FALSE(text::parse_double("1.0.0"));
    EXPECT_FALSE(text::parse_doubles("1 2", 3));
    EXPECT_EQ(*text::parse_ints("1, 2 3", 3), (std::vector<std::int64_t>{1, 2, 3}));
}

TEST(Text, SplitDropsEmptyTokens) {
    const auto parts = text::split("  a  b\tc ");
    ASSERT_EQ(parts.size(), 3u);
    EXPECT_EQ(parts[2], "c");
}

TEST(ScalarType, NamesAndAliases) {
    EXPECT_EQ(parse_scalar_type("short"), ScalarType::i16);
    EXPECT_EQ(parse_scalar_type("unsigned char"), ScalarType::u8);
    EXPECT_EQ(parse_scalar_type("Float"), ScalarType::f32);
    EXPECT_FALSE(parse_scalar_type("block"));
    for (auto t : {ScalarType::u8, ScalarType::i8, ScalarType::u16, ScalarType::i16, ScalarType::u32, ScalarType::i32, ScalarType::f32,
                   ScalarType::f64})
        EXPECT_EQ(parse_scalar_type(scalar_name(t)), t);
}

TEST(OptionError, SpellsItsOptionsAsEachFrontEndDoes) {
    const vistf::OptionError e("name one with {image} or {stimulus-msg} \"X\", or pool them all with {all-images=True}; give {volume=}");
    EXPECT_STREQ(e.what(), "name one with --image or --stimulus-msg \"X\", or pool them all with --all-images; give --volume");
    EXPECT_EQ(e.python_words(), "name one with image or stimulus_msg \"X\", or pool them all with all_images=True; give volume=");
    EXPECT_EQ(e.code(), vistf::ExitCode::usage);
    const vistf::OptionError other("give {no-background-removal|background_removal=False}");
    EXPECT_STREQ(other.what(), "give --no-background-removal");
    EXPECT_EQ(other.python_words(), "give background_removal=False");
    // An unclosed brace is text, and a doubled one a brace.
    EXPECT_STREQ(vistf::OptionError("{{a}").what(), "{a}");
    EXPECT_STREQ(vistf::OptionError("a {b").what(), "a {b");
}
