#include "core/calibration/StereoCalibrator.h"

#include "core/base/GreyImage.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

namespace stereoavoid {

namespace {

constexpr int kMinimumPairs = 3;

std::string number(double value, int decimals)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

cv::Mat grey(const cv::Mat &image)
{
    cv::Mat scratch;
    cv::Mat out = asGrey(image, scratch);
    if (out.depth() != CV_8U) {
        // 16-bit frames: scale the range into 8 bits, which is all the detector needs.
        double low = 0.0, high = 0.0;
        cv::minMaxLoc(out, &low, &high);
        cv::Mat eight;
        out.convertTo(eight, CV_8U, high > low ? 255.0 / (high - low) : 1.0, high > low ? -low * 255.0 / (high - low) : 0.0);
        out = eight;
    }
    return out;
}

// The corners' index under each way the detector may have walked a grid of cols x rows: as is,
// turned by half a turn, and for a square grid also by a quarter turn either way.
std::vector<std::vector<int>> orderings(cv::Size grid)
{
    const int cols = grid.width, rows = grid.height, n = cols * rows;
    std::vector<std::vector<int>> out;
    std::vector<int> identity(static_cast<std::size_t>(n));
    std::iota(identity.begin(), identity.end(), 0);
    std::vector<int> reversed(identity.rbegin(), identity.rend());
    out.push_back(identity);
    out.push_back(reversed);
    if (cols == rows) {
        std::vector<int> quarter(static_cast<std::size_t>(n)), threeQuarters(static_cast<std::size_t>(n));
        for (int r = 0; r < rows; ++r) {
            for (int c = 0; c < cols; ++c) {
                quarter[static_cast<std::size_t>(r * cols + c)] = c * cols + (cols - 1 - r);
                threeQuarters[static_cast<std::size_t>(r * cols + c)] = (cols - 1 - c) * cols + r;
            }
        }
        out.push_back(quarter);
        out.push_back(threeQuarters);
    }
    return out;
}

struct Correspondence {
    double meanAbsDy = 0.0;
    double meanDx = 0.0; // the mean disparity x_left - x_right
    double dySpread = 0.0; // mean |dy - mean dy|: near 0 when the rows are off by one offset
};

Correspondence correspondence(const std::vector<cv::Point2f> &left, const std::vector<cv::Point2f> &right,
                              const std::vector<int> &order)
{
    Correspondence c;
    for (std::size_t k = 0; k < left.size(); ++k) {
        const cv::Point2f &r = right[static_cast<std::size_t>(order[k])];
        c.meanAbsDy += std::abs(double(left[k].y) - double(r.y));
        c.meanDx += double(left[k].x) - double(r.x);
    }
    const double n = static_cast<double>(left.size());
    c.meanAbsDy /= n;
    c.meanDx /= n;
    double meanDy = 0.0;
    for (std::size_t k = 0; k < left.size(); ++k)
        meanDy += double(left[k].y) - double(right[static_cast<std::size_t>(order[k])].y);
    meanDy /= n;
    for (std::size_t k = 0; k < left.size(); ++k)
        c.dySpread += std::abs(double(left[k].y) - double(right[static_cast<std::size_t>(order[k])].y) - meanDy);
    c.dySpread /= n;
    return c;
}

// Puts the right corners in the left corners' physical order. A side-by-side pair sees a corner
// on nearly the same row in both images: the ordering that makes the rows agree is the right one,
// provided it is clearly better than the others. The disparity, whatever the order, must be
// positive (left and right not swapped). Returns a reason when the pair cannot be matched.
std::string alignOrder(const std::vector<cv::Point2f> &left, std::vector<cv::Point2f> &right, cv::Size grid,
                       int imageHeight, bool &reordered)
{
    const auto candidates = orderings(grid);
    std::size_t best = 0;
    Correspondence bestFit = correspondence(left, right, candidates[0]);
    double secondDy = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < candidates.size(); ++i) {
        const Correspondence fit = correspondence(left, right, candidates[i]);
        if (fit.meanAbsDy < bestFit.meanAbsDy) {
            secondDy = bestFit.meanAbsDy;
            best = i;
            bestFit = fit;
        } else {
            secondDy = std::min(secondDy, fit.meanAbsDy);
        }
    }
    float top = left.front().y, bottom = left.front().y;
    for (const cv::Point2f &p : left) {
        top = std::min(top, p.y);
        bottom = std::max(bottom, p.y);
    }
    const double height = double(bottom) - double(top);
    // The rows must agree to well under the board's height (another order is off by about half
    // of it), allowing for the few percent of the image an unrectified pair is off vertically;
    // and the offset must be nearly one for the whole board (in another order, or for two
    // different views, it changes across the board).
    if (bestFit.meanAbsDy > std::max(0.05 * imageHeight, 0.35 * height)
        || bestFit.dySpread > std::max(0.01 * imageHeight, 0.05 * height))
        return "the corners of the two images do not share rows in any order (mean |dy| "
            + number(bestFit.meanAbsDy, 1) + " px, varying by " + number(bestFit.dySpread, 1)
            + " px across the board): not one view of the board?";
    if (bestFit.meanAbsDy > 0.3 * secondDy)
        return "the corner order of the two images is ambiguous (mean |dy| " + number(bestFit.meanAbsDy, 1)
            + " px one way, " + number(secondDy, 1) + " px the other)";
    if (bestFit.meanDx < 0.0)
        return "negative disparity (the board lies further left in the left image by "
            + number(-bestFit.meanDx, 1) + " px): are left and right swapped?";
    reordered = best != 0;
    if (reordered) {
        std::vector<cv::Point2f> ordered(right.size());
        for (std::size_t k = 0; k < right.size(); ++k)
            ordered[k] = right[static_cast<std::size_t>(candidates[best][k])];
        right = std::move(ordered);
    }
    return {};
}

std::vector<cv::Point3f> boardPoints(const ChessboardSpec &board)
{
    std::vector<cv::Point3f> points;
    points.reserve(static_cast<std::size_t>(board.innerCorners.area()));
    for (int r = 0; r < board.innerCorners.height; ++r) {
        for (int c = 0; c < board.innerCorners.width; ++c)
            points.emplace_back(float(c * board.squareMetres), float(r * board.squareMetres), 0.0f);
    }
    return points;
}

double meanAbsDy(const std::vector<std::vector<cv::Point2f>> &left, const std::vector<std::vector<cv::Point2f>> &right)
{
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < left.size(); ++i) {
        for (std::size_t k = 0; k < left[i].size(); ++k)
            sum += std::abs(double(left[i][k].y) - double(right[i][k].y));
        count += left[i].size();
    }
    return count > 0 ? sum / double(count) : 0.0;
}

