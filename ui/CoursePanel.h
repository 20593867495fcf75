#pragma once

#include <QWidget>

class QLabel;
class QPushButton;

namespace stereoavoid {

class CourseView;
class SimSource;

// A simulated course in the window: the top-down view of the course with the robot, its path and
// its camera's field of view, what the run has done so far, and Reset (back to the start).
class CoursePanel : public QWidget
{
    Q_OBJECT

public:
    explicit CoursePanel(QWidget *parent = nullptr);
    // The playing source when it is a simulated course, else null. The panel only reads it.
    void setSource(SimSource *source);
    bool hasSource() const { return m_source != nullptr; }
    // Draws the robot where it is now.
    void refresh();
    CourseView *view() const { return m_view; }

private:
    SimSource *m_source = nullptr;
    CourseView *m_view = nullptr;
    QLabel *m_readout = nullptr;
    QPushButton *m_reset = nullptr;
};

} // namespace stereoavoid
