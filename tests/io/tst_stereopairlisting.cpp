// Finding the stereo pairs of a folder in each layout users bring.
#include "core/io/StereoPairListing.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;

namespace {

void touch(const QString &path)
{
    QDir().mkpath(QFileInfo(path).path());
    QFile file(path);
    file.open(QIODevice::WriteOnly);
}

QStringList names(const std::vector<StereoPairFiles> &pairs)
{
    QStringList out;
    for (const StereoPairFiles &p : pairs)
        out << QFileInfo(QString::fromStdString(p.left)).fileName() + QLatin1Char('+')
                + QFileInfo(QString::fromStdString(p.right)).fileName();
    return out;
}

} // namespace

class TestStereoPairListing : public QObject
{
    Q_OBJECT

private slots:
    void layouts_data()
    {
        QTest::addColumn<QStringList>("files");
        QTest::addColumn<QStringList>("pairs");
        QTest::newRow("NAME_left / NAME_right, natural order")
            << QStringList{"chair10_left.jpg", "chair10_right.jpg", "chair2_left.jpg", "chair2_right.jpg", "notes.txt"}
            << QStringList{"chair2_left.jpg+chair2_right.jpg", "chair10_left.jpg+chair10_right.jpg"};
        QTest::newRow("OpenCV's leftNN / rightNN")
            << QStringList{"left01.jpg", "right01.jpg", "left02.jpg", "right02.jpg", "left_intrinsics.yml"}
            << QStringList{"left01.jpg+right01.jpg", "left02.jpg+right02.jpg"};
        QTest::newRow("left/ and right/ folders")
            << QStringList{"left/000.png", "right/000.png", "left/001.png", "right/001.png"}
            << QStringList{"000.png+000.png", "001.png+001.png"};
        QTest::newRow("KITTI image_0 / image_1")
            << QStringList{"image_0/000070_10.png", "image_1/000070_10.png", "image_0/000070_11.png", "image_1/000070_11.png"}
            << QStringList{"000070_10.png+000070_10.png", "000070_11.png+000070_11.png"};
        QTest::newRow("KITTI colour image_2 / image_3")
            << QStringList{"image_2/000001.png", "image_3/000001.png"} << QStringList{"000001.png+000001.png"};
    }

    void layouts()
    {
        QFETCH(QStringList, files);
        QFETCH(QStringList, pairs);
        QTemporaryDir dir;
        for (const QString &f : files)
            touch(dir.filePath(f));
        const auto found = listStereoPairs(dir.path().toStdString());
        QVERIFY2(found, found ? "" : found.error().c_str());
        QCOMPARE(names(*found), pairs);
    }

    void realFolders()
    {
        const auto bumblebee = listStereoPairs(STEREOAVOID_TEST_DATA "/bumblebee2");
        QVERIFY(bumblebee);
        QCOMPARE(bumblebee->size(), std::size_t(5));
        QCOMPARE(bumblebee->front().name, std::string("chair01"));
        const auto opencv = listStereoPairs(STEREOAVOID_TESTS_DATA "/opencv-chessboard");
        QVERIFY(opencv);
        QCOMPARE(opencv->size(), std::size_t(13));
        QVERIFY(QString::fromStdString(opencv->back().left).endsWith(QLatin1String("left14.jpg")));
    }

    void errors_data()
    {
        QTest::addColumn<QStringList>("files");
        QTest::addColumn<QString>("problem");
        QTest::newRow("left without its right") << QStringList{"a_left.png", "a_right.png", "b_left.png"}
                                                << "b_left.png: no right image beside it";
        QTest::newRow("right without its left") << QStringList{"right07.jpg"} << "right07.jpg: no left image beside it";
        QTest::newRow("a folder missing a right image")
            << QStringList{"left/1.png", "right/2.png"} << "1.png: no right image";
        QTest::newRow("no pairs at all") << QStringList{"readme.txt", "photo.jpg"} << "no stereo pairs";
    }

    void errors()
    {
        QFETCH(QStringList, files);
        QFETCH(QString, problem);
        QTemporaryDir dir;
        for (const QString &f : files)
            touch(dir.filePath(f));
        const auto found = listStereoPairs(dir.path().toStdString());
        QVERIFY(!found);
        QVERIFY2(QString::fromStdString(found.error()).contains(problem), found.error().c_str());
    }

    void missingFolder()
    {
        const auto found = listStereoPairs("/no/such/folder");
        QVERIFY(!found);
        QCOMPARE(QString::fromStdString(found.error()), QStringLiteral("/no/such/folder: no such folder"));
    }

    void naturalOrder()
    {
        QVERIFY(naturalLess("left2.png", "left10.png"));
        QVERIFY(!naturalLess("left10.png", "left2.png"));
        QVERIFY(naturalLess("left02.png", "left3.png"));
        QVERIFY(naturalLess("a.png", "b.png"));
        QVERIFY(!naturalLess("x1", "x1"));
    }
};

QTEST_APPLESS_MAIN(TestStereoPairListing)
#include "tst_stereopairlisting.moc"
