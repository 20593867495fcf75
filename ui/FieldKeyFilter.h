#pragma once

#include <QObject>

class QKeyEvent;

namespace stereoavoid {

// Decides, for the whole application, which widget a key belongs to before any shortcut sees it
// (through Qt's ShortcutOverride event):
// - Escape, with or without Shift, belongs to the operator's STOP wherever the focus is: no field,
//   popup or editor may keep it.
// - A plain key (no Ctrl, Alt or Meta; not a function key) belongs to the field that has the
//   focus: a slider, spin box, line edit, combo box, check box, radio button or list. So Space and
//   the arrow keys nudge a slider there instead of pausing or stepping the run, and 1/2/3 type
//   into a field instead of choosing a method.
// Everything else (Ctrl+S, Ctrl+T, Ctrl+R, F11, and plain keys while no field has the focus) goes
// to the shortcuts as usual. Install it once on the application; it removes itself when deleted.
class FieldKeyFilter : public QObject
{
    Q_OBJECT

public:
    explicit FieldKeyFilter(QObject *parent = nullptr);
    ~FieldKeyFilter() override;

    // A widget that takes plain keys for its own editing.
    static bool isEditingWidget(const QObject *object);
    // No Ctrl, Alt or Meta, and not a function key (F1..F35) or Escape.
    static bool isPlainKey(const QKeyEvent &event);
    static bool isStopKey(const QKeyEvent &event);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;
};

} // namespace stereoavoid
