#include "core/calibration/CalibrationFileDetail.h"

#include <Eigen/LU>

#include <QByteArray>
#include <QUtf8StringView>
#include <QXmlStreamReader>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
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

// FileStorage keeps whole numbers in an int and wraps larger ones round (3000000000 reads as
// -1294967296), so they are found in the text first: the line of the first digit run, outside
// a comment, that is a whole number (not part of a real or a word) beyond 32 bits.
std::optional<std::pair<int, std::string>> wideInteger(const std::string &text)
{
    const auto digit = [](char c) { return c >= '0' && c <= '9'; };
    const auto wordy = [&](char c) { return digit(c) || std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
    int line = 1;
    bool comment = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            comment = false;
            continue;
        }
        if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1]))))
            comment = true;
        if (comment || !digit(c) || (i > 0 && (wordy(text[i - 1]) || text[i - 1] == '+')))
            continue;
        std::size_t end = i;
        while (end < text.size() && digit(text[end]))
            ++end;
        const bool negative = i > 0 && text[i - 1] == '-' && (i == 1 || !wordy(text[i - 2]));
        const std::size_t begin = negative ? i - 1 : i;
        if (end - i > 9 && (end == text.size() || (!wordy(text[end]) && text[end] != 'e' && text[end] != 'E'))) {
            long long value = 0;
            const auto [ptr, ec] = std::from_chars(text.data() + begin, text.data() + end, value);
            if (ec != std::errc() || value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
                return std::pair{line, text.substr(begin, end - begin)};
        }
        i = end - 1;
    }
    return std::nullopt;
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

namespace {

// The first line that is not blank, a comment, a directive or a document start begins a list.
bool topLevelIsList(const std::string &text)
{
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        const std::size_t content = text.find_first_not_of(" \t\r", at);
        if (content < end) {
            const char c = text[content];
            const bool skipped = c == '#' || (content == at && c == '%')
                || (content == at && text.compare(at, 3, "---") == 0
                    && text.find_first_not_of(" \t\r", at + 3) >= end);
            if (!skipped)
                return c == '-'; // "- x", and "--x", which the parser reads as lists in lists
        }
        at = end + 1;
    }
    return false;
}

