#include "core/io/CalibrationFolder.h"

#include "core/io/ImagePairReader.h"

namespace stereoavoid {

std::expected<CalibrationOutcome, std::string> calibrateStereo(const std::vector<StereoPairFiles> &files,
                                                               const ChessboardSpec &board)
{
    if (files.empty())
        return std::unexpected("no stereo pairs to calibrate from");
    std::vector<PairOutcome> pairs;
    std::vector<cv::Mat> sample; // a few images, for advice on the board size
    for (const StereoPairFiles &f : files) {
        PairOutcome p;
        const auto left = readImage(f.left);
        const auto right = left ? readImage(f.right) : std::expected<cv::Mat, std::string>();
        if (!left || !right) {
            p.name = f.name;
            p.rejectedBecause = !left ? left.error() : right.error();
        } else {
            p = detectChessboardPair(*left, *right, board.innerCorners, f.name);
            if (sample.size() < 4)
                sample.push_back(*left);
        }
        p.left = f.left;
        p.right = f.right;
        pairs.push_back(std::move(p));
    }

    if (sample.empty()) // no image could be read: the calibrator's message names each file
        return calibrateDetectedPairs(std::move(pairs), board);
    return calibrateDetections(std::move(pairs), board, sample);
}

std::expected<CalibrationOutcome, std::string> calibrateFolder(const std::string &folder, const ChessboardSpec &board)
{
    const auto files = listStereoPairs(folder);
    if (!files)
        return std::unexpected(files.error());
    if (files->empty())
        return std::unexpected(folder + ": no stereo pairs found (NAME_left/NAME_right, leftNN/rightNN, left/ + right/)");
    auto outcome = calibrateStereo(*files, board);
    if (!outcome)
        return std::unexpected(folder + ": " + outcome.error());
    outcome->calibration.source = folder;
    return outcome;
}

std::expected<int, std::string> addFolderPairs(CalibrationSession &session, const std::string &folder)
{
    const auto files = listStereoPairs(folder);
    if (!files)
        return std::unexpected(files.error());
    if (files->empty())
        return std::unexpected(folder + ": no stereo pairs (NAME_left/NAME_right, leftNN/rightNN, left/ + right/)");
    for (const StereoPairFiles &f : *files)
        session.addFiles(f.name, f.left, f.right, readImage);
    return static_cast<int>(files->size());
}

} // namespace stereoavoid
