// SPDX-License-Identifier: BSD-3-Clause
// coilpilot: the console, or a headless subcommand (DESIGN.md, Command line).

#include "console.h"
#include "replaycontroller.h"
#include "app/runtime/sessionrecorder.h"

#include "commands/calibratecommand.h"
#include "commands/commandhelp.h"
#include "commands/commandline.h"
#include "commands/fitcommand.h"
#include "commands/implantcommand.h"
#include "commands/measurecommand.h"
#include "commands/probecommand.h"
#include "commands/replaycommand.h"
#include "commands/reportcommand.h"
#include "commands/tracecommand.h"

#include "core/files/outputbatch.h"
#include "devices/benchprofile.h"
#include "devices/igtl/igtlserver.h"
#include "ui/scene/glprobe.h"
#include "ui/language.h"
#include "ui/panels/mainwindow.h"
#include "ui/theme.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QGuiApplication>
#include <QFile>
#include <QFileInfo>
#include <QHostAddress>
#include <QSettings>
#include <QSocketNotifier>
#include <QStandardPaths>
#include <QTextStream>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>

#include <sys/socket.h>
#include <unistd.h>
#include <memory>
#include <utility>
#include <vector>

namespace {

/// SIGTERM, SIGINT and SIGHUP to the console: what Quit does, without asking, on the GUI
/// thread. The handler only writes the signal's number to a socket the GUI thread reads.
class QuitSignals : public QObject {
public:
    explicit QuitSignals(std::function<void(int)> onSignal) : m_onSignal(std::move(onSignal))
    {
        if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, s_fds) != 0)
            return;
        auto *notifier = new QSocketNotifier(s_fds[1], QSocketNotifier::Read, this);
        connect(notifier, &QSocketNotifier::activated, this, [this] {
            unsigned char n = 0;
            if (::read(s_fds[1], &n, 1) == 1)
                m_onSignal(n);
        });
        struct sigaction action {};
        action.sa_handler = handler;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESTART;
        for (int s : {SIGTERM, SIGINT, SIGHUP})
            ::sigaction(s, &action, nullptr);
    }

private:
    static void handler(int signal)
    {
        const unsigned char n = static_cast<unsigned char>(signal);
        [[maybe_unused]] const ssize_t written = ::write(s_fds[0], &n, 1);
    }

    static inline int s_fds[2] = {-1, -1};
    std::function<void(int)> m_onSignal;
};


/// The console's language: --language, else the one last chosen from View → Language,
/// else the system's when the console speaks it, else English. False, with a message, for
/// a language the console does not speak.
bool startLanguage(const QString &requested)
{
    if (requested.isEmpty()) {
        coil::ui::applyLanguage(coil::ui::startupLanguage(QSettings().value(QLatin1String(coil::ui::kLanguageSetting)).toString()));
        return true;
    }
    if (coil::ui::applyLanguage(requested))
        return true;
    std::fprintf(stderr, "coilpilot: --language %s: not one of %s\n", qPrintable(requested),
                 qPrintable(coil::ui::languageCodes()));
    return false;
}

/// A language chosen in the console is the one it starts in next time.
void keepLanguageChoice(coil::ui::MainWindow &window)
{
    QObject::connect(&window, &coil::ui::MainWindow::languageChanged, &window,
                     [](const QString &code) { QSettings().setValue(QLatin1String(coil::ui::kLanguageSetting), code); });
}

