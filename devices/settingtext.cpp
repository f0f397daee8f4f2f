// SPDX-License-Identifier: BSD-3-Clause
#include "settingtext.h"

#include "core/format.h"

#include <QJsonArray>

#include <algorithm>

namespace coil::devices {

std::string fieldName(std::string_view parent, const QString &key)
{
    const std::string name = key.toStdString();
    // Letters, digits and punctuation as they are; any other name quoted (and cut), so that
    // a line break or a dot in a key cannot garble the message.
    const bool plain = name.size() <= kQuotedChars && !name.empty()
                       && std::all_of(name.begin(), name.end(), [](char c) {
                              return c > ' ' && c < 0x7F && c != '.' && c != '[' && c != ']' && c != '"';
                          });
    std::string out(parent);
    if (!out.empty())
        out += '.';
    if (plain)
        return out + name;
    // A key that looks like a known one but is not (a Cyrillic "і" in "limіts") says which
    // of its characters are not ASCII.
    std::string foreign;
    int shown = 0;
    for (const char32_t c : key.toUcs4())
        if (c >= 0x80 && shown++ < 3)
            foreign += format("{}U+{}", foreign.empty() ? "" : ", ", QString::number(uint(c), 16).toUpper().rightJustified(4, QLatin1Char('0')).toStdString());
    return out + quote(name) + (foreign.empty() ? std::string() : " (with " + foreign + ", not ASCII)");
}

std::string shownValue(const QJsonValue &value)
{
    if (value.isString())
        return quote(value.toString().toStdString());
    if (value.isDouble())
        return number(value.toDouble()); // to its last digit: 100.00000000001, not 100
    if (value.isBool())
        return value.toBool() ? "true" : "false";
    if (value.isNull())
        return "null";
    if (value.isArray())
        return "an array of " + std::to_string(value.toArray().size());
    if (value.isUndefined())
        return "nothing";
    return "an object";
}

} // namespace coil::devices