std::vector<std::vector<cv::Point2f>> undistorted(const std::vector<std::vector<cv::Point2f>> &views, const cv::Mat &k,
                                                  const cv::Mat &d, const cv::Mat &r, const cv::Mat &p)
{
    std::vector<std::vector<cv::Point2f>> out(views.size());
    for (std::size_t i = 0; i < views.size(); ++i)
        cv::undistortPoints(views[i], out[i], k, d, r, p);
    return out;
}

// One stereo refinement and the figures it gives.
struct StereoFit {
    cv::Mat k1, d1, k2, d2, r, t, perView;
    double rms = 0.0;
    StereoCalibration calibration;
    double dyAfter = 0.0;
};

StereoFit stereoFit(const std::vector<std::vector<cv::Point3f>> &objects, const std::vector<std::vector<cv::Point2f>> &left,
                    const std::vector<std::vector<cv::Point2f>> &right, const cv::Mat &k1, const cv::Mat &d1,
                    const cv::Mat &k2, const cv::Mat &d2, cv::Size size, int flags)
{
    StereoFit fit;
    fit.k1 = k1.clone();
    fit.d1 = d1.clone();
    fit.k2 = k2.clone();
    fit.d2 = d2.clone();
    cv::Mat e, f;
    fit.rms = cv::stereoCalibrate(objects, left, right, fit.k1, fit.d1, fit.k2, fit.d2, size, fit.r, fit.t, e, f,
                                  fit.perView, flags,
                                  cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
    StereoCalibration &c = fit.calibration;
    c.imageSize = {size.width, size.height};
    cv::cv2eigen(fit.k1, c.K1);
    cv::cv2eigen(fit.k2, c.K2);
    cv::Mat row1 = fit.d1.reshape(1, 1), row2 = fit.d2.reshape(1, 1);
    Eigen::RowVectorXd d1e, d2e;
    cv::cv2eigen(row1, d1e);
    cv::cv2eigen(row2, d2e);
    c.D1 = d1e.transpose();
    c.D2 = d2e.transpose();
    cv::cv2eigen(fit.r, c.R);
    cv::cv2eigen(fit.t, c.T);
    c.computeRectification();

    cv::Mat r1, r2, p1, p2;
    cv::eigen2cv(c.R1, r1);
    cv::eigen2cv(c.R2, r2);
    cv::eigen2cv(c.P1, p1);
    cv::eigen2cv(c.P2, p2);
    fit.dyAfter = meanAbsDy(undistorted(left, fit.k1, fit.d1, r1, p1), undistorted(right, fit.k2, fit.d2, r2, p2));
    return fit;
}

std::string rejectionSummary(const std::vector<PairOutcome> &pairs)
{
    // Group the pairs by reason so that eleven identical reasons read as one line.
    std::map<std::string, std::vector<std::string>> byReason;
    std::vector<std::string> reasons;
    for (const PairOutcome &p : pairs) {
        if (p.rejectedBecause.empty())
            continue;
        auto &names = byReason[p.rejectedBecause];
        if (names.empty())
            reasons.push_back(p.rejectedBecause);
        names.push_back(p.name.empty() ? p.left : p.name);
    }
    std::string out;
    for (const std::string &reason : reasons) {
        std::string names;
        for (const std::string &n : byReason[reason])
            names += (names.empty() ? "" : ", ") + n;
        out += (out.empty() ? "" : "; ") + names + ": " + reason;
    }
    return out;
}

} // namespace

