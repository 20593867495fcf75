#include "core/stereo/SpeckleFilter.h"

#include <algorithm>
#include <cstdlib>

namespace stereoavoid {

namespace {

int rootOf(std::vector<int> &parent, int i)
{
    while (parent[std::size_t(i)] != i) {
        const int up = parent[std::size_t(parent[std::size_t(i)])];
        parent[std::size_t(i)] = up; // path halving
        i = up;
    }
    return i;
}

// The smaller index becomes the root, so the result does not depend on the order of joins.
void join(std::vector<int> &parent, int a, int b)
{
    a = rootOf(parent, a);
    b = rootOf(parent, b);
    if (a < b)
        parent[std::size_t(b)] = a;
    else if (b < a)
        parent[std::size_t(a)] = b;
}

// Whether some column in [begin, end) links the two rows: both pixels are inside runs, so valid.
bool linked(const short *above, const short *below, int begin, int end, int maxDiff)
{
    for (int x = begin; x < end; ++x) {
        if (std::abs(int(above[x]) - int(below[x])) <= maxDiff)
            return true;
    }
    return false;
}

// Joins the runs of one row ([a, aEnd), indices from aOffset) with those of the row below
// ([b, bEnd), from bOffset); both lists are in column order.
template <class RunType>
void joinRows(std::vector<int> &parent, const RunType *aRuns, int a, int aEnd, int aOffset, const RunType *bRuns, int b,
              int bEnd, int bOffset, const short *above, const short *below, int maxDiff)
{
    while (a < aEnd && b < bEnd) {
        const RunType &ra = aRuns[a], &rb = bRuns[b];
        const int begin = std::max(ra.begin, rb.begin), end = std::min(ra.end, rb.end);
        if (begin < end && linked(above, below, begin, end, maxDiff))
            join(parent, aOffset + a, bOffset + b);
        if (ra.end < rb.end)
            ++a;
        else
            ++b;
    }
}

} // namespace

void SpeckleFilter::apply(cv::Mat &map, short newValue, int maxSize, int maxDiff)
{
    CV_Assert(map.type() == CV_16SC1);
    const int rows = map.rows, cols = map.cols;
    if (rows == 0 || cols == 0)
        return;
    // A few bands per thread keep both cores busy when one band has more runs.
    const int bands = std::clamp(4 * std::max(cv::getNumThreads(), 1), 1, std::max(rows / 8, 1));
    m_bands.resize(std::size_t(bands));

    // On every thread: the runs of each row of a band (neighbours along it joined), then the
    // band's rows joined, with indices local to the band.
    cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range &range) {
        for (int i = range.start; i < range.end; ++i) {
            Band &band = m_bands[std::size_t(i)];
            band.rowBegin = rows * i / bands;
            band.rowEnd = rows * (i + 1) / bands;
            band.runs.clear();
            band.rowFirst.clear();
            for (int y = band.rowBegin; y < band.rowEnd; ++y) {
                band.rowFirst.push_back(int(band.runs.size()));
                const short *row = map.ptr<short>(y);
                int x = 0;
                while (x < cols) {
                    if (row[x] == newValue) {
                        ++x;
                        continue;
                    }
                    const int begin = x++;
                    while (x < cols && row[x] != newValue && std::abs(int(row[x]) - int(row[x - 1])) <= maxDiff)
                        ++x;
                    band.runs.push_back(Run{y, begin, x});
                }
            }
            band.rowFirst.push_back(int(band.runs.size()));
            band.parent.resize(band.runs.size());
            for (std::size_t k = 0; k < band.parent.size(); ++k)
                band.parent[k] = int(k);
            for (int y = band.rowBegin + 1; y < band.rowEnd; ++y) {
                const int r = y - band.rowBegin;
                joinRows(band.parent, band.runs.data(), band.rowFirst[std::size_t(r - 1)], band.rowFirst[std::size_t(r)], 0,
                         band.runs.data(), band.rowFirst[std::size_t(r)], band.rowFirst[std::size_t(r + 1)], 0,
                         map.ptr<short>(y - 1), map.ptr<short>(y), maxDiff);
            }
        }
    });

    // On this thread (a few per cent of the pixels are in runs to look at): the bands joined,
    // region sizes, and the small regions cleared.
    int total = 0;
    for (Band &band : m_bands) {
        band.offset = total;
        total += int(band.runs.size());
    }
    m_parent.resize(std::size_t(total));
    for (const Band &band : m_bands) {
        for (std::size_t k = 0; k < band.parent.size(); ++k)
            m_parent[std::size_t(band.offset) + k] = band.offset + band.parent[k];
    }
    for (int i = 1; i < bands; ++i) {
        const Band &upper = m_bands[std::size_t(i - 1)], &lower = m_bands[std::size_t(i)];
        if (upper.rowEnd <= upper.rowBegin || lower.rowEnd <= lower.rowBegin)
            continue;
        const int last = upper.rowEnd - 1 - upper.rowBegin;
        joinRows(m_parent, upper.runs.data(), upper.rowFirst[std::size_t(last)], upper.rowFirst[std::size_t(last + 1)],
                 upper.offset, lower.runs.data(), lower.rowFirst[0], lower.rowFirst[1], lower.offset,
                 map.ptr<short>(upper.rowEnd - 1), map.ptr<short>(lower.rowBegin), maxDiff);
    }
    m_size.assign(std::size_t(total), 0);
    for (int i = 0; i < total; ++i) {
        const int root = rootOf(m_parent, i);
        m_parent[std::size_t(i)] = root; // each run now points at its root
    }
    for (const Band &band : m_bands) {
        for (std::size_t k = 0; k < band.runs.size(); ++k)
            m_size[std::size_t(m_parent[std::size_t(band.offset) + k])] += band.runs[k].end - band.runs[k].begin;
    }
    for (const Band &band : m_bands) {
        for (std::size_t k = 0; k < band.runs.size(); ++k) {
            const Run &run = band.runs[k];
            if (m_size[std::size_t(m_parent[std::size_t(band.offset) + k])] <= maxSize) {
                short *row = map.ptr<short>(run.row);
                std::fill(row + run.begin, row + run.end, newValue);
            }
        }
    }
}

} // namespace stereoavoid
