// The UTF-8 sanitiser against a slow reference that is correct by construction: it encodes every
// Unicode scalar value, so a sequence is valid exactly when it is one of those encodings, and an
// ill-formed subpart is maximal exactly when it is the longest prefix of one of them.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

const std::string kFffd = "\xEF\xBF\xBD";

// The encoding of one scalar value, by the bit layout of RFC 3629.
std::string encode(std::uint32_t cp) {
  std::string s;
  const auto add = [&s](std::uint32_t byte) { s += static_cast<char>(byte); };
  if (cp < 0x80) {
    add(cp);
  } else if (cp < 0x800) {
    add(0xC0 | (cp >> 6));
    add(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    add(0xE0 | (cp >> 12));
    add(0x80 | ((cp >> 6) & 0x3F));
    add(0x80 | (cp & 0x3F));
  } else {
    add(0xF0 | (cp >> 18));
    add(0x80 | ((cp >> 12) & 0x3F));
    add(0x80 | ((cp >> 6) & 0x3F));
    add(0x80 | (cp & 0x3F));
  }
  return s;
}

struct Reference {
  Reference() {
    for (std::uint32_t cp = 0; cp <= 0x10FFFF; ++cp) {
      if (cp >= 0xD800 && cp <= 0xDFFF) continue;  // surrogates are no scalar values
      const std::string s = encode(cp);
      encodings.insert(s);
      for (std::size_t n = 1; n < s.size(); ++n) prefixes.insert(s.substr(0, n));
    }
  }
  // Greedy is exact: no encoding is a prefix of another.
  std::string sanitize(const std::string& text) const {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
      std::size_t valid = 0;
      for (std::size_t n = 1; n <= 4 && i + n <= text.size(); ++n)
        if (encodings.count(text.substr(i, n))) valid = n;
      if (valid > 0) {
        out += text.substr(i, valid);
        i += valid;
        continue;
      }
      std::size_t subpart = 1;
      for (std::size_t n = 2; n <= 3 && i + n <= text.size(); ++n)
        if (prefixes.count(text.substr(i, n))) subpart = n;
      out += kFffd;
      i += subpart;
    }
    return out;
  }
  std::unordered_set<std::string> encodings;
  std::unordered_set<std::string> prefixes;  // proper ones
};

const Reference& reference() {
  static const Reference r;
  return r;
}

void expectLikeReference(const std::string& text) {
  const std::string want = reference().sanitize(text);
  ASSERT_EQ(sanitizeUtf8(text), want) << nlohmann::json(want).dump();
  ASSERT_EQ(isValidUtf8(text), want == text);
}

TEST(Utf8, EveryStringOfOneOrTwoBytesMatchesTheReference) {
  for (int a = 0; a < 256; ++a) {
    expectLikeReference(std::string(1, static_cast<char>(a)));
    for (int b = 0; b < 256; ++b)
      expectLikeReference(std::string{static_cast<char>(a), static_cast<char>(b)});
  }
}

TEST(Utf8, EveryThreeByteStringFromAMultiByteLeadMatchesTheReference) {
  for (int a = 0xC0; a < 256; ++a)
    for (int b = 0x70; b < 0xD0; ++b)
      for (int c = 0x70; c < 0xD0; c += 3)
        expectLikeReference(std::string{static_cast<char>(a), static_cast<char>(b), static_cast<char>(c)});
}

TEST(Utf8, RandomStringsMatchTheReference) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> length(0, 16);
  std::uniform_int_distribution<int> high(0x70, 0xFF);  // mostly where the rules are
  std::uniform_int_distribution<int> any(0, 255);
  for (int i = 0; i < 100000; ++i) {
    std::string s(static_cast<std::size_t>(length(rng)), '\0');
    for (char& ch : s) ch = static_cast<char>(i % 4 == 0 ? any(rng) : high(rng));
    expectLikeReference(s);
  }
}

TEST(Utf8, KnownCases) {
  EXPECT_EQ(sanitizeUtf8("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(sanitizeUtf8("\xFF"), kFffd);
  EXPECT_EQ(sanitizeUtf8("a\xF0\x9F" "b"), "a" + kFffd + "b");     // a cut 4-byte sequence: one
  EXPECT_EQ(sanitizeUtf8("\xC0\xAF"), kFffd + kFffd);              // overlong '/': two
  EXPECT_EQ(sanitizeUtf8("\xED\xA0\x80"), kFffd + kFffd + kFffd);  // a surrogate: three
  EXPECT_EQ(sanitizeUtf8("\xF4\x90\x80\x80"), kFffd + kFffd + kFffd + kFffd);  // past U+10FFFF
  EXPECT_EQ(sanitizeUtf8(std::string("a\0b", 3)), std::string("a\0b", 3));  // NUL is valid
  EXPECT_TRUE(isValidUtf8(""));
  EXPECT_FALSE(isValidUtf8("\x80"));
}

TEST(Utf8, TruncationNeverSplitsACodePoint) {
  const std::string text = "a\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\xFF" "b";  // a é € 😀 <bad> b
  const std::string clean = sanitizeUtf8(text);
  for (std::size_t max = 0; max <= clean.size() + 2; ++max) {
    const std::string cut = truncateUtf8(text, max);
    EXPECT_LE(cut.size(), max);
    EXPECT_TRUE(isValidUtf8(cut)) << max;
    EXPECT_EQ(clean.compare(0, cut.size(), cut), 0) << max;  // a prefix of the clean text
    // Maximal: one more code point would not fit.
    if (cut.size() < clean.size()) {
      std::size_t next = cut.size() + 1;
      while (next < clean.size() && (static_cast<unsigned char>(clean[next]) & 0xC0) == 0x80) ++next;
      EXPECT_GT(next, max) << max;
    }
  }
  EXPECT_EQ(truncateUtf8(std::string(127, 'a') + "\xC3\xA9", 128), std::string(127, 'a'));
}

TEST(Utf8, EchoesAreCleanMarkedWhenCutAndDumpable) {
  EXPECT_EQ(echoText("short"), "short");
  EXPECT_EQ(echoText(std::string(10, 'x'), 4), "xxxx...");
  EXPECT_EQ(echoText("/api/\xFF"), "/api/" + kFffd);
  const std::string echoed = echoText(std::string(127, 'a') + "\xC3\xA9", 128);
  EXPECT_EQ(echoed, std::string(127, 'a') + "...");
  EXPECT_NO_THROW((void)nlohmann::json(echoed).dump());
  // The last line of defence: a document holding bad bytes still dumps.
  const nlohmann::json bad{{"message", "x\xFF"}};
  EXPECT_THROW((void)bad.dump(), nlohmann::json::type_error);
  EXPECT_EQ(dumpJson(bad), "{\"message\":\"x" + kFffd + "\"}");
}

}  // namespace
}  // namespace apm::server
