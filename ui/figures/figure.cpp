// SPDX-License-Identifier: BSD-3-Clause
#include "ui/figures/figure.h"

#include "core/format.h"

#include "ui/figures/figurestyle.h"
#include "ui/figures/plotaxes.h"

#include <QBuffer>
#include <QFontMetricsF>
#include <QJsonArray>
#include <QLocale>
#include <QPainter>
#include <QSvgGenerator>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace coil::ui::figure {

namespace {

const QColor kGrid(0xDD, 0xDD, 0xDD);
const QColor kLegendGround(0xFF, 0xFF, 0xFF, 0xD8);
const QColor kLegendEdge(0xBB, 0xBB, 0xBB);
const QColor kLabelInk(0x33, 0x33, 0x33);

constexpr double kPadPx = 6.0; // around each panel's cell and the figure's title
constexpr double kTickPx = 4.0; // a tick mark's length, outside the frame
constexpr double kTickGapPx = 3.0; // between a tick mark and its number
constexpr int kTicks = 6; // about this many ticks per axis
constexpr int kSpanAlpha = 50; // a span's band over the data
constexpr double kBarFill = 0.6; // of the least spacing between bars
constexpr double kCapFill = 0.4; // an error whisker's caps, of the bar's width
constexpr double kPointsPerColumn = 4.0; // more than this per frame pixel: decimate
constexpr double kMinStepPx = 0.5; // a path's kept points are at least this far apart
constexpr double kPieceLengthPx = 200.0; // a path is drawn in pieces of about this length
constexpr std::size_t kPiecePoints = 128; // or of this many points
constexpr int kLegendMinPx = 7; // the legend's type shrinks to this before it overflows
constexpr double kLegendMarginPx = 6.0;
constexpr double kLegendPadPx = 5.0;
constexpr double kLegendSamplePx = 22.0;
constexpr double kLegendGapPx = 6.0;
constexpr double kLegendRowGapPx = 2.0;

const std::array<QColor, 7> kCycle { style::kBlue,      style::kOrange, style::kGreen,
                                     style::kVermilion, style::kPurple, style::kSky,
                                     style::kGrey };

QFont headingFont()
{
    QFont f = style::figureFont(style::kHeadingPx);
    f.setBold(true);
    return f;
}

QFont panelTitleFont()
{
    QFont f = style::figureFont(style::kTitlePx);
    f.setBold(true);
    return f;
}

QFont axisTitleFont()
{
    return style::figureFont(style::kTitlePx);
}

QFont tickFont()
{
    return style::figureFont(style::kTickPx);
}

bool isFinite(const QPointF &p)
{
    return std::isfinite(p.x()) && std::isfinite(p.y());
}

QColor orDefault(const QColor &colour, const QColor &fallback)
{
    return colour.isValid() ? colour : fallback;
}

QColor seriesColour(const Panel &panel, std::size_t i)
{
    return orDefault(panel.series[i].colour, kCycle[i % kCycle.size()]);
}

QPen seriesPen(const Series &s, const QColor &colour)
{
    return QPen(colour, s.widthPx, s.dashed ? Qt::DashLine : Qt::SolidLine,
                s.dashed ? Qt::FlatCap : Qt::RoundCap, Qt::RoundJoin);
}

/// What a panel's content covers, finite values only.
struct Extent {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double v)
    {
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    bool empty() const { return !(hi >= lo); }
};

struct Interval {
    double lo = 0.0;
    double hi = 1.0;
    double span() const { return hi - lo; }
};

/// The nice step after `step`: 1 → 2 → 5 → 10.
double nextStep(double step)
{
    const double magnitude = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double m = step / magnitude;
    return (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * magnitude;
}

/// The width of a panel's bars in data units.
double barWidth(const std::vector<Bar> &bars)
{
    std::vector<double> xs;
    for (const Bar &b : bars)
        if (std::isfinite(b.x))
            xs.push_back(b.x);
    std::sort(xs.begin(), xs.end());
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < xs.size(); ++i)
        if (xs[i] > xs[i - 1])
            least = std::min(least, xs[i] - xs[i - 1]);
    return kBarFill * (std::isfinite(least) ? least : 1.0);
}

std::pair<Extent, Extent> contentExtent(const Panel &panel)
{
    Extent x, y;
    for (const Series &s : panel.series)
        for (const QPointF &p : s.points)
            if (isFinite(p)) {
                x.add(p.x());
                y.add(p.y());
            }
    for (const Circle &c : panel.circles)
        if (isFinite(c.centre) && std::isfinite(c.radius)) {
            const double r = std::abs(c.radius);
            x.add(c.centre.x() - r);
            x.add(c.centre.x() + r);
            y.add(c.centre.y() - r);
            y.add(c.centre.y() + r);
        }
    const double halfBar = barWidth(panel.bars) / 2.0;
    for (const Bar &b : panel.bars) {
        if (!std::isfinite(b.x))
            continue;
        x.add(b.x - halfBar);
        x.add(b.x + halfBar);
        y.add(0.0);
        y.add(b.value);
        if (b.low)
            y.add(*b.low);
        if (b.high)
            y.add(*b.high);
    }
    for (const Rule &r : panel.rules)
        (r.orientation == Qt::Vertical ? x : y).add(r.at);
    for (const Span &s : panel.spans) {
        x.add(s.x0);
        x.add(s.x1);
    }
    return { x, y };
}

/// The axis' range: the caller's fixed ends, the rest from the content rounded out to whole
/// ticks; never empty.
Interval resolve(const Extent &content, std::optional<double> fixedLo,
                 std::optional<double> fixedHi)
{
    const bool hasLo = fixedLo && std::isfinite(*fixedLo);
    const bool hasHi = fixedHi && std::isfinite(*fixedHi);
    if (!hasLo && !hasHi && content.empty())
        return { 0.0, 1.0 };
    double lo = hasLo ? *fixedLo : content.lo;
    double hi = hasHi ? *fixedHi : content.hi;
    if (!std::isfinite(lo))
        lo = hi - 1.0;
    if (!std::isfinite(hi))
        hi = lo + 1.0;
    if (hasLo && hasHi && lo > hi)
        std::swap(lo, hi);
    if (!(hi > lo)) {
        // All content at one value, or all of it beyond the one fixed end.
        if (hasLo && !hasHi) {
            hi = lo + 1.0;
        } else if (hasHi && !hasLo) {
            lo = hi - 1.0;
        } else {
            lo -= 0.5;
            hi += 0.5;
        }
    }
    const double step = plot::niceStep(hi - lo, kTicks);
    if (!hasLo)
        lo = std::floor(lo / step + 1e-9) * step;
    if (!hasHi)
        hi = std::ceil(hi / step - 1e-9) * step;
    return { lo, hi };
}

/// Grows the smaller range about its centre so that a unit is as long across as up.
void fitAspect(Interval &x, Interval &y, const QRectF &frame)
{
    const double xPerUnit = frame.width() / x.span();
    const double yPerUnit = frame.height() / y.span();
    auto grow = [](Interval &r, double span) {
        const double centre = (r.lo + r.hi) / 2.0;
        r = { centre - span / 2.0, centre + span / 2.0 };
    };
    if (xPerUnit > yPerUnit)
        grow(x, frame.width() / yPerUnit);
    else if (yPerUnit > xPerUnit)
        grow(y, frame.height() / xPerUnit);
}

struct Tick {
    double at = 0.0;
    QString label;
};

/// The ticks at multiples of `step` in `range`, numbered compactly (no "-0", no trailing
/// zeros: "0", "0.5", "1") in `locale`'s format, without group separators.
std::vector<Tick> ticksAt(const Interval &range, double step, QLocale locale)
{
    std::vector<Tick> ticks;
    const double first = std::ceil(range.lo / step - 1e-9);
    const double last = std::floor(range.hi / step + 1e-9);
    if (!(last - first < 1000.0))
        return ticks;
    double largest = 0.0;
    for (double k = first; k <= last; k += 1.0) {
        double at = k * step;
        if (std::abs(at) < step * 1e-6)
            at = 0.0;
        largest = std::max(largest, std::abs(at));
        ticks.push_back({ at, {} });
    }
    locale.setNumberOptions(QLocale::OmitGroupSeparator);
    const QString point = locale.decimalPoint();
    const QString zero = locale.zeroDigit();
    const bool fixed = step >= 1e-4 && largest < 1e7;
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    const int digits = std::clamp(
        int(std::floor(std::log10(std::max(largest, step))) - std::floor(std::log10(step) + 1e-9))
            + 1,
        1, 15);
    for (Tick &t : ticks) {
        if (!fixed) {
            t.label = locale.toString(t.at, 'g', digits);
            continue;
        }
        t.label = locale.toString(t.at, 'f', decimals);
        if (t.label.contains(point)) {
            while (t.label.endsWith(zero))
                t.label.chop(zero.size());
            if (t.label.endsWith(point))
                t.label.chop(point.size());
        }
    }
    return ticks;
}

/// The ticks for an axis `lengthPx` long, their numbers not overlapping.
std::vector<Tick> chooseTicks(const Interval &range, double lengthPx, Qt::Orientation along,
                              const QFontMetricsF &fm, const QLocale &locale, double minStep = 0.0)
{
    double step = std::max(plot::niceStep(range.span(), kTicks), minStep);
    std::vector<Tick> ticks;
    for (int attempt = 0; attempt < 16; ++attempt, step = nextStep(step)) {
        ticks = ticksAt(range, step, locale);
        double needPx = fm.height() + 2.0;
        if (along == Qt::Horizontal) {
            needPx = 0.0;
            for (const Tick &t : ticks)
                needPx = std::max(needPx, fm.horizontalAdvance(t.label) + 8.0);
        }
        if (ticks.size() <= 2 || lengthPx * step / range.span() >= needPx)
            break;
    }
    return ticks;
}

double widest(const std::vector<Tick> &ticks, const QFontMetricsF &fm)
{
    double w = 0.0;
    for (const Tick &t : ticks)
        w = std::max(w, fm.horizontalAdvance(t.label));
    return w;
}

struct LegendEntry {
    std::size_t series = 0;
    QRectF text; // where its label goes, wrapped as `flags` says
    int flags = 0;
    QPointF sample; // the centre of its sample line or marker
};

struct Legend {
    QRectF box;
    int fontPx = style::kTickPx;
    std::vector<LegendEntry> entries;
};

/// Where everything of a panel goes: what paint() draws and layout() reports.
struct PanelGeometry {
    PanelLayout axes;
    QRectF inner; // the cell less its padding
    QRectF title;
    std::vector<Tick> xTicks, yTicks;
    double yLabelsPx = 0.0; // the y numbers' column width
    QRectF xTitle;
    QRectF yTitle; // before its turn by -90° about its left-centre: x along the frame
    bool yTitleAcross = false; // too long for the frame's height (a thin strip): drawn level, yTitle as it is
    Legend legend;
    std::vector<QRectF> ruleLabels; // per rule: where its label goes (empty: none, or off the frame)
};

struct Arrangement {
    QRectF title;
    std::vector<PanelGeometry> panels;
};

/// The legend in the frame's top-right corner (bottom-right: legendBelow): its type shrinks,
/// and labels wrap, until it fits; a label is never cut short.
Legend arrangeLegend(const Panel &panel, const QRectF &frame)
{
    Legend legend;
    std::vector<std::size_t> labelled;
    for (std::size_t i = 0; i < panel.series.size(); ++i)
        if (!panel.series[i].label.isEmpty())
            labelled.push_back(i);
    if (labelled.empty())
        return legend;
    const double textRoom = std::max(1.0,
                                     frame.width() - 2 * kLegendMarginPx - 2 * kLegendPadPx
                                         - kLegendSamplePx - kLegendGapPx);
    const double heightRoom = frame.height() - 2 * kLegendMarginPx - 2 * kLegendPadPx;
    double textWidth = 0.0, height = 0.0;
    for (int px = style::kTickPx; px >= kLegendMinPx; --px) {
        const QFontMetricsF fm(style::figureFont(px));
        legend.fontPx = px;
        legend.entries.clear();
        textWidth = height = 0.0;
        bool fits = true;
        for (std::size_t i : labelled) {
            const QString &label = panel.series[i].label;
            const double room = std::min(fm.horizontalAdvance(label) + 1.0, textRoom);
            int flags = Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap;
            QRectF r = fm.boundingRect(QRectF(0, 0, room, 1e6), flags, label);
            if (r.width() > room + 0.5) {
                // A word wider than the room: break it anywhere rather than cut it.
                flags = Qt::AlignLeft | Qt::AlignTop | Qt::TextWrapAnywhere;
                r = fm.boundingRect(QRectF(0, 0, room, 1e6), flags, label);
            }
            fits = fits && r.width() <= textRoom + 0.5;
            if (!legend.entries.empty())
                height += kLegendRowGapPx;
            const double rowHeight = std::max(r.height(), fm.height());
            legend.entries.push_back({ i, QRectF(0, height, room, rowHeight), flags,
                                       QPointF(0, height + fm.height() / 2.0) });
            height += rowHeight;
            textWidth = std::max(textWidth, std::min(r.width(), room));
        }
        if (fits && height <= heightRoom)
            break;
    }
    const QSizeF size(2 * kLegendPadPx + kLegendSamplePx + kLegendGapPx + textWidth,
                      2 * kLegendPadPx + height);
    legend.box = QRectF(QPointF(frame.right() - kLegendMarginPx - size.width(),
                                panel.legendBelow ? frame.bottom() - kLegendMarginPx - size.height()
                                                  : frame.top() + kLegendMarginPx),
                        size);
    const QPointF textOrigin = legend.box.topLeft()
        + QPointF(kLegendPadPx + kLegendSamplePx + kLegendGapPx, kLegendPadPx);
    const QPointF sampleOrigin
        = legend.box.topLeft() + QPointF(kLegendPadPx + kLegendSamplePx / 2.0, kLegendPadPx);
    for (LegendEntry &e : legend.entries) {
        e.text.translate(textOrigin);
        e.sample += sampleOrigin;
    }
    return legend;
}

bool clipSegment(const QRectF &r, QPointF &a, QPointF &b);

/// A legend outside the frame may take at most this share of the panel's width.
constexpr double kMaxLegendOutside = 0.3;

/// Moves a legend, its entries with it, so that its box's top-left is at `to`.
void moveLegend(Legend &legend, QPointF to)
{
    const QPointF by = to - legend.box.topLeft();
    legend.box.translate(by);
    for (LegendEntry &e : legend.entries) {
        e.text.translate(by);
        e.sample += by;
    }
}

/// How much of the panel's content falls in `box` (figure pixels): the points and segments
/// of its series, its spans, bars, circles and reference lines. 0: the box is clear.
std::size_t inkIn(const Panel &panel, const PanelLayout &axes, const QRectF &box)
{
    std::size_t ink = 0;
    auto segment = [&](QPointF a, QPointF b, const QRectF &r) {
        if (isFinite(a) && isFinite(b) && clipSegment(r, a, b))
            ++ink;
    };
    for (const Series &s : panel.series) {
        const double reach = s.kind == Series::Kind::Points ? 1.5 * s.widthPx + 1.0 : s.widthPx / 2.0 + 1.0;
        const QRectF r = box.adjusted(-reach, -reach, reach, reach);
        QPointF previous;
        bool havePrevious = false;
        for (const QPointF &p : s.points) {
            if (!isFinite(p)) {
                havePrevious = false;
                continue;
            }
            const QPointF px = axes.toPixel(p.x(), p.y());
            if (r.contains(px))
                ++ink;
            if (havePrevious && s.kind == Series::Kind::Line) {
                segment(previous, px, r);
            } else if (havePrevious && s.kind == Series::Kind::Steps) {
                segment(previous, QPointF(px.x(), previous.y()), r);
                segment(QPointF(px.x(), previous.y()), px, r);
            }
            previous = px;
            havePrevious = true;
        }
    }
    for (const Span &sp : panel.spans) {
        const double a = axes.toPixel(sp.x0, axes.y0).x(), b = axes.toPixel(sp.x1, axes.y0).x();
        if (std::max(a, b) >= box.left() && std::min(a, b) <= box.right())
            ++ink;
    }
    const double halfBar = barWidth(panel.bars) / 2.0;
    for (const Bar &bar : panel.bars) {
        const QRectF r = QRectF(axes.toPixel(bar.x - halfBar, 0.0), axes.toPixel(bar.x + halfBar, bar.high.value_or(bar.value)))
                             .normalized();
        if (r.intersects(box))
            ++ink;
    }
    for (const Circle &c : panel.circles) {
        if (!isFinite(c.centre) || !std::isfinite(c.radius))
            continue;
        QPointF previous;
        for (int k = 0; k <= 48; ++k) {
            const double angle = 2.0 * std::numbers::pi * k / 48;
            const QPointF px = axes.toPixel(c.centre.x() + c.radius * std::cos(angle), c.centre.y() + c.radius * std::sin(angle));
            if (k > 0)
                segment(previous, px, box);
            previous = px;
        }
    }
    for (const Rule &rule : panel.rules) {
        if (!std::isfinite(rule.at))
            continue;
        if (rule.orientation == Qt::Vertical) {
            const double x = axes.toPixel(rule.at, axes.y0).x();
            ink += x >= box.left() - 1.0 && x <= box.right() + 1.0 ? 1 : 0;
        } else {
            const double y = axes.toPixel(axes.x0, rule.at).y();
            ink += y >= box.top() - 1.0 && y <= box.bottom() + 1.0 ? 1 : 0;
        }
    }
    return ink;
}

/// Puts the legend in the frame's first clear corner: the one asked for (top-right, or
/// bottom-right with legendBelow), then the others. False when none is clear; the legend is
/// then in the corner with the least under it.
bool placeLegendInside(const Panel &panel, PanelGeometry &g)
{
    const QRectF &frame = g.axes.frame;
    const QSizeF size = g.legend.box.size();
    const double left = frame.left() + kLegendMarginPx, right = frame.right() - kLegendMarginPx - size.width();
    const double top = frame.top() + kLegendMarginPx, bottom = frame.bottom() - kLegendMarginPx - size.height();
    const std::array<QPointF, 4> corners = panel.legendBelow
        ? std::array<QPointF, 4>{QPointF(right, bottom), QPointF(left, bottom), QPointF(right, top), QPointF(left, top)}
        : std::array<QPointF, 4>{QPointF(right, top), QPointF(left, top), QPointF(right, bottom), QPointF(left, bottom)};
    std::size_t least = std::numeric_limits<std::size_t>::max();
    QPointF best = corners[0];
    for (const QPointF &corner : corners) {
        const std::size_t ink = inkIn(panel, g.axes, QRectF(corner, size));
        if (ink < least) {
            least = ink;
            best = corner;
        }
        if (ink == 0)
            break;
    }
    moveLegend(g.legend, best);
    return least == 0;
}

/// Each rule's label beside its line where nothing else is: clear of the data, the legend
/// and the labels placed before it; where all of it is taken, where least is — or, with
/// `outside`, a horizontal rule's right of the frame. Returns the room right of the frame
/// that the labels of covered horizontal rules would need there (0: none is covered).
double placeRuleLabels(const Panel &panel, PanelGeometry &g, bool outside)
{
    const PanelLayout &axes = g.axes;
    const QRectF &frame = axes.frame;
    const QFontMetricsF fm(tickFont());
    double outsideNeed = 0.0;
    g.ruleLabels.clear();
    std::vector<QRectF> taken;
    if (!g.legend.entries.empty())
        taken.push_back(g.legend.box);
    for (const Rule &r : panel.rules) {
        QRectF chosen;
        if (std::isfinite(r.at) && !r.label.isEmpty()) {
            const QSizeF size(fm.horizontalAdvance(r.label) + 1.0, fm.height());
            std::vector<QPointF> candidates;
            if (r.orientation == Qt::Vertical) {
                const double x = axes.toPixel(r.at, axes.y0).x();
                if (x >= frame.left() && x <= frame.right()) {
                    const double right = x + 4.0, left = x - 4.0 - size.width();
                    for (double y : {frame.top() + 3.0, frame.bottom() - 3.0 - size.height(),
                                     frame.center().y() - size.height() / 2.0, frame.top() + frame.height() * 0.25,
                                     frame.top() + frame.height() * 0.75 - size.height()})
                        for (double at : {right, left})
                            candidates.emplace_back(at, y);
                }
            } else {
                const double y = axes.toPixel(axes.x0, r.at).y();
                if (y >= frame.top() && y <= frame.bottom()) {
                    const double above = y - 2.0 - size.height(), below = y + 2.0;
                    for (double x : {frame.right() - 4.0 - size.width(), frame.left() + 4.0,
                                     frame.center().x() - size.width() / 2.0})
                        for (double at : {above, below})
                            candidates.emplace_back(x, at);
                }
            }
            std::size_t least = std::numeric_limits<std::size_t>::max();
            for (const QPointF &c : candidates) {
                const QRectF box(c, size);
                if (!frame.contains(box))
                    continue;
                std::size_t ink = inkIn(panel, axes, box);
                // Its own line is beside it, never under it; another label or the legend is as bad as data.
                for (const QRectF &t : taken)
                    ink += t.intersects(box) ? 1000 : 0;
                if (ink < least) {
                    least = ink;
                    chosen = box;
                }
                if (ink == 0)
                    break;
            }
            if (chosen.isNull() && !candidates.empty())
                chosen = QRectF(candidates.front(), size);
            if (least > 0 && r.orientation == Qt::Horizontal && !candidates.empty()) {
                outsideNeed = std::max(outsideNeed, size.width() + 8.0);
                const QRectF right(QPointF(frame.right() + 4.0, axes.toPixel(axes.x0, r.at).y() - size.height() / 2.0), size);
                const bool clear = std::none_of(taken.begin(), taken.end(), [&](const QRectF &t) { return t.intersects(right); });
                if (outside && clear && right.right() <= g.inner.right() + 0.5)
                    chosen = right;
            }
            if (!chosen.isNull())
                taken.push_back(chosen);
        }
        g.ruleLabels.push_back(chosen);
    }
    return outsideNeed;
}

PanelGeometry arrangePhoto(const Panel &panel, const QRectF &cell)
{
    PanelGeometry g;
    g.inner = cell.adjusted(kPadPx, kPadPx, -kPadPx, -kPadPx);
    QRectF room = g.inner;
    if (!panel.title.isEmpty()) {
        const QFontMetricsF fm(panelTitleFont());
        g.title = QRectF(room.left(), room.top(), room.width(), fm.height());
        room.setTop(g.title.bottom() + 4.0);
    }
    const QSizeF size = QSizeF(panel.photo.size())
                            .scaled(room.size().expandedTo(QSizeF(1, 1)), Qt::KeepAspectRatio);
    g.axes.frame = QRectF(room.center() - QPointF(size.width() / 2.0, size.height() / 2.0), size);
    g.axes.x0 = 0.0;
    g.axes.x1 = panel.photo.width();
    g.axes.y0 = 0.0;
    g.axes.y1 = panel.photo.height();
    g.axes.flipY = true; // an image's rows run down
    return g;
}

/// What one panel of a figure takes from its neighbours: stacked panels share a left edge
/// and a legend column, so that their time axes line up.
struct AlignHints {
    double minLeftPx = 0.0;      ///< from the cell's inner left
    double reserveRightPx = 0.0; ///< kept free right of the frame
    bool legendOutside = false;  ///< the legend in that room
};

PanelGeometry arrangeAxes(const Panel &panel, const QRectF &cell, const QLocale &locale, const AlignHints &hints = {})
{
    const QFontMetricsF titleFm(panelTitleFont());
    const QFontMetricsF axisFm(axisTitleFont());
    const QFontMetricsF tickFm(tickFont());
    PanelGeometry g;
    g.inner = cell.adjusted(kPadPx, kPadPx, -kPadPx, -kPadPx);
    const double titlePx = panel.title.isEmpty() ? 0.0 : titleFm.height() + 4.0;
    // The top y number stands half above the frame.
    const double top = g.inner.top() + std::max(titlePx, tickFm.height() / 2.0 + 1.0);
    const double bottom = g.inner.bottom() - kTickPx - (panel.xNumbers ? kTickGapPx + tickFm.height() : 0.0)
        - (panel.xTitle.isEmpty() ? 0.0 : 4.0 + axisFm.height());
    // A y title longer than the frame is high (a strip's "Ereignisse") would run into the
    // panels above and below: it is written level, left of the frame, instead.
    const double yTitleAdvance = axisFm.horizontalAdvance(panel.yTitle);
    g.yTitleAcross = !panel.yTitle.isEmpty() && yTitleAdvance > bottom - top;
    const double yTitlePx = panel.yTitle.isEmpty() ? 0.0 : g.yTitleAcross ? yTitleAdvance + 8.0 : axisFm.height() + 6.0;

    const auto [xContent, yContent] = contentExtent(panel);
    const Interval xRounded = resolve(xContent, panel.xMin, panel.xMax);
    const Interval yRounded = resolve(yContent, panel.yMin, panel.yMax);

    // The y numbers' width sets the frame's left, the frame's size the ticks (and, with
    // equal aspect, the ranges): settle the margins in a few passes, only ever widening.
    // `reserveRightPx`: room kept right of the frame (a legend outside it);
    // `hints.minLeftPx`: a frame's left no further in than a neighbour's (stacked panels).
    auto settle = [&](double reserveRightPx) {
        double labelsPx = 0.0, rightPx = 4.0;
        QRectF frame;
        Interval xRange, yRange;
        for (int pass = 0; pass < 4; ++pass) {
            const double left = std::max(std::round(g.inner.left() + yTitlePx + labelsPx + kTickGapPx + kTickPx),
                                         std::round(g.inner.left() + hints.minLeftPx));
            const double right = std::round(g.inner.right() - std::max(rightPx, reserveRightPx));
            frame = QRectF(QPointF(left, std::round(top)),
                           QPointF(std::max(right, left + 1.0),
                                   std::max(std::round(bottom), std::round(top) + 1.0)));
            xRange = xRounded;
            yRange = yRounded;
            if (panel.equalAspect)
                fitAspect(xRange, yRange, frame);
            g.xTicks = chooseTicks(xRange, frame.width(), Qt::Horizontal, tickFm, locale, panel.xIntegers ? 1.0 : 0.0);
            g.yTicks = panel.yNumbers ? chooseTicks(yRange, frame.height(), Qt::Vertical, tickFm, locale) : std::vector<Tick>{};
            const double needLabels = widest(g.yTicks, tickFm);
            const double needRight = std::max(4.0, widest(g.xTicks, tickFm) / 2.0 + 1.0);
            if (needLabels <= labelsPx + 0.5 && needRight <= rightPx + 0.5)
                break;
            labelsPx = std::max(labelsPx, needLabels);
            rightPx = std::max(rightPx, needRight);
        }
        g.yLabelsPx = labelsPx;
        g.axes.frame = frame;
        g.axes.x0 = xRange.lo;
        g.axes.x1 = xRange.hi;
        g.axes.y0 = yRange.lo;
        g.axes.y1 = yRange.hi;
        g.axes.flipX = panel.flipX;
        g.axes.flipY = panel.flipY;
    };
    // The legend where the data are not: the corner asked for, the others, or else outside
    // the frame on its right, when that leaves the frame most of its width. The rules'
    // labels likewise; a horizontal rule's outside at its right end when the data cover its
    // line all along.
    double reserve = hints.reserveRightPx;
    bool legendOutside = hints.legendOutside;
    for (int pass = 0; pass < 2; ++pass) {
        settle(reserve);
        g.legend = arrangeLegend(panel, g.axes.frame);
        if (!g.legend.entries.empty()) {
            const double need = g.legend.box.width() + 2 * kLegendMarginPx;
            if (!legendOutside && !placeLegendInside(panel, g) && need <= kMaxLegendOutside * g.inner.width()) {
                legendOutside = true;
                reserve = std::max(reserve, need);
                settle(reserve);
            }
            if (legendOutside) {
                g.legend = arrangeLegend(panel, QRectF(g.axes.frame.topLeft(),
                                                       QSizeF(g.inner.right() - g.axes.frame.left(), g.axes.frame.height())));
                moveLegend(g.legend, QPointF(g.axes.frame.right() + kLegendMarginPx, g.axes.frame.top()));
            }
        }
        const double outside = placeRuleLabels(panel, g, pass == 1);
        if (pass == 1 || outside <= 0.0 || outside > kMaxLegendOutside * g.inner.width())
            break;
        reserve = std::max(reserve, outside);
    }
    const QRectF &frame = g.axes.frame;
    if (!panel.title.isEmpty())
        g.title = QRectF(frame.left(), g.inner.top(), frame.width(), titleFm.height());
    g.xTitle = QRectF(frame.left(), frame.bottom() + kTickPx + kTickGapPx + tickFm.height() + 4.0,
                      frame.width(), axisFm.height());
    g.yTitle = g.yTitleAcross ? QRectF(g.inner.left(), frame.center().y() - axisFm.height() / 2.0, yTitleAdvance, axisFm.height())
                              : QRectF(g.inner.left(), frame.center().y(), frame.height(), axisFm.height());
    return g;
}

Arrangement arrange(const Figure &figure)
{
    Arrangement a;
    const double width = figure.size.width();
    const double height = figure.size.height();
    double top = 0.0;
    if (!figure.title.isEmpty()) {
        a.title = QRectF(0.0, kPadPx, width, QFontMetricsF(headingFont()).height());
        top = a.title.bottom();
    }
    const int count = int(figure.panels.size());
    if (count == 0)
        return a;
    const int columns = figure.columns > 0 ? std::min(figure.columns, count) : count;
    const int rows = (count + columns - 1) / columns;
    const QSizeF cell(width / columns, (height - top) / rows);
    // One column: each panel as tall as its share; otherwise a grid of equal cells.
    double shares = 0.0;
    for (const Panel &p : figure.panels)
        shares += std::max(p.heightShare, 0.05);
    auto cellOf = [&](int i) {
        if (columns != 1)
            return QRectF(QPointF((i % columns) * cell.width(), top + (i / columns) * cell.height()), cell);
        double above = 0.0;
        for (int k = 0; k < i; ++k)
            above += std::max(figure.panels[std::size_t(k)].heightShare, 0.05);
        const double unit = (height - top) / shares;
        return QRectF(0.0, top + above * unit, width, std::max(figure.panels[std::size_t(i)].heightShare, 0.05) * unit);
    };
    for (int i = 0; i < count; ++i) {
        const Panel &panel = figure.panels[std::size_t(i)];
        a.panels.push_back(panel.photo.isNull() ? arrangeAxes(panel, cellOf(i), figure.locale) : arrangePhoto(panel, cellOf(i)));
    }
    // Panels stacked in one column share their frames' left and right edges (a time axis
    // lines up across them): the widest margins of them all, the legends outside where one is.
    if (columns == 1 && count > 1) {
        double left = 0.0, reserve = 0.0;
        bool photo = false;
        std::vector<bool> outside(std::size_t(count), false);
        for (int i = 0; i < count; ++i) {
            const PanelGeometry &g = a.panels[std::size_t(i)];
            photo = photo || !figure.panels[std::size_t(i)].photo.isNull();
            left = std::max(left, g.axes.frame.left() - g.inner.left());
            if (!g.legend.entries.empty() && g.legend.box.left() >= g.axes.frame.right()) {
                outside[std::size_t(i)] = true;
                reserve = std::max(reserve, g.legend.box.width() + 2 * kLegendMarginPx);
            }
            reserve = std::max(reserve, g.inner.right() - g.axes.frame.right());
        }
        if (!photo)
            for (int i = 0; i < count; ++i)
                a.panels[std::size_t(i)] = arrangeAxes(figure.panels[std::size_t(i)], cellOf(i), figure.locale,
                                                       AlignHints{left, reserve, outside[std::size_t(i)]});
    }
    return a;
}

/// Clips the segment a–b to `r` (Liang–Barsky); false when none of it is inside.
bool clipSegment(const QRectF &r, QPointF &a, QPointF &b)
{
    const QPointF d = b - a;
    double t0 = 0.0, t1 = 1.0;
    auto edge = [&](double p, double q) { // inside where p·t <= q
        if (p == 0.0)
            return q >= 0.0;
        const double t = q / p;
        if (p < 0.0) {
            if (t > t1)
                return false;
            t0 = std::max(t0, t);
        } else {
            if (t < t0)
                return false;
            t1 = std::min(t1, t);
        }
        return true;
    };
    if (!edge(-d.x(), a.x() - r.left()) || !edge(d.x(), r.right() - a.x())
        || !edge(-d.y(), a.y() - r.top()) || !edge(d.y(), r.bottom() - a.y()))
        return false;
    const QPointF start = a;
    if (t1 < 1.0)
        b = start + t1 * d;
    if (t0 > 0.0)
        a = start + t0 * d;
    return true;
}

/// Collects a path's vertices (in pixels) as polylines clipped to the frame. The clipping
/// is ours, not the painter's, because QSvgGenerator writes no clip paths.
class PolylineSink {
public:
    explicit PolylineSink(const QRectF &frame)
        : m_frame(frame)
    {
    }

