#include "core/io/StereoPairListing.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>
#include <system_error>

namespace stereoavoid {

namespace fs = std::filesystem;

namespace {

bool isImage(const fs::path &path)
{
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const char *known : {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff", ".webp"}) {
        if (ext == known)
            return true;
    }
    return false;
}

std::vector<fs::path> imagesIn(const fs::path &folder)
{
    std::vector<fs::path> images;
    std::error_code ec;
    for (const auto &entry : fs::directory_iterator(folder, ec)) {
        if (entry.is_regular_file(ec) && isImage(entry.path()))
            images.push_back(entry.path());
    }
    return images;
}

// Which side a file name is, and the key that pairs it with its partner.
struct Side {
    bool left = false;
    std::string key;  // the name with the side marker taken out
    std::string name; // the pair's name in reports
};

std::optional<Side> sideOf(const fs::path &path)
{
    const std::string stem = path.stem().string();
    const std::string ext = path.extension().string();
    for (const auto &[marker, left] : {std::pair{"_left", true}, std::pair{"_right", false}}) {
        const std::string m = marker;
        if (stem.size() > m.size() && stem.compare(stem.size() - m.size(), m.size(), m) == 0) {
            const std::string base = stem.substr(0, stem.size() - m.size());
            return Side{left, base + "|" + ext, base};
        }
    }
    for (const auto &[marker, left] : {std::pair{"left", true}, std::pair{"right", false}}) {
        const std::string m = marker;
        if (stem.rfind(m, 0) == 0) {
            const std::string rest = stem.substr(m.size());
            return Side{left, rest + "|" + ext, rest.empty() ? stem : rest};
        }
    }
    return std::nullopt;
}

std::expected<std::vector<StereoPairFiles>, std::string> pairFolders(const fs::path &leftDir, const fs::path &rightDir)
{
    std::map<std::string, fs::path> rights;
    for (const fs::path &p : imagesIn(rightDir))
        rights[p.filename().string()] = p;
    std::vector<StereoPairFiles> pairs;
    for (const fs::path &p : imagesIn(leftDir)) {
        const auto it = rights.find(p.filename().string());
        if (it == rights.end())
            return std::unexpected(p.string() + ": no right image " + (rightDir / p.filename()).string());
        pairs.push_back({p.string(), it->second.string(), p.stem().string()});
        rights.erase(it);
    }
    if (!rights.empty())
        return std::unexpected(rights.begin()->second.string() + ": no left image "
                               + (leftDir / rights.begin()->first).string());
    return pairs;
}

} // namespace

bool naturalLess(const std::string &a, const std::string &b)
{
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
            std::size_t ie = i, je = j;
            while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie])))
                ++ie;
            while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je])))
                ++je;
            std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
            na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
            nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
            if (na.size() != nb.size())
                return na.size() < nb.size();
            if (na != nb)
                return na < nb;
            i = ie;
            j = je;
        } else {
            if (a[i] != b[j])
                return a[i] < b[j];
            ++i;
            ++j;
        }
    }
    return a.size() - i < b.size() - j;
}

std::expected<std::vector<StereoPairFiles>, std::string> listStereoPairs(const std::string &folder)
{
    std::error_code ec;
    const fs::path dir(folder);
    if (!fs::exists(dir, ec))
        return std::unexpected(folder + ": no such folder");
    if (!fs::is_directory(dir, ec))
        return std::unexpected(folder + ": not a folder");

    std::vector<StereoPairFiles> pairs;
    for (const auto &[l, r] : {std::pair{"left", "right"}, std::pair{"image_0", "image_1"}, std::pair{"image_2", "image_3"}}) {
        if (fs::is_directory(dir / l, ec) && fs::is_directory(dir / r, ec)) {
            auto found = pairFolders(dir / l, dir / r);
            if (!found)
                return found;
            pairs = std::move(*found);
            break;
        }
    }
    if (pairs.empty()) {
        std::map<std::string, StereoPairFiles> byKey;
        for (const fs::path &p : imagesIn(dir)) {
            const auto side = sideOf(p);
            if (!side)
                continue;
            StereoPairFiles &pair = byKey[side->key];
            (side->left ? pair.left : pair.right) = p.string();
            pair.name = side->name;
        }
        for (auto &[key, pair] : byKey) {
            if (pair.right.empty())
                return std::unexpected(pair.left + ": no right image beside it");
            if (pair.left.empty())
                return std::unexpected(pair.right + ": no left image beside it");
            pairs.push_back(pair);
        }
    }
    if (pairs.empty())
        return std::unexpected(folder + ": no stereo pairs (expected NAME_left/NAME_right, leftNN/rightNN, "
                                        "left/ and right/ folders, or KITTI image_0/ and image_1/)");
    std::sort(pairs.begin(), pairs.end(), [](const StereoPairFiles &a, const StereoPairFiles &b) {
        return naturalLess(fs::path(a.left).filename().string(), fs::path(b.left).filename().string());
    });
    return pairs;
}

} // namespace stereoavoid
