#include "ui/CoursePanel.h"

#include "core/sim/SimSource.h"
#include "ui/CourseView.h"
#include "ui/DirectionStyle.h"

#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace stereoavoid {

CoursePanel::CoursePanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    m_view = new CourseView(this);
    m_view->setObjectName(QStringLiteral("courseView"));
    layout->addWidget(m_view, 1);
    m_readout = new QLabel(this);
    m_readout->setObjectName(QStringLiteral("courseReadout"));
    m_readout->setWordWrap(true);
    layout->addWidget(m_readout);
    m_reset = new QPushButton(tr("Reset: back to the start"), this);
    m_reset->setObjectName(QStringLiteral("courseReset"));
    m_reset->setToolTip(tr("Put the robot back at the start and clear its path and counts"));
    layout->addWidget(m_reset);
    connect(m_reset, &QPushButton::clicked, this, [this] {
        if (m_source) {
            m_source->robotDrive()->resetRobot();
            refresh();
        }
    });
    setSource(nullptr);
}

void CoursePanel::setSource(SimSource *source)
{
    m_source = source;
    m_reset->setEnabled(source != nullptr);
    if (!source) {
        m_view->setScene({});
        m_readout->setText(tr("Not a simulated course: open sim:NAME (Source: Simulated course) to drive a robot here."));
        return;
    }
    refresh();
}

void CoursePanel::refresh()
{
    if (!m_source)
        return;
    const SimSnapshot s = m_source->snapshot();
    CourseScene scene;
    scene.course = m_source->course();
    scene.tracks.push_back({QString(), QColor(30, 80, 190), s.path, s.collisionPoses});
    scene.robot = s.pose;
    m_view->setScene(std::move(scene));
    QString state;
    if (s.results.reached)
        state = tr("<b style='color:#2eb45a'>reached the goal</b>");
    else if (s.finished)
        state = tr("<b style='color:#dc3232'>time limit reached</b>");
    else if (s.acting)
        state = tr("acting: <b>%1</b>").arg(directionLabel(*s.acting).toLower());
    m_readout->setText(tr("%1 &nbsp; %2 s, %3 m, <b>%4</b> collision(s), %5 rotation(s), %6 stop tick(s)")
                           .arg(state)
                           .arg(s.results.timeS, 0, 'f', 1)
                           .arg(s.results.pathM, 0, 'f', 2)
                           .arg(s.results.collisions)
                           .arg(s.results.rotations)
                           .arg(s.results.stops));
}

} // namespace stereoavoid
