#include "core/calibration/CalibrationFileDetail.h"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace stereoavoid::calibration_detail {

namespace fsys = std::filesystem;

namespace {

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

} // namespace

std::unexpected<std::string> fail(const std::string &file, const std::string &what)
{
    return std::unexpected(file + ": " + what);
}

std::string matrixSizeText(int rows, int cols)
{
    return std::to_string(rows) + "x" + std::to_string(cols);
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

// ---- Files of a pair -------------------------------------------------------------------------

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

} // namespace stereoavoid::calibration_detail