int boardsFound(const std::vector<PairOutcome> &pairs)
{
    int found = 0;
    for (const PairOutcome &p : pairs)
        found += (!p.leftCorners.empty() ? 1 : 0) + (!p.rightCorners.empty() ? 1 : 0);
    return found;
}

std::vector<cv::Point2f> findChessboard(const cv::Mat &image, cv::Size innerCorners)
{
    if (image.empty() || innerCorners.width < 2 || innerCorners.height < 2)
        return {};
    const cv::Mat g = grey(image);
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(g, innerCorners, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK))
        return {};
    // The refinement window must stay inside one square: take it from the closest neighbours,
    // along the rows and down the columns (a board seen at a slant is narrow one way only).
    double spacing = std::numeric_limits<double>::infinity();
    const auto at = [&](int r, int c) { return corners[static_cast<std::size_t>(r * innerCorners.width + c)]; };
    for (int r = 0; r < innerCorners.height; ++r) {
        for (int c = 0; c < innerCorners.width; ++c) {
            if (c + 1 < innerCorners.width)
                spacing = std::min(spacing, cv::norm(at(r, c + 1) - at(r, c)));
            if (r + 1 < innerCorners.height)
                spacing = std::min(spacing, cv::norm(at(r + 1, c) - at(r, c)));
        }
    }
    const int half = std::clamp(static_cast<int>(spacing * 0.35), 2, 11);
    cv::cornerSubPix(g, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
    return corners;
}

