#include "core/calibration/CalibrationReader.h"

#include "core/calibration/triclops/TriclopsWarp.h"

#include <Eigen/LU>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace stereoavoid {

namespace {

namespace fsys = std::filesystem;

template <typename T>
using Expected = std::expected<T, std::string>;

std::unexpected<std::string> fail(const std::string &file, const std::string &what)
{
    return std::unexpected(file + ": " + what);
}

std::string matrixSizeText(int rows, int cols)
{
    return std::to_string(rows) + "x" + std::to_string(cols);
}

bool startsWith(const std::string &s, std::size_t at, const char *prefix)
{
    return s.compare(at, std::char_traits<char>::length(prefix), prefix) == 0;
}

// ---- Text and storage ------------------------------------------------------------------------

// OpenCV's YAML parser rejects "indentless" block sequences (`key:` followed by `- item` at the
// same indentation), which PyYAML and SnakeYAML (ROS, BoofCV) write by default. Indent each such
// sequence by two spaces; nested ones are shifted together with their parent, so passes repeat
// until nothing changes. Line numbers are kept.
bool indentSequencesOnce(std::vector<std::string> &lines)
{
    bool changed = false;
    int keyIndent = -1; // indentation of the previous line when it was a bare `key:`
    int sequenceIndent = -1; // indentation of the sequence being shifted, -1 outside one
    for (std::string &line : lines) {
        const std::size_t first = line.find_first_not_of(' ');
        if (first == std::string::npos || line[first] == '#')
            continue;
        const int indent = static_cast<int>(first);
        const bool item = line[first] == '-' && (first + 1 == line.size() || line[first + 1] == ' ');
        if (sequenceIndent >= 0) {
            if (indent > sequenceIndent || (indent == sequenceIndent && item)) {
                line.insert(0, 2, ' ');
                continue;
            }
            sequenceIndent = -1;
        }
        if (item && indent == keyIndent) {
            sequenceIndent = indent;
            keyIndent = -1;
            line.insert(0, 2, ' ');
            changed = true;
            continue;
        }
        const std::size_t last = line.find_last_not_of(' ');
        keyIndent = !item && line[last] == ':' ? indent : -1;
    }
    return changed;
}

std::string indentSequences(const std::string &text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        lines.push_back(std::move(line));
    }
    for (int pass = 0; pass < 32 && indentSequencesOnce(lines); ++pass) {
    }
    std::string out;
    out.reserve(text.size() + 64);
    for (const std::string &line : lines)
        out.append(line).push_back('\n');
    return out;
}

// OpenCV reports YAML errors as "(line): what" in the exception's function field; give the line
// of the user's file (not counting a header added in memory).
std::string parserMessage(const cv::Exception &e, int addedLines)
{
    const std::string &where = e.func;
    if (!where.empty() && where[0] == '(') {
        const std::size_t close = where.find(')');
        if (close != std::string::npos) {
            try {
                const int line = std::stoi(where.substr(1, close - 1)) - addedLines;
                std::string rest = where.substr(close + 1);
                rest.erase(0, rest.find_first_not_of(": "));
                return "line " + std::to_string(line) + ": " + rest;
            } catch (const std::exception &) {
            }
        }
    }
    return e.err;
}

Expected<cv::FileStorage> openStorage(const std::string &file)
{
    std::error_code ec;
    if (!fsys::exists(file, ec))
        return fail(file, "file not found");
    if (fsys::is_directory(file, ec))
        return fail(file, "is a folder, not a calibration file");
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return fail(file, "cannot be read");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();

    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
        return fail(file, "file is empty");

    // FileStorage recognises YAML only by its "%YAML:1.0" header (ROS and BoofCV write none), so
    // the header is added in memory. XML and JSON are recognised as they are.
    int addedLines = 0;
    if (!startsWith(text, first, "%YAML") && text[first] != '<' && text[first] != '{') {
        text = indentSequences(text);
        const std::size_t content = text.find_first_not_of(" \t\r\n");
        bool documentStart = false;
        for (std::size_t at = content; at != std::string::npos && at < text.size();) {
            if (text[at] == '#') { // skip comment lines to find a "---" document start
                at = text.find('\n', at);
                at = at == std::string::npos ? at : text.find_first_not_of(" \t\r\n", at);
                continue;
            }
            documentStart = startsWith(text, at, "---");
            break;
        }
        text.insert(0, documentStart ? "%YAML:1.0\n" : "%YAML:1.0\n---\n");
        addedLines = documentStart ? 1 : 2;
    }

    try {
        cv::FileStorage storage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
        if (!storage.isOpened())
            return fail(file, "not a YAML or XML file");
        return storage;
    } catch (const cv::Exception &e) {
        return fail(file, "cannot be parsed as YAML or XML (" + parserMessage(e, addedLines) + ")");
    }
}

