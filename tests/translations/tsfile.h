// SPDX-License-Identifier: BSD-3-Clause
// Reads a Qt Linguist catalogue (.ts), for the translation tests.
#pragma once

#include <QFile>
#include <QString>
#include <QXmlStreamReader>
#include <QtGlobal>

#include <vector>

namespace coil::test {

struct TsEntry {
    QString context, source, comment, translation;
    QString type; ///< "unfinished", "vanished", "obsolete", or empty when done
    QString where() const
    {
        return context + QStringLiteral(": \"") + source + QStringLiteral("\"")
               + (comment.isEmpty() ? QString() : QStringLiteral(" (") + comment + QStringLiteral(")"));
    }
};

/// The entries of a catalogue; none, with a warning naming the file and line, if it is
/// not one.
inline std::vector<TsEntry> readTs(const QString &path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        qWarning("%s: cannot be read", qPrintable(path));
        return {};
    }
    std::vector<TsEntry> out;
    QXmlStreamReader xml(&file);
    QString context;
    TsEntry current;
    while (!xml.atEnd()) {
        xml.readNext();
        if (!xml.isStartElement())
            continue;
        const auto name = xml.name();
        if (name == QLatin1String("name")) {
            context = xml.readElementText();
        } else if (name == QLatin1String("message")) {
            current = TsEntry{context, {}, {}, {}, {}};
        } else if (name == QLatin1String("source")) {
            current.source = xml.readElementText();
        } else if (name == QLatin1String("comment")) {
            current.comment = xml.readElementText();
        } else if (name == QLatin1String("translation")) {
            current.type = xml.attributes().value(QLatin1String("type")).toString();
            current.translation = xml.readElementText(QXmlStreamReader::IncludeChildElements);
            out.push_back(current);
        }
    }
    if (xml.hasError()) {
        qWarning("%s: line %lld: %s", qPrintable(path), xml.lineNumber(), qPrintable(xml.errorString()));
        return {};
    }
    return out;
}

/// The committed catalogue of a language.
inline QString tsPath(const QString &code)
{
    return QStringLiteral(COILPILOT_SOURCE_DIR "/translations/coilpilot_%1.ts").arg(code);
}

} // namespace coil::test
