// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"

#include <QWidget>

#include <vector>

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;

namespace coil::ui {

/// One event on the replay timeline, for the jump list.
struct ReplayMark {
    Timestamp time{};
    QString label;
};

/// The replay transport: play / pause, the timeline (scrub it), the speed (0.25× to 16×),
/// and jumps to the recorded events (the list, previous and next). Shows what it is told;
/// emits intents. GUI thread.
class ReplayBar : public QWidget {
    Q_OBJECT
public:
    static constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};

    explicit ReplayBar(QWidget *parent = nullptr);

    void setSpan(Timestamp first, Timestamp last);
    void setMarks(std::vector<ReplayMark> marks);
    void setPosition(Timestamp t);
    void setPlaying(bool playing);
    double speed() const;
    const std::vector<ReplayMark> &marks() const { return m_marks; }

signals:
    void playRequested(bool play);
    void seekRequested(coil::Timestamp t);
    void speedChanged(double speed);

protected:
    void changeEvent(QEvent *event) override;

private:
    void jump(int direction);
    void retranslate();

    QPushButton *m_play;
    QSlider *m_timeline;
    QLabel *m_time;
    QComboBox *m_speed;
    QComboBox *m_events;
    QPushButton *m_previous;
    QPushButton *m_next;
    Timestamp m_first{};
    Timestamp m_last{};
    Timestamp m_position{};
    bool m_playing = false;
    std::vector<ReplayMark> m_marks;
};

} // namespace coil::ui
