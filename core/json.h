// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A small strict JSON reader for the Qt-free layers (3D Slicer markups, plans, calibration
// files). Strict: RFC 8259 grammar only (no comments, no trailing commas, no NaN), duplicate
// keys are errors, nesting is bounded. Every value keeps the line it started on, so that a
// message can say where a bad field is.

#include "result.h"

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coil::json {

class Value;
using Member = std::pair<std::string, Value>;

/// One parsed JSON value. Accessors of the wrong type are programming errors (asserted):
/// check the type first.
class Value {
public:
    enum class Type { Null, Bool, Number, String, Array, Object };

    Value() = default;
    static Value makeNull(int line);
    static Value makeBool(bool value, int line);
    static Value makeNumber(double value, int line);
    static Value makeString(std::string value, int line);
    static Value makeArray(std::vector<Value> items, int line);
    static Value makeObject(std::vector<Member> members, int line);

    Type type() const { return m_type; }
    int line() const { return m_line; }
    bool isNull() const { return m_type == Type::Null; }
    bool isBool() const { return m_type == Type::Bool; }
    bool isNumber() const { return m_type == Type::Number; }
    bool isString() const { return m_type == Type::String; }
    bool isArray() const { return m_type == Type::Array; }
    bool isObject() const { return m_type == Type::Object; }

    bool boolean() const;
    double number() const;
    const std::string &string() const;
    const std::vector<Value> &array() const;
    const std::vector<Member> &object() const;

    /// The member called `key` of an object, or nullptr (also for a non-object).
    const Value *find(std::string_view key) const;

private:
    Type m_type = Type::Null;
    int m_line = 0;
    bool m_bool = false;
    double m_number = 0.0;
    std::string m_string;
    std::vector<Value> m_items;
    std::vector<Member> m_members;
};

/// "null", "a boolean", "a number", ... for messages.
const char *typeName(Value::Type type);

/// An error naming the first member of `object` whose name is not in `known`:
/// "unknown field \"colour\" (the fields are schema, targetsMm)".
Status rejectUnknownMembers(const Value &object, std::initializer_list<std::string_view> known);

/// Parses a whole document. Errors say "line L, column C: what was expected".
Result<Value> parse(std::string_view text);

} // namespace coil::json