// FileNode::operator[] asserts on non-maps: look children up safely.
cv::FileNode child(const cv::FileNode &node, const char *key)
{
    return node.isMap() ? node[key] : cv::FileNode();
}

bool has(const cv::FileNode &node, const char *key)
{
    return !child(node, key).empty();
}

Expected<double> number(const cv::FileNode &node, const std::string &file, const std::string &key)
{
    if (!node.isInt() && !node.isReal())
        return fail(file, "'" + key + "' is missing or not a number");
    const double value = static_cast<double>(node);
    if (!std::isfinite(value))
        return fail(file, "'" + key + "' is not finite");
    return value;
}

Expected<int> integer(const cv::FileNode &node, const std::string &file, const std::string &key)
{
    if (!node.isInt())
        return fail(file, "'" + key + "' is missing or not an integer");
    return static_cast<int>(node);
}

// A dense matrix, either OpenCV's `!!opencv-matrix` {rows cols dt data} or ROS's {rows cols data};
// CV_64F, one channel, finite.
Expected<cv::Mat> denseMatrix(const cv::FileNode &root, const std::string &file, const char *key,
                              const std::string &expected)
{
    const cv::FileNode node = child(root, key);
    if (node.empty())
        return fail(file, std::string("no '") + key + "' matrix (" + expected + ")");
    if (!node.isMap() || !has(node, "rows") || !has(node, "cols") || !has(node, "data"))
        return fail(file, std::string("'") + key + "' is not a matrix (" + expected + ")");

    cv::Mat m;
    if (has(node, "dt")) {
        try {
            cv::read(node, m);
        } catch (const cv::Exception &e) {
            return fail(file, std::string("'") + key + "' is not a valid matrix (" + e.err + ")");
        }
        if (m.channels() != 1)
            return fail(file, std::string("'") + key + "' has " + std::to_string(m.channels()) + " channels");
        m.convertTo(m, CV_64F);
    } else {
        auto rows = integer(node["rows"], file, std::string(key) + ".rows");
        auto cols = integer(node["cols"], file, std::string(key) + ".cols");
        if (!rows)
            return std::unexpected(rows.error());
        if (!cols)
            return std::unexpected(cols.error());
        const cv::FileNode data = node["data"];
        if (*rows < 0 || *cols < 0 || !data.isSeq()
            || data.size() != static_cast<std::size_t>(*rows) * static_cast<std::size_t>(*cols))
            return fail(file, std::string("'") + key + "' data does not hold " + matrixSizeText(*rows, *cols) + " values");
        m = cv::Mat::zeros(*rows, *cols, CV_64F);
        int i = 0;
        for (const cv::FileNode &value : data) {
            auto v = number(value, file, std::string(key) + ".data");
            if (!v)
                return std::unexpected(v.error());
            m.at<double>(i / *cols, i % *cols) = *v;
            ++i;
        }
    }
    if (!m.empty() && !cv::checkRange(m))
        return fail(file, std::string("'") + key + "' holds values that are not finite");
    return m;
}

