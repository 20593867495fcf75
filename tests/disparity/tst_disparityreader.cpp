// Reading disparity map files: formats, scale, invalid values, and clear errors for bad files.
#include "core/disparity/DisparityReader.h"

#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

using namespace stereoavoid;

namespace {

void writeBytes(const std::string &path, const std::string &bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A PFM file as Middlebury writes it: rows bottom to top; a negative scale means little endian.
void writePfm(const std::string &path, const cv::Mat1f &image, bool littleEndian)
{
    std::string bytes = "Pf\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n"
        + (littleEndian ? "-1.0\n" : "1.0\n");
    for (int y = image.rows - 1; y >= 0; --y) {
        for (int x = 0; x < image.cols; ++x) {
            char raw[4];
            std::memcpy(raw, &image(y, x), 4);
            if (!littleEndian)
                std::swap(raw[0], raw[3]), std::swap(raw[1], raw[2]);
            bytes.append(raw, 4);
        }
    }
    writeBytes(path, bytes);
}

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

class TestDisparityReader : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;
    std::string file(const char *name) const { return m_dir.filePath(QString::fromLatin1(name)).toStdString(); }

private slots:
    void integerFormats_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("depth");
        QTest::newRow("8-bit PNG") << "map8.png" << CV_8U;
        QTest::newRow("16-bit PNG") << "map16.png" << CV_16U;
        QTest::newRow("8-bit PGM") << "map8.pgm" << CV_8U;
        QTest::newRow("16-bit PGM") << "map16.pgm" << CV_16U;
    }

    void integerFormats()
    {
        QFETCH(QString, name);
        QFETCH(int, depth);
        cv::Mat stored(4, 6, depth, cv::Scalar(0));
        const double big = depth == CV_16U ? 40000.0 : 200.0;
        stored.at<uchar>(0, 0) = 0; // invalid
        if (depth == CV_16U) {
            stored.at<ushort>(1, 2) = 40000;
            stored.at<ushort>(3, 5) = 7;
        } else {
            stored.at<uchar>(1, 2) = 200;
            stored.at<uchar>(3, 5) = 7;
        }
        const std::string path = m_dir.filePath(name).toStdString();
        QVERIFY(cv::imwrite(path, stored));

        const auto map = readDisparityMap(path, DisparityEncoding{4.0, 0.0});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(map->width(), 6);
        QCOMPARE(map->height(), 4);
        QCOMPARE(double(map->pixels(1, 2)), big / 4.0);
        QCOMPARE(double(map->pixels(3, 5)), 7.0 / 4.0);
        QVERIFY(std::isnan(map->pixels(0, 0)));
        QCOMPARE(cv::countNonZero(map->validMask()), 2);
    }

    void chosenInvalidValue()
    {
        cv::Mat1b stored(2, 3, uchar(255));
        stored(0, 1) = 0;
        const std::string path = file("invalid255.png");
        QVERIFY(cv::imwrite(path, stored));
        const auto map = readDisparityMap(path, DisparityEncoding{1.0, 255.0});
        QVERIFY(map);
        QCOMPARE(cv::countNonZero(map->validMask()), 1);
        QCOMPARE(double(map->pixels(0, 1)), 0.0); // 0 is a real disparity when 255 marks invalid
    }

