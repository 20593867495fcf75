#include "app/FrameOutputs.h"

#include "core/disparity/DisparityWriter.h"

#include <QDir>
#include <QFileInfo>

#include <opencv2/imgcodecs.hpp>

namespace stereoavoid {

namespace {

// PATH for a single frame; PATH with the frame number before the extension for a sequence.
QString numberedPath(const QString &path, long long frame, bool sequence)
{
    if (!sequence)
        return path;
    const QFileInfo info(path);
    return info.dir().filePath(QStringLiteral("%1_%2.%3")
                                   .arg(info.completeBaseName())
                                   .arg(frame, 6, 10, QLatin1Char('0'))
                                   .arg(info.suffix().isEmpty() ? QStringLiteral("png") : info.suffix()));
}

} // namespace

std::expected<FrameOutputs, std::string> FrameOutputs::open(const RunOptions &options, bool sequence)
{
    FrameOutputs outputs;
    outputs.m_sequence = sequence;
    outputs.m_saveDisparity = options.saveDisparity;
    outputs.m_saveDecisionMap = options.saveDecisionMap;
    outputs.m_saveRectifiedDir = options.saveRectifiedDir;
    // Found before the first frame, in every mode: a window would otherwise be open by then.
    for (const QString &file : {options.saveDisparity, options.saveDecisionMap}) {
        if (file.isEmpty())
            continue;
        const QFileInfo folder(QFileInfo(file).absolutePath());
        if (!folder.isDir())
            return std::unexpected(file.toStdString() + ": cannot be written (there is no folder "
                                   + folder.filePath().toStdString() + ")");
        if (!folder.isWritable())
            return std::unexpected(file.toStdString() + ": cannot be written (the folder "
                                   + folder.filePath().toStdString() + " is not writable)");
    }
    if (!options.saveRectifiedDir.isEmpty() && !QDir().mkpath(options.saveRectifiedDir))
        return std::unexpected(options.saveRectifiedDir.toStdString() + ": cannot create the folder");
    // A sweep names its own files after --report.
    if (!options.reportFile.isEmpty() && options.sweeps.empty()) {
        auto writer = ReportWriter::open(options.reportFile.toStdString());
        if (!writer)
            return std::unexpected(writer.error());
        outputs.m_report = std::move(*writer);
    }
    return outputs;
}

std::expected<void, std::string> FrameOutputs::write(const FrameResult &result)
{
    const long long frame = result.report.frame;
    if (!m_saveDisparity.isEmpty()) {
        const QString path = numberedPath(m_saveDisparity, frame, m_sequence);
        if (auto saved = writeDisparityPng(result.disparity, path.toStdString()); !saved)
            return saved;
    }
    if (!m_saveDecisionMap.isEmpty()) {
        const QString path = numberedPath(m_saveDecisionMap, frame, m_sequence);
        const DisparityMap &used = result.decisionMap.empty() ? result.disparity : result.decisionMap;
        if (auto saved = writeDisparityPng(used, path.toStdString()); !saved)
            return saved;
    }
    if (!m_saveRectifiedDir.isEmpty()) {
        const QString stem = QDir(m_saveRectifiedDir).filePath(QStringLiteral("%1").arg(frame, 6, 10, QLatin1Char('0')));
        for (const auto &[suffix, image] :
             {std::pair{"_left.png", &result.reference}, std::pair{"_right.png", &result.rectifiedRight}}) {
            const std::string path = (stem + QLatin1String(suffix)).toStdString();
            if (!cv::imwrite(path, *image))
                return std::unexpected(path + ": cannot be written");
        }
    }
    if (m_report)
        return m_report->write(result.report);
    return {};
}

} // namespace stereoavoid