    void add(const QPointF &p)
    {
        if (!m_pen) {
            m_last = p;
            m_pen = true;
            return;
        }
        QPointF a = m_last, b = p;
        m_last = p;
        if (!clipSegment(m_frame, a, b)) {
            flush();
            return;
        }
        if (m_run.empty() || m_run.back() != a) {
            flush();
            m_run.push_back(a);
        }
        m_run.push_back(b);
        if (b != p)
            flush();
    }

    /// The pen up: the next vertex starts a new line.
    void lift()
    {
        flush();
        m_pen = false;
    }

    const std::vector<std::vector<QPointF>> &runs()
    {
        flush();
        return m_runs;
    }

private:
    void flush()
    {
        if (m_run.size() >= 2)
            m_runs.push_back(std::move(m_run));
        m_run.clear();
    }

    QRectF m_frame;
    QPointF m_last;
    bool m_pen = false;
    std::vector<QPointF> m_run;
    std::vector<std::vector<QPointF>> m_runs;
};

double squared(const QPointF &d)
{
    return d.x() * d.x() + d.y() * d.y();
}

/// Drops the vertices that would not show. By pixel column when x only ever grows (or only
/// shrinks): each column keeps its first, lowest, highest and last vertex, in their order, so
/// every spike still reaches its pixel. Otherwise (a path in x–y) a vertex closer than half a
/// pixel to the one kept before it goes, the last of a run stays.
class Reducer {
public:
    enum class Mode { Keep, Columns, Distance };

