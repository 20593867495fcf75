// The operator window started from the command line: when what the command line named fails
// after the window has opened, the window says it and stays open, and the exit status when the
// operator closes it is the one a headless run ends with.
#include "app/CommandLine.h"
#include "app/WindowRun.h"
#include "ui/MainWindow.h"
#include "ui/SourcePanel.h"

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

using namespace stereoavoid;

namespace {

const QString kSample = QStringLiteral(STEREOAVOID_TEST_DATA "/bumblebee2/");

// A recording of the sample's chair pair, then `moreLines`.
bool writeRecording(const QString &folder, const QByteArray &moreLines)
{
    QDir dir(folder);
    if (!dir.mkpath(QStringLiteral("frames")) || !QFile::copy(kSample + "chair01_left.jpg", dir.filePath("frames/0_left.jpg"))
        || !QFile::copy(kSample + "chair01_right.jpg", dir.filePath("frames/0_right.jpg")))
        return false;
    for (const auto &[name, text] :
         {std::pair{"session.json", QByteArray(R"({"format":"stereoavoid-session","version":1})")},
          std::pair{"frames.jsonl", R"({"left":"frames/0_left.jpg","right":"frames/0_right.jpg"})" "\n" + moreLines}}) {
        QFile f(dir.filePath(QLatin1String(name)));
        if (!f.open(QIODevice::WriteOnly) || f.write(text) != text.size())
            return false;
    }
    return true;
}

} // namespace

class TestWindowRun : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); } // the window's state is saved at close

    void theExitStatusAtCloseIsHeadless_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("waitFor"); // on stderr or in the source panel: then the operator closes the window
        QTest::addColumn<int>("exitCode");
        const QString good = m_dir.filePath(QStringLiteral("good"));
        const QString bad = m_dir.filePath(QStringLiteral("bad"));
        QVERIFY(writeRecording(good, {}));
        QVERIFY(writeRecording(bad, R"({"left":"../../chair.jpg","right":"frames/0_right.jpg"})" "\n"));
        const QString folderPath = m_dir.filePath(QStringLiteral("map-is-a-folder.png"));
        QVERIFY(QDir().mkpath(folderPath));
        QTest::newRow("a recording that ends") << QStringList{"--source", "replay:" + good, "--fps", "0"}
                                               << "ended: replay:" + good << 0;
        QTest::newRow("a recording with a bad line")
            << QStringList{"--source", "replay:" + bad, "--fps", "0"}
            << "stereo-avoid: " + bad + R"(/frames.jsonl:2: "left" names ../../chair.jpg, outside the recording)" << 3;
        QTest::newRow("a map that cannot be written")
            << QStringList{"--source", "replay:" + good, "--fps", "0", "--frames", "1", "--save-disparity", folderPath}
            << "stereo-avoid: " + folderPath + ": cannot be written" << 3;
    }

    void theExitStatusAtCloseIsHeadless()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, waitFor);
        QFETCH(int, exitCode);
        CommandLine commandLine;
        QCOMPARE(commandLine.parse(QStringList{"stereo-avoid"} + arguments), CommandLine::Outcome::Run);
        QString said;
        QTextStream err(&said);
        bool closed = false;
        QTimer operatorCloses;
        connect(&operatorCloses, &QTimer::timeout, this, [&] {
            for (QWidget *widget : QApplication::topLevelWidgets()) {
                auto *window = qobject_cast<MainWindow *>(widget);
                if (!window || !window->isVisible())
                    continue;
                err.flush();
                if (said.contains(waitFor) || window->sourcePanel()->lastMessage().contains(waitFor)) {
                    closed = true;
                    window->close();
                }
            }
        });
        operatorCloses.start(50);
        QTimer hang; // only ends a run that hangs
        hang.setSingleShot(true);
        connect(&hang, &QTimer::timeout, qApp, [] { QCoreApplication::exit(-1); });
        hang.start(20000);
        const int code = runWindow(commandLine.options(), err, QString());
        QVERIFY2(closed, qPrintable(said));
        QCOMPARE(code, exitCode);
        err.flush();
        if (exitCode != 0)
            QCOMPARE(said.split(QLatin1Char('\n'), Qt::SkipEmptyParts).size(), 1); // said once
        else
            QVERIFY2(said.isEmpty(), qPrintable(said));
    }
};

QTEST_MAIN(TestWindowRun)
#include "tst_windowrun.moc"
