// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/replaybar.h"

#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>

#include <algorithm>

namespace coil::ui {

namespace {

QString clock(Timestamp t)
{
    const double s = std::max(0.0, seconds(t));
    return QStringLiteral("%1:%2").arg(int(s) / 60, 2, 10, QLatin1Char('0')).arg(s - 60 * (int(s) / 60), 4, 'f', 1, QLatin1Char('0'));
}

constexpr qint64 kNsPerMs = 1'000'000;

} // namespace

ReplayBar::ReplayBar(QWidget *parent)
    : QWidget(parent), m_play(new QPushButton(this)), m_timeline(new QSlider(Qt::Horizontal, this)),
      m_time(new QLabel(this)), m_speed(new QComboBox(this)), m_events(new QComboBox(this)),
      m_previous(new QPushButton(this)), m_next(new QPushButton(this))
{
    setObjectName(QStringLiteral("replayBar"));
    m_play->setObjectName(QStringLiteral("replayPlay"));
    m_timeline->setObjectName(QStringLiteral("replayTimeline"));
    m_time->setObjectName(QStringLiteral("replayTime"));
    m_speed->setObjectName(QStringLiteral("replaySpeed"));
    m_events->setObjectName(QStringLiteral("replayEvents"));
    m_previous->setObjectName(QStringLiteral("replayPreviousEvent"));
    m_next->setObjectName(QStringLiteral("replayNextEvent"));
    m_play->setShortcut(QKeySequence(Qt::Key_Space));
    m_events->setMinimumContentsLength(26);
    m_events->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    for (std::size_t i = 0; i < std::size(kSpeeds); ++i)
        m_speed->addItem(QString());
    m_speed->setCurrentIndex(2);

    auto *row = new QHBoxLayout(this);
    row->setContentsMargins(6, 2, 6, 2);
    row->addWidget(m_play);
    row->addWidget(m_timeline, 1);
    row->addWidget(m_time);
    row->addWidget(m_speed);
    row->addWidget(m_previous);
    row->addWidget(m_events);
    row->addWidget(m_next);

    connect(m_play, &QPushButton::clicked, this, [this] { emit playRequested(!m_playing); });
    connect(m_timeline, &QSlider::valueChanged, this,
            [this](int ms) { emit seekRequested(m_first + Timestamp(qint64(ms) * kNsPerMs)); });
    connect(m_speed, &QComboBox::currentIndexChanged, this, [this] { emit speedChanged(speed()); });
    connect(m_events, &QComboBox::activated, this, [this](int i) {
        if (i >= 0 && i < int(m_marks.size()))
            emit seekRequested(m_marks[std::size_t(i)].time);
    });
    connect(m_previous, &QPushButton::clicked, this, [this] { jump(-1); });
    connect(m_next, &QPushButton::clicked, this, [this] { jump(+1); });
    setPosition({});
    retranslate();
}

void ReplayBar::retranslate()
{
    m_play->setText(m_playing ? tr("Pause") : tr("Play"));
    m_play->setToolTip(tr("Play or pause (Space)"));
    m_previous->setText(tr("◀ Event"));
    m_next->setText(tr("Event ▶"));
    m_timeline->setToolTip(tr("Drag to scrub through the session"));
    m_events->setToolTip(tr("Jump to a recorded event"));
    for (int i = 0; i < int(std::size(kSpeeds)); ++i)
        m_speed->setItemText(i, tr("%L1×", "playback speed").arg(kSpeeds[i]));
    m_speed->setToolTip(tr("Playback speed; the session's own time runs at this rate"));
}

void ReplayBar::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QWidget::changeEvent(event);
}

void ReplayBar::setSpan(Timestamp first, Timestamp last)
{
    m_first = first;
    m_last = std::max(first, last);
    const QSignalBlocker block(m_timeline);
    m_timeline->setRange(0, int((m_last - m_first).count() / kNsPerMs));
    m_timeline->setPageStep(10'000);
    setPosition(m_position);
}

void ReplayBar::setMarks(std::vector<ReplayMark> marks)
{
    m_marks = std::move(marks);
    const QSignalBlocker block(m_events);
    m_events->clear();
    for (const ReplayMark &m : m_marks)
        m_events->addItem(clock(m.time - m_first) + QStringLiteral("  ") + m.label);
    m_previous->setEnabled(!m_marks.empty());
    m_next->setEnabled(!m_marks.empty());
}

void ReplayBar::setPosition(Timestamp t)
{
    m_position = t;
    {
        const QSignalBlocker block(m_timeline);
        m_timeline->setValue(int((t - m_first).count() / kNsPerMs));
    }
    m_time->setText(clock(t - m_first) + QStringLiteral(" / ") + clock(m_last - m_first));
}

void ReplayBar::setPlaying(bool playing)
{
    m_playing = playing;
    retranslate();
}

double ReplayBar::speed() const
{
    return kSpeeds[std::clamp(m_speed->currentIndex(), 0, int(std::size(kSpeeds)) - 1)];
}

void ReplayBar::jump(int direction)
{
    // The first event after (or the last before) where we are, a millisecond's grace so
    // that pressing again moves on.
    const Timestamp grace = Timestamp(kNsPerMs);
    if (direction > 0) {
        for (std::size_t i = 0; i < m_marks.size(); ++i)
            if (m_marks[i].time > m_position + grace) {
                m_events->setCurrentIndex(int(i));
                emit seekRequested(m_marks[i].time);
                return;
            }
    } else {
        for (std::size_t i = m_marks.size(); i-- > 0;)
            if (m_marks[i].time < m_position - grace) {
                m_events->setCurrentIndex(int(i));
                emit seekRequested(m_marks[i].time);
                return;
            }
    }
}

} // namespace coil::ui