    Reducer(PolylineSink &sink, Mode mode)
        : m_sink(sink)
        , m_mode(mode)
    {
    }

    void add(const QPointF &p)
    {
        switch (m_mode) {
        case Mode::Keep:
            m_sink.add(p);
            break;
        case Mode::Columns: {
            const double column = std::floor(p.x());
            if (!m_open || column != m_column) {
                emitColumn();
                m_open = true;
                m_column = column;
                m_first = m_low = m_high = m_latest = { p, m_seq };
            } else {
                if (p.y() < m_low.p.y())
                    m_low = { p, m_seq };
                if (p.y() > m_high.p.y())
                    m_high = { p, m_seq };
                m_latest = { p, m_seq };
            }
            ++m_seq;
            break;
        }
        case Mode::Distance:
            if (!m_open || squared(p - m_kept) >= kMinStepPx * kMinStepPx) {
                m_sink.add(p);
                m_kept = p;
                m_open = true;
                m_pending = false;
            } else {
                m_skipped = p;
                m_pending = true;
            }
            break;
        }
    }

    void lift()
    {
        if (m_mode == Mode::Columns)
            emitColumn();
        if (m_mode == Mode::Distance && m_pending)
            m_sink.add(m_skipped);
        m_open = m_pending = false;
        m_sink.lift();
    }

private:
    struct Kept {
        QPointF p;
        long long seq = 0;
    };

