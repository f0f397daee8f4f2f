// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/devicesetupdialog.h"

#include <QComboBox>
#include <QEvent>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSaveFile>
#include <QVBoxLayout>

namespace coil::ui {

namespace {

const char *kNone = "none";

QString roleName(const QString &role)
{
    if (role == QLatin1String("pressure"))
        return DeviceSetupDialog::tr("Pump controller");
    if (role == QLatin1String("tracker"))
        return DeviceSetupDialog::tr("Tracker");
    if (role == QLatin1String("torque"))
        return DeviceSetupDialog::tr("Torque handle");
    return DeviceSetupDialog::tr("Motile plate");
}

} // namespace

const QStringList &DeviceSetupDialog::roles()
{
    static const QStringList all = {QStringLiteral("pressure"), QStringLiteral("tracker"), QStringLiteral("torque"),
                                    QStringLiteral("stage")};
    return all;
}

DeviceSetupDialog::DeviceSetupDialog(const QByteArray &profileJson, std::map<QString, QStringList> drivers,
                                     ProfileCheck check, QWidget *parent)
    : QDialog(parent), m_original(profileJson), m_check(std::move(check))
{
    setObjectName(QStringLiteral("deviceSetupDialog"));
    auto *layout = new QVBoxLayout(this);
    auto *grid = new QGridLayout;
    const QJsonObject devices = QJsonDocument::fromJson(profileJson).object().value(QLatin1String("devices")).toObject();
    int r = 0;
    for (const QString &role : roles()) {
        Row row{role, new QLabel, new QComboBox, new QLineEdit, new QPushButton, new QLabel};
        const bool required = role == QLatin1String("pressure") || role == QLatin1String("tracker");
        if (!required)
            row.driver->addItem(QLatin1String(kNone));
        row.driver->addItems(drivers[role]);
        QJsonObject spec = devices.value(role).toObject();
        const QString driver = spec.take(QLatin1String("driver")).toString();
        row.driver->setCurrentText(driver.isEmpty() ? QLatin1String(kNone) : driver);
        row.settings->setText(QString::fromUtf8(QJsonDocument(spec).toJson(QJsonDocument::Compact)));
        row.driver->setObjectName(QStringLiteral("driver_") + role);
        row.settings->setObjectName(QStringLiteral("settings_") + role);
        row.test->setObjectName(QStringLiteral("test_") + role);
        row.result->setObjectName(QStringLiteral("result_") + role);
        row.result->setWordWrap(true);
        row.result->setTextInteractionFlags(Qt::TextSelectableByMouse);
        row.settings->setMinimumWidth(320);
        grid->addWidget(row.label, r, 0);
        grid->addWidget(row.driver, r, 1);
        grid->addWidget(row.settings, r, 2);
        grid->addWidget(row.test, r, 3);
        grid->addWidget(row.result, r + 1, 1, 1, 3);
        connect(row.test, &QPushButton::clicked, this, [this, role] {
            auto profile = editedProfile();
            if (!profile) {
                showTestResult(role, QString::fromStdString(profile.error()), false);
                return;
            }
            for (Row &x : m_rows)
                if (x.role == role) {
                    x.result->setText(tr("Testing…"));
                    x.test->setEnabled(false);
                }
            emit testRequested(role, profile.value());
        });
        m_rows.push_back(row);
        r += 2;
    }
    layout->addLayout(grid);
    m_note = new QLabel;
    m_note->setWordWrap(true);
    layout->addWidget(m_note);
    m_status = new QLabel;
    m_status->setObjectName(QStringLiteral("setupStatus"));
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    auto *buttons = new QHBoxLayout;
    m_save = new QPushButton;
    m_save->setObjectName(QStringLiteral("saveProfile"));
    m_close = new QPushButton;
    buttons->addStretch(1);
    buttons->addWidget(m_save);
    buttons->addWidget(m_close);
    layout->addLayout(buttons);
    connect(m_close, &QPushButton::clicked, this, &QDialog::reject);
    connect(m_save, &QPushButton::clicked, this, [this] {
        if (auto profile = editedProfile(); !profile) {
            setStatus(QString::fromStdString(profile.error()), true);
            return;
        }
        const QString path = QFileDialog::getSaveFileName(this, tr("Save bench profile"), QStringLiteral("bench.json"),
                                                          tr("Bench profile (*.json)"));
        if (!path.isEmpty())
            saveTo(path);
    });
    retranslate();
}

void DeviceSetupDialog::retranslate()
{
    setWindowTitle(tr("Set up devices"));
    for (Row &row : m_rows) {
        row.label->setText(roleName(row.role));
        row.test->setText(tr("Test"));
        row.test->setToolTip(tr("Connect this device alone and stream it for a second"));
        row.settings->setPlaceholderText(tr("settings, as JSON: {\"port\": \"/dev/ttyACM0\"}"));
    }
    m_note->setText(tr("The console keeps the bench it started with. A saved profile is used from the next start "
                       "(coilpilot --profile FILE); run coilpilot probe FILE to check the whole bench first."));
    m_save->setText(tr("Save as…"));
    m_close->setText(tr("Close"));
}

void DeviceSetupDialog::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QDialog::changeEvent(event);
}

