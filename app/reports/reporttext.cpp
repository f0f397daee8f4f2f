// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/reporttext.h"

#include "ui/language.h"

#include <QTranslator>

#include <cmath>

namespace coil::app {

struct ReportText::Scope::State {
    QString code = QStringLiteral("en");
    QTranslator translator; ///< empty for English, the source language
    QLocale locale = QLocale::c();
};

namespace {

constexpr const char *kContext = "ReportText";

/// The report being made on this thread: each report is made on one thread (a worker's, in
/// the console), so two reports in two languages at once never see each other's words.
thread_local const ReportText::Scope::State *t_current = nullptr;

const ReportText::Scope::State &english()
{
    static const ReportText::Scope::State *state = [] {
        auto *s = new ReportText::Scope::State;
        s->locale.setNumberOptions(QLocale::OmitGroupSeparator);
        return s;
    }();
    return *state;
}

const ReportText::Scope::State &current()
{
    return t_current ? *t_current : english();
}

} // namespace

ReportText::Scope::Scope(const QString &code) : m_state(std::make_unique<State>()), m_previous(t_current)
{
    m_ok = ui::speaks(code) && (code == QLatin1String("en")
                    || m_state->translator.load(QStringLiteral("coilpilot_") + code, QStringLiteral(":/i18n")));
    if (m_ok) {
        m_state->code = code;
        m_state->locale = ui::localeFor(code);
    }
    m_state->locale.setNumberOptions(QLocale::OmitGroupSeparator);
    t_current = m_state.get();
}

ReportText::Scope::~Scope()
{
    t_current = m_previous;
}

QString ReportText::tr(const char *source, const char *disambiguation, int n)
{
    const Scope::State &s = current();
    if (!s.translator.isEmpty()) {
        const QString t = s.translator.translate(kContext, source, disambiguation, n);
        if (!t.isEmpty())
            return t;
    }
    return QString::fromUtf8(source);
}

QString ReportText::tr(const std::string &source)
{
    return tr(source.c_str());
}

const QLocale &ReportText::locale()
{
    return current().locale;
}

QString ReportText::number(double v, int decimals)
{
    return std::isfinite(v) ? locale().toString(v, 'f', decimals) : QStringLiteral("–");
}

QString ReportText::language()
{
    return current().code;
}

} // namespace coil::app