PairOutcome detectChessboardPair(const cv::Mat &left, const cv::Mat &right, cv::Size innerCorners, const std::string &name)
{
    PairOutcome p;
    p.name = name;
    p.imageSize = {left.cols, left.rows};
    if (left.empty() || right.empty()) {
        p.rejectedBecause = left.empty() ? "the left image is empty" : "the right image is empty";
        return p;
    }
    if (left.size() != right.size()) {
        p.rejectedBecause = "the left image is " + sizeText(left.size()) + " and the right one " + sizeText(right.size());
        return p;
    }
    p.leftCorners = findChessboard(left, innerCorners);
    p.rightCorners = findChessboard(right, innerCorners);
    if (p.leftCorners.empty() && p.rightCorners.empty()) {
        p.rejectedBecause = "no " + sizeText(innerCorners) + " board found in either image";
        return p;
    }
    if (p.leftCorners.empty() || p.rightCorners.empty()) {
        p.rejectedBecause = std::string("board found in the ") + (p.leftCorners.empty() ? "right" : "left") + " image only";
        return p;
    }
    p.rejectedBecause = alignOrder(p.leftCorners, p.rightCorners, innerCorners, left.rows, p.reordered);
    p.used = p.rejectedBecause.empty();
    return p;
}

std::expected<CalibrationOutcome, std::string> calibrateDetectedPairs(std::vector<PairOutcome> pairs,
                                                                      const ChessboardSpec &board)
{
    if (board.innerCorners.width < 2 || board.innerCorners.height < 2)
        return std::unexpected("the board must have at least 2x2 inner corners, not " + sizeText(board.innerCorners));
    if (!(board.squareMetres > 0.0) || !std::isfinite(board.squareMetres))
        return std::unexpected("the square size must be a positive length in metres, not " + number(board.squareMetres, 4));

    // One image size for all: the first usable pair's.
    ImageSize size;
    for (PairOutcome &p : pairs) {
        p.used = p.rejectedBecause.empty() && !p.leftCorners.empty() && !p.rightCorners.empty();
        if (!p.used)
            continue;
        if (p.leftCorners.size() != static_cast<std::size_t>(board.innerCorners.area())
            || p.rightCorners.size() != p.leftCorners.size()) {
            p.used = false;
            p.rejectedBecause = "detected with another board size";
            continue;
        }
        // Pairs may come from a caller that did not detect them here: check the order again, so
        // that a pair with mismatched corners is never used.
        bool reordered = false;
        p.rejectedBecause = alignOrder(p.leftCorners, p.rightCorners, board.innerCorners, p.imageSize.height, reordered);
        p.reordered = p.reordered || reordered;
        if (!p.rejectedBecause.empty()) {
            p.used = false;
            continue;
        }
        if (size.width == 0)
            size = p.imageSize;
        else if (!(p.imageSize == size)) {
            p.used = false;
            p.rejectedBecause = "its images are " + sizeText(p.imageSize) + ", the first pair's " + sizeText(size);
        }
    }

    std::vector<std::vector<cv::Point2f>> left, right;
    std::vector<std::size_t> usedIndex;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        if (!pairs[i].used)
            continue;
        left.push_back(pairs[i].leftCorners);
        right.push_back(pairs[i].rightCorners);
        usedIndex.push_back(i);
    }
    const int used = static_cast<int>(usedIndex.size());
    if (used < kMinimumPairs) {
        std::string message = "only " + std::to_string(used) + " of " + std::to_string(pairs.size())
            + " pairs are usable for calibration, at least " + std::to_string(kMinimumPairs) + " are needed";
        const std::string why = rejectionSummary(pairs);
        if (!why.empty())
            message += " (" + why + ")";
        return std::unexpected(message);
    }

    const cv::Size cvSize(size.width, size.height);
    const std::vector<std::vector<cv::Point3f>> objects(left.size(), boardPoints(board));
    CalibrationOutcome out;
    try {
        // Each camera alone first: with a few views the joint problem converges far better from
        // good intrinsics. k3 stays fixed: a dozen views do not pin a sixth-order term down, and
        // freeing it bends the edges of the image.
        const int cameraFlags = cv::CALIB_FIX_K3;
        const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-7);
        cv::Mat k1, d1, k2, d2;
        std::vector<cv::Mat> rvecs, tvecs;
        out.rmsLeft = cv::calibrateCamera(objects, left, cvSize, k1, d1, rvecs, tvecs, cameraFlags, criteria);
        out.rmsRight = cv::calibrateCamera(objects, right, cvSize, k2, d2, rvecs, tvecs, cameraFlags, criteria);

        // Both refinements; the one whose rectification leaves the rows closer together wins
        // (freeing the intrinsics always lowers the RMS, but can trade it for a worse geometry).
        StereoFit fixed = stereoFit(objects, left, right, k1, d1, k2, d2, cvSize, cv::CALIB_FIX_INTRINSIC);
        StereoFit refined = stereoFit(objects, left, right, k1, d1, k2, d2, cvSize,
                                      cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3);
        const bool useRefined = refined.dyAfter < fixed.dyAfter && refined.rms <= fixed.rms;
        StereoFit &best = useRefined ? refined : fixed;
        out.stereoMode = useRefined ? "refined intrinsics" : "fixed intrinsics";
        out.rmsStereo = best.rms;
        out.calibration = best.calibration;
        out.meanAbsDyAfter = best.dyAfter;
        for (std::size_t v = 0; v < usedIndex.size(); ++v) {
            PairOutcome &p = pairs[usedIndex[v]];
            p.rmsLeft = best.perView.at<double>(static_cast<int>(v), 0);
            p.rmsRight = best.perView.at<double>(static_cast<int>(v), 1);
        }
    } catch (const cv::Exception &e) {
        return std::unexpected("the calibration failed in OpenCV: " + std::string(e.what()));
    }
    if (out.calibration.P1(0, 0) <= 0.0 || !std::isfinite(out.calibration.P1(0, 0)))
        return std::unexpected("the calibration gave no usable rectification (are the views too alike?)");

    out.meanAbsDyBefore = meanAbsDy(left, right);
    out.baselineMetres = out.calibration.T.norm();
    out.imageSize = size;
    out.usedPairs = used;
    out.calibration.source = "chessboard calibration of " + std::to_string(used) + " pairs";
    out.pairs = std::move(pairs);
    return out;
}

