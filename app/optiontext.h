// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A command-line value in a message, capped as coil::quote() caps every value a message
// shows: "--points '1e309000…' (400 characters) is not a whole number".

#include "core/format.h"

#include <QString>

namespace coil::app {

inline QString quotedOption(const QString &value)
{
    return QString::fromStdString(quote(value.toStdString(), '\''));
}

} // namespace coil::app
