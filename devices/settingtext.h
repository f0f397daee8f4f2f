// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// How the bench profile's reader and the drivers' settings parsers name a field and show
// the value they were given, in messages: "devices.torque.address: \"C4:4F\" is not ...".
// Values and names are capped as coil::quote() caps them, whatever their size.

#include <QJsonValue>
#include <QString>

#include <string>
#include <string_view>

namespace coil::devices {

/// `parent.key` ("devices.torque" and "address": "devices.torque.address"); a key longer
/// than a message shows is quoted and cut.
std::string fieldName(std::string_view parent, const QString &key);

/// The value as a message shows it: a string quoted and capped, a number with up to ten
/// significant digits, true/false/null, "an array of N", "an object".
std::string shownValue(const QJsonValue &value);

} // namespace coil::devices
