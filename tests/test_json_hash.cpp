// The two readers behind batch --resume, against independent implementations: the JSON reader against
// nlohmann::json, SHA-256 against FIPS 180-4's test vectors and coreutils' sha256sum.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "binary_support.hpp"
#include "content_hash.hpp"  // src/io, private to the io layer
#include "scarasim/core/error.hpp"
#include "scarasim/io/json_reader.hpp"

namespace scarasim {
namespace {

// The same tree as nlohmann's: kinds, numbers exactly, strings byte for byte, members in order.
void expect_same(const JsonValue& v, const nlohmann::ordered_json& n, const std::string& where) {
    using K = JsonValue::Kind;
    switch (v.kind) {
        case K::null: EXPECT_TRUE(n.is_null()) << where; break;
        case K::boolean: ASSERT_TRUE(n.is_boolean()) << where; EXPECT_EQ(v.boolean, n.get<bool>()) << where; break;
        case K::number: ASSERT_TRUE(n.is_number()) << where; EXPECT_EQ(v.number, n.get<double>()) << where; break;
        case K::string: ASSERT_TRUE(n.is_string()) << where; EXPECT_EQ(v.text, n.get<std::string>()) << where; break;
        case K::array:
            ASSERT_TRUE(n.is_array()) << where;
            ASSERT_EQ(v.items.size(), n.size()) << where;
            for (size_t i = 0; i < v.items.size(); ++i) expect_same(v.items[i], n[i], where + "[" + std::to_string(i) + "]");
            break;
        case K::object: {
            ASSERT_TRUE(n.is_object()) << where;
            ASSERT_EQ(v.members.size(), n.size()) << where;
            size_t i = 0;
            for (auto it = n.begin(); it != n.end(); ++it, ++i) {
                EXPECT_EQ(v.members[i].first, it.key()) << where;
                expect_same(v.members[i].second, it.value(), where + "." + it.key());
            }
            break;
        }
    }
}

TEST(JsonReader, ReadsWhatNlohmannReads) {
    const std::string texts[] = {
        R"({"a": 1, "b": [true, false, null], "c": {"d": -0.5e-3, "e": "x\"y\\z\/\b\f\n\r\t"}})",
        R"(["\u00e9\u20ac\ud83d\ude00", "\u0001", 0, -0, 1e308, 2.2250738585072014e-308, 0.1, 123456789012345678])",
        " \n\t[ ] ",
        R"({"": {}, "k": [[], [[1]]]})",
        R"("caf\u00E9 ü")",
    };
    for (const std::string& t : texts) {
        SCOPED_TRACE(t);
        expect_same(parse_json(t, "t.json"), nlohmann::ordered_json::parse(t), "$");
    }
}

TEST(JsonReader, RefusesWhatIsNotJsonWithItsLine) {
    const std::string bad[] = {"", "{", "[1,]", "{\"a\" 1}", "01", "1.", "-", "1e", "tru", "\"a", "\"\\x\"", "\"\\ud800\"",
                               "[1] 2", "{\"a\": 1,}", "\"tab\there\"", "nan", "1e999"};
    for (const std::string& t : bad) {
        EXPECT_THROW(nlohmann::json::parse(t), nlohmann::json::exception) << "nlohmann accepts: " << t;
        EXPECT_THROW(parse_json(t, "t.json"), InputError) << "accepted: " << t;
    }
    // Deeper than 64 levels: valid JSON, but no summary is so deep (a bound on the recursion).
    EXPECT_THROW(parse_json(std::string(100, '[') + std::string(100, ']'), "t.json"), InputError);
    EXPECT_NO_THROW(parse_json(std::string(60, '[') + std::string(60, ']'), "t.json"));
    try {
        parse_json("{\n\"a\":\n[1,\n}", "f.json");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "f.json");
        EXPECT_EQ(e.line(), 4);
    }
}

TEST(TaskHash, Sha256GivesTheFipsVectors) {
    EXPECT_EQ(content_hash::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(content_hash::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(content_hash::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(content_hash::sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(TaskHash, Sha256AgreesWithSha256sumAtEveryPaddingLength) {
    if (test::run_shell("command -v sha256sum >/dev/null").code != 0) GTEST_SKIP() << "sha256sum not installed";
    std::mt19937 random(14);
    for (size_t n : {0, 1, 54, 55, 56, 57, 63, 64, 65, 119, 120, 127, 128, 129, 1000}) {
        std::string bytes(n, '\0');
        for (char& c : bytes) c = static_cast<char>('a' + random() % 26);
        const test::Result r = test::run_shell("printf %s " + test::quote(bytes) + " | sha256sum");
        EXPECT_EQ(content_hash::sha256_hex(bytes), r.out.substr(0, 64)) << n << " bytes";
    }
}

TEST(TaskHash, TheCanonicalFormIsUnambiguous) {
    // Map entries in any order are one tree; values that would run together as text are not.
    ConfigNode a, b;
    a.kind = b.kind = ConfigNode::Kind::map;
    ConfigNode x, y;
    x.value = "1";
    y.value = "2";
    a.entries = {{"x", x}, {"y", y}};
    b.entries = {{"y", y}, {"x", x}};
    EXPECT_EQ(content_hash::canonical_text(a), content_hash::canonical_text(b));
    ConfigNode l1, l2;
    l1.kind = l2.kind = ConfigNode::Kind::list;
    ConfigNode ab, a1, b1;
    ab.value = "ab";
    a1.value = "a";
    b1.value = "b";
    l1.items = {ab};
    l2.items = {a1, b1};
    EXPECT_NE(content_hash::canonical_text(l1), content_hash::canonical_text(l2));
    EXPECT_NE(content_hash::task_hash(a, "t"), content_hash::task_hash(a, "u"));
}

}  // namespace
}  // namespace scarasim