    void emitColumn()
    {
        if (!m_open)
            return;
        std::array<Kept, 4> kept { m_first, m_low, m_high, m_latest };
        std::sort(kept.begin(), kept.end(),
                  [](const Kept &a, const Kept &b) { return a.seq < b.seq; });
        for (std::size_t i = 0; i < kept.size(); ++i)
            if (i == 0 || kept[i].seq != kept[i - 1].seq)
                m_sink.add(kept[i].p);
        m_open = false;
    }

    PolylineSink &m_sink;
    Mode m_mode;
    bool m_open = false;
    // Columns
    double m_column = 0.0;
    long long m_seq = 0;
    Kept m_first, m_low, m_high, m_latest;
    // Distance
    QPointF m_kept, m_skipped;
    bool m_pending = false;
};

bool monotonicInX(const std::vector<QPointF> &points)
{
    bool up = false, down = false;
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (const QPointF &p : points) {
        if (!isFinite(p))
            continue;
        if (p.x() > previous)
            up = true;
        else if (p.x() < previous)
            down = true;
        if (up && down)
            return false;
        previous = p.x();
    }
    return true;
}

void drawRuns(QPainter &painter, PolylineSink &sink)
{
    // The raster engine fills a stroke's whole outline at once, in bands that it halves while
    // the outline has more cells than its pool: a long polyline, or a decimated one's tall
    // zigzags, costs about the square of its length. So a path goes in short pieces: their
    // round caps meet as a round join would, and a dashed one's dashes run on from piece to
    // piece by their offset.
    QPen pen = painter.pen();
    const bool dashed = pen.style() != Qt::SolidLine;
    const double dashUnitPx = std::max(pen.widthF(), 1.0); // Qt measures dashes in pen widths
    double travelledPx = 0.0;
    for (const std::vector<QPointF> &run : sink.runs()) {
        std::size_t from = 0;
        double piecePx = 0.0;
        for (std::size_t i = 1; i < run.size(); ++i) {
            piecePx += std::hypot(run[i].x() - run[i - 1].x(), run[i].y() - run[i - 1].y());
            if (piecePx < kPieceLengthPx && i - from < kPiecePoints && i + 1 < run.size())
                continue;
            if (dashed) {
                pen.setDashOffset(travelledPx / dashUnitPx);
                painter.setPen(pen);
            }
            painter.drawPolyline(run.data() + from, int(i - from + 1));
            travelledPx += piecePx;
            from = i;
            piecePx = 0.0;
        }
    }
}

void paintPath(QPainter &painter, const Series &s, const QColor &colour, const PanelLayout &axes)
{
    PolylineSink sink(axes.frame);
    Reducer::Mode mode = Reducer::Mode::Keep;
    if (double(s.points.size()) > kPointsPerColumn * axes.frame.width())
        mode = monotonicInX(s.points) ? Reducer::Mode::Columns : Reducer::Mode::Distance;
    Reducer reducer(sink, mode);
    const bool steps = s.kind == Series::Kind::Steps;
    bool held = false;
    double heldY = 0.0;
    for (const QPointF &p : s.points) {
        const QPointF at = axes.toPixel(p.x(), p.y());
        // A number too large for the pixels (1e308 on an axis of 1) breaks the line as NaN does.
        if (!isFinite(p) || !isFinite(at)) {
            reducer.lift();
            held = false;
            continue;
        }
        if (steps && held)
            reducer.add(axes.toPixel(p.x(), heldY));
        reducer.add(at);
        held = true;
        heldY = p.y();
    }
    reducer.lift();
    painter.setPen(seriesPen(s, colour));
    painter.setBrush(Qt::NoBrush);
    drawRuns(painter, sink);
}

void paintPoints(QPainter &painter, const Series &s, const QColor &colour, const PanelLayout &axes)
{
    const QRectF &frame = axes.frame;
    const int columns = std::max(1, int(std::ceil(frame.width())));
    const int rows = std::max(1, int(std::ceil(frame.height())));
    // One marker per pixel: a later one on the same pixel would not show.
    std::vector<bool> taken(std::size_t(columns) * std::size_t(rows), false);
    const double radius = 1.5 * s.widthPx;
    painter.setPen(Qt::NoPen);
    painter.setBrush(colour);
    for (const QPointF &p : s.points) {
        if (!isFinite(p))
            continue;
        const QPointF at = axes.toPixel(p.x(), p.y());
        if (!frame.contains(at))
            continue;
        const int column = std::clamp(int(at.x() - frame.left()), 0, columns - 1);
        const int row = std::clamp(int(at.y() - frame.top()), 0, rows - 1);
        const std::size_t index = std::size_t(row) * std::size_t(columns) + std::size_t(column);
        if (taken[index])
            continue;
        taken[index] = true;
        painter.drawEllipse(at, radius, radius);
    }
}

void paintSpans(QPainter &painter, const Panel &panel, const PanelLayout &axes)
{
    const QRectF &frame = axes.frame;
    const QFont font = tickFont();
    const QFontMetricsF fm(font);
    painter.setFont(font);
    for (const Span &s : panel.spans) {
        if (!std::isfinite(s.x0) || !std::isfinite(s.x1))
            continue;
        QColor fill = orDefault(s.colour, style::kYellow);
        if (fill.alpha() == 255)
            fill.setAlpha(kSpanAlpha);
        const QRectF band = QRectF(QPointF(axes.toPixel(s.x0, axes.y0).x(), frame.top()),
                                   QPointF(axes.toPixel(s.x1, axes.y0).x(), frame.bottom()))
                                .normalized()
                                .intersected(frame);
        if (band.isEmpty())
            continue;
        painter.fillRect(band, fill);
        if (!s.label.isEmpty() && fm.horizontalAdvance(s.label) + 6.0 <= band.width()) {
            painter.setPen(kLabelInk);
            painter.drawText(QRectF(band.left(), band.top() + 4.0, band.width(), fm.height()),
                             Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip, s.label);
        }
    }
}

void paintBars(QPainter &painter, const Panel &panel, const PanelLayout &axes)
{
    const double width = barWidth(panel.bars);
    for (std::size_t i = 0; i < panel.bars.size(); ++i) {
        const Bar &b = panel.bars[i];
        if (!std::isfinite(b.x) || !std::isfinite(b.value))
            continue;
        const QRectF bar
            = QRectF(axes.toPixel(b.x - width / 2.0, 0.0), axes.toPixel(b.x + width / 2.0, b.value))
                  .normalized()
                  .intersected(axes.frame);
        if (!bar.isEmpty())
            painter.fillRect(bar, orDefault(b.colour, style::kBlue));
        if (!b.low && !b.high)
            continue;
        const double low = b.low.value_or(b.value);
        const double high = b.high.value_or(b.value);
        if (!std::isfinite(low) || !std::isfinite(high))
            continue;
        const double cap = kCapFill * width / 2.0;
        PolylineSink sink(axes.frame);
        for (const auto &[from, to] :
             { std::pair { QPointF(b.x, low), QPointF(b.x, high) },
               std::pair { QPointF(b.x - cap, low), QPointF(b.x + cap, low) },
               std::pair { QPointF(b.x - cap, high), QPointF(b.x + cap, high) } }) {
            sink.add(axes.toPixel(from.x(), from.y()));
            sink.add(axes.toPixel(to.x(), to.y()));
            sink.lift();
        }
        painter.setPen(QPen(style::kBlack, 1.2, Qt::SolidLine, Qt::FlatCap));
        drawRuns(painter, sink);
    }
}

void paintCircles(QPainter &painter, const Panel &panel, const PanelLayout &axes)
{
    const double xPerUnit = axes.frame.width() / (axes.x1 - axes.x0);
    const double yPerUnit = axes.frame.height() / (axes.y1 - axes.y0);
    for (std::size_t i = 0; i < panel.circles.size(); ++i) {
        const Circle &c = panel.circles[i];
        if (!isFinite(c.centre) || !std::isfinite(c.radius))
            continue;
        const QPointF centre = axes.toPixel(c.centre.x(), c.centre.y());
        const double rx = std::abs(c.radius) * xPerUnit;
        const double ry = std::abs(c.radius) * yPerUnit;
        // A polygon, so that it clips as a path does; a vertex every 2 px or so.
        const int sides
            = std::clamp(int(std::ceil(2.0 * std::numbers::pi * std::max(rx, ry) / 2.0)), 32, 2048);
        PolylineSink sink(axes.frame);
        for (int k = 0; k <= sides; ++k) {
            const double angle = 2.0 * std::numbers::pi * k / sides;
            sink.add(centre + QPointF(rx * std::cos(angle), ry * std::sin(angle)));
        }
        painter.setPen(QPen(orDefault(c.colour, kCycle[i % kCycle.size()]), 1.6,
                            c.dashed ? Qt::DashLine : Qt::SolidLine, Qt::FlatCap, Qt::RoundJoin));
        painter.setBrush(Qt::NoBrush);
        drawRuns(painter, sink);
    }
}

void paintRules(QPainter &painter, const Panel &panel, const PanelGeometry &g)
{
    const PanelLayout &axes = g.axes;
    const QRectF &frame = axes.frame;
    for (const Rule &r : panel.rules) {
        if (!std::isfinite(r.at))
            continue;
        painter.setPen(QPen(orDefault(r.colour, style::kBlack), 1.2, r.dashed ? Qt::DashLine : Qt::SolidLine, Qt::FlatCap));
        if (r.orientation == Qt::Vertical) {
            const double x = axes.toPixel(r.at, axes.y0).x();
            if (x >= frame.left() && x <= frame.right())
                painter.drawLine(QPointF(x, frame.top()), QPointF(x, frame.bottom()));
        } else {
            const double y = axes.toPixel(axes.x0, r.at).y();
            if (y >= frame.top() && y <= frame.bottom())
                painter.drawLine(QPointF(frame.left(), y), QPointF(frame.right(), y));
        }
    }
}

/// The rules' labels, over everything in the frame.
void paintRuleLabels(QPainter &painter, const Panel &panel, const PanelGeometry &g)
{
    painter.setFont(tickFont());
    for (std::size_t i = 0; i < panel.rules.size() && i < g.ruleLabels.size(); ++i) {
        const QRectF &box = g.ruleLabels[i];
        if (box.isNull())
            continue;
        painter.setPen(orDefault(panel.rules[i].colour, style::kBlack));
        painter.drawText(box, Qt::AlignLeft | Qt::AlignTop | Qt::TextDontClip, panel.rules[i].label);
    }
}

void paintLegend(QPainter &painter, const Panel &panel, const Legend &legend)
{
    if (legend.entries.empty())
        return;
    painter.setPen(QPen(kLegendEdge, 1.0));
    painter.setBrush(kLegendGround);
    painter.drawRect(legend.box);
    painter.setFont(style::figureFont(legend.fontPx));
    for (std::size_t k = 0; k < legend.entries.size(); ++k) {
        const LegendEntry &e = legend.entries[k];
        const Series &s = panel.series[e.series];
        const QColor colour = seriesColour(panel, e.series);
        if (s.kind == Series::Kind::Points) {
            const double radius = std::min(1.5 * s.widthPx, kLegendSamplePx / 2.0);
            painter.setPen(Qt::NoPen);
            painter.setBrush(colour);
            painter.drawEllipse(e.sample, radius, radius);
        } else {
            QPen pen = seriesPen(s, colour);
            pen.setCapStyle(Qt::FlatCap); // a broad one stays within its sample's width
            painter.setPen(pen);
            painter.drawLine(e.sample - QPointF(kLegendSamplePx / 2.0, 0.0),
                             e.sample + QPointF(kLegendSamplePx / 2.0, 0.0));
        }
        painter.setPen(style::kBlack);
        painter.drawText(e.text, e.flags | Qt::TextDontClip, s.label);
    }
}

/// The centre of the pixel that `v` falls in, in [lo, hi): a 1 px line there is crisp, and a
/// line at the frame's far edge lies on the frame's last pixel, as the frame's own line does.
double crisp(double v, double lo, double hi)
{
    return std::floor(std::clamp(v, lo, hi - 0.5)) + 0.5;
}

void paintAxes(QPainter &painter, const Panel &panel, const PanelGeometry &g)
{
    const PanelLayout &axes = g.axes;
    const QRectF &frame = axes.frame;
    const QFont ticks = tickFont();
    const QFontMetricsF tickFm(ticks);
    painter.setBrush(Qt::NoBrush);
    painter.setPen(QPen(style::kBlack, 1.0, Qt::SolidLine, Qt::FlatCap));
    painter.drawRect(frame.adjusted(0.5, 0.5, -0.5, -0.5));
    painter.setFont(ticks);
    for (const Tick &t : g.xTicks) {
        const double x = crisp(axes.toPixel(t.at, axes.y0).x(), frame.left(), frame.right());
        painter.drawLine(QPointF(x, frame.bottom()), QPointF(x, frame.bottom() + kTickPx));
        if (!panel.xNumbers)
            continue;
        const double w = tickFm.horizontalAdvance(t.label) + 2.0;
        painter.drawText(
            QRectF(x - w / 2.0, frame.bottom() + kTickPx + kTickGapPx, w, tickFm.height()),
            Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip, t.label);
    }
    for (const Tick &t : g.yTicks) {
        const double y = crisp(axes.toPixel(axes.x0, t.at).y(), frame.top(), frame.bottom());
        painter.drawLine(QPointF(frame.left() - kTickPx, y), QPointF(frame.left(), y));
        const double right = frame.left() - kTickPx - kTickGapPx;
        painter.drawText(QRectF(right - g.yLabelsPx - 2.0, y - tickFm.height() / 2.0,
                                g.yLabelsPx + 2.0, tickFm.height()),
                         Qt::AlignRight | Qt::AlignVCenter | Qt::TextDontClip, t.label);
    }
    painter.setFont(axisTitleFont());
    if (!panel.xTitle.isEmpty())
        painter.drawText(g.xTitle, Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip,
                         panel.xTitle);
    if (!panel.yTitle.isEmpty() && g.yTitleAcross) {
        painter.drawText(g.yTitle, Qt::AlignLeft | Qt::AlignVCenter | Qt::TextDontClip, panel.yTitle);
    } else if (!panel.yTitle.isEmpty()) {
        painter.save();
        painter.translate(g.yTitle.topLeft());
        painter.rotate(-90.0);
        painter.drawText(QRectF(-g.yTitle.width() / 2.0, 0.0, g.yTitle.width(), g.yTitle.height()),
                         Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip, panel.yTitle);
        painter.restore();
    }
}

void paintGrid(QPainter &painter, const PanelGeometry &g)
{
    const PanelLayout &axes = g.axes;
    const QRectF &frame = axes.frame;
    painter.setPen(QPen(kGrid, 1.0, Qt::SolidLine, Qt::FlatCap));
    for (const Tick &t : g.xTicks) {
        const double x = crisp(axes.toPixel(t.at, axes.y0).x(), frame.left(), frame.right());
        painter.drawLine(QPointF(x, frame.top()), QPointF(x, frame.bottom()));
    }
    for (const Tick &t : g.yTicks) {
        const double y = crisp(axes.toPixel(axes.x0, t.at).y(), frame.top(), frame.bottom());
        painter.drawLine(QPointF(frame.left(), y), QPointF(frame.right(), y));
    }
}

void paintPhoto(QPainter &painter, const Panel &panel, const PanelGeometry &g)
{
    const QRectF &frame = g.axes.frame;
    // Scale it down here once, to what the device shows, rather than embed or resample
    // a camera's full frame.
    const QTransform device = painter.deviceTransform();
    const double scale = std::max(1.0, std::hypot(device.m11(), device.m12()));
    const QSize want = (frame.size() * scale).toSize().expandedTo(QSize(1, 1));
    const QImage image = panel.photo.width() > want.width() || panel.photo.height() > want.height()
        ? panel.photo.scaled(want, Qt::KeepAspectRatio, Qt::SmoothTransformation)
        : panel.photo;
    painter.drawImage(frame, image);
}

void paintPanel(QPainter &painter, const Panel &panel, const PanelGeometry &g)
{
    if (!panel.title.isEmpty()) {
        painter.setFont(panelTitleFont());
        painter.setPen(style::kBlack);
        painter.drawText(g.title, Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip, panel.title);
    }
    if (!panel.photo.isNull()) {
        paintPhoto(painter, panel, g);
        return;
    }
    paintGrid(painter, g);
    painter.save();
    painter.setClipRect(g.axes.frame);
    paintSpans(painter, panel, g.axes);
    paintBars(painter, panel, g.axes);
    paintCircles(painter, panel, g.axes);
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
        const Series &s = panel.series[i];
        if (s.kind == Series::Kind::Points)
            paintPoints(painter, s, seriesColour(panel, i), g.axes);
        else
            paintPath(painter, s, seriesColour(panel, i), g.axes);
    }
    paintRules(painter, panel, g);
    painter.restore();
    paintRuleLabels(painter, panel, g);
    paintAxes(painter, panel, g);
    paintLegend(painter, panel, g.legend);
}