template <int Rows, int Cols>
Expected<Eigen::Matrix<double, Rows, Cols>> fixedMatrix(const cv::FileNode &root, const std::string &file,
                                                        const char *key)
{
    const std::string expected = matrixSizeText(Rows, Cols);
    auto m = denseMatrix(root, file, key, expected);
    if (!m)
        return std::unexpected(m.error());
    // A vector may be stored as a row or as a column.
    const bool vector = Cols == 1 && m->rows == 1 && m->cols == Rows;
    if (!vector && (m->rows != Rows || m->cols != Cols))
        return fail(file, std::string("'") + key + "' must be " + expected + ", it is " + matrixSizeText(m->rows, m->cols));
    Eigen::Matrix<double, Rows, Cols> out;
    cv::cv2eigen(vector ? m->reshape(1, Rows) : *m, out);
    return out;
}

// Distortion coefficients in OpenCV order: a row or a column of 0, 4, 5, 8, 12 or 14 values.
Expected<Eigen::VectorXd> distortion(const cv::FileNode &root, const std::string &file, const char *key)
{
    auto m = denseMatrix(root, file, key, "1xN");
    if (!m)
        return std::unexpected(m.error());
    const int n = static_cast<int>(m->total());
    if (!m->empty() && m->rows != 1 && m->cols != 1)
        return fail(file, std::string("'") + key + "' must be a row or a column, it is " + matrixSizeText(m->rows, m->cols));
    constexpr std::array allowed{0, 4, 5, 8, 12, 14};
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end())
        return fail(file, std::string("'") + key + "' must have 4, 5, 8, 12 or 14 coefficients, it has "
                              + std::to_string(n));
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i)
        d(i) = m->at<double>(i);
    return d;
}

// ---- Checks and derived values ---------------------------------------------------------------

Expected<void> checkCameraMatrix(const Eigen::Matrix3d &k, const std::string &file, const std::string &key)
{
    if (!(k(0, 0) > 0.0) || !(k(1, 1) > 0.0) || k(1, 0) != 0.0 || k(2, 0) != 0.0 || k(2, 1) != 0.0 || k(2, 2) != 1.0)
        return fail(file, "'" + key + "' is not a camera matrix [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
    return {};
}

Expected<void> checkRotation(const Eigen::Matrix3d &r, const std::string &file, const std::string &key)
{
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || r.determinant() < 0.0)
        return fail(file, "'" + key + "' is not a rotation matrix");
    return {};
}

// Q as cv::stereoRectify defines it for a horizontal pair, from the rectified projections.
Eigen::Matrix4d disparityToDepth(const Eigen::Matrix<double, 3, 4> &p1, const Eigen::Matrix<double, 3, 4> &p2)
{
    const double tx = p2(0, 3) / p2(0, 0); // -baseline
    Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
    q(0, 0) = 1.0;
    q(0, 3) = -p1(0, 2);
    q(1, 1) = 1.0;
    q(1, 3) = -p1(1, 2);
    q(2, 3) = p1(0, 0);
    q(3, 2) = -1.0 / tx;
    q(3, 3) = (p1(0, 2) - p2(0, 2)) / tx;
    return q;
}

Expected<ImageSize> imageSizeIn(const cv::FileNode &root, const std::string &file)
{
    ImageSize size;
    if (has(root, "image_width") || has(root, "image_height")) {
        auto w = integer(child(root, "image_width"), file, "image_width");
        auto h = integer(child(root, "image_height"), file, "image_height");
        if (!w)
            return std::unexpected(w.error());
        if (!h)
            return std::unexpected(h.error());
        size = {*w, *h};
    } else {
        for (const char *key : {"imageSize", "image_size"}) {
            const cv::FileNode node = child(root, key);
            if (node.empty())
                continue;
            if (!node.isSeq() || node.size() != 2 || !node[0].isInt() || !node[1].isInt())
                return fail(file, std::string("'") + key + "' must be [width, height]");
            size = {static_cast<int>(node[0]), static_cast<int>(node[1])};
            break;
        }
    }
    // 0x0 is what writeCalibration stores for "unknown".
    if (size.width < 0 || size.height < 0 || (size.width == 0) != (size.height == 0))
        return fail(file, "image size " + sizeText(size.width, size.height) + " is not valid");
    return size;
}

bool sizeKnown(ImageSize size)
{
    return size.width > 0 && size.height > 0;
}

