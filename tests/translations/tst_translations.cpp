// SPDX-License-Identifier: BSD-3-Clause
// Every text the operator can see is translated into German and Spanish, completely and
// faithfully to its placeholders and shortcuts, and the catalogues are those of the code
// as it is now (lupdate is run on the sources and compared entry for entry).
#include "tsfile.h"

#include "ui/language.h"

#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTranslator>
#include <QtTest>

#include <map>
#include <set>

namespace {

using coil::test::readTs;
using coil::test::tsPath;
using Entry = coil::test::TsEntry;
using Key = std::tuple<QString, QString, QString>;

/// The placeholders of a text: "%1", "%L2", … each once, sorted.
std::set<QString> placeholders(const QString &text)
{
    static const QRegularExpression re(QStringLiteral("%L?\\d+"));
    std::set<QString> out;
    for (auto it = re.globalMatch(text); it.hasNext();)
        out.insert(it.next().captured());
    return out;
}

/// How many keyboard mnemonics a text marks: "&File" one, "&&" none.
int mnemonics(const QString &text)
{
    int n = 0;
    for (qsizetype i = 0; i + 1 < text.size(); ++i) {
        if (text[i] != QLatin1Char('&'))
            continue;
        if (text[i + 1] == QLatin1Char('&')) {
            ++i;
            continue;
        }
        if (!text[i + 1].isSpace())
            ++n;
    }
    return n;
}

const QStringList kLanguages = {QStringLiteral("de"), QStringLiteral("es")};

} // namespace

class TestTranslations : public QObject {
    Q_OBJECT
private slots:
    void everyLanguageTheConsoleOffersIsBuiltIn()
    {
        QStringList codes;
        for (const auto &l : coil::ui::languages())
            codes << l.code;
        QCOMPARE(codes, QStringList({QStringLiteral("en"), QStringLiteral("de"), QStringLiteral("es")}));
        for (const QString &code : kLanguages)
            QVERIFY2(QFile::exists(QStringLiteral(":/i18n/coilpilot_%1.qm").arg(code)), qPrintable(code));
    }

    void everyEntryIsFinishedAndFaithful_data()
    {
        QTest::addColumn<QString>("code");
        for (const QString &code : kLanguages)
            QTest::newRow(qPrintable(code)) << code;
    }

    void everyEntryIsFinishedAndFaithful()
    {
        QFETCH(QString, code);
        const std::vector<Entry> entries = readTs(tsPath(code));
        QVERIFY2(entries.size() > 200, qPrintable(tsPath(code)));
        QStringList problems;
        for (const Entry &e : entries) {
            if (!e.type.isEmpty())
                problems << e.type + QStringLiteral(": ") + e.where();
            else if (e.translation.trimmed().isEmpty())
                problems << QStringLiteral("empty: ") + e.where();
            else if (placeholders(e.source) != placeholders(e.translation))
                problems << QStringLiteral("placeholders differ: ") + e.where() + QStringLiteral(" → \"") + e.translation + QStringLiteral("\"");
            else if (mnemonics(e.source) != mnemonics(e.translation))
                problems << QStringLiteral("shortcut (&) missing or doubled: ") + e.where() + QStringLiteral(" → \"") + e.translation + QStringLiteral("\"");
        }
        QVERIFY2(problems.isEmpty(), qPrintable(tsPath(code) + QStringLiteral(":\n  ") + problems.join(QStringLiteral("\n  "))));
    }

    void theCataloguesAreThoseOfTheCodeAsItIs()
    {
        // lupdate on today's sources, into a fresh catalogue: what the code asks to translate.
        QTemporaryDir dir;
        const QString fresh = dir.filePath(QStringLiteral("fresh_de.ts"));
        QProcess lupdate;
        lupdate.setProcessChannelMode(QProcess::MergedChannels);
        lupdate.start(QStringLiteral(COILPILOT_LUPDATE),
                      {QStringLiteral("-silent"), QStringLiteral("-no-obsolete"), QStringLiteral("-locations"),
                       QStringLiteral("none"), QStringLiteral("-I"), QStringLiteral(COILPILOT_SOURCE_DIR),
                       QStringLiteral("@" COILPILOT_SOURCE_LIST), QStringLiteral("-ts"), fresh});
        QVERIFY(lupdate.waitForFinished(120000));
        QVERIFY2(lupdate.exitCode() == 0, lupdate.readAll().constData());
        std::set<Key> wanted;
        for (const Entry &e : readTs(fresh))
            wanted.insert({e.context, e.source, e.comment});
        QVERIFY2(wanted.size() > 200, "lupdate found too few texts: is the source list right?");

        for (const QString &code : kLanguages) {
            std::set<Key> have;
            for (const Entry &e : readTs(tsPath(code)))
                have.insert({e.context, e.source, e.comment});
            QStringList missing, stale;
            for (const Key &k : wanted)
                if (!have.count(k))
                    missing << std::get<0>(k) + QStringLiteral(": \"") + std::get<1>(k) + QStringLiteral("\"");
            for (const Key &k : have)
                if (!wanted.count(k))
                    stale << std::get<0>(k) + QStringLiteral(": \"") + std::get<1>(k) + QStringLiteral("\"");
            QVERIFY2(missing.isEmpty() && stale.isEmpty(),
                     qPrintable(tsPath(code) + QStringLiteral(" is not the code's (cmake --build --preset dev --target "
                                                              "update_translations, then translate):\n  missing: ")
                                + missing.join(QStringLiteral("\n  missing: ")) + QStringLiteral("\n  stale: ")
                                + stale.join(QStringLiteral("\n  stale: "))));
        }
    }