std::string boardSizeAdvice(const std::vector<cv::Mat> &images, cv::Size innerCorners)
{
    struct Candidate {
        cv::Size size;
        std::string why;
    };
    const int cols = innerCorners.width, rows = innerCorners.height;
    std::vector<Candidate> candidates;
    if (cols != rows)
        candidates.push_back({{rows, cols}, "the rows and columns the other way round"});
    if (cols > 2 && rows > 2) {
        candidates.push_back({{cols - 1, rows - 1}, "the inner corners, not the squares, counted"});
        if (cols != rows)
            candidates.push_back({{rows - 1, cols - 1}, "the inner corners counted, the other way round"});
    }
    for (const Candidate &c : candidates) {
        for (const cv::Mat &image : images) {
            if (!findChessboard(image, c.size).empty())
                return "a " + sizeText(c.size) + " board is found (" + c.why + "): try --board " + sizeText(c.size);
        }
    }
    return {};
}

std::expected<CalibrationOutcome, std::string> calibrateDetections(std::vector<PairOutcome> detections,
                                                                   const ChessboardSpec &board,
                                                                   const std::vector<cv::Mat> &sample)
{
    if (boardsFound(detections) > 0)
        return calibrateDetectedPairs(std::move(detections), board);
    const std::string message = "no chessboard of " + sizeText(board.innerCorners)
        + " inner corners was found in any of the " + std::to_string(detections.size()) + " pairs";
    const std::string advice = boardSizeAdvice(sample, board.innerCorners);
    return std::unexpected(advice.empty() ? message : message + "; " + advice);
}

} // namespace stereoavoid