// Replaces the last `from` in the file name (not the folder) with `to`.
std::string sibling(const fsys::path &file, const std::string &from, const std::string &to)
{
    std::string name = file.filename().string();
    const std::size_t at = name.rfind(from);
    if (at == std::string::npos)
        return {};
    name.replace(at, from.size(), to);
    return (file.parent_path() / name).string();
}

std::string fileName(const std::string &path)
{
    return fsys::path(path).filename().string();
}

std::string besideName(const std::string &named, const std::string &other)
{
    return named + " (with " + fileName(other) + ")";
}

// ---- OpenCV FileStorage ----------------------------------------------------------------------

Expected<StereoCalibration> readOpenCv(const std::string &named, const cv::FileStorage &namedStorage)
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

// ---- ROS camera_info -------------------------------------------------------------------------

struct RosCamera {
    ImageSize size;
    Eigen::Matrix3d K;
    Eigen::VectorXd D;
    Eigen::Matrix3d R;
    Eigen::Matrix<double, 3, 4> P;
};

bool isRos(const cv::FileNode &root)
{
    return has(root, "camera_matrix") && has(root, "projection_matrix");
}

Expected<RosCamera> readRosCamera(const std::string &file)
{
    auto storage = openStorage(file);
    if (!storage)
        return std::unexpected(storage.error());
    const cv::FileNode root = storage->root();
    if (!isRos(root))
        return fail(file, "not a ROS camera_info file (no camera_matrix and projection_matrix)");

    RosCamera cam;
    auto size = imageSizeIn(root, file);
    if (!size)
        return std::unexpected(size.error());
    cam.size = *size;
    auto k = fixedMatrix<3, 3>(root, file, "camera_matrix");
    if (!k)
        return std::unexpected(k.error());
    if (auto check = checkCameraMatrix(*k, file, "camera_matrix"); !check)
        return std::unexpected(check.error());
    cam.K = *k;

    // plumb_bob and rational_polynomial are OpenCV's own order; equidistant is the fisheye model,
    // which the pinhole rectification here cannot use.
    const cv::FileNode modelNode = child(root, "distortion_model");
    const std::string model = modelNode.isString() ? static_cast<std::string>(modelNode) : std::string();
    if (!model.empty() && model != "plumb_bob" && model != "rational_polynomial")
        return fail(file, "distortion model '" + model + "' is not supported (plumb_bob or rational_polynomial)");
    if (has(root, "distortion_coefficients")) {
        auto d = distortion(root, file, "distortion_coefficients");
        if (!d)
            return std::unexpected(d.error());
        cam.D = *d;
    }

    auto r = fixedMatrix<3, 3>(root, file, "rectification_matrix");
    if (!r)
        return std::unexpected(r.error());
    if (auto check = checkRotation(*r, file, "rectification_matrix"); !check)
        return std::unexpected(check.error());
    cam.R = *r;
    auto p = fixedMatrix<3, 4>(root, file, "projection_matrix");
    if (!p)
        return std::unexpected(p.error());
    if (!((*p)(0, 0) > 0.0) || std::abs(p->leftCols<3>().determinant()) < 1e-12)
        return fail(file, "'projection_matrix' is not a camera projection");
    cam.P = *p;
    return cam;
}

