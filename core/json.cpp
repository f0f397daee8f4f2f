// SPDX-License-Identifier: BSD-3-Clause
#include "json.h"
#include "textencoding.h"

#include "format.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace coil::json {

Value Value::makeNull(int line)
{
    Value v;
    v.m_line = line;
    return v;
}

Value Value::makeBool(bool value, int line)
{
    Value v;
    v.m_type = Type::Bool;
    v.m_bool = value;
    v.m_line = line;
    return v;
}

Value Value::makeNumber(double value, int line)
{
    Value v;
    v.m_type = Type::Number;
    v.m_number = value;
    v.m_line = line;
    return v;
}

Value Value::makeString(std::string value, int line)
{
    Value v;
    v.m_type = Type::String;
    v.m_string = std::move(value);
    v.m_line = line;
    return v;
}

Value Value::makeArray(std::vector<Value> items, int line)
{
    Value v;
    v.m_type = Type::Array;
    v.m_items = std::move(items);
    v.m_line = line;
    return v;
}

Value Value::makeObject(std::vector<Member> members, int line)
{
    Value v;
    v.m_type = Type::Object;
    v.m_members = std::move(members);
    v.m_line = line;
    return v;
}

bool Value::boolean() const
{
    assert(isBool());
    return m_bool;
}

double Value::number() const
{
    assert(isNumber());
    return m_number;
}

const std::string &Value::string() const
{
    assert(isString());
    return m_string;
}

const std::vector<Value> &Value::array() const
{
    assert(isArray());
    return m_items;
}

const std::vector<Member> &Value::object() const
{
    assert(isObject());
    return m_members;
}

const Value *Value::find(std::string_view key) const
{
    if (!isObject())
        return nullptr;
    for (const auto &[name, value] : m_members)
        if (name == key)
            return &value;
    return nullptr;
}

const char *typeName(Value::Type type)
{
    switch (type) {
    case Value::Type::Null: return "null";
    case Value::Type::Bool: return "a boolean";
    case Value::Type::Number: return "a number";
    case Value::Type::String: return "a string";
    case Value::Type::Array: return "an array";
    case Value::Type::Object: return "an object";
    }
    return "a value";
}

namespace {

// Deep enough for any real document; shallow enough that hostile input cannot overflow
// the stack.
constexpr int kMaxDepth = 200;
// A parsed value takes about 140 bytes: a bound on the count bounds the memory a document
// can make the parser take (4 million values, about 600 MB) whatever its size.
constexpr std::size_t kMaxValues = 4'000'000;

class Parser {
public:
    explicit Parser(std::string_view text) : m_text(text) {}

    Result<Value> document()
    {
        skipSpace();
        auto value = parseValue(0);
        if (!value)
            return value;
        skipSpace();
        if (m_at != m_text.size())
            return fail("unexpected text after the end of the document");
        return value;
    }

private:
    Error fail(const std::string &what) const { return failAt(m_line, column(), what); }

    /// "line L, column C: limits.maxPressureKPa: what": where, and in which member.
    Error failAt(int line, int column, const std::string &what) const
    {
        const std::string path = pathText();
        return Error{format("line {}, column {}: {}{}", line, column, path.empty() ? "" : path + ": ", what)};
    }

    /// The member being read, as "limits.maxPressureKPa" or "markups[0].controlPoints[2]";
    /// long names quoted and cut, and only the innermost part of a deep path.
    std::string pathText() const
    {
        constexpr std::size_t kMaxPathChars = 120;
        std::string out;
        for (auto s = m_path.rbegin(); s != m_path.rend(); ++s) {
            std::string part;
            if (s->isIndex) {
                part = "[" + std::to_string(s->index) + "]";
            } else {
                // A name of letters, digits and punctuation as it is; any other quoted, so that
                // a line break or a dot in a member's name cannot garble the message.
                const bool plain = !s->key.empty() && s->key.size() <= kQuotedChars
                                   && std::all_of(s->key.begin(), s->key.end(), [](char c) {
                                          return c > ' ' && c < 0x7F && c != '.' && c != '[' && c != ']' && c != '"';
                                      });
                part = (std::next(s) == m_path.rend() ? "" : ".") + (plain ? std::string(s->key) : quote(s->key));
            }
            if (out.size() + part.size() > kMaxPathChars) {
                out = "…" + (out[0] == '.' ? out.substr(1) : out);
                break;
            }
            out = part + out;
        }
        if (!out.empty() && out[0] == '.')
            out.erase(0, 1);
        return out;
    }

    struct PathStep {
        std::string_view key; ///< valid while its member is being read
        std::size_t index = 0;
        bool isIndex = false;
    };

    int column() const { return int(m_at - m_lineStart) + 1; }
    bool atEnd() const { return m_at >= m_text.size(); }
    char peek() const { return m_text[m_at]; }

