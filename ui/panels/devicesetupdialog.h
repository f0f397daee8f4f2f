// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <QByteArray>
#include <QDialog>
#include <QStringList>

#include <functional>
#include <map>
#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace coil::ui {

/// File → Set up devices: the bench profile's devices, one row per role — the driver,
/// its settings (the rest of the device's JSON object), a Test that connects that device
/// alone and streams it for a second, and what the test found — and Save as…, which writes
/// the profile with the devices as edited. The console keeps its bench: a saved profile is
/// used from the next start. Knows no device: the app tests and checks. GUI thread.
class DeviceSetupDialog : public QDialog {
    Q_OBJECT
public:
    /// Checks a whole profile (the app's parser); the error names the field.
    using ProfileCheck = std::function<Status(const QByteArray &profileJson)>;

    DeviceSetupDialog(const QByteArray &profileJson, std::map<QString, QStringList> drivers, ProfileCheck check,
                      QWidget *parent = nullptr);

    /// The profile with the devices as edited, checked; the error names the role or field.
    Result<QByteArray> editedProfile() const;
    /// What a test of `role` found, shown in its row.
    void showTestResult(const QString &role, const QString &text, bool ok);
    /// Writes the edited profile to `path` (also what Save as… does); false, with the reason
    /// shown, when it is not valid or cannot be written. Nothing is written half-way.
    bool saveTo(const QString &path);

    static const QStringList &roles();

signals:
    /// Test `role` as the edited profile describes it.
    void testRequested(const QString &role, const QByteArray &profileJson);

protected:
    void changeEvent(QEvent *event) override;

private:
    struct Row {
        QString role;
        QLabel *label;
        QComboBox *driver;
        QLineEdit *settings;
        QPushButton *test;
        QLabel *result;
    };
    void retranslate();
    void setStatus(const QString &text, bool problem);

    QByteArray m_original;
    ProfileCheck m_check;
    std::vector<Row> m_rows;
    QLabel *m_note;
    QLabel *m_status;
    QPushButton *m_save;
    QPushButton *m_close;
};

} // namespace coil::ui
