// Hysteresis on the suggestion: a new direction must persist before it is suggested.
#include "core/decision/SuggestionStabilizer.h"

#include <QTest>

using namespace stereoavoid;

namespace {

Direction parse(QChar c)
{
    switch (c.toLatin1()) {
    case 'L': return Direction::Left;
    case 'R': return Direction::Right;
    case 'T': return Direction::Rotate;
    case 'S': return Direction::Stop;
    default: return Direction::Forward;
    }
}

} // namespace

class TestSuggestionStabilizer : public QObject
{
    Q_OBJECT

private slots:
    void sequences_data()
    {
        QTest::addColumn<int>("holdFrames");
        QTest::addColumn<int>("holdMs");
        QTest::addColumn<int>("frameMs");
        QTest::addColumn<QString>("raw");
        QTest::addColumn<QString>("held");
        // F forward, L left, R right, T turn around, S stop; one letter a frame.
        QTest::newRow("no hysteresis: held is raw") << 0 << 0 << 100 << "FLFRRT" << "FLFRRT";
        QTest::newRow("3 frames: a one-frame flicker is ignored") << 3 << 0 << 100 << "FFLFFF" << "FFFFFF";
        QTest::newRow("3 frames: a lasting change comes on its third frame") << 3 << 0 << 100 << "FFLLLL" << "FFFFLL";
        QTest::newRow("3 frames: alternating never changes") << 3 << 0 << 100 << "FLRLRLR" << "FFFFFFF";
        QTest::newRow("3 frames: the count starts over for each challenger") << 3 << 0 << 100 << "FLLRRRR" << "FFFFFRR";
        QTest::newRow("250 ms at 100 ms a frame: 300 ms after the first left") << 0 << 250 << 100 << "FLLLLF" << "FFFFLL";
        QTest::newRow("both: 2 frames and 250 ms, the time decides") << 2 << 250 << 100 << "FLLLL" << "FFFFL";
        QTest::newRow("both: 4 frames and 100 ms, the frames decide") << 4 << 100 << 100 << "FLLLLL" << "FFFFLL";
        QTest::newRow("3 frames: turning around comes at once") << 3 << 0 << 100 << "FFTTFFFF" << "FFTTTTFF";
        QTest::newRow("3 frames: stop comes at once, the way back is held") << 3 << 0 << 100 << "FSSLLLL" << "FSSSSLL";
        QTest::newRow("500 ms: a one-frame stop is still sent") << 0 << 500 << 100 << "FFSFFFFFFF" << "FFSSSSSSFF";
    }

    void sequences()
    {
        QFETCH(int, holdFrames);
        QFETCH(int, holdMs);
        QFETCH(int, frameMs);
        QFETCH(QString, raw);
        QFETCH(QString, held);
        SuggestionStabilizer s(StabilizerOptions{holdFrames, holdMs});
        QString out;
        for (qsizetype i = 0; i < raw.size(); ++i) {
            const Direction d = s.update(parse(raw[i]), 1000 + i * frameMs);
            out += QLatin1Char(d == Direction::Left ? 'L' : d == Direction::Right ? 'R' : d == Direction::Rotate ? 'T'
                               : d == Direction::Stop ? 'S' : 'F');
        }
        QCOMPARE(out, held);
    }
};

QTEST_APPLESS_MAIN(TestSuggestionStabilizer)
#include "tst_suggestionstabilizer.moc"
