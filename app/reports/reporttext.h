// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The language a report is written in: the words of its page and figures and the format of
// their numbers. File → Export report writes in the console's language, `coilpilot report`
// in --language's (else the console's); report.json and `replay --report` are data, and stay
// English and C-locale whatever the language. What the session recorded (the message log's
// texts, a quit's words, a device's details) reads as recorded, as in the console.

#include <QCoreApplication>
#include <QLocale>
#include <QString>

#include <memory>

namespace coil::app {

class ReportText {
public:
#ifdef COILPILOT_LUPDATE_ONLY
    // lupdate reads every branch of an #ifdef: this names the catalogues' context of the
    // ReportText::tr() calls ("ReportText"). The compiler never sees it.
    Q_DECLARE_TR_FUNCTIONS(ReportText)
#endif
    /// `source` in the language of the report this thread is making; English outside one.
    /// A text the catalogue does not hold (a recorded one) comes back as it is.
    static QString tr(const char *source, const char *disambiguation = nullptr, int n = -1);
    /// The same for a text made at run time (a run's kind or ending from the session), which
    /// the catalogue holds when its source marks it with QT_TRANSLATE_NOOP("ReportText", …).
    static QString tr(const std::string &source);

    /// The report's number format: its language's locale, without group separators (a
    /// duration of 1234.5 s is "1234,5" in German, never "1.234,5").
    static const QLocale &locale();
    /// `v` with `decimals` decimals in the report's format; "–" when it is not finite.
    static QString number(double v, int decimals = 2);

    /// The language code of the report this thread is making: "en", "de" or "es".
    static QString language();

    /// While it lives, the reports this thread makes are in the language `code` ("en", "de",
    /// "es"). Check ok(): false, and English, for a code CoilPilot does not speak.
    class Scope {
    public:
        explicit Scope(const QString &code);
        ~Scope();
        Scope(const Scope &) = delete;
        Scope &operator=(const Scope &) = delete;
        bool ok() const { return m_ok; }

        struct State; ///< reporttext.cpp's

    private:
        std::unique_ptr<State> m_state;
        const State *m_previous = nullptr;
        bool m_ok = false;
    };
};

} // namespace coil::app
