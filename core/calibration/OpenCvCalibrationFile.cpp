#include "core/calibration/OpenCvCalibrationFile.h"

#include <filesystem>
#include <utility>

namespace stereoavoid::calibration_detail {

namespace fsys = std::filesystem;

namespace {

bool sizeKnown(ImageSize size)
{
    return size.width > 0 && size.height > 0;
}

} // namespace

bool isOpenCvCalibration(const cv::FileNode &root)
{
    return has(root, "M1") || (has(root, "R") && has(root, "T"));
}

Expected<StereoCalibration> readOpenCvCalibration(const std::string &named, const cv::FileStorage &namedStorage)
{
    const cv::FileNode namedRoot = namedStorage.root();
    const bool hasIntrinsics = has(namedRoot, "M1");
    const bool hasExtrinsics = has(namedRoot, "R") && has(namedRoot, "T");

    // stereo_calib writes intrinsics.yml and extrinsics.yml: read the missing half from beside.
    std::string intrinsicsFile = named, extrinsicsFile = named;
    cv::FileStorage other;
    if (!hasIntrinsics || !hasExtrinsics) {
        const char *want = hasIntrinsics ? "extrinsics" : "intrinsics";
        const char *have = hasIntrinsics ? "intrinsics" : "extrinsics";
        std::string path = sibling(named, have, want);
        if (path.empty())
            path = (fsys::path(named).parent_path() / (std::string(want) + ".yml")).string();
        std::error_code ec;
        if (!fsys::is_regular_file(path, ec))
            return fail(named, std::string(hasIntrinsics ? "no 'R' and 'T'" : "no 'M1' matrix (3x3)") + " and "
                                   + fileName(path) + " not found beside it");
        auto opened = openStorage(path);
        if (!opened)
            return std::unexpected(opened.error());
        other = *opened;
        (hasIntrinsics ? extrinsicsFile : intrinsicsFile) = path;
    }
    const cv::FileNode intrinsics = intrinsicsFile == named ? namedRoot : other.root();
    const cv::FileNode extrinsics = extrinsicsFile == named ? namedRoot : other.root();

    StereoCalibration c;
    c.source = intrinsicsFile == extrinsicsFile ? named
                                                : besideName(named, named == intrinsicsFile ? extrinsicsFile
                                                                                            : intrinsicsFile);
    auto k1 = fixedMatrix<3, 3>(intrinsics, intrinsicsFile, "M1");
    if (!k1)
        return std::unexpected(k1.error());
    auto d1 = distortion(intrinsics, intrinsicsFile, "D1");
    if (!d1)
        return std::unexpected(d1.error());
    auto k2 = fixedMatrix<3, 3>(intrinsics, intrinsicsFile, "M2");
    if (!k2)
        return std::unexpected(k2.error());
    auto d2 = distortion(intrinsics, intrinsicsFile, "D2");
    if (!d2)
        return std::unexpected(d2.error());
    auto r = fixedMatrix<3, 3>(extrinsics, extrinsicsFile, "R");
    if (!r)
        return std::unexpected(r.error());
    auto t = fixedMatrix<3, 1>(extrinsics, extrinsicsFile, "T");
    if (!t)
        return std::unexpected(t.error());
    for (auto check : {checkCameraMatrix(*k1, intrinsicsFile, "M1"), checkCameraMatrix(*k2, intrinsicsFile, "M2"),
                       checkRotation(*r, extrinsicsFile, "R")}) {
        if (!check)
            return std::unexpected(check.error());
    }
    c.K1 = *k1;
    c.D1 = *d1;
    c.K2 = *k2;
    c.D2 = *d2;
    c.R = *r;
    c.T = *t;

    // The size may be in either file; the sample writes it in neither.
    for (const auto &[root, file] : {std::pair{intrinsics, intrinsicsFile}, std::pair{extrinsics, extrinsicsFile}}) {
        auto size = imageSizeIn(root, file);
        if (!size)
            return std::unexpected(size.error());
        if (sizeKnown(*size)) {
            if (sizeKnown(c.imageSize) && !(c.imageSize == *size))
                return fail(c.source, "the two files give different image sizes");
            c.imageSize = *size;
        }
    }

    const bool stored = has(extrinsics, "R1") && has(extrinsics, "R2") && has(extrinsics, "P1")
        && has(extrinsics, "P2");
    if (stored) {
        auto r1 = fixedMatrix<3, 3>(extrinsics, extrinsicsFile, "R1");
        auto r2 = fixedMatrix<3, 3>(extrinsics, extrinsicsFile, "R2");
        auto p1 = fixedMatrix<3, 4>(extrinsics, extrinsicsFile, "P1");
        auto p2 = fixedMatrix<3, 4>(extrinsics, extrinsicsFile, "P2");
        if (!r1)
            return std::unexpected(r1.error());
        if (!r2)
            return std::unexpected(r2.error());
        if (!p1)
            return std::unexpected(p1.error());
        if (!p2)
            return std::unexpected(p2.error());
        if (!((*p1)(0, 0) > 0.0) || !((*p2)(0, 0) > 0.0) || (*p2)(0, 3) == 0.0)
            return fail(extrinsicsFile, "'P1' and 'P2' are not the projections of a rectified horizontal pair");
        c.R1 = *r1;
        c.R2 = *r2;
        c.P1 = *p1;
        c.P2 = *p2;
        if (has(extrinsics, "Q")) {
            auto q = fixedMatrix<4, 4>(extrinsics, extrinsicsFile, "Q");
            if (!q)
                return std::unexpected(q.error());
            c.Q = *q;
        } else {
            c.Q = disparityToDepth(c.P1, c.P2);
        }
        return c;
    }

    if (!sizeKnown(c.imageSize))
        return fail(c.source, "no R1 R2 P1 P2 Q and no image size (image_width, image_height) to compute them");
    c.computeRectification();
    return c;
}

} // namespace stereoavoid::calibration_detail