// The first line (1-based) whose indentation block YAML cannot have: deeper than the line before
// when that line opens no block (a key with nothing after its colon but a tag, or a list item),
// or back to a column that no enclosing block starts at; or a [ or { never closed. Lines inside
// [ ] or { } are not looked at otherwise.
std::optional<std::string> misindentedLine(const std::string &text)
{
    std::vector<int> levels;
    bool opens = false;
    int depth = 0, number = 0;
    for (std::size_t at = 0; at < text.size(); at = std::min(text.find('\n', at), text.size()) + 1) {
        ++number;
        const std::size_t end = std::min(text.find('\n', at), text.size());
        std::string_view line(text.data() + at, end - at);
        if (const std::size_t hash = line.find(" #"); hash != std::string_view::npos)
            line = line.substr(0, hash);
        const std::size_t first = line.find_first_not_of(' ');
        const std::size_t last = line.find_last_not_of(" \t\r");
        if (first == std::string_view::npos || last == std::string_view::npos || line[first] == '#'
            || line[first] == '%' || (first == 0 && line.substr(0, 3) == "---")) {
            continue;
        }
        const bool inside = depth > 0;
        char quote = 0;
        for (const char c : line) {
            if (quote != 0)
                quote = c == quote ? 0 : quote;
            else if (c == '"' || c == '\'')
                quote = c;
            else if (c == '[' || c == '{')
                ++depth;
            else if ((c == ']' || c == '}') && depth > 0)
                --depth;
        }
        if (inside)
            continue;

        const int indent = static_cast<int>(first);
        if (levels.empty() || indent > levels.back()) {
            if (!levels.empty() && !opens)
                return "line " + std::to_string(number) + ": indented as no YAML block can be";
            levels.push_back(indent);
        } else {
            while (!levels.empty() && levels.back() > indent)
                levels.pop_back();
            if (levels.empty() || levels.back() != indent)
                return "line " + std::to_string(number) + ": indented as no YAML block can be";
        }
        const std::string_view content = line.substr(first, last + 1 - first);
        const std::size_t colon = content.rfind(':');
        opens = content.front() == '-' || content.back() == ':'
            || (colon != std::string_view::npos && content.find_first_not_of(' ', colon + 1) != std::string_view::npos
                && content[content.find_first_not_of(' ', colon + 1)] == '!');
    }
    if (depth > 0)
        return "line " + std::to_string(number) + ": a [ or { is never closed";
    return std::nullopt;
}

} // namespace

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
    if (const auto wide = wideInteger(text))
        return fail(file, "line " + std::to_string(wide->first) + ": " + wide->second
                              + " is too large for a whole number (32 bits at most)");

    // A calibration is a map of fields. A list at the top is refused here: OpenCV 4.6's YAML
    // parser never returns on some of them (an indented list, a word at column 0, another item;
    // or "------871" then "z: -0.91"), which would freeze the program on a broken file.
    if (!QUtf8StringView(text).isValidUtf8())
        return fail(file, "is not a text file (it holds bytes that are not UTF-8)");
    if (text[first] != '<' && text[first] != '{' && topLevelIsList(text))
        return fail(file, "is a list at its top level, not a map of calibration fields");
    // OpenCV 4.6's XML parser crashes on some malformed files (an attribute with no value at the
    // end, found by fuzzing); every file it writes is well-formed XML, so Qt's reader checks first.
    if (text[first] == '<') {
        QXmlStreamReader xml(QByteArray::fromStdString(text));
        while (!xml.atEnd())
            xml.readNext();
        if (xml.hasError())
            return fail(file, "line " + std::to_string(xml.lineNumber()) + ": not well-formed XML ("
                                  + xml.errorString().toStdString() + ")");
    }

    // FileStorage recognises YAML only by its "%YAML:1.0" header (ROS and BoofCV write none), so
    // the header is added in memory. XML and JSON are recognised as they are.
    int addedLines = 0;
    if (!startsWith(text, first, "%YAML") && text[first] != '<' && text[first] != '{') {
        text = indentSequences(text);
        // OpenCV 4.6's YAML parser never returns on some of these (found by fuzzing).
        if (const std::optional<std::string> problem = misindentedLine(text))
            return fail(file, *problem);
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

Expected<int> integer(const cv::FileNode &node, const std::string &file, const std::string &key, int low, int high)
{
    if (!node.isInt())
        return fail(file, "'" + key + "' is missing or not an integer");
    const int value = static_cast<int>(node);
    if (value < low || value > high)
        return fail(file, "'" + key + "' is " + std::to_string(value) + ", not within " + std::to_string(low) + ".."
                              + std::to_string(high));
    return value;
}

Expected<cv::Mat> denseMatrix(const cv::FileNode &root, const std::string &file, const char *key,
                              const std::string &expected)
{
    const cv::FileNode node = child(root, key);
    if (node.empty())
        return fail(file, std::string("no '") + key + "' matrix (" + expected + ")");
    if (!node.isMap() || !has(node, "rows") || !has(node, "cols") || !has(node, "data"))
        return fail(file, std::string("'") + key + "' is not a matrix (" + expected + ")");

    // The sizes are checked against the data before anything is allocated for them (a matrix of
    // several channels holds rows x cols x channels values, refused below).
    auto rows = integer(node["rows"], file, std::string(key) + ".rows", 0, kLargestImageSide);
    if (!rows)
        return std::unexpected(rows.error());
    auto cols = integer(node["cols"], file, std::string(key) + ".cols", 0, kLargestImageSide);
    if (!cols)
        return std::unexpected(cols.error());
    const cv::FileNode data = node["data"];
    const std::size_t values = static_cast<std::size_t>(*rows) * static_cast<std::size_t>(*cols);
    if (!data.isSeq() || data.size() < values || (!has(node, "dt") && data.size() != values))
        return fail(file, std::string("'") + key + "' data does not hold " + matrixSizeText(*rows, *cols) + " values");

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
        auto w = integer(child(root, "image_width"), file, "image_width", 0, kLargestImageSide);
        auto h = integer(child(root, "image_height"), file, "image_height", 0, kLargestImageSide);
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
            if (!node.isSeq() || node.size() != 2)
                return fail(file, std::string("'") + key + "' must be [width, height]");
            auto w = integer(node[0], file, std::string(key) + "[0] (width)", 0, kLargestImageSide);
            if (!w)
                return std::unexpected(w.error());
            auto h = integer(node[1], file, std::string(key) + "[1] (height)", 0, kLargestImageSide);
            if (!h)
                return std::unexpected(h.error());
            size = {*w, *h};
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