Expected<StereoCalibration> readRos(const std::string &leftFile, const std::string &rightFile,
                                    const std::string &named)
{
    std::error_code ec;
    for (const auto &[file, other] : {std::pair{leftFile, rightFile}, std::pair{rightFile, leftFile}}) {
        if (!fsys::is_regular_file(file, ec))
            return fail(other, fileName(file) + " not found beside it");
    }
    auto left = readRosCamera(leftFile);
    if (!left)
        return std::unexpected(left.error());
    auto right = readRosCamera(rightFile);
    if (!right)
        return std::unexpected(right.error());

    StereoCalibration c;
    c.source = besideName(named, named == leftFile ? rightFile : leftFile);
    if (!(left->size == right->size))
        return fail(c.source, "left images are " + sizeText(left->size.width, left->size.height) + ", right ones "
                                  + sizeText(right->size.width, right->size.height));
    const double tx = right->P(0, 3) / right->P(0, 0);
    if (tx == 0.0)
        return fail(rightFile, "projection_matrix has no baseline (P[0][3] = 0): not the right camera of a "
                               "rectified stereo pair");
    c.imageSize = left->size;
    c.K1 = left->K;
    c.D1 = left->D;
    c.K2 = right->K;
    c.D2 = right->D;
    c.R1 = left->R;
    c.R2 = right->R;
    c.P1 = left->P;
    c.P2 = right->P;

    // Rectified frames: X_rl = R1 X_left, X_rr = R2 X_right, and P2 = K' [I | t] with the right
    // rectified camera displaced by t = K'^-1 P2.col(3) (= (-B, 0, 0) for a horizontal pair), so
    // X_rr = X_rl + t. Hence X_right = R2^T R1 X_left + R2^T t.
    const Eigen::Vector3d t = right->P.leftCols<3>().inverse() * right->P.col(3);
    c.R = c.R2.transpose() * c.R1;
    c.T = c.R2.transpose() * t;
    c.Q = disparityToDepth(c.P1, c.P2);
    return c;
}

// The other file of a ROS pair: left <-> right in the file name.
Expected<StereoCalibration> readRosPair(const std::string &named)
{
    const fsys::path path(named);
    for (const auto &[from, to] : {std::pair{"left", "right"}, std::pair{"Left", "Right"},
                                   std::pair{"right", "left"}, std::pair{"Right", "Left"}}) {
        const std::string other = sibling(path, from, to);
        if (other.empty())
            continue;
        const bool namedIsLeft = std::string(from) == "left" || std::string(from) == "Left";
        return namedIsLeft ? readRos(named, other, named) : readRos(other, named, named);
    }
    return fail(named, "a ROS camera_info file whose name says neither left nor right: name the pair "
                       "left.yaml and right.yaml");
}

// ---- BoofCV ----------------------------------------------------------------------------------

struct BoofCamera {
    ImageSize size;
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    Eigen::VectorXd D;
};

Expected<BoofCamera> readBoofCamera(const cv::FileNode &root, const std::string &file, const std::string &side)
{
    const cv::FileNode node = child(root, side.c_str());
    const cv::FileNode pinhole = child(node, "pinhole");
    if (!pinhole.isMap())
        return fail(file, "'" + side + "' has no 'pinhole' parameters");
    const cv::FileNode modelNode = child(node, "model");
    const std::string model = modelNode.isString() ? static_cast<std::string>(modelNode) : std::string();
    if (!model.empty() && model != "pinhole_radial_tangential" && model != "pinhole")
        return fail(file, "'" + side + "' camera model '" + model + "' is not supported (pinhole_radial_tangential)");

    BoofCamera cam;
    const std::string prefix = side + ".pinhole.";
    std::array<double, 4> f{};
    const std::array<const char *, 4> keys{"fx", "fy", "cx", "cy"};
    for (std::size_t i = 0; i < keys.size(); ++i) {
        auto v = number(child(pinhole, keys[i]), file, prefix + keys[i]);
        if (!v)
            return std::unexpected(v.error());
        f[i] = *v;
    }
    double skew = 0.0;
    if (has(pinhole, "skew")) {
        auto v = number(child(pinhole, "skew"), file, prefix + "skew");
        if (!v)
            return std::unexpected(v.error());
        skew = *v;
    }
    auto w = integer(child(pinhole, "width"), file, prefix + "width");
    if (!w)
        return std::unexpected(w.error());
    auto h = integer(child(pinhole, "height"), file, prefix + "height");
    if (!h)
        return std::unexpected(h.error());
    if (*w <= 0 || *h <= 0)
        return fail(file, "'" + side + "' image size " + sizeText(*w, *h) + " is not valid");
    cam.size = {*w, *h};
    cam.K << f[0], skew, f[2], 0.0, f[1], f[3], 0.0, 0.0, 1.0;
    if (auto check = checkCameraMatrix(cam.K, file, side + ".pinhole"); !check)
        return std::unexpected(check.error());

    // BoofCV: radial k1 k2 [k3] as OpenCV's; tangential t1 t2 enter x and y exactly as OpenCV's
    // p1 p2 (x += 2 t1 x y + t2 (r^2 + 2 x^2)). OpenCV order: k1 k2 p1 p2 [k3].
    std::array<double, 3> k{};
    double t1 = 0.0, t2 = 0.0;
    std::size_t radialCount = 0;
    const cv::FileNode rt = child(node, "radial_tangential");
    if (!rt.empty()) {
        const cv::FileNode radial = child(rt, "radial");
        if (!radial.empty()) {
            if (!radial.isSeq() || radial.size() > 3)
                return fail(file, "'" + side + ".radial_tangential.radial' must hold at most 3 coefficients");
            radialCount = radial.size();
            for (std::size_t i = 0; i < radialCount; ++i) {
                auto v = number(radial[static_cast<int>(i)], file, side + ".radial_tangential.radial");
                if (!v)
                    return std::unexpected(v.error());
                k[i] = *v;
            }
        }
        for (auto &[key, value] : {std::pair{"t1", &t1}, std::pair{"t2", &t2}}) {
            if (!has(rt, key))
                continue;
            auto v = number(child(rt, key), file, side + ".radial_tangential." + key);
            if (!v)
                return std::unexpected(v.error());
            *value = *v;
        }
    }
    cam.D = radialCount == 3 ? Eigen::VectorXd(5) : Eigen::VectorXd(4);
    cam.D.head<4>() << k[0], k[1], t1, t2;
    if (radialCount == 3)
        cam.D(4) = k[2];
    return cam;
}