    void theBuiltInCataloguesGiveEveryTranslation_data() { everyEntryIsFinishedAndFaithful_data(); }

    void theBuiltInCataloguesGiveEveryTranslation()
    {
        // What lrelease built into the program answers what the .ts says, entry by entry.
        QFETCH(QString, code);
        QTranslator translator;
        QVERIFY(translator.load(QStringLiteral("coilpilot_") + code, QStringLiteral(":/i18n")));
        for (const Entry &e : readTs(tsPath(code))) {
            const QString got = translator.translate(e.context.toUtf8().constData(), e.source.toUtf8().constData(),
                                                     e.comment.isEmpty() ? nullptr : e.comment.toUtf8().constData());
            QVERIFY2(got == e.translation, qPrintable(e.where() + QStringLiteral(" → \"") + got + QStringLiteral("\"")));
        }
    }

    void aLanguageTheConsoleDoesNotSpeakChangesNothing()
    {
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("de")));
        QCOMPARE(coil::ui::currentLanguage(), QStringLiteral("de"));
        QCOMPARE(QLocale().language(), QLocale::German);
        QVERIFY(!coil::ui::applyLanguage(QStringLiteral("fr")));
        QVERIFY(!coil::ui::applyLanguage(QString()));
        QCOMPARE(coil::ui::currentLanguage(), QStringLiteral("de"));
        QCOMPARE(QLocale().language(), QLocale::German);
        QCOMPARE(QCoreApplication::translate("coil::ui::MainWindow", "&File"), QStringLiteral("&Datei"));
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("en")));
        QCOMPARE(QCoreApplication::translate("coil::ui::MainWindow", "&File"), QStringLiteral("&File"));
        QCOMPARE(QLocale().language(), QLocale::English);
    }

    void theStartLanguageIsTheChoiceTheSystemsOrEnglish()
    {
        QCOMPARE(coil::ui::startupLanguage(QStringLiteral("es")), QStringLiteral("es"));
        const QString system = QLocale::languageToCode(QLocale::system().language(), QLocale::ISO639Part1);
        const bool ours = system == QLatin1String("de") || system == QLatin1String("es") || system == QLatin1String("en");
        QCOMPARE(coil::ui::startupLanguage(QStringLiteral("fr")), ours ? system : QStringLiteral("en"));
        QCOMPARE(coil::ui::startupLanguage(QString()), ours ? system : QStringLiteral("en"));
    }

    void theLocaleFormatsNumbers()
    {
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("de")));
        QCOMPARE(QStringLiteral("%L1 mm").arg(75.6, 0, 'f', 1), QStringLiteral("75,6 mm"));
        QCOMPARE(QStringLiteral("%L1").arg(36570), QStringLiteral("36.570"));
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("es")));
        QCOMPARE(QStringLiteral("%L1 mm").arg(75.6, 0, 'f', 1), QStringLiteral("75,6 mm"));
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("en")));
        QCOMPARE(QStringLiteral("%L1 mm").arg(75.6, 0, 'f', 1), QStringLiteral("75.6 mm"));
        QCOMPARE(QStringLiteral("%L1").arg(36570), QStringLiteral("36,570"));
        // Files and reports never follow the locale: plain arg() stays C.
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("de")));
        QCOMPARE(QStringLiteral("%1").arg(75.6, 0, 'f', 1), QStringLiteral("75.6"));
        QCOMPARE(QString::number(75.6, 'f', 1), QStringLiteral("75.6"));
        QVERIFY(coil::ui::applyLanguage(QStringLiteral("en")));
    }
};

QTEST_MAIN(TestTranslations)
#include "tst_translations.moc"
