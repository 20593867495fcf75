#include "core/calibration/CalibrationWriter.h"

#include "core/base/FileWrite.h"
#include "core/calibration/CalibrationFileDetail.h"

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <filesystem>

namespace stereoavoid {

namespace {

namespace fsys = std::filesystem;

} // namespace

std::expected<void, std::string> writeCalibration(const StereoCalibration &calibration, const std::string &path)
{
    using calibration_detail::fail;
    std::error_code ec;
    const fsys::path folder = fsys::path(path).parent_path();
    if (!folder.empty() && !fsys::is_directory(folder, ec))
        return fail(path, "cannot be written: folder " + folder.string() + " does not exist");
    if (calibration.warp) {
        // Only the warp's own format holds it (a recording of raw frames needs it to replay
        // rectified); readCalibration recognises that text whatever the file is named.
        return writeWholeFile(path, calibration.warp->fileText());
    }
    std::string text;
    try {
        // Into memory, then written whole and renamed into place: a reader (another run of the
        // same course, in parallel) never sees half a file.
        const bool xml = fsys::path(path).extension() == ".xml";
        cv::FileStorage storage(path, cv::FileStorage::WRITE | cv::FileStorage::MEMORY
                                          | (xml ? cv::FileStorage::FORMAT_XML : cv::FileStorage::FORMAT_YAML));
        if (!storage.isOpened())
            return fail(path, "cannot be written");
        const auto write = [&storage](const char *key, const auto &matrix) {
            cv::Mat m;
            cv::eigen2cv(matrix, m);
            storage << key << m;
        };
        const auto writeVector = [&storage](const char *key, const Eigen::VectorXd &v) {
            cv::Mat m;
            if (v.size() > 0)
                cv::eigen2cv(Eigen::RowVectorXd(v.transpose()), m);
            storage << key << m;
        };
        // 0x0 when unknown; readCalibration reads it back as unknown.
        storage << "image_width" << calibration.imageSize.width;
        storage << "image_height" << calibration.imageSize.height;
        write("M1", calibration.K1);
        writeVector("D1", calibration.D1);
        write("M2", calibration.K2);
        writeVector("D2", calibration.D2);
        write("R", calibration.R);
        write("T", calibration.T);
        // A calibration that was never rectified has no R1..Q to store; the reader computes them.
        if (calibration.P1(0, 0) != 0.0) {
            write("R1", calibration.R1);
            write("R2", calibration.R2);
            write("P1", calibration.P1);
            write("P2", calibration.P2);
            write("Q", calibration.Q);
        }
        text = storage.releaseAndGetString();
    } catch (const cv::Exception &e) {
        return fail(path, "cannot be written (" + e.err + ")");
    }
    return writeWholeFile(path, text);
}

} // namespace stereoavoid
