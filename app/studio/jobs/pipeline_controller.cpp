#include "app/studio/jobs/pipeline_controller.h"

#include <QSettings>
#include <memory>

#include "app/studio/session/studio_session.h"
#include "core/common/progress.h"
#include "core/pipeline/generate.h"
#include "widgets/jobs/background_job.h"

namespace wildocc {
namespace fs = std::filesystem;

PipelineController::PipelineController(StudioSession& session, BackgroundJob& job, QObject* parent)
    : QObject(parent), session_(session), job_(job) {}

bool PipelineController::start(const QString& out, QString* why) {
  if (!session_.has_scan() || job_.running()) {
    *why = job_.running() ? tr("a job is running") : tr("open a sequence first");
    return false;
  }
  const QString folder = out.isEmpty() ? session_.cache_folder() : out;
  GtConfig config;
  const QString config_file = QSettings().value("pipeline/config").toString();
  try {
    if (!config_file.isEmpty()) config = GtConfig::from_yaml_file(config_file.toStdString());
  } catch (const std::exception& e) {
    *why = QString::fromStdString(e.what());
    return false;
  }
  config.grid = session_.grid_spec();
  config.save_intermediate = true;  // the window layers come from these
  const fs::path root = session_.seq().root();
  const auto scan = static_cast<size_t>(session_.current_scan());
  // The job opens its own Sequence: the window may open another meanwhile.
  job_.start(tr("Generating ground truth"),
             [root, scan, config, target = folder.toStdString()](Progress& progress) {
               const Sequence seq = Sequence::open(root);
               generate_ground_truth(seq, target, config, progress, scan);
             });
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(
      &job_, &BackgroundJob::finished, this,
      [this, folder, connection](bool ok, bool cancelled, const QString& error) {
        disconnect(*connection);
        if (ok)
          emit generated(folder);
        else
          emit failed(cancelled ? tr("generation cancelled; finished scans are kept and reused") : error,
                      cancelled);
      });
  return true;
}

}  // namespace wildocc
