#pragma once

#include <QByteArray>
#include <QList>
#include <QPair>
#include <QStringList>

// The stereo-avoid program run as a user runs it, for the tests of its command line.
struct Run {
    int exitCode = -1; // -1: it did not end within 30 s; -2: it crashed
    QByteArray out;
    QByteArray err;
};

// `environment`: variables set for this run only, over the test's own environment.
Run run(const QStringList &arguments, const QList<QPair<QString, QString>> &environment = {});