    void skipSpace()
    {
        while (!atEnd()) {
            const char c = peek();
            if (c == '\n') {
                ++m_line;
                m_lineStart = ++m_at;
            } else if (c == ' ' || c == '\t' || c == '\r') {
                ++m_at;
            } else {
                break;
            }
        }
    }

    Result<Value> parseValue(int depth)
    {
        if (depth > kMaxDepth)
            return fail(format("nested deeper than {} levels", kMaxDepth));
        if (++m_values > kMaxValues)
            return fail(format("more than {} values: too large a document", kMaxValues));
        if (atEnd())
            return fail("the document ends where a value was expected");
        const int line = m_line;
        switch (peek()) {
        case '{': return parseObject(depth);
        case '[': return parseArray(depth);
        case '"': {
            auto text = parseString();
            if (!text)
                return Error{text.error()};
            return Value::makeString(std::move(text).value(), line);
        }
        case 't': return literal("true", Value::makeBool(true, line));
        case 'f': return literal("false", Value::makeBool(false, line));
        case 'n': return literal("null", Value::makeNull(line));
        default: return parseNumber();
        }
    }

    Result<Value> literal(std::string_view word, Value value)
    {
        if (m_text.substr(m_at, word.size()) != word)
            return fail(format("expected a value, found '{}'", excerpt()));
        m_at += word.size();
        return value;
    }

    std::string excerpt() const
    {
        // The token at the error: up to the next space or structural character, at least one.
        std::string out;
        for (std::size_t i = m_at; i < m_text.size() && out.size() < 16; ++i) {
            const char c = m_text[i];
            const bool stop = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ']'
                              || c == '}' || c == ':';
            if (stop && !out.empty())
                break;
            out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
            if (stop)
                break;
        }
        return out;
    }

    Result<Value> parseNumber()
    {
        const int line = m_line;
        const std::size_t start = m_at;
        // Validate the JSON number grammar first: from_chars alone would take "1." or
        // "inf", and JSON does not.
        std::size_t i = m_at;
        auto digits = [&] {
            const std::size_t from = i;
            while (i < m_text.size() && m_text[i] >= '0' && m_text[i] <= '9')
                ++i;
            return i - from;
        };
        if (i < m_text.size() && m_text[i] == '-')
            ++i;
        if (i < m_text.size() && m_text[i] == '0') {
            ++i;
        } else if (digits() == 0) {
            return fail(format("expected a value, found '{}'", excerpt()));
        }
        if (i < m_text.size() && m_text[i] == '.') {
            ++i;
            if (digits() == 0)
                return fail("a number needs digits after its decimal point");
        }
        if (i < m_text.size() && (m_text[i] == 'e' || m_text[i] == 'E')) {
            ++i;
            if (i < m_text.size() && (m_text[i] == '+' || m_text[i] == '-'))
                ++i;
            if (digits() == 0)
                return fail("a number needs digits in its exponent");
        }
        double value = 0.0;
        const auto [end, ec] = std::from_chars(m_text.data() + start, m_text.data() + i, value);
        if (ec == std::errc::result_out_of_range || !std::isfinite(value))
            return fail(format("{} is out of range", quote(m_text.substr(start, i - start), '\'')));
        if (ec != std::errc() || end != m_text.data() + i)
            return fail(format("{} is not a number", quote(m_text.substr(start, i - start), '\'')));
        m_at = i;
        return Value::makeNumber(value, line);
    }

    static void appendUtf8(std::string &out, std::uint32_t code)
    {
        if (code < 0x80) {
            out += char(code);
        } else if (code < 0x800) {
            out += char(0xC0 | (code >> 6));
            out += char(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
            out += char(0xE0 | (code >> 12));
            out += char(0x80 | ((code >> 6) & 0x3F));
            out += char(0x80 | (code & 0x3F));
        } else {
            out += char(0xF0 | (code >> 18));
            out += char(0x80 | ((code >> 12) & 0x3F));
            out += char(0x80 | ((code >> 6) & 0x3F));
            out += char(0x80 | (code & 0x3F));
        }
    }

    Result<std::uint32_t> hex4()
    {
        if (m_at + 4 > m_text.size())
            return fail("a \\u escape needs four hex digits");
        std::uint32_t code = 0;
        for (int k = 0; k < 4; ++k) {
            const char c = m_text[m_at++];
            code <<= 4;
            if (c >= '0' && c <= '9')
                code |= std::uint32_t(c - '0');
            else if (c >= 'a' && c <= 'f')
                code |= std::uint32_t(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F')
                code |= std::uint32_t(c - 'A' + 10);
            else
                return fail("a \\u escape needs four hex digits");
        }
        return code;
    }

    Result<std::string> parseString()
    {
        ++m_at; // the opening quote
        std::string out;
        while (true) {
            if (atEnd())
                return fail("the document ends inside a string");
            const char c = m_text[m_at];
            if (c == '"') {
                ++m_at;
                return out;
            }
            if (static_cast<unsigned char>(c) < 0x20)
                return fail("a control character inside a string (a string cannot span lines)");
            if (c != '\\') {
                out += c;
                ++m_at;
                continue;
            }
            ++m_at;
            if (atEnd())
                return fail("the document ends inside a string");
            const char e = m_text[m_at++];
            switch (e) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                auto code = hex4();
                if (!code)
                    return Error{code.error()};
                std::uint32_t cp = code.value();
                if (cp >= 0xD800 && cp < 0xDC00) {
                    if (m_text.substr(m_at, 2) != "\\u")
                        return fail("a lone UTF-16 surrogate in a \\u escape");
                    m_at += 2;
                    auto low = hex4();
                    if (!low)
                        return Error{low.error()};
                    if (low.value() < 0xDC00 || low.value() >= 0xE000)
                        return fail("a lone UTF-16 surrogate in a \\u escape");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low.value() - 0xDC00);
                } else if (cp >= 0xDC00 && cp < 0xE000) {
                    return fail("a lone UTF-16 surrogate in a \\u escape");
                }
                appendUtf8(out, cp);
                break;
            }
            default: return fail(format("{} is not a JSON escape", quote(std::string{'\\', e}, '\'')));
            }
        }
    }