int runConsole(int argc, char **argv)
{
    // QGuiApplication takes "-session ID" (and "--session") for the desktop's session
    // manager and removes it from the arguments. Ours is a recording: parse the command line
    // as given, and keep the pair away from Qt.
    QStringList arguments;
    std::vector<char *> qtArgv;
    for (int i = 0; i < argc; ++i) {
        arguments << QString::fromLocal8Bit(argv[i]);
        const bool ours = std::strcmp(argv[i], "--session") == 0 || std::strcmp(argv[i], "-session") == 0;
        if (ours && i + 1 < argc) {
            arguments << QString::fromLocal8Bit(argv[++i]);
            continue;
        }
        if (std::strncmp(argv[i], "--session=", 10) != 0)
            qtArgv.push_back(argv[i]);
    }
    qtArgv.push_back(nullptr);
    int qtArgc = int(qtArgv.size()) - 1;
    QApplication app(qtArgc, qtArgv.data());
    QApplication::setApplicationName(QStringLiteral("CoilPilot"));
    QApplication::setApplicationVersion(QStringLiteral(COILPILOT_VERSION));
    QApplication::setOrganizationName(QStringLiteral("CoilPilot"));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("CoilPilot, the bench console"));
    parser.addHelpOption();
    const coil::app::CommandSpec consoleOptions = coil::app::consoleSpec();
    const QCommandLineOption &profileOption = consoleOptions.option(QStringLiteral("profile"));
    const QCommandLineOption &seedOption = consoleOptions.option(QStringLiteral("seed"));
    const QCommandLineOption &landmarksOption = consoleOptions.option(QStringLiteral("landmarks"));
    const QCommandLineOption &anatomyOption = consoleOptions.option(QStringLiteral("anatomy"));
    const QCommandLineOption &sessionOption = consoleOptions.option(QStringLiteral("session"));
    const QCommandLineOption &noSessionOption = consoleOptions.option(QStringLiteral("no-session"));
    const QCommandLineOption &replayOption = consoleOptions.option(QStringLiteral("replay"));
    const QCommandLineOption &languageOption = consoleOptions.option(QStringLiteral("language"));
    const QCommandLineOption &igtlOption = consoleOptions.option(QStringLiteral("igtl"));
    const QCommandLineOption &igtlBindOption = consoleOptions.option(QStringLiteral("igtl-bind"));
    const QCommandLineOption &igtlLandmarksOption = consoleOptions.option(QStringLiteral("igtl-landmarks"));
    parser.addOptions(consoleOptions.options);
    if (!parser.parse(arguments)) {
        std::fprintf(stderr, "coilpilot: %s\n", qPrintable(parser.errorText()));
        return 2;
    }
    if (!startLanguage(parser.value(languageOption)))
        return 2;
    if (parser.isSet(replayOption)) {
        // A replay alone: no bench, nothing recorded, nothing that could move a robot.
        coil::ui::applyConsoleTheme(app);
        coil::ui::MainWindow window(coil::ui::probeOpenGl());
        keepLanguageChoice(window);
        auto replay = coil::app::ReplayController::open(parser.value(replayOption), window);
        if (!replay) {
            std::fprintf(stderr, "coilpilot: %s\n", replay.error().c_str());
            return 2;
        }
        window.resize(coil::ui::sizeOnScreen(&window, QSize(1280, 800))); // a replay's layout is not kept
        window.show();
        return QApplication::exec();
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

    // The stream to 3D Slicer, before anything is recorded: a port that is wrong or taken is
    // refused with nothing left behind. It outlives the console, which streams to it.
    std::unique_ptr<coil::devices::IgtlServer> broadcast;
    for (const QCommandLineOption *needsPort : {&igtlBindOption, &igtlLandmarksOption})
        if (parser.isSet(*needsPort) && !parser.isSet(igtlOption)) {
            std::fprintf(stderr, "coilpilot: --%s needs --igtl PORT\n", qPrintable(needsPort->names().first()));
            return 2;
        }
    const QString landmarkDevice = parser.value(igtlLandmarksOption);
    if (landmarkDevice.isEmpty() || landmarkDevice.toUtf8().size() > 20) {
        std::fprintf(stderr, "coilpilot: --igtl-landmarks %s: an OpenIGTLink device name has 1 to 20 characters\n",
                     qPrintable(coil::app::quotedOption(landmarkDevice.left(60))));
        return 2;
    }
    if (parser.isSet(igtlOption)) {
        // Loopback unless the operator opens it up: whoever connects sees the robot.
        QHostAddress bind(QHostAddress::LocalHost);
        if (parser.isSet(igtlBindOption) && !bind.setAddress(parser.value(igtlBindOption))) {
            std::fprintf(stderr, "coilpilot: --igtl-bind %s: not an IP address (127.0.0.1 this computer only, "
                                 "0.0.0.0 every network)\n",
                         qPrintable(parser.value(igtlBindOption).left(60)));
            return 2;
        }
        bool ok = false;
        const uint port = parser.value(igtlOption).toUInt(&ok);
        if (!ok || port < 1 || port > 65535) {
            std::fprintf(stderr, "coilpilot: --igtl %s: not a TCP port (1 to 65535)\n",
                         qPrintable(coil::app::quotedOption(parser.value(igtlOption))));
            return 2;
        }
        auto server = coil::devices::IgtlServer::listen(quint16(port), bind);
        if (!server) {
            std::fprintf(stderr, "coilpilot: %s\n", server.error().c_str());
            return 2;
        }
        broadcast = std::move(server).value();
    }

    // Every session is recorded unless the operator says not to: a file of its own, never
    // over another. A recording that cannot start is refused before anything moves.
    std::unique_ptr<coil::app::SessionRecorder> recorder;
    if (!parser.isSet(noSessionOption)) {
        const coil::devices::SessionInfo info = coil::app::sessionInfo(
            profile.value(), parser.value(profileOption), "console", false, parser.value(seedOption).toULongLong(), 0.0);
        QString sessionPath = parser.value(sessionOption);
        coil::Result<std::unique_ptr<coil::app::SessionRecorder>> started = coil::Error{};
        if (sessionPath.isEmpty()) {
            const QString folder = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation)
                                   + QStringLiteral("/sessions");
            QDir().mkpath(folder);
            const QString stem = folder + QStringLiteral("/")
                                 + QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"));
            // Two consoles started in one second: the recorder takes a name by creating its
            // file exclusively, so the one that finds its name taken tries the next.
            started = coil::Error{stem.toStdString() + "*.coilsession: no free name (100 taken this second)"};
            for (int n = 1; n <= 100; ++n) {
                sessionPath = n == 1 ? stem + QStringLiteral(".coilsession")
                                     : stem + QStringLiteral("-%1.coilsession").arg(n);
                if (QFileInfo::exists(sessionPath))
                    continue;
                started = coil::app::SessionRecorder::start(sessionPath, info);
                if (started || !QFileInfo::exists(sessionPath))
                    break;
            }
        } else {
            started = coil::app::SessionRecorder::start(sessionPath, info);
        }
        if (!started) {
            std::fprintf(stderr, "coilpilot: %s\n", started.error().c_str());
            return 2;
        }
        recorder = std::move(started).value();
    }
    // A console that refuses to start recorded nothing: its session file goes too.
    auto refuse = [&recorder](const std::string &message) {
        std::fprintf(stderr, "coilpilot: %s\n", message.c_str());
        if (recorder) {
            const QString file = recorder->path();
            recorder.reset();
            for (const char *suffix : {"", "-wal", "-shm"})
                QFile::remove(file + QLatin1String(suffix));
        }
        return 2;
    };

    coil::ui::applyConsoleTheme(app);
    coil::ui::MainWindow window(coil::ui::probeOpenGl());
    keepLanguageChoice(window);
    auto console = coil::app::ConsoleController::create(profile.value(), parser.value(seedOption).toULongLong(),
                                                        window, recorder.get());
    if (!console)
        return refuse(console.error());
    console.value()->setProfileSource(parser.value(profileOption));
    console.value()->setBroadcast(broadcast.get(), landmarkDevice.toStdString());
    if (broadcast && !broadcast->reachWarning().empty()) {
        // Bound where IPv4 clients cannot dial: said before anyone wonders why Slicer waits.
        std::fprintf(stderr, "coilpilot: warning: %s\n", broadcast->reachWarning().c_str());
        console.value()->warn("igtl", broadcast->reachWarning());
    }
    console.value()->setPath(path.value());
    if (parser.isSet(landmarksOption)) {
        auto landmarks = coil::app::readLandmarkFile(parser.value(landmarksOption));
        if (!landmarks)
            return refuse(landmarks.error());
        const std::string source = parser.value(landmarksOption).toStdString();
        if (auto loaded = console.value()->loadLandmarks(source, std::move(landmarks).value(),
                                                         profile.value().ctToBase);
            !loaded)
            return refuse(loaded.error());
    }
    if (parser.isSet(anatomyOption))
        console.value()->importAnatomy(parser.value(anatomyOption));
    console.value()->start();
    window.restoreLayout(QSettings());
    window.show();
    // Killed politely (a shutdown, the terminal closed, Ctrl-C): the robot is made safe and the
    // session closed before the process goes.
    QuitSignals quitSignals([&console](int signal) {
        console.value()->quitNow(QStringLiteral("quit on signal %1 (%2): stopping and venting")
                                     .arg(signal)
                                     .arg(QString::fromLocal8Bit(::strsignal(signal))));
    });
    const int status = QApplication::exec();
    QSettings settings;
    window.saveLayout(settings); // the panels as the operator left them, for the next session
    return status;
}

} // namespace

