#pragma once

#include "core/capture/SourceFactory.h"
#include "core/sim/Course.h"

#include <expected>
#include <string>
#include <vector>

namespace stereoavoid {

// The courses compiled into the program (resources/courses), named by sim:NAME.
std::vector<std::string> bundledCourseNames();
// The same as one line: "corridor, dead-end, ...".
std::string bundledCourseList();

// What sim:COURSE names (SPEC 4c): a file when it ends in .json or holds a '/', else a bundled
// course. An unknown name is a BadSpec listing the bundled ones (exit 2); a file that cannot be
// read or a course that is wrong is Unavailable, naming the file and the field (exit 3).
bool namesCourseFile(const std::string &course);
std::expected<void, SourceError> checkCourseName(const std::string &course);
std::expected<Course, SourceError> loadCourse(const std::string &course);

} // namespace stereoavoid
