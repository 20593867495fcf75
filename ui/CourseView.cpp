#include "ui/CourseView.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stereoavoid {

namespace {

constexpr double kMargin = 0.6;   // metres around what is drawn
constexpr double kFovRange = 3.0; // metres of the field of view's wedge

double radians(double degrees)
{
    return degrees * std::numbers::pi / 180.0;
}

struct Bounds {
    double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
    void add(double x, double y, double r = 0.0)
    {
        minX = std::min(minX, x - r);
        maxX = std::max(maxX, x + r);
        minY = std::min(minY, y - r);
        maxY = std::max(maxY, y + r);
    }
};

Bounds boundsOf(const CourseScene &scene)
{
    Bounds b;
    const Course &c = scene.course;
    b.add(c.start.x, c.start.y, c.robot.radiusM);
    b.add(c.goal.x, c.goal.y, c.goal.radiusM);
    for (const CourseObject &o : c.objects) {
        switch (o.type) {
        case CourseObject::Type::Wall:
            b.add(o.x1, o.y1);
            b.add(o.x2, o.y2);
            break;
        case CourseObject::Type::Cylinder: b.add(o.x, o.y, o.radius); break;
        case CourseObject::Type::Box: b.add(o.x, o.y, 0.5 * std::hypot(o.width, o.depth)); break;
        }
    }
    for (const CourseTrack &t : scene.tracks)
        for (const Pose2 &p : t.path)
            b.add(p.x, p.y);
    return b;
}

QColor objectColor(const CourseObject &o)
{
    switch (o.texture) {
    case SurfaceTexture::Noise: return QColor(110, 110, 120);
    case SurfaceTexture::Checker: return QColor(80, 80, 95);
    case SurfaceTexture::Plain: return QColor(200, 200, 205);
    }
    return Qt::gray;
}

} // namespace

