#include <gtest/gtest.h>

#include "mien/core/xml_text.hpp"

TEST(XmlText, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(mien::xml_escaped("a&b<c>d'e\"f"), "a&amp;b&lt;c&gt;d&apos;e&quot;f");
  EXPECT_EQ(mien::xml_escaped("plain/ü.jpg"), "plain/ü.jpg");
  EXPECT_EQ(mien::xml_escaped(""), "");
}
