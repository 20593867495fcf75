// Named profiles as files: the round trip, a folder of them, and bad files that name the file
// and the field while leaving the caller's settings alone.
#include "core/settings/ProfileFile.h"
#include "core/settings/SettingsJson.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRandomGenerator>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

using namespace stereoavoid;

namespace {

Settings tunedSettings()
{
    Settings s;
    s.decision.method = DecisionMethod::Threshold;
    s.decision.threshold = 87.25;
    s.decision.rate = 0.35;
    s.decision.band = Band{0.25, 0.9};
    s.matcher = MatcherParameters::defaultsFor(MatcherKind::SemiGlobal);
    s.matcher.blockSize = 7;
    s.matcher.range = SearchRange{16, 128};
    return s;
}

void writeFile(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    QCOMPARE(file.write(bytes), bytes.size());
}

QByteArray profileWith(const QJsonObject &parameters)
{
    return QJsonDocument(QJsonObject{{"format", "stereoavoid-settings"},
                                     {"version", 1},
                                     {"name", "field"},
                                     {"parameters", parameters}})
        .toJson();
}

} // namespace

class TestProfileFile : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void roundTrip()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("indoor.json");
        const Settings s = tunedSettings();
        const auto saved = saveProfile(path, s, "Indoor, slow");
        QVERIFY2(saved, saved ? "" : saved.error().c_str());

        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject json = QJsonDocument::fromJson(file.readAll()).object();
        QCOMPARE(json["name"].toString(), QStringLiteral("Indoor, slow"));
        QCOMPARE(json["format"].toString(), QStringLiteral("stereoavoid-settings"));
        QCOMPARE(json["version"].toInt(), 1);
        QCOMPARE(json["parameters"].toObject()["threshold"].toDouble(), 87.25);

        const auto back = loadProfile(path, Settings{});
        QVERIFY2(back, back ? "" : back.error().c_str());
        QVERIFY(back->decision == s.decision);
        QVERIFY(back->matcher == s.matcher);
    }

    void absentFieldsKeepTheCurrentSettings()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("partial.json");
        writeFile(path, profileWith({{"threshold", 60}}));
        Settings current;
        current.decision.rate = 0.45;
        const auto s = loadProfile(path, current);
        QVERIFY2(s, s ? "" : s.error().c_str());
        QCOMPARE(s->decision.threshold, 60.0);
        QCOMPARE(s->decision.rate, 0.45);
    }

    void badFiles_data()
    {
        QTest::addColumn<QByteArray>("contents"); // "<none>": the file does not exist
        QTest::addColumn<QString>("message");     // a pattern, after "PATH: "

        QTest::newRow("missing file") << QByteArray("<none>") << "no such file";
        QTest::newRow("empty file") << QByteArray() << "the file is empty";
        QTest::newRow("only white space") << QByteArray(" \n\t") << "the file is empty";
        QTest::newRow("not JSON, with the offset") << QByteArray("{\"threshold\": 120,,}")
                                                   << "not JSON: .+ at offset 19";
        QTest::newRow("a JSON array") << QByteArray("[1, 2]") << "expected a JSON object";
        QTest::newRow("not a settings file") << QByteArray("{\"x\": 1}") << "field 'format'";
        QTest::newRow("a future version")
            << QJsonDocument(QJsonObject{{"format", "stereoavoid-settings"}, {"version", 2},
                                         {"parameters", QJsonObject{}}})
                   .toJson()
            << "field 'version': expected 1, found 2";
        QTest::newRow("threshold out of range")
            << profileWith({{"threshold", 5000}})
            << "field 'threshold': 5000 is out of range; allowed: a number from 0 to 1024";
        QTest::newRow("block size even") << profileWith({{"block-size", 8}}) << "field 'block-size': 8 is not odd";
        QTest::newRow("unknown field") << profileWith({{"speed", 3}}) << "field 'speed': not a StereoAvoid parameter";
        QTest::newRow("name not text")
            << QJsonDocument(QJsonObject{{"format", "stereoavoid-settings"}, {"version", 1}, {"name", 3},
                                         {"parameters", QJsonObject{}}})
                   .toJson()
            << "field 'name': is not a string";
        QTest::newRow("block too small for bm") << profileWith({{"matcher", "bm"}, {"block-size", 3}})
                                                << "--block-size: 3 is too small for block matching";
        // A number for a choice is range-checked before it is made a whole number.
        QTest::newRow("a downscale beyond any whole number")
            << profileWith({{"downscale", 1e300}}) << "field 'downscale': 1e\\+300 is not one of 1, 2 or 4";
        QTest::newRow("a number of disparities beyond an int")
            << profileWith({{"num-disparities", 4294967296.0}})
            << "field 'num-disparities': 4294967296 is out of range; allowed: a whole number from 16 to 1024";
    }

    // A profile cut anywhere, or with bytes overwritten, is refused naming the file (or, cut after
    // its closing brace, read as the whole one); it never throws.
    void truncatedAndGarbage()
    {
        Settings saved;
        saved.decision.threshold = 77.0;
        saved.matcher.range.numDisparities = 128;
        QTemporaryDir dir;
        const QString path = dir.filePath("field.json");
        QVERIFY(saveProfile(path, saved, QStringLiteral("field")));
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QByteArray whole = file.readAll();
        file.close();
        const QByteArray end = whole.left(whole.lastIndexOf('}') + 1);
        for (qsizetype cut = 0; cut < whole.size(); ++cut) {
            writeFile(path, whole.left(cut));
            const auto s = loadProfile(path, Settings{});
            if (cut >= end.size()) {
                QVERIFY2(s && s->decision.threshold == 77.0 && s->matcher.range.numDisparities == 128,
                         qPrintable(QStringLiteral("cut at %1").arg(cut)));
                continue;
            }
            QVERIFY2(!s, qPrintable(QStringLiteral("cut at %1 was read").arg(cut)));
            QVERIFY2(QString::fromStdString(s.error()).startsWith(path + ": "), s.error().c_str());
        }
        QRandomGenerator rng(3);
        for (int round = 0; round < 200; ++round) {
            QByteArray garbage = whole;
            for (int i = 0; i < 4; ++i)
                garbage[rng.bounded(garbage.size())] = static_cast<char>(rng.bounded(256));
            writeFile(path, garbage);
            const auto s = loadProfile(path, Settings{});
            QVERIFY2(s || QString::fromStdString(s.error()).startsWith(path + ": "), s ? "" : s.error().c_str());
        }
    }

    void badFiles()
    {
        QFETCH(QByteArray, contents);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath("field.json");
        if (contents != "<none>")
            writeFile(path, contents);

        const auto s = loadProfile(path, Settings{});
        QVERIFY(!s);
        const QString error = QString::fromStdString(s.error());
        QVERIFY2(error.startsWith(path + ": "), qPrintable(error));
        QVERIFY2(error.contains(QRegularExpression(message)), qPrintable(error));
    }

    void aFolderIsNotAProfile()
    {
        QTemporaryDir dir;
        const auto s = loadProfile(dir.path(), Settings{});
        QVERIFY(!s);
        QVERIFY2(QString::fromStdString(s.error()).contains("is a folder"), s.error().c_str());
    }

    void refusesSettingsThatWouldNotLoadBack()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("broken.json");
        Settings s;
        s.matcher.blockSize = 3; // block matching needs 5 or more
        const auto saved = saveProfile(path, s, "broken");
        QVERIFY(!saved);
        QVERIFY2(QString::fromStdString(saved.error()).startsWith(path + ": not saved: --block-size"),
                 saved.error().c_str());
        QVERIFY(!QFile::exists(path));
    }

    void reportsAnUnwritablePath()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("no/such/folder/p.json");
        const auto saved = saveProfile(path, Settings{}, "p");
        QVERIFY(!saved);
        QVERIFY2(QString::fromStdString(saved.error()).startsWith(path + ": cannot be written"),
                 saved.error().c_str());
    }

    void overwritesAWholeFile()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("p.json");
        writeFile(path, QByteArray(4096, 'x'));
        QVERIFY(saveProfile(path, Settings{}, "p"));
        QVERIFY(loadProfile(path, Settings{}));
    }

    void fileNames_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("fileName");
        QTest::newRow("plain") << "indoor" << "indoor";
        QTest::newRow("spaces and case kept") << "Garden Slow" << "Garden Slow";
        QTest::newRow("slashes replaced") << "indoor/slow\\fast" << "indoor_slow_fast";
        QTest::newRow("no climbing out") << "../../etc/passwd" << "_.._etc_passwd";
        QTest::newRow("no hidden file") << ".hidden" << "hidden";
        QTest::newRow("outer spaces trimmed") << "  lab  " << "lab";
        QTest::newRow("letters beyond ASCII kept") << "Käfer" << "Käfer";
        QTest::newRow("nothing usable") << "..." << "";
    }

    void fileNames()
    {
        QFETCH(QString, name);
        QFETCH(QString, fileName);
        QCOMPARE(ProfileLibrary::fileNameOf(name), fileName);
    }

    void libraryRoundTrip()
    {
        QTemporaryDir dir;
        const ProfileLibrary library(dir.filePath("profiles"));
        QVERIFY(library.names().isEmpty()); // the folder does not exist yet

        const Settings s = tunedSettings();
        const auto saved = library.save("indoor/slow", s);
        QVERIFY2(saved, saved ? "" : saved.error().c_str());
        QVERIFY(library.save("Garden", Settings{}));
        QCOMPARE(library.pathOf("indoor/slow"), dir.filePath("profiles/indoor_slow.json"));
        QVERIFY(QFile::exists(library.pathOf("indoor/slow")));
        QCOMPARE(library.names(), (QStringList{"Garden", "indoor/slow"}));

        const auto back = library.load("indoor/slow", Settings{});
        QVERIFY2(back, back ? "" : back.error().c_str());
        QVERIFY(back->decision == s.decision);
        QVERIFY(back->matcher == s.matcher);

        QVERIFY(library.save("Garden", s)); // overwrites
        QCOMPARE(library.names().size(), 2);
        QVERIFY(library.load("Garden", Settings{})->matcher == s.matcher);
    }

    void libraryListsForeignFilesByTheirFileName()
    {
        QTemporaryDir dir;
        const ProfileLibrary library(dir.path());
        writeFile(dir.filePath("copied.json"), profileWith({{"threshold", 60}})); // stored name "field"
        writeFile(dir.filePath("notes.txt"), "not a profile");
        QCOMPARE(library.names(), QStringList{"copied"});
        QCOMPARE(library.load("copied", Settings{})->decision.threshold, 60.0);
    }

    void libraryRemove()
    {
        QTemporaryDir dir;
        const ProfileLibrary library(dir.path());
        QVERIFY(library.save("a", Settings{}));
        QVERIFY(library.save("b", Settings{}));
        const auto removed = library.remove("a");
        QVERIFY2(removed, removed ? "" : removed.error().c_str());
        QCOMPARE(library.names(), QStringList{"b"});
        QVERIFY(!QFile::exists(library.pathOf("a")));

        const auto again = library.remove("a");
        QVERIFY(!again);
        QVERIFY2(QString::fromStdString(again.error()).contains("no profile named 'a'"), again.error().c_str());
    }

    void libraryErrors()
    {
        QTemporaryDir dir;
        const ProfileLibrary library(dir.path());
        const auto unnamed = library.save(" ... ", Settings{});
        QVERIFY(!unnamed);
        QVERIFY2(QString::fromStdString(unnamed.error()).contains("nothing usable as a file name"), unnamed.error().c_str());

        const auto missing = library.load("nowhere", Settings{});
        QVERIFY(!missing);
        QCOMPARE(QString::fromStdString(missing.error()), dir.filePath("nowhere.json") + ": no such file");
    }

    void defaultFolderIsTheAppConfigProfiles()
    {
        const QString folder = ProfileLibrary::defaultFolder();
        QVERIFY2(folder.endsWith("/profiles"), qPrintable(folder));
        QVERIFY(folder.startsWith(QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation)));
        QCOMPARE(ProfileLibrary().folder(), folder);
    }

    // A profile carries the camera settings as texts in its "camera" object, and only those set.
    void cameraSettingsRoundTrip()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("camera.json");
        Settings s = tunedSettings();
        s.camera.exposure = CameraFeatureValue{};                // auto
        s.camera.gain = CameraFeatureValue{false, 250.0, 0.0};
        s.camera.whiteBalance = CameraFeatureValue{false, 512.0, 640.5};
        QVERIFY(saveProfile(path, s, "camera"));

        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject json = QJsonDocument::fromJson(file.readAll()).object();
        QCOMPARE(json.value("camera").toObject(),
                 (QJsonObject{{"exposure", "auto"}, {"gain", "250"}, {"white-balance", "512,640.5"}}));

        Settings base;
        base.camera.shutter = CameraFeatureValue{false, 7.0, 0.0}; // not in the file: kept
        const auto loaded = loadProfile(path, base);
        QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
        CameraSettings expected = s.camera;
        expected.shutter = base.camera.shutter;
        QVERIFY(loaded->camera == expected);
        QCOMPARE(loaded->decision.threshold, 87.25);
    }

    void noCameraSettingsNoCameraObject()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("plain.json");
        QVERIFY(saveProfile(path, tunedSettings(), "plain"));
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        QVERIFY(!QJsonDocument::fromJson(file.readAll()).object().contains("camera"));
        const auto loaded = loadProfile(path, Settings{});
        QVERIFY(loaded);
        QVERIFY(loaded->camera.empty());
    }

    void badCameraSettings_data()
    {
        QTest::addColumn<QJsonValue>("camera");
        QTest::addColumn<QString>("message");

        QTest::newRow("not an object") << QJsonValue("auto") << "field 'camera': expected an object";
        QTest::newRow("unknown feature") << QJsonValue(QJsonObject{{"focus", "auto"}})
                                         << "field 'camera.focus': not a camera setting; allowed: exposure, gain";
        QTest::newRow("not a number") << QJsonValue(QJsonObject{{"gain", "loud"}})
                                      << "field 'camera.gain': 'loud' is not a number; allowed: auto or a number";
        QTest::newRow("white balance one value") << QJsonValue(QJsonObject{{"white-balance", "512"}})
                                                 << "field 'camera.white-balance': '512' is not two values";
        QTest::newRow("white balance as a number") << QJsonValue(QJsonObject{{"white-balance", 512}})
                                                   << "field 'camera.white-balance': is not a text; allowed: auto or U,V";
        QTest::newRow("a boolean") << QJsonValue(QJsonObject{{"exposure", true}})
                                   << "field 'camera.exposure': is not a text";
    }

    void badCameraSettings()
    {
        QFETCH(QJsonValue, camera);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString path = dir.filePath("camera.json");
        QJsonObject json = QJsonDocument::fromJson(profileWith({{"threshold", 100}})).object();
        json.insert("camera", camera);
        writeFile(path, QJsonDocument(json).toJson());
        const auto loaded = loadProfile(path, Settings{});
        QVERIFY(!loaded);
        const QString error = QString::fromStdString(loaded.error());
        QVERIFY2(error.startsWith(path + ": " + message), qPrintable(error));
    }

    // A number is taken for the one-value features, as the text it would be written as.
    void cameraNumbersAreTaken()
    {
        const auto camera = cameraSettingsFromJson(QJsonObject{{"shutter", 0.25}});
        QVERIFY(camera);
        QVERIFY(camera->shutter == (CameraFeatureValue{false, 0.25, 0.0}));
        QVERIFY(!camera->exposure);
    }
};

QTEST_APPLESS_MAIN(TestProfileFile)
#include "tst_profilefile.moc"
