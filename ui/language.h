// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QLocale>
#include <QString>

#include <vector>

namespace coil::ui {

/// A language the console speaks: its code ("de") and its name in itself ("Deutsch").
struct Language {
    QString code;
    QString name;
};

/// English (the source language) and the translations built in (translations/*.ts).
const std::vector<Language> &languages();

/// Whether `code` is one of languages().
bool speaks(const QString &code);

/// The codes of languages(), for a message: "en, de, es".
QString languageCodes();

/// The settings key of the language last chosen in the console (View → Language).
inline constexpr const char *kLanguageSetting = "language";

/// The language in use: "en" until another is applied.
QString currentLanguage();

/// The locale that goes with `code`: the system's own when it speaks that language (so a
/// Swiss German system keeps its formats), else the language's main country.
QLocale localeFor(const QString &code);

/// Switches the whole application to `code`, at run time: the console's translation and
/// Qt's own (standard buttons, file dialogs) when Debian's qt6-translations-l10n is there,
/// and the locale's number format as the default (QLocale(), `%L1`). Every window then gets
/// a LanguageChange event and builds its texts again; that is done before this returns.
/// False, and nothing changed, for a code not in languages(). GUI thread.
///
/// Qt warns that QLocale::setDefault is not safe while other threads read the default
/// locale. Nothing off the GUI thread here does: the control thread, the recorder and the
/// import and measurement jobs format with std::format, QString::number and arg() without
/// %L, all in the C locale. Keep it so: QLocale() and %L1 belong to the GUI thread.
bool applyLanguage(const QString &code);

/// The language to start in: `requested` (the command line, or the saved choice) when it is
/// one of ours, else the system's when we have it, else English.
QString startupLanguage(const QString &requested);

} // namespace coil::ui
