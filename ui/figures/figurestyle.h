// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The one style of CoilPilot's figures and charts: the report's figures (ui/figures/figure.h), the
// calibration plots and the console's strip charts. Okabe–Ito colours, told apart with
// every common colour-vision deficiency; each chamber keeps its colour everywhere.

#include <QColor>
#include <QFont>

namespace coil::ui::style {

inline const QColor kBlue(0x00, 0x72, 0xB2);
inline const QColor kOrange(0xE6, 0x9F, 0x00);
inline const QColor kVermilion(0xD5, 0x5E, 0x00);
inline const QColor kGreen(0x00, 0x9E, 0x73);
inline const QColor kPurple(0xCC, 0x79, 0xA7);
inline const QColor kSky(0x56, 0xB4, 0xE9);
inline const QColor kYellow(0xF0, 0xE4, 0x42);
inline const QColor kGrey(0x99, 0x99, 0x99);
inline const QColor kBlack(0x00, 0x00, 0x00);

/// Chamber i (0, 1, 2): the same in the console's pressure chart and every report figure.
/// Sky blue rather than blue for chamber 3: it reads on the console's dark ground too.
inline QColor chamberColour(int i)
{
    switch (i) {
    case 0: return kVermilion;
    case 1: return kGreen;
    default: return kSky;
    }
}

// The roles a figure's series play.
inline const QColor kPath = kGrey;        ///< the planned path
inline const QColor kTrueTip = kBlue;     ///< the tip as it was (ground truth)
inline const QColor kTrackedTip = kOrange; ///< the tip as the tracker saw it
inline const QColor kError = kSky;        ///< tip error
inline const QColor kLimit = kVermilion;  ///< a safety limit (the 5.5 N damage line)
inline const QColor kTorque = kOrange;
inline const QColor kContact = kPurple;

/// The figures' type: DejaVu Sans (Debian's fonts-dejavu-core), in pixels.
inline QFont figureFont(int pixelSize)
{
    QFont f(QStringLiteral("DejaVu Sans"));
    f.setPixelSize(pixelSize);
    return f;
}
inline constexpr int kTickPx = 12;
inline constexpr int kTitlePx = 13;
inline constexpr int kHeadingPx = 15;

} // namespace coil::ui::style
