// Long work off the GUI thread: `work` runs on Qt's thread pool; `done`
// gets its result, or `failed` the one-line message of what it threw, on
// the GUI thread, unless `context` is gone by then.
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QtConcurrent/QtConcurrent>
#include <exception>
#include <functional>
#include <memory>
#include <optional>

namespace mesoscan::gui {

// (Shared: QFuture copies its results, and planes do not copy.)
template <typename T>
struct Outcome {
  std::shared_ptr<T> value;
  QString error;
};

template <typename T>
QFuture<Outcome<T>> RunInBackground(QObject* context, std::function<T()> work,
                                    std::function<void(T)> done,
                                    std::function<void(QString)> failed) {
  auto* watcher = new QFutureWatcher<Outcome<T>>(context);
  QObject::connect(watcher, &QFutureWatcher<Outcome<T>>::finished, context,
                   [watcher, done, failed] {
                     Outcome<T> o = watcher->result();
                     watcher->deleteLater();
                     if (o.value)
                       done(std::move(*o.value));
                     else
                       failed(o.error);
                   });
  QFuture<Outcome<T>> future = QtConcurrent::run([work] {
    Outcome<T> o;
    try {
      o.value = std::make_shared<T>(work());
    } catch (const std::exception& e) {
      o.error = QString::fromStdString(e.what());
    }
    return o;
  });
  watcher->setFuture(future);
  return future;
}

}  // namespace mesoscan::gui
