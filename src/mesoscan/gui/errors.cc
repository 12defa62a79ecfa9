#include "mesoscan/gui/errors.h"

#include <QMessageBox>

namespace mesoscan::gui {

void ShowError(QWidget* parent, const QString& message) {
  auto* box =
      new QMessageBox(QMessageBox::Warning, "mesoscan", message,
                      QMessageBox::Ok, parent ? parent->window() : nullptr);
  box->setObjectName("error");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setWindowModality(Qt::WindowModal);
  box->open();
}

}  // namespace mesoscan::gui