/// Every message but QStandardPaths' XDG_RUNTIME_DIR warning, as Qt would print it.
static void quietRuntimeDirWarning(QtMsgType type, const QMessageLogContext &context, const QString &message)
{
    if (message.startsWith(QLatin1String("QStandardPaths: XDG_RUNTIME_DIR not set")))
        return;
    std::fprintf(stderr, "%s\n", qPrintable(qFormatLogMessage(type, context, message)));
}

/// A command killed politely leaves no half-written temporary output behind; then it dies
/// of the signal as it would have (calibrate handles its own: the E-stop, then the vent).
extern "C" void removeTemporariesAndDie(int signal)
{
    coil::files::removeTemporaryOutputs();
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

int main(int argc, char **argv)
{
    using Command = int (*)(const QStringList &, QTextStream &, QTextStream &);
    for (const auto &[name, run] : {std::pair<const char *, Command>{"fit", coil::app::runFitCommand},
                                    std::pair<const char *, Command>{"trace", coil::app::runTraceCommand},
                                    std::pair<const char *, Command>{"implant", coil::app::runImplantCommand},
                                    std::pair<const char *, Command>{"measure", coil::app::runMeasureCommand},
                                    std::pair<const char *, Command>{"replay", coil::app::runReplayCommand},
                                    std::pair<const char *, Command>{"report", coil::app::runReportCommand},
                                    std::pair<const char *, Command>{"probe", coil::app::runProbeCommand},
                                    std::pair<const char *, Command>{"calibrate", coil::app::runCalibrateCommand}}) {
        if (argc >= 2 && std::strcmp(argv[1], name) == 0) {
            // Commands that draw figures paint with fonts, which needs a QGuiApplication; they
            // need no display (the offscreen platform).
            const bool paints = std::strcmp(name, "calibrate") == 0 || std::strcmp(name, "report") == 0;
            // The arguments as given: QGuiApplication takes its own (-session, -platform, …)
            // out of argv, and --session is ours.
            QStringList arguments;
            for (int i = 2; i < argc; ++i)
                arguments << QString::fromLocal8Bit(argv[i]);
            // COMMAND --help (calibrate KIND --help): its options, from the same declaration as its parser.
            if (arguments.contains(QLatin1String("--help")) || arguments.contains(QLatin1String("-h"))) {
                QString command = QString::fromLatin1(name);
                if (command == QLatin1String("calibrate") && !arguments.isEmpty()
                    && coil::app::findCommandSpec(command + QLatin1Char(' ') + arguments.front()))
                    command += QLatin1Char(' ') + arguments.front();
                std::fputs(qPrintable(coil::app::commandHelpText(command)), stdout);
                return 0;
            }
            if (paints && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
                qputenv("QT_QPA_PLATFORM", "offscreen");
            // Off a desktop session the platform plugin warns that XDG_RUNTIME_DIR is not set
            // (and uses a private folder in /tmp): nothing a command's user needs to read.
            const QtMessageHandler previous = paints ? qInstallMessageHandler(quietRuntimeDirWarning) : nullptr;
            std::unique_ptr<QCoreApplication> application = paints ? std::make_unique<QGuiApplication>(argc, argv)
                                                                   : std::make_unique<QCoreApplication>(argc, argv);
            if (paints)
                qInstallMessageHandler(previous);
            QCoreApplication::setApplicationName(QStringLiteral("CoilPilot"));
            QCoreApplication::setOrganizationName(QStringLiteral("CoilPilot")); // the console's settings
            QCoreApplication::setApplicationVersion(QStringLiteral(COILPILOT_VERSION));
            if (std::strcmp(name, "calibrate") != 0)
                for (int s : {SIGTERM, SIGINT, SIGHUP})
                    std::signal(s, removeTemporariesAndDie);
            QTextStream out(stdout);
            QTextStream err(stderr);
            return run(arguments, out, err);
        }
    }
    if (argc >= 2 && (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "-v") == 0)) {
        std::printf("coilpilot %s\n", COILPILOT_VERSION);
        return 0;
    }
    if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
        std::fputs(qPrintable(coil::app::usageText()), stdout);
        return 0;
    }
    if (argc >= 2 && std::strcmp(argv[1], "help") == 0) {
        QStringList arguments;
        for (int i = 2; i < argc; ++i)
            arguments << QString::fromLocal8Bit(argv[i]);
        QTextStream out(stdout);
        QTextStream err(stderr);
        return coil::app::runHelpCommand(arguments, out, err);
    }
    if (argc >= 2 && argv[1][0] != '-') {
        std::fprintf(stderr, "coilpilot: %s is not a command (fit, trace, implant, measure, replay, report, probe, calibrate, help; see coilpilot --help)\n",
                     coil::quote(argv[1], '\'').c_str());
        return 2;
    }
    return runConsole(argc, argv);
}
