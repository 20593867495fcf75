// Bumblebee2 frames: de-interlacing the 16-bit stereo stream and demosaicing each camera, on
// synthetic frames whose content is known.
#include "core/capture/dc1394/BumblebeeImage.h"

#include <QTest>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

using namespace stereoavoid;

Q_DECLARE_METATYPE(stereoavoid::BayerPattern)
Q_DECLARE_METATYPE(stereoavoid::BayerMethod)
Q_DECLARE_METATYPE(cv::Size)

namespace {

// The mosaic a sensor with `pattern` ("RGGB": R at (0,0), G at (1,0) and (0,1), B at (1,1))
// records of a scene of one colour.
cv::Mat mosaicOf(const char *pattern, cv::Vec3b bgr, cv::Size size)
{
    cv::Mat mosaic(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
            const char c = pattern[(y % 2) * 2 + (x % 2)];
            mosaic.at<std::uint8_t>(y, x) = c == 'R' ? bgr[2] : c == 'G' ? bgr[1] : bgr[0];
        }
    }
    return mosaic;
}

// What the camera sends: each 16-bit pixel holds `first`'s byte, then `second`'s.
std::vector<std::uint8_t> interleave(const cv::Mat &first, const cv::Mat &second)
{
    std::vector<std::uint8_t> bytes(first.total() * 2);
    for (std::size_t i = 0; i < first.total(); ++i) {
        bytes[2 * i] = first.data[i];
        bytes[2 * i + 1] = second.data[i];
    }
    return bytes;
}

cv::Mat gradient(cv::Size size, int seed)
{
    cv::Mat image(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((x * 7 + y * 13 + seed) & 0xFF);
    return image;
}

// Largest difference from `bgr` over every pixel.
int maxDeviation(const cv::Mat &image, cv::Vec3b bgr)
{
    int worst = 0;
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(p[c]) - int(bgr[c])));
        }
    }
    return worst;
}

const cv::Size kSize(16, 12);

} // namespace

class TestBumblebeeImage : public QObject
{
    Q_OBJECT

private slots:
    void bayerRegister_data()
    {
        QTest::addColumn<quint32>("value");
        QTest::addColumn<bool>("known");
        QTest::addColumn<BayerPattern>("pattern");
        QTest::newRow("'RGGB'") << quint32(0x52474742) << true << BayerPattern::RGGB;
        QTest::newRow("'GBRG'") << quint32(0x47425247) << true << BayerPattern::GBRG;
        QTest::newRow("'GRBG'") << quint32(0x47524247) << true << BayerPattern::GRBG;
        QTest::newRow("'BGGR'") << quint32(0x42474752) << true << BayerPattern::BGGR;
        QTest::newRow("'YYYY': monochrome sensor") << quint32(0x59595959) << true << BayerPattern::Mono;
        QTest::newRow("zero: not a Point Grey register") << quint32(0) << false << BayerPattern::Mono;
        QTest::newRow("'GGRB': no such tile") << quint32(0x47475242) << false << BayerPattern::Mono;
        QTest::newRow("'YYYY' with a stray bit") << quint32(0x59595958) << false << BayerPattern::Mono;
    }

    void bayerRegister()
    {
        QFETCH(quint32, value);
        QFETCH(bool, known);
        QFETCH(BayerPattern, pattern);
        const auto parsed = bayerPatternFromRegister(value);
        QCOMPARE(parsed.has_value(), known);
        if (known) {
            QVERIFY(*parsed == pattern);
            QCOMPARE(bayerPatternRegisterValue(pattern), std::uint32_t(value));
        }
    }

    void monoDeinterlace_data()
    {
        QTest::addColumn<bool>("swap");
        QTest::newRow("camera order: right in the first byte") << false;
        QTest::newRow("swapLeftRight: left in the first byte") << true;
    }

