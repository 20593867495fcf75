#include "core/sim/BundledCourses.h"

#include <QDir>
#include <QFile>

#include <algorithm>

namespace stereoavoid {

namespace {

const QString kFolder = QStringLiteral(":/courses");

} // namespace

std::string bundledCourseList()
{
    std::string list;
    for (const std::string &name : bundledCourseNames())
        list += (list.empty() ? "" : ", ") + name;
    return list;
}

std::vector<std::string> bundledCourseNames()
{
    std::vector<std::string> names;
    const QStringList files = QDir(kFolder).entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name);
    for (const QString &file : files)
        names.push_back(file.chopped(5).toStdString());
    return names;
}

bool namesCourseFile(const std::string &course)
{
    return course.ends_with(".json") || course.find('/') != std::string::npos;
}

std::expected<void, SourceError> checkCourseName(const std::string &course)
{
    if (course.empty())
        return std::unexpected(SourceError{SourceError::Kind::BadSpec,
                                           "--source: 'sim:' needs a course: a file (COURSE.json) or one of "
                                               + bundledCourseList()});
    if (namesCourseFile(course))
        return {};
    const std::vector<std::string> names = bundledCourseNames();
    if (std::find(names.begin(), names.end(), course) == names.end())
        return std::unexpected(SourceError{SourceError::Kind::BadSpec, "--source: 'sim:" + course
                                                                           + "' is not a bundled course; bundled: "
                                                                           + bundledCourseList()
                                                                           + " (a file needs .json or a /)"});
    return {};
}

std::expected<Course, SourceError> loadCourse(const std::string &course)
{
    if (auto checked = checkCourseName(course); !checked)
        return std::unexpected(checked.error());
    std::expected<Course, std::string> loaded;
    if (namesCourseFile(course)) {
        loaded = readCourseFile(course);
    } else {
        QFile file(kFolder + QLatin1Char('/') + QString::fromStdString(course) + QStringLiteral(".json"));
        if (!file.open(QIODevice::ReadOnly))
            return std::unexpected(SourceError{SourceError::Kind::Unavailable, "sim:" + course + ": not readable"});
        loaded = parseCourse(file.readAll(), "sim:" + course);
    }
    if (!loaded)
        return std::unexpected(SourceError{SourceError::Kind::Unavailable, loaded.error()});
    return std::move(*loaded);
}

} // namespace stereoavoid
