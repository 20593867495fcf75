#pragma once

#include "core/sim/Course.h"

// Course objects for the simulator's tests, in one line each.
namespace stereoavoid::test {

inline CourseObject box(double x, double y, double depth, double width, double height, double yaw,
                        SurfaceTexture texture = SurfaceTexture::Noise)
{
    CourseObject o;
    o.type = CourseObject::Type::Box;
    o.x = x;
    o.y = y;
    o.depth = depth;
    o.width = width;
    o.height = height;
    o.yawDeg = yaw;
    o.texture = texture;
    return o;
}

inline CourseObject cylinder(double x, double y, double radius, double height = 1.0,
                             SurfaceTexture texture = SurfaceTexture::Noise)
{
    CourseObject o;
    o.type = CourseObject::Type::Cylinder;
    o.x = x;
    o.y = y;
    o.radius = radius;
    o.height = height;
    o.texture = texture;
    return o;
}

inline CourseObject wall(double x1, double y1, double x2, double y2, double height = 1.0,
                         SurfaceTexture texture = SurfaceTexture::Noise)
{
    CourseObject o;
    o.type = CourseObject::Type::Wall;
    o.x1 = x1;
    o.y1 = y1;
    o.x2 = x2;
    o.y2 = y2;
    o.height = height;
    o.texture = texture;
    return o;
}

} // namespace stereoavoid::test
