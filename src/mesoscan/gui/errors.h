// Errors as dialogs: the same one-line message the CLI prints, in a
// window-modal box that does not block the event loop.
#pragma once

#include <QString>
#include <QWidget>

namespace mesoscan::gui {

// Shows `message` over `parent`'s window (objectName "error").
void ShowError(QWidget* parent, const QString& message);

}  // namespace mesoscan::gui
