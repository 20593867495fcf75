#pragma once

#include <QByteArray>
#include <QStringList>

// The stereo-avoid program run as a user runs it, for the tests of its command line.
struct Run {
    int exitCode = -1; // -1: it did not end within 30 s; -2: it crashed
    QByteArray out;
    QByteArray err;
};

Run run(const QStringList &arguments);
