#include "ui/FieldKeyFilter.h"

#include <QAbstractItemView>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QRadioButton>
#include <QTextEdit>

namespace stereoavoid {

FieldKeyFilter::FieldKeyFilter(QObject *parent) : QObject(parent)
{
    if (QCoreApplication *app = QCoreApplication::instance())
        app->installEventFilter(this);
}

FieldKeyFilter::~FieldKeyFilter()
{
    if (QCoreApplication *app = QCoreApplication::instance())
        app->removeEventFilter(this);
}

bool FieldKeyFilter::isEditingWidget(const QObject *object)
{
    return qobject_cast<const QAbstractSlider *>(object) || qobject_cast<const QAbstractSpinBox *>(object)
           || qobject_cast<const QLineEdit *>(object) || qobject_cast<const QComboBox *>(object)
           || qobject_cast<const QCheckBox *>(object) || qobject_cast<const QRadioButton *>(object)
           || qobject_cast<const QTextEdit *>(object) || qobject_cast<const QPlainTextEdit *>(object)
           || qobject_cast<const QAbstractItemView *>(object);
}

bool FieldKeyFilter::isStopKey(const QKeyEvent &event)
{
    return event.key() == Qt::Key_Escape && (event.modifiers() & ~(Qt::ShiftModifier | Qt::KeypadModifier)) == 0;
}

bool FieldKeyFilter::isPlainKey(const QKeyEvent &event)
{
    if (event.modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
        return false;
    const int key = event.key();
    return key != Qt::Key_Escape && !(key >= Qt::Key_F1 && key <= Qt::Key_F35);
}

bool FieldKeyFilter::eventFilter(QObject *watched, QEvent *event)
{
    if (event->type() != QEvent::ShortcutOverride)
        return false;
    const auto &key = static_cast<const QKeyEvent &>(*event);
    if (isStopKey(key)) {
        // Nobody overrides it: the STOP shortcut gets it, whatever has the focus. (Qt sends the
        // override to the focus widget, then to its parents; each is refused the same way.)
        event->ignore();
        return true;
    }
    if (isPlainKey(key) && isEditingWidget(watched)) {
        event->accept(); // the field gets the key as a key press; no shortcut fires
        return true;
    }
    return false;
}

} // namespace stereoavoid