Expected<StereoCalibration> readBoofCv(const std::string &file, const cv::FileNode &root)
{
    auto left = readBoofCamera(root, file, "left");
    if (!left)
        return std::unexpected(left.error());
    auto right = readBoofCamera(root, file, "right");
    if (!right)
        return std::unexpected(right.error());
    if (!(left->size == right->size))
        return fail(file, "left images are " + sizeText(left->size.width, left->size.height) + ", right ones "
                              + sizeText(right->size.width, right->size.height));

    const cv::FileNode rightToLeft = child(root, "rightToLeft");
    const cv::FileNode rotation = child(rightToLeft, "rotation");
    if (!rotation.isSeq() || rotation.size() != 9)
        return fail(file, "'rightToLeft.rotation' must hold 9 values (3x3, row-major)");
    Eigen::Matrix3d r;
    for (int i = 0; i < 9; ++i) {
        auto v = number(rotation[i], file, "rightToLeft.rotation");
        if (!v)
            return std::unexpected(v.error());
        r(i / 3, i % 3) = *v;
    }
    if (auto check = checkRotation(r, file, "rightToLeft.rotation"); !check)
        return std::unexpected(check.error());
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
        const char *key = i == 0 ? "x" : i == 1 ? "y" : "z";
        auto v = number(child(rightToLeft, key), file, std::string("rightToLeft.") + key);
        if (!v)
            return std::unexpected(v.error());
        t(i) = *v;
    }

    StereoCalibration c;
    c.source = file;
    c.imageSize = left->size;
    c.K1 = left->K;
    c.D1 = left->D;
    c.K2 = right->K;
    c.D2 = right->D;
    // BoofCV: X_left = R X_right + t (millimetres). OpenCV: X_right = R^T X_left - R^T t.
    c.R = r.transpose();
    c.T = -r.transpose() * t / 1000.0;
    c.computeRectification();
    return c;
}

// ---- Point Grey Triclops ---------------------------------------------------------------------

// The whole file, empty when it is missing or unreadable (openStorage then says why).
std::string wholeFile(const std::string &file)
{
    std::error_code ec;
    if (!fsys::is_regular_file(file, ec))
        return {};
    std::ifstream in(file, std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return in ? buffer.str() : std::string();
}

// Triclops text is a keyword and its values a line, never YAML's "key:": the camera writes
// Version first; a file without it is still recognised by its focal length and warp blocks.
bool isTriclops(const std::string &text)
{
    std::istringstream in(text);
    bool first = true, focalLength = false, warp = false;
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        std::string keyword;
        if (!(words >> keyword) || keyword[0] == '#')
            continue;
        keyword.erase(std::remove(keyword.begin(), keyword.end(), '\0'), keyword.end());
        if (first && keyword == "Version")
            return true;
        first = false;
        focalLength = focalLength || keyword == "FocalLength";
        warp = warp || keyword == "BeginWarp";
        if (focalLength && warp)
            return true;
    }
    return false;
}

