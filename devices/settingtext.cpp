// SPDX-License-Identifier: BSD-3-Clause
#include "settingtext.h"

#include "core/format.h"

#include <QJsonArray>

namespace coil::devices {

std::string fieldName(std::string_view parent, const QString &key)
{
    const std::string name = key.toStdString();
    const bool plain = key.size() <= qsizetype(kQuotedChars) && !name.empty()
                       && name.find_first_of(" .\"\t\n\r") == std::string::npos;
    std::string out(parent);
    if (!out.empty())
        out += '.';
    return out + (plain ? name : quote(name));
}

std::string shownValue(const QJsonValue &value)
{
    if (value.isString())
        return quote(value.toString().toStdString());
    if (value.isDouble())
        return QString::number(value.toDouble(), 'g', 10).toStdString();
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
