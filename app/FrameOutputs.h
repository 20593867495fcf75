#pragma once

#include "app/CommandLine.h"
#include "core/io/ReportWriter.h"
#include "core/pipeline/FrameAnalyzer.h"

#include <expected>
#include <memory>
#include <string>

namespace stereoavoid {

// What the command line asks to be written for each fresh frame, the same in every mode:
// --report (a row), --save-disparity and --save-decision-map (16-bit PNGs), --save-rectified (the
// rectified pair).
class FrameOutputs
{
public:
    // `sequence`: more than one frame will come, so --save-disparity's PATH gets the frame
    // number. An error names the file that cannot be opened.
    static std::expected<FrameOutputs, std::string> open(const RunOptions &options, bool sequence);

    // An error names the file that cannot be written.
    std::expected<void, std::string> write(const FrameResult &result);
    bool isEmpty() const
    {
        return !m_report && m_saveDisparity.isEmpty() && m_saveDecisionMap.isEmpty() && m_saveRectifiedDir.isEmpty();
    }

private:
    std::shared_ptr<ReportWriter> m_report; // shared: the outputs are copied into a Qt connection
    QString m_saveDisparity;
    QString m_saveDecisionMap;
    QString m_saveRectifiedDir;
    bool m_sequence = false;
};

} // namespace stereoavoid
