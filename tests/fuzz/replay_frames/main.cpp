// A recording's frames.jsonl (replay:DIR), one JSON line per frame naming its two images, read
// beside a session.json and the images a recorder writes, then played back. A frame must come from
// inside the recording: images of another size wait outside it under the same names.

#include "core/capture/ReplaySource.h"
#include "tests/fuzz/ScratchFolder.h"

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace stereoavoid;

namespace {

QByteArray png(int width, int height)
{
    std::vector<std::uint8_t> bytes;
    cv::imencode(".png", cv::Mat1b(height, width, std::uint8_t(128)), bytes);
    return QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()));
}

const cv::Size kInside(8, 6);
const cv::Size kOutside(7, 5);

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const QByteArray inside = png(kInside.width, kInside.height);
    static const QByteArray outside = png(kOutside.width, kOutside.height);

    const fuzz::ScratchFolder folder;
    if (!folder.isValid())
        return 0;
    folder.write(QStringLiteral("session/session.json"), R"({"format": "stereoavoid-session", "version": 1})");
    for (const char *name : {"000000_left.png", "000000_right.png", "000001_left.png", "000001_right.png"}) {
        folder.write(QStringLiteral("session/frames/") + QLatin1String(name), inside);
        folder.write(QStringLiteral("frames/") + QLatin1String(name), outside);
        folder.write(QLatin1String(name), outside);
    }
    folder.write(QStringLiteral("session/frames.jsonl"), fuzz::bytesOf(data, size));

    auto source = ReplaySource::fromFolder(folder.path(QStringLiteral("session")).toStdString(),
                                           ReplaySource::Options{0.0, false});
    if (!source)
        return 0;
    (void)(*source)->description();
    (void)(*source)->calibrationFile();
    if (!(*source)->open())
        return 0;
    for (int i = 0; i < 16; ++i) {
        auto frame = (*source)->grab(std::chrono::milliseconds(0));
        if (!frame)
            break;
        if (frame->left.size() != kInside || frame->right.size() != kInside) {
            std::fprintf(stderr, "a replay read an image from outside its recording (%s)\n", frame->origin.c_str());
            std::abort();
        }
    }
    (*source)->close();
    return 0;
}
