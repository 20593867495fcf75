#include "ui/SweepPlot.h"

#include "ui/AxisTicks.h"
#include "ui/DirectionStyle.h"

#include <QPainter>

#include <algorithm>
#include <array>
#include <cmath>

namespace stereoavoid {

QImage renderSweepPlot(const std::vector<SweepCount> &counts, const QString &title, QSize size)
{
    QImage image(size, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    QFont font = p.font();
    font.setPixelSize(14);
    p.setFont(font);
    const QFontMetrics fm(font);

    const QRect plot(70, 50, size.width() - 70 - 170, size.height() - 50 - 110);
    QFont titleFont = font;
    titleFont.setPixelSize(18);
    titleFont.setBold(true);
    p.setFont(titleFont);
    p.setPen(Qt::black);
    p.drawText(QRect(0, 10, size.width(), 30), Qt::AlignCenter, title);
    p.setFont(font);

    long long most = 1;
    for (const SweepCount &c : counts)
        most = std::max(most, c.total());
    // Frames are counted in whole numbers: the axis's top is its last whole tick.
    const std::vector<long long> ticks = frameCountTicks(most);
    most = ticks.back();

    // Axes and the frame count grid.
    for (long long tick : ticks) {
        const int y = plot.bottom() - int(std::lround(double(plot.height()) * double(tick) / double(most)));
        p.setPen(QColor(200, 200, 200));
        p.drawLine(plot.left(), y, plot.right(), y);
        p.setPen(Qt::black);
        p.drawText(QRect(0, y - 10, plot.left() - 8, 20), Qt::AlignRight | Qt::AlignVCenter, QString::number(tick));
    }
    p.setPen(Qt::black);
    p.drawLine(plot.bottomLeft(), plot.bottomRight());
    p.drawLine(plot.bottomLeft(), plot.topLeft());
    p.save();
    p.translate(18, plot.center().y());
    p.rotate(-90);
    p.drawText(QRect(-100, -10, 200, 20), Qt::AlignCenter, QStringLiteral("frames"));
    p.restore();

    // Stop last: it sits on top of the bar, where a sweep of min-known shows it grow.
    const std::array<Direction, kDirectionCount> order{Direction::Forward, Direction::Left, Direction::Right,
                                                       Direction::Rotate, Direction::Stop};
    const double slot = counts.empty() ? 0.0 : double(plot.width()) / double(counts.size());
    const double barWidth = std::max(2.0, slot * 0.7);
    for (std::size_t i = 0; i < counts.size(); ++i) {
        const double x = plot.left() + slot * double(i) + (slot - barWidth) / 2.0;
        double y = plot.bottom();
        for (Direction d : order) {
            const double h = double(plot.height()) * double(counts[i].counts[static_cast<std::size_t>(d)]) / double(most);
            if (h > 0.0) {
                const QRectF segment(x, y - h, barWidth, h);
                p.fillRect(segment, directionColor(d));
                p.setPen(QPen(QColor(60, 60, 60), 1.0));
                p.drawRect(segment);
                // The symbol too where it fits: the meaning without the colour.
                if (h >= fm.height() && barWidth >= fm.horizontalAdvance(directionSymbol(d)) + 4) {
                    p.setPen(directionColor(d).lightness() < 110 ? Qt::white : QColor(20, 20, 20));
                    p.drawText(segment, Qt::AlignCenter, directionSymbol(d));
                }
                p.setPen(Qt::black);
            }
            y -= h;
        }
        // The setting under its bar, turned when they are many.
        p.save();
        p.translate(x + barWidth / 2.0, plot.bottom() + 8);
        if (counts.size() > 6 || fm.horizontalAdvance(QString::fromStdString(counts[i].label)) > slot)
            p.rotate(35);
        p.drawText(QRect(-4, 0, 200, 20), Qt::AlignLeft | Qt::AlignTop, QString::fromStdString(counts[i].label));
        p.restore();
    }

    // Legend.
    int ly = plot.top();
    for (Direction d : order) {
        const QRect swatch(plot.right() + 20, ly, 18, 18);
        p.fillRect(swatch, directionColor(d));
        p.setPen(QPen(QColor(60, 60, 60), 1.0));
        p.drawRect(swatch);
        p.setPen(Qt::black);
        p.drawText(QRect(plot.right() + 46, ly, 140, 18), Qt::AlignLeft | Qt::AlignVCenter,
                   directionSymbol(d) + QLatin1Char(' ') + directionLabel(d).toLower());
        ly += 26;
    }
    return image;
}

} // namespace stereoavoid
