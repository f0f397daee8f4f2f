// SPDX-License-Identifier: BSD-3-Clause
// coilpilot: the console, or a headless subcommand (DESIGN.md, Command line).

#include "console.h"
#include "fitcommand.h"
#include "implantcommand.h"
#include "measurecommand.h"
#include "tracecommand.h"

#include "devices/benchprofile.h"
#include "ui/glprobe.h"
#include "ui/mainwindow.h"
#include "ui/theme.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QTextStream>

#include <cstdio>
#include <cstring>
#include <utility>

namespace {

constexpr const char *kUsage =
    "usage: coilpilot [--profile BENCH.json] [--seed S] [--landmarks FILE] [--anatomy FILE]   the console\n"
    "       coilpilot --version | --help\n"
    "       coilpilot fit LANDMARKS [--points N] [--knots uniform|chord|centripetal] [--out PATH.csv]\n"
    "       coilpilot trace LANDMARKS [--points N] [--profile P] [--seed S] [--report R.json]\n"
    "       coilpilot implant [LANDMARKS] [--circle-radius-mm R] [--anchors N] [--medium ef30|tissue]\n"
    "                         [--profile P] [--seed S] [--report R.json]\n"
    "       coilpilot measure IMAGE [--marker-mm M] [--targets T.json] [--calibration C.json]\n"
    "                         [--report R.json] [--overlay OUT.png]\n";

int runConsole(int argc, char **argv)
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("CoilPilot"));
    QApplication::setApplicationVersion(QStringLiteral(COILPILOT_VERSION));
    QApplication::setOrganizationName(QStringLiteral("CoilPilot"));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("CoilPilot, the bench console"));
    parser.addHelpOption();
    const QCommandLineOption profileOption(QStringLiteral("profile"), QStringLiteral("Bench profile (JSON)."),
                                           QStringLiteral("BENCH.json"),
                                           QString::fromLatin1(coil::devices::kDefaultProfilePath));
    const QCommandLineOption seedOption(QStringLiteral("seed"), QStringLiteral("Simulation seed."),
                                        QStringLiteral("S"), QStringLiteral("1"));
    const QCommandLineOption landmarksOption(
        QStringLiteral("landmarks"), QStringLiteral("Annulus landmarks to trace (.mrk.json, .fcsv, .vtp, .vtk, .csv), "
                                                    "placed with the profile's ctToBase."),
        QStringLiteral("FILE"));
    const QCommandLineOption anatomyOption(
        QStringLiteral("anatomy"), QStringLiteral("Anatomy to show (.stl, .ply, .obj, .vtp, .vtk, .nrrd, .mha, .nii)."),
        QStringLiteral("FILE"));
    parser.addOptions({profileOption, seedOption, landmarksOption, anatomyOption});
    if (!parser.parse(QApplication::arguments())) {
        std::fprintf(stderr, "coilpilot: %s\n", qPrintable(parser.errorText()));
        return 2;
    }
    auto profile = coil::devices::loadBenchProfile(parser.value(profileOption));
    if (!profile) {
        std::fprintf(stderr, "coilpilot: %s\n", profile.error().c_str());
        return 2;
    }
    auto path = coil::app::loadSampleAnnulus();
    if (!path) {
        std::fprintf(stderr, "coilpilot: %s\n", path.error().c_str());
        return 2;
    }

    coil::ui::applyConsoleTheme(app);
    coil::ui::MainWindow window(coil::ui::probeOpenGl());
    auto console = coil::app::ConsoleController::create(profile.value(), parser.value(seedOption).toULongLong(),
                                                        window);
    if (!console) {
        std::fprintf(stderr, "coilpilot: %s\n", console.error().c_str());
        return 2;
    }
    console.value()->setProfileSource(parser.value(profileOption));
    console.value()->setPath(path.value());
    if (parser.isSet(landmarksOption)) {
        auto landmarks = coil::app::readLandmarkFile(parser.value(landmarksOption));
        if (!landmarks) {
            std::fprintf(stderr, "coilpilot: %s\n", landmarks.error().c_str());
            return 2;
        }
        const std::string source = parser.value(landmarksOption).toStdString();
        if (auto loaded = console.value()->loadLandmarks(source, std::move(landmarks).value(),
                                                         profile.value().ctToBase);
            !loaded) {
            std::fprintf(stderr, "coilpilot: %s\n", loaded.error().c_str());
            return 2;
        }
    }
    if (parser.isSet(anatomyOption))
        console.value()->importAnatomy(parser.value(anatomyOption));
    console.value()->start();
    window.resize(1280, 800);
    window.show();
    return QApplication::exec();
}

} // namespace

int main(int argc, char **argv)
{
    using Command = int (*)(const QStringList &, QTextStream &, QTextStream &);
    for (const auto &[name, run] : {std::pair<const char *, Command>{"fit", coil::app::runFitCommand},
                                    std::pair<const char *, Command>{"trace", coil::app::runTraceCommand},
                                    std::pair<const char *, Command>{"implant", coil::app::runImplantCommand},
                                    std::pair<const char *, Command>{"measure", coil::app::runMeasureCommand}}) {
        if (argc >= 2 && std::strcmp(argv[1], name) == 0) {
            QCoreApplication app(argc, argv);
            QTextStream out(stdout);
            QTextStream err(stderr);
            return run(QCoreApplication::arguments().mid(2), out, err);
        }
    }
    if (argc >= 2 && (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "-v") == 0)) {
        std::printf("coilpilot %s\n", COILPILOT_VERSION);
        return 0;
    }
    if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (argc >= 2 && argv[1][0] != '-') {
        std::fprintf(stderr, "coilpilot: '%s' is not a command (fit, trace, implant, measure; see coilpilot --help)\n", argv[1]);
        return 2;
    }
    return runConsole(argc, argv);
}