void paintCourse(QPainter &painter, const QRectF &area, const CourseScene &scene)
{
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(area, QColor(246, 244, 238));
    const Bounds b = boundsOf(scene);
    const double worldW = b.maxX - b.minX + 2 * kMargin;
    const double worldH = b.maxY - b.minY + 2 * kMargin;
    const double captionSpace = scene.caption.isEmpty() ? 0.0 : 22.0;
    const QRectF drawArea = area.adjusted(4, 4 + captionSpace, -4, -4);
    const double scale = std::min(drawArea.width() / worldW, drawArea.height() / worldH);
    const QPointF origin(drawArea.center().x() - scale * (b.minX + b.maxX) / 2.0,
                         drawArea.center().y() + scale * (b.minY + b.maxY) / 2.0);
    const auto at = [&](double x, double y) { return QPointF(origin.x() + scale * x, origin.y() - scale * y); };

    // 1 m grid over the whole area.
    const double left = (drawArea.left() - origin.x()) / scale, right = (drawArea.right() - origin.x()) / scale;
    const double top = (origin.y() - drawArea.top()) / scale, bottom = (origin.y() - drawArea.bottom()) / scale;
    painter.setPen(QPen(QColor(222, 219, 210), 1));
    for (double x = std::ceil(left); x <= right; x += 1.0)
        painter.drawLine(at(x, top), at(x, bottom));
    for (double y = std::ceil(bottom); y <= top; y += 1.0)
        painter.drawLine(at(left, y), at(right, y));

    const Course &c = scene.course;
    for (const CourseObject &o : c.objects) {
        const QColor color = objectColor(o);
        QBrush brush(color);
        if (o.texture == SurfaceTexture::Plain)
            brush = QBrush(QColor(150, 150, 160), Qt::BDiagPattern);
        painter.setPen(QPen(color.darker(140), 1.5));
        painter.setBrush(brush);
        switch (o.type) {
        case CourseObject::Type::Wall:
            painter.setPen(QPen(o.texture == SurfaceTexture::Plain ? QColor(150, 150, 160) : color, std::max(3.0, 0.05 * scale),
                                Qt::SolidLine, Qt::FlatCap));
            painter.drawLine(at(o.x1, o.y1), at(o.x2, o.y2));
            break;
        case CourseObject::Type::Cylinder: {
            const double r = std::max(o.radius * scale, 2.0);
            painter.drawEllipse(at(o.x, o.y), r, r);
            break;
        }
        case CourseObject::Type::Box: {
            const double yaw = radians(o.yawDeg);
            const double cx = std::cos(yaw), sx = std::sin(yaw);
            QPolygonF box;
            for (const auto &[u, v] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}}) {
                const double lx = u * o.depth, ly = v * o.width;
                box << at(o.x + cx * lx - sx * ly, o.y + sx * lx + cx * ly);
            }
            painter.drawPolygon(box);
            break;
        }
        }
    }

    // Goal and start.
    painter.setPen(QPen(QColor(30, 150, 70), 2, Qt::DashLine));
    painter.setBrush(QColor(30, 150, 70, 40));
    painter.drawEllipse(at(c.goal.x, c.goal.y), c.goal.radiusM * scale, c.goal.radiusM * scale);
    painter.setPen(QPen(QColor(60, 60, 60), 1.5));
    painter.setBrush(Qt::NoBrush);
    painter.drawEllipse(at(c.start.x, c.start.y), c.robot.radiusM * scale, c.robot.radiusM * scale);

    // Tracks and their collisions.
    int legendRow = 0;
    for (const CourseTrack &t : scene.tracks) {
        QPolygonF line;
        for (const Pose2 &p : t.path)
            line << at(p.x, p.y);
        painter.setPen(QPen(t.color, 2.2));
        painter.setBrush(Qt::NoBrush);
        painter.drawPolyline(line);
        if (!t.path.empty() && !scene.robot) { // where the run ended
            painter.setBrush(t.color);
            painter.drawEllipse(line.back(), 4.0, 4.0);
            painter.setBrush(Qt::NoBrush);
        }
        painter.setPen(QPen(QColor(220, 40, 40), 2.5));
        for (const Pose2 &p : t.collisions) {
            const QPointF q = at(p.x, p.y);
            painter.drawLine(q + QPointF(-6, -6), q + QPointF(6, 6));
            painter.drawLine(q + QPointF(-6, 6), q + QPointF(6, -6));
        }
        if (!t.label.isEmpty()) {
            const QPointF legend(drawArea.left() + 8, drawArea.top() + 16 + 18 * legendRow++);
            painter.setPen(QPen(t.color, 4));
            painter.drawLine(legend, legend + QPointF(22, 0));
            painter.setPen(Qt::black);
            painter.drawText(legend + QPointF(28, 5), t.label);
        }
    }

    // The robot, its heading and what its camera sees.
    if (scene.robot) {
        const Pose2 &p = *scene.robot;
        const double halfFov = std::atan(0.5 * c.camera.width / c.camera.focalPx);
        const double h = radians(p.headingDeg);
        QPolygonF wedge;
        wedge << at(p.x, p.y);
        for (int i = 0; i <= 16; ++i) {
            const double a = h - halfFov + 2 * halfFov * i / 16.0;
            wedge << at(p.x + kFovRange * std::cos(a), p.y + kFovRange * std::sin(a));
        }
        painter.setPen(Qt::NoPen);
        painter.setBrush(QColor(40, 110, 220, 45));
        painter.drawPolygon(wedge);
        painter.setPen(QPen(QColor(30, 80, 190), 2));
        painter.setBrush(QColor(40, 110, 220, 120));
        painter.drawEllipse(at(p.x, p.y), c.robot.radiusM * scale, c.robot.radiusM * scale);
        painter.drawLine(at(p.x, p.y), at(p.x + c.robot.radiusM * std::cos(h), p.y + c.robot.radiusM * std::sin(h)));
    }

    if (!scene.caption.isEmpty()) {
        painter.setPen(Qt::black);
        painter.drawText(QRectF(area.left() + 6, area.top() + 2, area.width() - 12, captionSpace),
                         Qt::AlignLeft | Qt::AlignVCenter, scene.caption);
    }
    painter.restore();
}

QColor methodColor(DecisionMethod method)
{
    switch (method) {
    case DecisionMethod::Mean: return QColor(230, 159, 0);
    case DecisionMethod::Threshold: return QColor(0, 158, 115);
    case DecisionMethod::Multi: return QColor(0, 114, 178);
    }
    return Qt::black;
}

QImage renderCourseMap(const CourseScene &scene, QSize size)
{
    QImage image(size, QImage::Format_RGB32);
    QPainter painter(&image);
    paintCourse(painter, QRectF(QPointF(0, 0), QSizeF(size)), scene);
    return image;
}

CourseView::CourseView(QWidget *parent) : QWidget(parent)
{
    setMinimumSize(200, 160);
}

void CourseView::setScene(CourseScene scene)
{
    m_scene = std::move(scene);
    update();
}

void CourseView::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    paintCourse(painter, rect(), m_scene);
}

} // namespace stereoavoid