std::string nameOf(const Figure &figure)
{
    return figure.name.isEmpty() ? std::string("the figure")
                                 : "the figure " + figure.name.toStdString();
}

} // namespace

QPointF PanelLayout::toPixel(double x, double y) const
{
    double fx = (x - x0) / (x1 - x0);
    double fy = (y - y0) / (y1 - y0);
    if (flipX)
        fx = 1.0 - fx;
    if (flipY)
        fy = 1.0 - fy;
    return { frame.left() + fx * frame.width(), frame.bottom() - fy * frame.height() };
}

std::vector<PanelLayout> layout(const Figure &figure)
{
    std::vector<PanelLayout> layouts;
    for (const PanelGeometry &g : arrange(figure).panels)
        layouts.push_back(g.axes);
    return layouts;
}

void paint(QPainter &painter, const Figure &figure)
{
    const Arrangement a = arrange(figure);
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::TextAntialiasing);
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    painter.fillRect(QRectF(QPointF(0, 0), QSizeF(figure.size)), Qt::white);
    if (!figure.title.isEmpty()) {
        painter.setFont(headingFont());
        painter.setPen(style::kBlack);
        painter.drawText(a.title, Qt::AlignHCenter | Qt::AlignTop | Qt::TextDontClip, figure.title);
    }
    for (std::size_t i = 0; i < a.panels.size(); ++i)
        paintPanel(painter, figure.panels[i], a.panels[i]);
    painter.restore();
}

