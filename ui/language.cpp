// SPDX-License-Identifier: BSD-3-Clause
#include "language.h"

#include <QApplication>
#include <QLibraryInfo>
#include <QPointer>
#include <QTranslator>
#include <QWidget>

namespace coil::ui {

namespace {

struct Installed {
    QString code = QStringLiteral("en");
    QPointer<QTranslator> ours;
    QPointer<QTranslator> qt;
};

Installed &installed()
{
    static Installed state;
    return state;
}

void remove(QPointer<QTranslator> &translator)
{
    if (translator) {
        QCoreApplication::removeTranslator(translator);
        delete translator;
    }
}

} // namespace

const std::vector<Language> &languages()
{
    static const std::vector<Language> all = {
        {QStringLiteral("en"), QStringLiteral("English")},
        {QStringLiteral("de"), QStringLiteral("Deutsch")},
        {QStringLiteral("es"), QStringLiteral("Español")},
    };
    return all;
}

bool speaks(const QString &code)
{
    for (const Language &l : languages())
        if (l.code == code)
            return true;
    return false;
}

QString languageCodes()
{
    QStringList codes;
    for (const Language &l : languages())
        codes << l.code;
    return codes.join(QStringLiteral(", "));
}

QString currentLanguage()
{
    return installed().code;
}

QLocale localeFor(const QString &code)
{
    const QLocale wanted(code);
    const QLocale system = QLocale::system();
    if (system.language() == wanted.language())
        return system;
    if (wanted.language() == QLocale::English)
        return QLocale(QLocale::English, QLocale::UnitedStates);
    return wanted;
}

bool applyLanguage(const QString &code)
{
    if (!speaks(code))
        return false;
    auto translator = [](const QString &file, const QString &folder) -> QTranslator * {
        auto *t = new QTranslator(qApp);
        if (t->load(file, folder))
            return t;
        delete t;
        return nullptr;
    };
    QTranslator *ours = nullptr;
    if (code != QLatin1String("en")) {
        ours = translator(QStringLiteral("coilpilot_") + code, QStringLiteral(":/i18n"));
        if (!ours)
            return false; // built in: only a broken build lacks it
    }
    Installed &state = installed();
    remove(state.ours);
    remove(state.qt);
    const QLocale locale = localeFor(code);
    QLocale::setDefault(locale);
    // Widgets keep the locale they were made with: tell the windows (their children
    // follow), so spin boxes and charts format numbers the new way.
    for (QWidget *w : QApplication::topLevelWidgets())
        w->setLocale(locale);
    if (code != QLatin1String("en"))
        state.qt = translator(QStringLiteral("qt_") + code, QLibraryInfo::path(QLibraryInfo::TranslationsPath));
    state.ours = ours;
    state.code = code;
    if (state.qt)
        QCoreApplication::installTranslator(state.qt);
    if (state.ours)
        QCoreApplication::installTranslator(state.ours);
    else
        QCoreApplication::postEvent(qApp, new QEvent(QEvent::LanguageChange)); // back to the source texts
    // The application passes LanguageChange on to every window: deliver both rounds now,
    // so that whoever switched sees the new texts when this returns.
    QCoreApplication::sendPostedEvents(qApp, QEvent::LanguageChange);
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LanguageChange);
    return true;
}

QString startupLanguage(const QString &requested)
{
    if (speaks(requested))
        return requested;
    const QString system = QLocale::languageToCode(QLocale::system().language(), QLocale::ISO639Part1);
    return speaks(system) ? system : QStringLiteral("en");
}

} // namespace coil::ui