    Result<Value> parseArray(int depth)
    {
        const int line = m_line;
        ++m_at; // [
        std::vector<Value> items;
        skipSpace();
        if (!atEnd() && peek() == ']') {
            ++m_at;
            return Value::makeArray(std::move(items), line);
        }
        while (true) {
            skipSpace();
            m_path.push_back(PathStep{{}, items.size(), true});
            auto item = parseValue(depth + 1);
            m_path.pop_back();
            if (!item)
                return item;
            items.push_back(std::move(item).value());
            skipSpace();
            if (atEnd())
                return fail("the document ends inside an array (expected ',' or ']')");
            if (peek() == ']') {
                ++m_at;
                return Value::makeArray(std::move(items), line);
            }
            if (peek() != ',')
                return fail(format("expected ',' or ']' in an array, found '{}'", excerpt()));
            ++m_at;
        }
    }

    Result<Value> parseObject(int depth)
    {
        const int line = m_line;
        ++m_at; // {
        std::vector<Member> members;
        std::unordered_set<std::string> names;
        skipSpace();
        if (!atEnd() && peek() == '}') {
            ++m_at;
            return Value::makeObject(std::move(members), line);
        }
        while (true) {
            skipSpace();
            if (atEnd())
                return fail("the document ends inside an object");
            if (peek() != '"')
                return fail(format("expected a quoted member name, found '{}'", excerpt()));
            // A repeated member is reported where its second name starts.
            const int keyLine = m_line;
            const int keyColumn = column();
            auto key = parseString();
            if (!key)
                return Error{key.error()};
            if (!names.insert(key.value()).second)
                return failAt(keyLine, keyColumn, format("the member {} appears twice", quote(key.value())));
            skipSpace();
            if (atEnd() || peek() != ':')
                return fail(format("expected ':' after {}", quote(key.value())));
            ++m_at;
            skipSpace();
            m_path.push_back(PathStep{key.value(), 0, false});
            auto value = parseValue(depth + 1);
            m_path.pop_back();
            if (!value)
                return value;
            members.emplace_back(std::move(key).value(), std::move(value).value());
            skipSpace();
            if (atEnd())
                return fail("the document ends inside an object (expected ',' or '}')");
            if (peek() == '}') {
                ++m_at;
                return Value::makeObject(std::move(members), line);
            }
            if (peek() != ',')
                return fail(format("expected ',' or '}' in an object, found '{}'", excerpt()));
            ++m_at;
        }
    }

    std::string_view m_text;
    std::vector<PathStep> m_path;
    std::size_t m_at = 0;
    std::size_t m_lineStart = 0;
    std::size_t m_values = 0;
    int m_line = 1;
};

} // namespace

Status rejectUnknownMembers(const Value &object, std::initializer_list<std::string_view> known)
{
    if (!object.isObject())
        return {};
    for (const auto &member : object.object()) {
        if (std::find(known.begin(), known.end(), member.first) != known.end())
            continue;
        std::string list;
        for (const auto k : known)
            list += (list.empty() ? "" : ", ") + std::string(k);
        return Error{format("unknown field {} (the fields are {})", quote(member.first), list)};
    }
    return {};
}

Result<Value> parse(std::string_view text)
{
    if (auto wide = wideTextProblem(text))
        return Error{"the document " + *wide};
    // A UTF-8 byte-order mark is not JSON, but editors on Windows write one.
    if (text.substr(0, 3) == "\xEF\xBB\xBF")
        text.remove_prefix(3);
    return Parser(text).document();
}

} // namespace coil::json