Result<QByteArray> png(const Figure &figure, double scale)
{
    if (!(scale > 0.0) || !std::isfinite(scale))
        return Error { nameOf(figure) + ": a scale must be above 0, not " + number(scale) };
    const QSize pixels(int(std::lround(figure.size.width() * scale)),
                       int(std::lround(figure.size.height() * scale)));
    if (pixels.isEmpty())
        return Error { nameOf(figure) + " has no pixels (" + std::to_string(figure.size.width())
                       + " × " + std::to_string(figure.size.height()) + ")" };
    QImage image(pixels, QImage::Format_RGB32);
    if (image.isNull())
        return Error { nameOf(figure) + ": no memory for an image of "
                       + std::to_string(pixels.width()) + " × " + std::to_string(pixels.height())
                       + " pixels" };
    image.fill(Qt::white);
    QPainter painter(&image);
    painter.scale(scale, scale);
    paint(painter, figure);
    painter.end();
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "PNG"))
        return Error { nameOf(figure) + " could not be encoded as PNG" };
    return bytes;
}

Result<QByteArray> svg(const Figure &figure)
{
    if (figure.size.isEmpty())
        return Error { nameOf(figure) + " has no size (" + std::to_string(figure.size.width())
                       + " × " + std::to_string(figure.size.height()) + ")" };
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QSvgGenerator generator;
    generator.setOutputDevice(&buffer);
    // At the CSS pixel's 96 dpi, a browser shows it at figure.size (the size is written in mm).
    generator.setResolution(96);
    generator.setSize(figure.size);
    generator.setViewBox(QRect(QPoint(0, 0), figure.size));
    generator.setTitle(figure.title);
    generator.setDescription(figure.caption);
    QPainter painter;
    if (!painter.begin(&generator))
        return Error { nameOf(figure) + " could not be written as SVG" };
    paint(painter, figure);
    painter.end();
    return bytes;
}

