#pragma once

#include <QKeySequence>
#include <QList>

namespace stereoavoid::OperatorKeys {

// The operator's keys that are named in more than one place (menus, buttons, tooltips, README).

// Latches the operator's STOP wherever the focus is. Shift+Escape too: a Shift held by chance
// never keeps the STOP from latching. Nothing that Escape does releases it.
inline QList<QKeySequence> stop() { return {QKeySequence(Qt::Key_Escape), QKeySequence(Qt::SHIFT | Qt::Key_Escape)}; }
// Releases it: a key of its own, far from Escape, so that a release is always meant.
inline QKeySequence release() { return QKeySequence(Qt::CTRL | Qt::Key_R); }
// Opens the teleoperation view from the window, and leaves it from the view.
inline QKeySequence teleopView() { return QKeySequence(Qt::CTRL | Qt::Key_T); }

inline QString text(const QKeySequence &keys) { return keys.toString(QKeySequence::NativeText); }

} // namespace stereoavoid::OperatorKeys
