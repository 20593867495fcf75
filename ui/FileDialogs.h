#pragma once

#include <QString>

class QWidget;

namespace stereoavoid {

// The file choosers the source panel uses, behind a seam so that tests never block on a modal
// dialog.
class FileDialogs
{
public:
    virtual ~FileDialogs() = default;
    virtual QString openFile(QWidget *parent, const QString &title, const QString &filter);
    virtual QString openFolder(QWidget *parent, const QString &title);
};

} // namespace stereoavoid