bool hasCalExtension(const std::string &file)
{
    std::string extension = fsys::path(file).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return extension == ".cal";
}

Expected<StereoCalibration> readTriclops(const std::string &file, std::string text)
{
    auto parsed = parseTriclopsCalibration(text, file);
    if (!parsed)
        return std::unexpected(parsed.error());
    return triclopsRawCalibration(*parsed, std::move(text));
}

// ---- Dispatch --------------------------------------------------------------------------------

Expected<StereoCalibration> readFile(const std::string &file)
{
    // Triclops text is not YAML: it must not reach the YAML parser, which would misread it.
    if (std::string text = wholeFile(file);
        text.find_first_not_of(" \t\r\n") != std::string::npos && (isTriclops(text) || hasCalExtension(file)))
        return readTriclops(file, std::move(text));
    auto storage = openStorage(file);
    if (!storage)
        return std::unexpected(storage.error());
    const cv::FileNode root = storage->root();
    if (has(root, "M1") || (has(root, "R") && has(root, "T")))
        return readOpenCv(file, *storage);
    if (has(root, "rightToLeft") && has(root, "left"))
        return readBoofCv(file, root);
    if (isRos(root))
        return readRosPair(file);
    return fail(file, "no 'M1' matrix (3x3) and not a BoofCV or ROS calibration");
}

Expected<StereoCalibration> readFolder(const fsys::path &folder)
{
    std::error_code ec;
    const fsys::path left = folder / "left.yaml", right = folder / "right.yaml";
    if (fsys::exists(left, ec) || fsys::exists(right, ec)) {
        const std::string named = (fsys::exists(left, ec) ? left : right).string();
        return readRos(left.string(), right.string(), named);
    }
    for (const char *name : {"stereo.yaml", "intrinsics.yml", "extrinsics.yml", "calibration.yml"}) {
        if (fsys::is_regular_file(folder / name, ec))
            return readFile((folder / name).string());
    }
    return fail(folder.string(), "folder holds no left.yaml and right.yaml, stereo.yaml or intrinsics.yml");
}

} // namespace

std::expected<StereoCalibration, std::string> readCalibration(const std::string &path)
{
    // Never let a bad file take the program down: OpenCV and the file system report by throwing.
    try {
        std::error_code ec;
        if (fsys::is_directory(path, ec))
            return readFolder(path);
        return readFile(path);
    } catch (const cv::Exception &e) {
        return fail(path, "cannot be read (" + e.err + ")");
    } catch (const std::exception &e) {
        return fail(path, std::string("cannot be read (") + e.what() + ")");
    }
}

std::expected<void, std::string> writeCalibration(const StereoCalibration &calibration, const std::string &path)
{
    std::error_code ec;
    const fsys::path folder = fsys::path(path).parent_path();
    if (!folder.empty() && !fsys::is_directory(folder, ec))
        return fail(path, "cannot be written: folder " + folder.string() + " does not exist");
    if (calibration.warp) {
        // Only the warp's own format holds it (a recording of raw frames needs it to replay
        // rectified); readCalibration recognises that text whatever the file is named.
        const std::string &text = calibration.warp->fileText();
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.close();
        if (!out)
            return fail(path, "cannot be written");
        return {};
    }
    try {
        const bool xml = fsys::path(path).extension() == ".xml";
        cv::FileStorage storage(path, cv::FileStorage::WRITE | (xml ? cv::FileStorage::FORMAT_XML
                                                                    : cv::FileStorage::FORMAT_YAML));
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
        storage.release();
    } catch (const cv::Exception &e) {
        return fail(path, "cannot be written (" + e.err + ")");
    }
    if (!fsys::is_regular_file(path, ec))
        return fail(path, "cannot be written");
    return {};
}

} // namespace stereoavoid
