// The studio on a dataset root: the sequence chooser, and labels folders of a
// whole dataset (OUT/<seq>/ of `wildocc generate ROOT --out OUT`).
#include <QComboBox>
#include <QLabel>
#include <QMessageBox>
#include <QToolBar>

#include "app/studio/main_window.h"
#include "core/rellis/dataset.h"

namespace wildocc {
namespace fs = std::filesystem;

void MainWindow::build_dataset_bar() {
  dataset_bar_ = addToolBar(tr("Dataset"));
  dataset_bar_->setObjectName("dataset");
  dataset_bar_->addWidget(new QLabel(tr(" Sequence: "), dataset_bar_));
  sequence_chooser_ = new QComboBox(dataset_bar_);
  sequence_chooser_->setObjectName("sequence_chooser");
  sequence_chooser_->setToolTip(tr("The sequences of the dataset root (or of its split)"));
  dataset_bar_->addWidget(sequence_chooser_);
  connect(sequence_chooser_, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    try {
      switch_sequence(index, true);
    } catch (const std::exception& e) {
      QMessageBox::critical(this, tr("Cannot open sequence"), QString::fromStdString(e.what()));
    }
  });
  dataset_bar_->hide();
}

std::optional<QString> MainWindow::open_sequence(const QString& folder, bool interactive, const QString& sequence_name) {
  const std::string text = folder.toStdString();
  if (is_sequence_folder(text)) {
    dataset_.reset();
    dataset_labels_.reset();
    dataset_bar_->hide();
    return open_single_sequence(folder, interactive);
  }
  try {
    dataset_ = std::make_unique<DatasetSelection>(select_dataset(text, open_options_));
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (interactive) QMessageBox::critical(this, tr("Cannot open sequence"), message);
    return message;
  }
  dataset_labels_.reset();
  sequence_chooser_->clear();
  int chosen = 0;
  for (size_t i = 0; i < dataset_->sequences.size(); ++i) {
    const auto& s = dataset_->sequences[i];
    const QString name = QString::fromStdString(s.name);
    sequence_chooser_->addItem(s.frames ? tr("%1 (%2 scans of the split)").arg(name).arg(s.frames->size()) : name);
    if (name == sequence_name) chosen = static_cast<int>(i);
  }
  if (!sequence_name.isEmpty() && sequence_chooser_->itemText(chosen).section(' ', 0, 0) != sequence_name)
    return tr("%1: no sequence %2 in the dataset").arg(folder, sequence_name);
  dataset_bar_->show();
  return switch_sequence(chosen, interactive);
}

QStringList MainWindow::dataset_sequences() const {
  QStringList names;
  if (dataset_)
    for (const auto& s : dataset_->sequences) names << QString::fromStdString(s.name);
  return names;
}

std::optional<QString> MainWindow::switch_sequence(int index, bool interactive) {
  if (!dataset_ || index < 0 || index >= static_cast<int>(dataset_->sequences.size()))
    return tr("no sequence %1 in the dataset").arg(index);
  const auto& s = dataset_->sequences[static_cast<size_t>(index)];
  const auto labels = dataset_labels_;
  if (auto error = open_single_sequence(QString::fromStdString(s.folder.string()), interactive)) return error;
  sequence_chooser_->setCurrentIndex(index);
  // The first scan of the split, when the dataset was opened with one.
  if (s.frames && !s.frames->empty())
    if (auto first = sequence_->index_of_frame(*s.frames->begin())) show_scan(static_cast<int>(*first));
  if (labels) {
    dataset_labels_ = labels;
    if (fs::is_directory(*labels / s.name)) return open_labels_folder(QString::fromStdString((*labels / s.name).string()), interactive);
    return tr("%1: no labels for sequence %2").arg(QString::fromStdString(labels->string()), QString::fromStdString(s.name));
  }
  return std::nullopt;
}

std::optional<QString> MainWindow::open_labels(const QString& folder, bool interactive) {
  const fs::path dir = folder.toStdString();
  // A dataset's labels: one folder per sequence, the open one's shown.
  if (dataset_ && sequence_ && !fs::exists(dir / "grid.yaml") && fs::is_directory(dir / sequence_->name())) {
    dataset_labels_ = dir;
    return open_labels_folder(QString::fromStdString((dir / sequence_->name()).string()), interactive);
  }
  dataset_labels_.reset();
  return open_labels_folder(folder, interactive);
}

}  // namespace wildocc
