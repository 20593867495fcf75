// The direction palette: told apart with normal vision and with the common colour-vision
// deficiencies, simulated with Machado, Oliveira & Fernandes (2009) at full severity.
#include "ui/AxisTicks.h"
#include "ui/DirectionStyle.h"
#include "ui/WindowStyle.h"

#include <QTest>

#include <array>
#include <cmath>

using namespace stereoavoid;

namespace {

using Matrix = std::array<std::array<double, 3>, 3>;
using Triple = std::array<double, 3>;

struct Vision {
    const char *name;
    Matrix matrix; // on linear RGB
};

const Vision kVisions[] = {
    {"normal", {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}},
    {"protanopia", {{{0.152286, 1.052583, -0.204868}, {0.114503, 0.786281, 0.099216}, {-0.003882, -0.048116, 1.051998}}}},
    {"deuteranopia", {{{0.367322, 0.860646, -0.227968}, {0.280085, 0.672501, 0.047413}, {-0.011820, 0.042940, 0.968881}}}},
    {"tritanopia", {{{1.255528, -0.076749, -0.178779}, {-0.078411, 0.930809, 0.147602}, {0.004733, 0.691367, 0.303900}}}},
};

double linear(int channel)
{
    const double c = channel / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// CIE L*a*b* (D65) of `colour` as `vision` sees it.
Triple labAsSeen(const QColor &colour, const Vision &vision)
{
    const Triple rgb{linear(colour.red()), linear(colour.green()), linear(colour.blue())};
    Triple seen{};
    for (int i = 0; i < 3; ++i)
        seen[i] = std::clamp(vision.matrix[i][0] * rgb[0] + vision.matrix[i][1] * rgb[1] + vision.matrix[i][2] * rgb[2], 0.0, 1.0);
    const double x = (0.4124 * seen[0] + 0.3576 * seen[1] + 0.1805 * seen[2]) / 0.95047;
    const double y = 0.2126 * seen[0] + 0.7152 * seen[1] + 0.0722 * seen[2];
    const double z = (0.0193 * seen[0] + 0.1192 * seen[1] + 0.9505 * seen[2]) / 1.08883;
    const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
    return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

double deltaE(const Triple &a, const Triple &b)
{
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

struct Named {
    const char *name;
    QColor colour;
};

std::vector<Named> palette()
{
    return {{"forward", directionColor(Direction::Forward)}, {"left", directionColor(Direction::Left)},
            {"right", directionColor(Direction::Right)},     {"rotate", directionColor(Direction::Rotate)},
            {"stop", directionColor(Direction::Stop)},       {"unknown", unknownColor()}};
}

} // namespace

class TestDirectionStyle : public QObject
{
    Q_OBJECT

private slots:
    void everyPairIsToldApart_data()
    {
        QTest::addColumn<int>("vision");
        for (int v = 0; v < int(std::size(kVisions)); ++v)
            QTest::newRow(kVisions[v].name) << v;
    }

    // 15 in CIE76 is several times the difference one notices side by side (about 2.3). Unknown
    // is never shown by its colour alone (a hatch, dashes), and stays darker than a known
    // window's white: 9 from every direction.
    void everyPairIsToldApart()
    {
        QFETCH(int, vision);
        const auto colours = palette();
        for (std::size_t i = 0; i < colours.size(); ++i) {
            for (std::size_t j = i + 1; j < colours.size(); ++j) {
                const double d = deltaE(labAsSeen(colours[i].colour, kVisions[vision]),
                                        labAsSeen(colours[j].colour, kVisions[vision]));
                const bool unknown = j == colours.size() - 1;
                QVERIFY2(d >= (unknown ? 9.0 : 15.0), qPrintable(QStringLiteral("%1 and %2: %3").arg(QLatin1String(colours[i].name),
                                                                                QLatin1String(colours[j].name))
                                                   .arg(d, 0, 'f', 1)));
            }
        }
    }

    void theAlarmAndTheUnknownComeFromTheTable()
    {
        QVERIFY(alarmColor() == directionColor(Direction::Stop));
        QVERIFY(unknownWindowColor() == unknownColor());
    }

    // Captions in a direction's colour are darkened or lightened until they can be read, on the
    // light and dark themes and the teleoperation view's black.
    void textInADirectionsColourCanBeRead()
    {
        for (const QColor background : {QColor(Qt::white), QColor(239, 239, 239), QColor(49, 54, 59), QColor(12, 12, 12)}) {
            for (const Named &n : palette()) {
                for (double wanted : {3.0, 4.5}) {
                    const QColor text = readableOn(n.colour, background, wanted);
                    QVERIFY2(contrastRatio(text, background) >= wanted,
                             qPrintable(QStringLiteral("%1 on %2: %3").arg(QLatin1String(n.name), background.name())
                                            .arg(contrastRatio(text, background))));
                    if (contrastRatio(n.colour, background) >= wanted)
                        QVERIFY(text == n.colour); // left as it is where it can be read
                    else if (n.colour.hsvSaturation() > 50 && text.hsvSaturation() > 20)
                        QVERIFY2(std::abs(text.hsvHue() - n.colour.hsvHue()) <= 8, n.name); // the same hue
                }
            }
        }
        QCOMPARE(contrastRatio(Qt::black, Qt::white), 21.0);
    }

    void everyDirectionHasItsOwnSymbol()
    {
        QSet<QString> symbols;
        for (Direction d : {Direction::Forward, Direction::Left, Direction::Right, Direction::Rotate, Direction::Stop})
            symbols.insert(directionSymbol(d));
        QCOMPARE(symbols.size(), 5);
    }

    void frameCountTicksAreWholeNumbers_data()
    {
        QTest::addColumn<long long>("most");
        for (long long most : {0LL, 1LL, 2LL, 3LL, 5LL, 7LL, 10LL, 13LL, 99LL, 100LL, 1001LL, 123457LL})
            QTest::newRow(qPrintable(QString::number(most))) << most;
    }

    void frameCountTicksAreWholeNumbers()
    {
        QFETCH(long long, most);
        const std::vector<long long> ticks = frameCountTicks(most);
        QCOMPARE(ticks.front(), 0LL);
        QVERIFY(ticks.back() >= most);
        QVERIFY2(ticks.size() >= 2 && ticks.size() <= 6, qPrintable(QString::number(ticks.size())));
        const long long step = ticks[1] - ticks[0];
        QVERIFY(step >= 1);
        for (std::size_t i = 1; i < ticks.size(); ++i)
            QCOMPARE(ticks[i] - ticks[i - 1], step);
        QVERIFY2(ticks.back() - step < std::max(most, 1LL), "no tick beyond the one that reaches the count");
    }
};

QTEST_APPLESS_MAIN(TestDirectionStyle)
#include "tst_directionstyle.moc"
