// Opening a source off the caller's thread: the caller goes on while a camera takes its time,
// the outcome comes back on the caller's thread, and a cancelled opening's source is closed.
#include "core/pipeline/SourceOpening.h"

#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <QTimer>

#include <condition_variable>

using namespace stereoavoid;

namespace {

// Stands in for a camera whose open takes as long as the test wants.
struct Gate {
    std::mutex mutex;
    std::condition_variable changed;
    bool open = false;
    std::atomic<int> closes{0};
    std::atomic<bool> waiting{false};
    void release()
    {
        {
            const std::lock_guard lock(mutex);
            open = true;
        }
        changed.notify_all();
    }
};

class GatedSource : public FrameSource
{
public:
    explicit GatedSource(Gate &gate) : m_gate(gate) {}
    std::string description() const override { return "gated"; }

protected:
    std::expected<void, std::string> openDevice() override
    {
        m_gate.waiting = true;
        std::unique_lock lock(m_gate.mutex);
        m_gate.changed.wait(lock, [this] { return m_gate.open; });
        return {};
    }
    std::expected<CapturedPair, GrabError> grabFrame(std::chrono::milliseconds) override
    {
        return std::unexpected(GrabError{GrabError::Kind::EndOfStream, "none"});
    }
    void closeDevice() override { ++m_gate.closes; }

private:
    Gate &m_gate;
};

SourceOpening::Open gatedOpen(Gate &gate)
{
    return [&gate]() -> SourceOpening::Opened {
        auto source = std::make_unique<GatedSource>(gate);
        if (auto opened = source->open(); !opened)
            return std::unexpected(SourceError{SourceError::Kind::Unavailable, opened.error()});
        return std::unique_ptr<FrameSource>(std::move(source));
    };
}

} // namespace

class TestSourceOpening : public QObject
{
    Q_OBJECT

private slots:
    void theCallerGoesOnWhileTheSourceOpens()
    {
        Gate gate;
        SourceOpening opening;
        std::optional<SourceOpening::Opened> outcome;
        Qt::HANDLE doneOn = nullptr;
        opening.start(gatedOpen(gate), [&](SourceOpening::Opened o) {
            outcome = std::move(o);
            doneOn = QThread::currentThreadId();
        });
        // start() returned with the open still blocked on the gate, and events go on.
        QTRY_VERIFY(gate.waiting.load());
        QVERIFY(opening.isBusy());
        int ticks = 0;
        QTimer timer;
        QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
        timer.start(1);
        QTRY_VERIFY(ticks >= 3);
        QVERIFY(!outcome);
        gate.release();
        QTRY_VERIFY(outcome.has_value());
        QVERIFY(*outcome && (**outcome)->isOpen());
        QCOMPARE(doneOn, QThread::currentThreadId()); // on the owner's thread
        QVERIFY(!opening.isBusy());
    }

    void aCancelledOpeningsSourceIsClosedAndNeverHandedOver()
    {
        Gate gate;
        bool done = false;
        {
            SourceOpening opening;
            opening.start(gatedOpen(gate), [&](SourceOpening::Opened) { done = true; });
            QTRY_VERIFY(gate.waiting.load());
            opening.cancel();
            QVERIFY(!opening.isBusy());
            gate.release();
            QTRY_COMPARE(gate.closes.load(), 1);
        }
        QTest::qWait(20); // let a stray queued outcome show, if there were one
        QVERIFY(!done);
    }

    void aNewOpeningReplacesTheOneUnderWay()
    {
        Gate slow, quick;
        quick.release();
        SourceOpening opening;
        QStringList done;
        opening.start(gatedOpen(slow), [&](SourceOpening::Opened) { done << QStringLiteral("slow"); });
        QTRY_VERIFY(slow.waiting.load());
        opening.start(gatedOpen(quick), [&](SourceOpening::Opened) { done << QStringLiteral("quick"); });
        QTRY_COMPARE(done, QStringList{QStringLiteral("quick")});
        slow.release();
        QTRY_COMPARE(slow.closes.load(), 1);
        QCOMPARE(done, QStringList{QStringLiteral("quick")});
    }

    void aFailureComesBackAsIs()
    {
        SourceOpening opening;
        std::optional<SourceOpening::Opened> outcome;
        opening.start([] { return openSource("dir:/no/such/folder", SourceOptions{}); },
                      [&](SourceOpening::Opened o) { outcome = std::move(o); });
        QTRY_VERIFY(outcome.has_value());
        QVERIFY(!*outcome);
        QVERIFY(outcome->error().kind == SourceError::Kind::Unavailable);
        QVERIFY2(outcome->error().message.find("/no/such/folder") != std::string::npos, outcome->error().message.c_str());
    }
};

QTEST_GUILESS_MAIN(TestSourceOpening)
#include "tst_sourceopening.moc"
