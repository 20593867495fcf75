#pragma once

#include "core/decision/DecisionParameters.h"
#include "core/sim/Course.h"

#include <QColor>
#include <QImage>
#include <QString>
#include <QWidget>

#include <optional>
#include <vector>

class QPainter;

namespace stereoavoid {

// One path over a course: a run of one method, or the live robot's.
struct CourseTrack {
    QString label;
    QColor color;
    std::vector<Pose2> path;
    std::vector<Pose2> collisions; // where a translation was refused
};

// What a top-down view of a course shows.
struct CourseScene {
    Course course;
    std::vector<CourseTrack> tracks;
    std::optional<Pose2> robot; // drawn with its disc, heading and the camera's field of view
    QString caption;
};

// Paints a course from above: x to the right, y up, 1 m grid; objects by their footprints (plain
// ones hatched: the stereo camera cannot see them), the start, the goal, each track's path with
// its collisions as red crosses, and the robot with its camera's field of view.
void paintCourse(QPainter &painter, const QRectF &area, const CourseScene &scene);
// The same into an image, for the PNG of an evaluation.
QImage renderCourseMap(const CourseScene &scene, QSize size = QSize(1100, 800));

// Each method's colour in pictures of several runs (colour-blind safe).
QColor methodColor(DecisionMethod method);

// The live view of a simulated course in the window.
class CourseView : public QWidget
{
    Q_OBJECT

public:
    explicit CourseView(QWidget *parent = nullptr);
    void setScene(CourseScene scene);
    const CourseScene &scene() const { return m_scene; }
    QSize sizeHint() const override { return {360, 300}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    CourseScene m_scene;
};

} // namespace stereoavoid