    void monoDeinterlace()
    {
        QFETCH(bool, swap);
        const cv::Mat leftScene = gradient(kSize, 0);
        const cv::Mat rightScene = gradient(kSize, 100);
        const auto bytes = swap ? interleave(leftScene, rightScene) : interleave(rightScene, leftScene);

        BumblebeeDecodeOptions options;
        options.pattern = BayerPattern::Mono;
        options.swapLeftRight = swap;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        const auto decoded = decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right);
        QVERIFY2(decoded, decoded ? "" : decoded.error().c_str());
        QCOMPARE(left.type(), CV_8UC1);
        QCOMPARE(left.size(), kSize);
        QCOMPARE(cv::norm(left, leftScene, cv::NORM_INF), 0.0);
        QCOMPARE(cv::norm(right, rightScene, cv::NORM_INF), 0.0);
    }

    void demosaicUniformScene_data()
    {
        QTest::addColumn<QByteArray>("pattern");
        QTest::addColumn<BayerPattern>("tile");
        QTest::addColumn<BayerMethod>("method");
        const struct {
            const char *name;
            BayerPattern tile;
        } patterns[] = {{"RGGB", BayerPattern::RGGB},
                        {"GBRG", BayerPattern::GBRG},
                        {"GRBG", BayerPattern::GRBG},
                        {"BGGR", BayerPattern::BGGR}};
        const struct {
            const char *name;
            BayerMethod method;
        } methods[] = {{"nearest", BayerMethod::Nearest}, {"bilinear", BayerMethod::Bilinear}, {"HQ linear", BayerMethod::HqLinear}};
        for (const auto &p : patterns) {
            for (const auto &m : methods) {
                QTest::addRow("%s, %s: left red, right blue", p.name, m.name) << QByteArray(p.name) << p.tile << m.method;
            }
        }
    }

    // A uniform scene decodes to itself, every pixel, edges included; the left camera saw red
    // and the right one blue, so a swapped pair or swapped channels both fail.
    void demosaicUniformScene()
    {
        QFETCH(QByteArray, pattern);
        QFETCH(BayerPattern, tile);
        QFETCH(BayerMethod, method);
        const cv::Vec3b red(0, 0, 255);
        const cv::Vec3b blue(255, 0, 0);
        const auto bytes = interleave(mosaicOf(pattern.constData(), blue, kSize), mosaicOf(pattern.constData(), red, kSize));

        BumblebeeDecodeOptions options;
        options.pattern = tile;
        options.method = method;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        const auto decoded = decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right);
        QVERIFY2(decoded, decoded ? "" : decoded.error().c_str());
        QCOMPARE(left.type(), CV_8UC3);
        QCOMPARE(left.size(), kSize);
        QCOMPARE(maxDeviation(left, red), 0);
        QCOMPARE(maxDeviation(right, blue), 0);
    }

    void demosaicMixedColour_data()
    {
        QTest::addColumn<QByteArray>("pattern");
        QTest::addColumn<BayerPattern>("tile");
        QTest::newRow("RGGB") << QByteArray("RGGB") << BayerPattern::RGGB;
        QTest::newRow("GBRG") << QByteArray("GBRG") << BayerPattern::GBRG;
        QTest::newRow("GRBG") << QByteArray("GRBG") << BayerPattern::GRBG;
        QTest::newRow("BGGR") << QByteArray("BGGR") << BayerPattern::BGGR;
    }

    // Three different channel values, so that any channel mix-up shows.
    void demosaicMixedColour()
    {
        QFETCH(QByteArray, pattern);
        QFETCH(BayerPattern, tile);
        const cv::Vec3b olive(30, 120, 220);
        const cv::Vec3b teal(200, 160, 10);
        const auto bytes = interleave(mosaicOf(pattern.constData(), teal, kSize), mosaicOf(pattern.constData(), olive, kSize));
        BumblebeeDecodeOptions options;
        options.pattern = tile;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        QVERIFY(decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right));
        QCOMPARE(maxDeviation(left, olive), 0);
        QCOMPARE(maxDeviation(right, teal), 0);
    }

    // A mosaic read with the wrong tile gives wrong colours: the pattern really is used.
    void wrongPatternGivesWrongColours()
    {
        const cv::Vec3b red(0, 0, 255);
        const auto bytes = interleave(mosaicOf("RGGB", red, kSize), mosaicOf("RGGB", red, kSize));
        BumblebeeDecodeOptions options;
        options.pattern = BayerPattern::BGGR;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        QVERIFY(decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right));
        QVERIFY(maxDeviation(left, red) > 200);
    }

    void buffersReused()
    {
        const auto bytes = interleave(mosaicOf("RGGB", {1, 2, 3}, kSize), mosaicOf("RGGB", {4, 5, 6}, kSize));
        BumblebeeDecodeOptions options;
        options.pattern = BayerPattern::RGGB;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        QVERIFY(decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right));
        const std::uint8_t *leftData = left.data;
        const std::uint8_t *scratchData = scratch.deinterlaced.data();
        QVERIFY(decodeBumblebeeFrame(bytes, kSize, options, scratch, left, right));
        QCOMPARE(left.data, leftData);
        QCOMPARE(scratch.deinterlaced.data(), scratchData);
    }

    // A frame still held by a consumer is not overwritten by the next decode.
    void heldFrameLeftAlone()
    {
        const cv::Size size = kSize;
        BumblebeeDecodeOptions options;
        options.pattern = BayerPattern::Mono;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        QVERIFY(decodeBumblebeeFrame(interleave(gradient(size, 1), gradient(size, 2)), size, options, scratch, left, right));
        const cv::Mat held = left;
        const cv::Mat expected = held.clone();
        QVERIFY(decodeBumblebeeFrame(interleave(gradient(size, 50), gradient(size, 60)), size, options, scratch, left, right));
        QVERIFY(held.data != left.data);
        QCOMPARE(cv::norm(held, expected, cv::NORM_INF), 0.0);
        QCOMPARE(cv::norm(left, gradient(size, 60), cv::NORM_INF), 0.0);
    }

    void bayerMinimumSizes()
    {
        QCOMPARE(bayerMinimumSize(BayerMethod::Nearest), cv::Size(2, 2));
        QCOMPARE(bayerMinimumSize(BayerMethod::Bilinear), cv::Size(3, 3));
        QCOMPARE(bayerMinimumSize(BayerMethod::HqLinear), cv::Size(5, 5));
    }

    void everySmallSize_data()
    {
        QTest::addColumn<QByteArray>("pattern");
        QTest::addColumn<BayerPattern>("tile");
        QTest::addColumn<BayerMethod>("method");
        QTest::addColumn<cv::Size>("minimum");
        QTest::addColumn<bool>("swap");
        const struct {
            const char *name;
            BayerPattern tile;
        } patterns[] = {{"YYYY", BayerPattern::Mono},
                        {"RGGB", BayerPattern::RGGB},
                        {"GBRG", BayerPattern::GBRG},
                        {"GRBG", BayerPattern::GRBG},
                        {"BGGR", BayerPattern::BGGR}};
        // libdc1394's loops need a column and a row inside the border each method leaves black
        // (nearest: right and bottom, bilinear: 1 all round, HQ linear: 2 all round).
        const struct {
            const char *name;
            BayerMethod method;
            cv::Size minimum;
        } methods[] = {{"nearest", BayerMethod::Nearest, {2, 2}},
                       {"bilinear", BayerMethod::Bilinear, {3, 3}},
                       {"HQ linear", BayerMethod::HqLinear, {5, 5}}};
        for (const auto &p : patterns) {
            for (const auto &m : methods) {
                for (const bool swap : {false, true}) {
                    const cv::Size minimum = p.tile == BayerPattern::Mono ? cv::Size(1, 1) : m.minimum;
                    QTest::addRow("%s, %s%s", p.name, m.name, swap ? ", left first" : "")
                        << QByteArray(p.name) << p.tile << m.method << minimum << swap;
                }
            }
        }
    }

    // Every frame from 1x1 to 16x40 either decodes to the uniform scene it shows, edges included,
    // or is refused with its size and the minimum; none may run libdc1394 past its buffers
    // (HQ linear once wrote through the heap at heights 2 and 3, and at widths 2 to 4).
    void everySmallSize()
    {
        QFETCH(QByteArray, pattern);
        QFETCH(BayerPattern, tile);
        QFETCH(BayerMethod, method);
        QFETCH(cv::Size, minimum);
        QFETCH(bool, swap);
        const cv::Vec3b red(0, 0, 255);
        const cv::Vec3b blue(255, 0, 0);
        const bool mono = tile == BayerPattern::Mono;
        BumblebeeDecodeOptions options;
        options.pattern = tile;
        options.method = method;
        options.swapLeftRight = swap;
        BumblebeeScratch scratch;
        for (int width = 1; width <= 16; ++width) {
            for (int height = 1; height <= 40; ++height) {
                const cv::Size size(width, height);
                const cv::Mat leftScene = mono ? gradient(size, 3) : mosaicOf(pattern.constData(), red, size);
                const cv::Mat rightScene = mono ? gradient(size, 90) : mosaicOf(pattern.constData(), blue, size);
                const auto bytes = swap ? interleave(leftScene, rightScene) : interleave(rightScene, leftScene);
                // Fresh outputs each time, allocated to the exact size.
                cv::Mat left, right;
                const auto decoded = decodeBumblebeeFrame(bytes, size, options, scratch, left, right);
                const QByteArray where = QByteArray::number(width) + "x" + QByteArray::number(height);
                if (width < minimum.width || height < minimum.height) {
                    QVERIFY2(!decoded, where.constData());
                    const QString message = QString::fromStdString(decoded.error());
                    QVERIFY2(message.contains(QString::fromLatin1(where)), qPrintable(message));
                    QVERIFY2(message.contains(QStringLiteral("%1x%2").arg(minimum.width).arg(minimum.height)),
                             qPrintable(message));
                    continue;
                }
                QVERIFY2(decoded, (where + ": " + (decoded ? "" : decoded.error().c_str())).constData());
                QCOMPARE(left.size(), size);
                if (mono) {
                    QVERIFY2(cv::norm(left, leftScene, cv::NORM_INF) == 0.0, where.constData());
                    QVERIFY2(cv::norm(right, rightScene, cv::NORM_INF) == 0.0, where.constData());
                } else {
                    QVERIFY2(maxDeviation(left, red) == 0, where.constData());
                    QVERIFY2(maxDeviation(right, blue) == 0, where.constData());
                }
            }
        }
    }

    void badInput_data()
    {
        QTest::addColumn<int>("bytes");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<QString>("message");
        QTest::newRow("one row short") << 2 * 16 * 11 << 16 << 12 << "expected 384";
        QTest::newRow("8-bit frame for 16-bit pixels") << 16 * 12 << 16 << 12 << "expected 384";
        QTest::newRow("no size") << 0 << 0 << 0 << "no size";
    }

    void badInput()
    {
        QFETCH(int, bytes);
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(QString, message);
        const std::vector<std::uint8_t> data(static_cast<std::size_t>(bytes), 0);
        BumblebeeDecodeOptions options;
        options.pattern = BayerPattern::RGGB;
        BumblebeeScratch scratch;
        cv::Mat left, right;
        const auto decoded = decodeBumblebeeFrame(data, cv::Size(width, height), options, scratch, left, right);
        QVERIFY(!decoded);
        QVERIFY2(QString::fromStdString(decoded.error()).contains(message), decoded.error().c_str());
    }
};

QTEST_APPLESS_MAIN(TestBumblebeeImage)
#include "tst_bumblebeeimage.moc"