namespace {

/// Where the y title is drawn, in figure pixels (turned, it stands along the frame's height).
QRectF yTitleBox(const PanelGeometry &g)
{
    if (g.yTitleAcross)
        return g.yTitle;
    return QRectF(g.yTitle.left(), g.yTitle.top() - g.yTitle.width() / 2.0, g.yTitle.height(), g.yTitle.width());
}

} // namespace

QJsonObject layoutJson(const Figure &figure)
{
    const Arrangement a = arrange(figure);
    auto box = [](const QRectF &r) { return QJsonArray { r.left(), r.top(), r.width(), r.height() }; };
    QJsonArray panels;
    for (std::size_t i = 0; i < a.panels.size(); ++i) {
        const PanelLayout &p = a.panels[i].axes;
        QJsonArray labels; // the rules' labels, where each went
        for (const QRectF &r : a.panels[i].ruleLabels)
            if (!r.isNull())
                labels.append(box(r));
        panels.append(QJsonObject {
            { QStringLiteral("title"), figure.panels[i].title },
            { QStringLiteral("frame"),
              QJsonArray { p.frame.left(), p.frame.top(), p.frame.width(), p.frame.height() } },
            { QStringLiteral("x"), QJsonArray { p.x0, p.x1 } },
            { QStringLiteral("y"), QJsonArray { p.y0, p.y1 } },
            { QStringLiteral("flipX"), p.flipX },
            { QStringLiteral("flipY"), p.flipY },
            { QStringLiteral("legend"), a.panels[i].legend.entries.empty() ? QJsonValue() : box(a.panels[i].legend.box) },
            { QStringLiteral("labels"), labels },
            { QStringLiteral("yTitle"), figure.panels[i].yTitle.isEmpty() ? QJsonValue() : box(yTitleBox(a.panels[i])) },
        });
    }
    return { { QStringLiteral("panels"), panels } };
}

} // namespace coil::ui::figure