    // Below the search range's smallest disparity nothing can be a match: invalid in every format,
    // the minimum compared after the scale.
    void belowMinimumIsInvalid_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("depth");
        QTest::newRow("8-bit PNG") << "low8.png" << CV_8U;
        QTest::newRow("16-bit PNG") << "low16.png" << CV_16U;
        QTest::newRow("8-bit PGM") << "low8.pgm" << CV_8U;
        QTest::newRow("16-bit PGM") << "low16.pgm" << CV_16U;
        QTest::newRow("PFM") << "low.pfm" << CV_32F;
    }

    void belowMinimumIsInvalid()
    {
        QFETCH(QString, name);
        QFETCH(int, depth);
        // Stored 7, 8, 40 and 3 at scale 4: 1.75, 2, 10 and 0.75 px; minimum 2 px.
        cv::Mat1f values(1, 4);
        values << 7.0f, 8.0f, 40.0f, 3.0f;
        const std::string path = m_dir.filePath(name).toStdString();
        if (depth == CV_32F) {
            writePfm(path, values, true);
        } else {
            cv::Mat stored;
            values.convertTo(stored, depth);
            QVERIFY(cv::imwrite(path, stored));
        }
        const auto map = readDisparityMap(path, DisparityEncoding{4.0, 0.0, 2.0});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QVERIFY(std::isnan(map->pixels(0, 0)));
        QCOMPARE(double(map->pixels(0, 1)), 2.0); // the minimum itself is a disparity
        QCOMPARE(double(map->pixels(0, 2)), 10.0);
        QVERIFY(std::isnan(map->pixels(0, 3)));
        QCOMPARE(cv::countNonZero(map->validMask()), 2);
    }

    void negativePfmValues_data()
    {
        QTest::addColumn<double>("minimum");
        QTest::addColumn<int>("valid");
        QTest::addColumn<double>("minusFive");
        // Row 0 is -5 throughout, row 1 holds a -300 region beside 0 and 30.
        QTest::newRow("minimum 0 (default): every negative value is invalid") << 0.0 << 2 << qQNaN();
        QTest::newRow("minimum -16: -5 is a disparity, -300 is not") << -16.0 << 6 << -5.0;
    }

    // A negative value once counted as a valid disparity: an all -5 map had window means of -5,
    // and a -300 region made `mean` choose its window.
    void negativePfmValues()
    {
        QFETCH(double, minimum);
        QFETCH(int, valid);
        QFETCH(double, minusFive);
        cv::Mat1f image(2, 4, -5.0f);
        image(1, 0) = -300.0f;
        image(1, 1) = -300.0f;
        image(1, 2) = 0.0f;
        image(1, 3) = 30.0f;
        const std::string path = file("negative.pfm");
        writePfm(path, image, true);
        DisparityEncoding encoding;
        encoding.invalidValue = -1.0; // so that 0 is a disparity here
        encoding.minDisparity = minimum;
        const auto map = readDisparityMap(path, encoding);
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(cv::countNonZero(map->validMask()), valid);
        for (int x = 0; x < 4; ++x) {
            if (std::isnan(minusFive))
                QVERIFY(std::isnan(map->pixels(0, x)));
            else
                QCOMPARE(double(map->pixels(0, x)), minusFive);
        }
        QVERIFY(std::isnan(map->pixels(1, 0)));
        QVERIFY(std::isnan(map->pixels(1, 1)));
        QCOMPARE(double(map->pixels(1, 2)), 0.0);
        QCOMPARE(double(map->pixels(1, 3)), 30.0);
    }

    // A finite stored value whose disparity overflows a float is no disparity either.
    void scaledToInfinityIsInvalid()
    {
        cv::Mat1f image(1, 3, 3.0e38f);
        image(0, 1) = 12.0f;
        const std::string path = file("huge.pfm");
        writePfm(path, image, false);
        const auto map = readDisparityMap(path, DisparityEncoding{0.5, 0.0});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QVERIFY(std::isnan(map->pixels(0, 0)));
        QCOMPARE(double(map->pixels(0, 1)), 24.0);
        QCOMPARE(cv::countNonZero(map->validMask()), 1);
    }

    void pfmRowsBottomToTop_data()
    {
        QTest::addColumn<bool>("littleEndian");
        QTest::newRow("little endian (scale -1)") << true;
        QTest::newRow("big endian (scale 1)") << false;
    }

    void pfmRowsBottomToTop()
    {
        QFETCH(bool, littleEndian);
        cv::Mat1f image(3, 4);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x)
                image(y, x) = float(10 * y + x) + 0.25f;
        image(0, 0) = std::numeric_limits<float>::infinity(); // Middlebury 2014's "unknown"
        image(2, 3) = std::numeric_limits<float>::quiet_NaN();
        const std::string path = file(littleEndian ? "le.pfm" : "be.pfm");
        writePfm(path, image, littleEndian);

        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(map->height(), 3);
        QCOMPARE(double(map->pixels(0, 1)), 1.25);  // top row first in memory
        QCOMPARE(double(map->pixels(2, 0)), 20.25); // bottom row
        QVERIFY(std::isnan(map->pixels(0, 0)));     // infinity is invalid
        QVERIFY(std::isnan(map->pixels(2, 3)));     // NaN is invalid
        QCOMPARE(cv::countNonZero(map->validMask()), 10);
    }

    // SPEC 3: a PFM's values are pixels as stored; the scale field's magnitude is not a unit.
    void pfmScaleMagnitudeIsIgnored()
    {
        cv::Mat1f image(2, 3, 40.5f);
        const std::string path = file("middlebury-scale.pfm");
        std::string bytes = "Pf\n3 2\n-0.003922\n";
        for (int i = 0; i < 6; ++i)
            bytes.append(reinterpret_cast<const char *>(&image(0, 0)), 4);
        writeBytes(path, bytes);
        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(double(map->pixels(1, 2)), 40.5);
        // --disparity-scale still applies on top, as for any map.
        QCOMPARE(double(readDisparityMap(path, DisparityEncoding{2.0, 0.0})->pixels(0, 0)), 20.25);
    }

    // The real Middlebury 2014 file (written with scale -0.003922): disparities of 9.4 to 62.9 px,
    // not 255 times that. Values checked against the file's own bytes.
    void middlebury2014PfmReadsAsStored()
    {
        const std::string path = STEREOAVOID_TESTS_DATA "/middlebury-motorcycle-2014/disp1GT.pfm";
        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(map->width(), 741);
        QCOMPARE(map->height(), 497);
        double low = 0.0, high = 0.0;
        cv::minMaxLoc(map->pixels, &low, &high, nullptr, nullptr, map->validMask());
        QVERIFY2(std::abs(low - 9.434986) < 1e-4 && std::abs(high - 62.880585) < 1e-4,
                 qPrintable(QStringLiteral("range %1..%2").arg(low).arg(high)));
        QCOMPARE(cv::countNonZero(map->validMask()), 362328); // inf is unknown
        QVERIFY(std::abs(map->pixels(0, 370) - 22.8392f) < 1e-3f); // first row of the image: last in the file
        QVERIFY(std::abs(map->pixels(248, 370) - 54.1126f) < 1e-3f);
        QVERIFY(std::isnan(map->pixels(248, 100)));
    }

    void brokenPfm_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("problem");
        QTest::newRow("data shorter than the header says") << QByteArray("Pf\n4 4\n-1.0\n0123456789") << "truncated PFM";
        QTest::newRow("no height") << QByteArray("Pf\n4 x\n-1.0\n") << "no valid width and height";
        QTest::newRow("zero scale") << QByteArray("Pf\n1 1\n0\n\0\0\0\0", 13) << "no valid scale";
        QTest::newRow("colour PFM") << QByteArray("PF\n1 1\n-1.0\n000011112222") << "3 channels";
    }

    void brokenPfm()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, problem);
        const std::string path = file("broken.pfm");
        writeBytes(path, bytes.toStdString());
        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY(!map);
        const QString error = QString::fromStdString(map.error());
        QVERIFY2(error.startsWith(QString::fromStdString(path)) && error.contains(problem), qPrintable(error));
    }

    void realGroundTruth()
    {
        const auto map = readDisparityMap(STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png", DisparityEncoding{4.0, 0.0});
        QVERIFY(map);
        QCOMPARE(map->width(), 450);
        QCOMPARE(map->height(), 375);
        double lo = 0, hi = 0;
        cv::minMaxLoc(map->pixels, &lo, &hi, nullptr, nullptr, map->validMask());
        QCOMPARE(lo, 12.5); // the data set's documented range
        QCOMPARE(hi, 52.75);
    }

    // A map file cut anywhere is refused naming the file, and one with bytes overwritten is read
    // or refused naming it: never a throw, never a partly filled map.
    void truncatedAndGarbage_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("depth");
        QTest::newRow("8-bit PNG") << "cut8.png" << CV_8U;
        QTest::newRow("16-bit PNG") << "cut16.png" << CV_16U;
        QTest::newRow("8-bit PGM") << "cut8.pgm" << CV_8U;
        QTest::newRow("16-bit PGM") << "cut16.pgm" << CV_16U;
        QTest::newRow("PFM") << "cut.pfm" << CV_32F;
    }

    void truncatedAndGarbage()
    {
        QFETCH(QString, name);
        QFETCH(int, depth);
        cv::Mat1f values(5, 7);
        cv::randu(values, 1.0f, 200.0f);
        const std::string path = m_dir.filePath(name).toStdString();
        if (depth == CV_32F) {
            writePfm(path, values, true);
        } else {
            cv::Mat stored;
            values.convertTo(stored, depth);
            QVERIFY(cv::imwrite(path, stored));
        }
        const std::string whole = readAll(path);
        QVERIFY(readDisparityMap(path, DisparityEncoding{}));
        for (std::size_t cut = 0; cut < whole.size(); ++cut) {
            writeBytes(path, whole.substr(0, cut));
            const auto map = readDisparityMap(path, DisparityEncoding{});
            QVERIFY2(!map, qPrintable(QStringLiteral("cut at byte %1 was read").arg(cut)));
            QVERIFY2(QString::fromStdString(map.error()).startsWith(QString::fromStdString(path)), map.error().c_str());
        }
        cv::RNG rng(11);
        for (int round = 0; round < 100; ++round) {
            std::string garbage = whole;
            for (int i = 0; i < 3; ++i)
                garbage[std::size_t(rng.uniform(0, int(garbage.size())))] = static_cast<char>(rng.uniform(0, 256));
            writeBytes(path, garbage);
            const auto map = readDisparityMap(path, DisparityEncoding{});
            QVERIFY2(map || QString::fromStdString(map.error()).startsWith(QString::fromStdString(path)),
                     map ? "" : map.error().c_str());
        }
    }

    void hugePgmHeaderIsRefusedBeforeReading()
    {
        const std::string path = file("huge.pgm");
        writeBytes(path, "P5\n# a header only\n30000 30000\n65535\n");
        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY(!map);
        QVERIFY2(QString::fromStdString(map.error()).contains("truncated PGM (0 bytes of data, 1800000000 needed)"),
                 map.error().c_str());
        writeBytes(path, "P5 70000 2 255\n");
        QVERIFY(!readDisparityMap(path, DisparityEncoding{}));
    }

    void badFiles_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("problem");
        QTest::newRow("missing file") << "missing.png" << "no such file";
        QTest::newRow("empty file") << "empty.png" << "the file is empty";
        QTest::newRow("text, not an image") << "notes.png" << "not an image";
        QTest::newRow("truncated PNG") << "truncated.png" << "truncated PNG";
        QTest::newRow("colour image") << "colour.png" << "has 3 channels";
        QTest::newRow("two columns") << "narrow.png" << "at least 3 columns";
        QTest::newRow("a directory") << "folder" << "is a directory";
    }

    void badFiles()
    {
        QFETCH(QString, name);
        QFETCH(QString, problem);
        writeBytes(file("empty.png"), "");
        writeBytes(file("notes.png"), "these are field notes, not a disparity map\n");
        const std::string teddy = readAll(STEREOAVOID_TESTS_DATA "/middlebury-teddy/disp2.png");
        writeBytes(file("truncated.png"), teddy.substr(0, teddy.size() / 2));
        cv::imwrite(file("colour.png"), cv::Mat3b(4, 4, cv::Vec3b(1, 2, 3)));
        cv::imwrite(file("narrow.png"), cv::Mat1b(4, 2, uchar(9)));
        QDir(m_dir.path()).mkdir(QStringLiteral("folder"));

        const std::string path = m_dir.filePath(name).toStdString();
        const auto map = readDisparityMap(path, DisparityEncoding{});
        QVERIFY(!map);
        const QString message = QString::fromStdString(map.error());
        QVERIFY2(message.startsWith(QString::fromStdString(path)), qPrintable(message));
        QVERIFY2(message.contains(problem), qPrintable(message));
    }
};

QTEST_APPLESS_MAIN(TestDisparityReader)
#include "tst_disparityreader.moc"