Result<QByteArray> DeviceSetupDialog::editedProfile() const
{
    QJsonParseError parseError{};
    QJsonObject root = QJsonDocument::fromJson(m_original, &parseError).object();
    if (parseError.error != QJsonParseError::NoError)
        return Error{"the profile itself does not parse: " + parseError.errorString().toStdString()};
    QJsonObject devices;
    for (const Row &row : m_rows) {
        const QString driver = row.driver->currentText();
        if (driver == QLatin1String(kNone))
            continue;
        const QString text = row.settings->text().trimmed();
        QJsonObject spec;
        if (!text.isEmpty()) {
            QJsonParseError e{};
            const QJsonDocument doc = QJsonDocument::fromJson(text.toUtf8(), &e);
            if (e.error != QJsonParseError::NoError || !doc.isObject())
                return Error{"devices." + row.role.toStdString() + " settings are not a JSON object"
                             + (e.error != QJsonParseError::NoError
                                    ? " (" + e.errorString().toStdString() + " at character " + std::to_string(e.offset + 1) + ")"
                                    : std::string())};
            spec = doc.object();
        }
        spec[QStringLiteral("driver")] = driver;
        devices[row.role] = spec;
    }
    root[QStringLiteral("devices")] = devices;
    const QByteArray json = QJsonDocument(root).toJson(QJsonDocument::Indented);
    if (m_check)
        if (Status s = m_check(json); !s)
            return Error{s.error()};
    return json;
}

void DeviceSetupDialog::showTestResult(const QString &role, const QString &text, bool ok)
{
    for (Row &row : m_rows) {
        if (row.role != role)
            continue;
        row.result->setText(text);
        row.result->setProperty("severity", ok ? QStringLiteral("ok") : QStringLiteral("warning"));
        row.test->setEnabled(true);
    }
}

void DeviceSetupDialog::setStatus(const QString &text, bool problem)
{
    m_status->setText(text);
    m_status->setProperty("severity", problem ? QStringLiteral("warning") : QString());
}

bool DeviceSetupDialog::saveTo(const QString &path)
{
    auto profile = editedProfile();
    if (!profile) {
        setStatus(QString::fromStdString(profile.error()), true);
        return false;
    }
    QSaveFile out(path);
    if (!out.open(QIODevice::WriteOnly) || out.write(profile.value()) != profile.value().size() || !out.commit()) {
        setStatus(tr("%1: cannot write: %2").arg(path, out.errorString()), true);
        return false;
    }
    setStatus(tr("Saved to %1. Start the console with it to use these devices.").arg(path), false);
    return true;
}

} // namespace coil::ui
