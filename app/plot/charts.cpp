#include "app/plot/charts.h"

#include <QPainter>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/ontology/ontology.h"

namespace wildocc {

namespace {
constexpr int kMargin = 24, kRow = 30, kBarWidth = 420, kNameWidth = 110;
const QColor kInk(30, 30, 30), kGrid(200, 200, 200), kMatrixFull(31, 78, 121);

QColor class_color(const Ontology& ontology, uint8_t id) {
  const OccupancyClass* c = ontology.find_occupancy(id);
  return c ? QColor(c->color[0], c->color[1], c->color[2]) : QColor(128, 128, 128);
}

QString class_name(const Ontology& ontology, uint8_t id) {
  const OccupancyClass* c = ontology.find_occupancy(id);
  return c ? QString::fromStdString(c->name) : QString::number(id);
}

// A white canvas with the title line on top.
QImage canvas(int width, int height, const QString& title, QPainter& p) {
  QImage image(width, height, QImage::Format_RGB32);
  image.fill(Qt::white);
  p.begin(&image);
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::TextAntialiasing);
  QFont bold = p.font();
  bold.setPixelSize(18);
  bold.setBold(true);
  p.setFont(bold);
  p.setPen(kInk);
  p.drawText(QRect(kMargin, 8, width - 2 * kMargin, 30), Qt::AlignLeft | Qt::AlignVCenter, title);
  QFont plain = p.font();
  plain.setPixelSize(13);
  plain.setBold(false);
  p.setFont(plain);
  return image;
}

// One horizontal bar: its name on the left, the bar in `color` scaled to `fraction` of kBarWidth, the value after it.
void bar(QPainter& p, int x, int y, const QString& name, double fraction, const QColor& color, const QString& value) {
  p.setPen(kInk);
  p.drawText(QRect(x, y, kNameWidth - 8, kRow - 6), Qt::AlignRight | Qt::AlignVCenter, name);
  const int length = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * kBarWidth));
  p.setPen(QPen(kGrid, 1));
  p.drawRect(x + kNameWidth, y, kBarWidth, kRow - 6);
  p.fillRect(x + kNameWidth, y, length, kRow - 6, color);
  p.setPen(QPen(color.darker(160), 1));
  p.drawRect(x + kNameWidth, y, length, kRow - 6);
  p.setPen(kInk);
  p.drawText(QRect(x + kNameWidth + length + 6, y, 200, kRow - 6), Qt::AlignLeft | Qt::AlignVCenter, value);
}

// The matrix normalised by its rows (the truth), each cell shaded by its share, shares of 0.5 % or more written.
void confusion(QPainter& p, int x, int y, int cell, const std::vector<uint8_t>& ids,
               const std::vector<std::vector<double>>& m, const Ontology& ontology) {
  const int n = static_cast<int>(ids.size());
  p.setPen(kInk);
  p.drawText(QRect(x, y - 60, n * cell + kNameWidth, 20), Qt::AlignHCenter, QObject::tr("prediction →"));
  for (int c = 0; c < n; ++c) {  // column names, turned
    p.save();
    p.translate(x + kNameWidth + c * cell + cell / 2 + 4, y - 6);
    p.rotate(-45);
    p.drawText(0, 0, class_name(ontology, ids[static_cast<size_t>(c)]));
    p.restore();
  }
  for (int r = 0; r < n; ++r) {
    double total = 0;
    for (double v : m[static_cast<size_t>(r)]) total += v;
    const int top = y + r * cell;
    p.fillRect(x + kNameWidth - 16, top + cell / 2 - 5, 10, 10, class_color(ontology, ids[static_cast<size_t>(r)]));
    p.setPen(kInk);
    p.drawText(QRect(x, top, kNameWidth - 20, cell), Qt::AlignRight | Qt::AlignVCenter, class_name(ontology, ids[static_cast<size_t>(r)]));
    for (int c = 0; c < n; ++c) {
      const double share = total > 0 ? m[static_cast<size_t>(r)][static_cast<size_t>(c)] / total : 0;
      const QColor shade(255 - static_cast<int>(share * (255 - kMatrixFull.red())), 255 - static_cast<int>(share * (255 - kMatrixFull.green())),
                         255 - static_cast<int>(share * (255 - kMatrixFull.blue())));
      const QRect rect(x + kNameWidth + c * cell, top, cell, cell);
      p.fillRect(rect, shade);
      p.setPen(QPen(kGrid, 1));
      p.drawRect(rect);
      if (share >= 0.005) {
        p.setPen(share > 0.5 ? Qt::white : kInk);
        p.drawText(rect, Qt::AlignCenter, QString::number(100 * share, 'f', share >= 0.1 ? 0 : 1));
      }
    }
  }
  p.setPen(kInk);
  p.save();
  p.translate(x + 10, y + n * cell / 2 + 20);
  p.rotate(-90);
  p.drawText(0, 0, QObject::tr("truth (rows sum to 100 %)"));
  p.restore();
}
}  // namespace

QImage eval_chart(const nlohmann::json& in, const Ontology& ontology, const QString& title) {
  const nlohmann::json& e = in.contains("overall") ? in.at("overall") : in;
  const std::vector<uint8_t> ids = e.at("confusion_ids").get<std::vector<uint8_t>>();
  const auto m = e.at("confusion").get<std::vector<std::vector<double>>>();
  std::vector<uint8_t> classes;  // the bars: every class but empty
  for (uint8_t id : ids)
    if (id != 0) classes.push_back(id);
  const int cell = 44, n = static_cast<int>(ids.size());
  const int width = kMargin * 3 + kNameWidth + kBarWidth + 150 + kNameWidth + n * cell + 40;  // room for the last turned name
  const int height = std::max(110 + static_cast<int>(classes.size()) * kRow + 70, 140 + n * cell + kMargin);
  QPainter p;
  const QString heading = QObject::tr("%1  ·  geometry IoU %2  ·  mIoU %3  ·  %4 scans")
                              .arg(title)
                              .arg(100 * e.value("geometry_iou", 0.0), 0, 'f', 1)
                              .arg(100 * e.value("miou", 0.0), 0, 'f', 1)
                              .arg(e.value("scans", 0));
  QImage image = canvas(width, height, heading, p);
  p.drawText(QRect(kMargin, 50, kNameWidth + kBarWidth, 20), Qt::AlignLeft, QObject::tr("IoU per class, %"));
  int y = 80;
  for (uint8_t id : classes) {
    const OccupancyClass* c = ontology.find_occupancy(id);
    const std::string name = c ? c->name : std::to_string(id);
    const nlohmann::json& ious = e.at("class_iou");
    const bool scored = ious.contains(name) && ious.at(name).is_number();
    const double iou = scored ? ious.at(name).get<double>() : 0;
    QString value = scored ? QString::number(100 * iou, 'f', 1) : QObject::tr("no voxels");
    if (c && !c->evaluated) value += QObject::tr("  (not in mIoU)");
    bar(p, kMargin, y, class_name(ontology, id), iou, class_color(ontology, id), value);
    y += kRow;
  }
  confusion(p, kMargin * 2 + kNameWidth + kBarWidth + 150, 130, cell, ids, m, ontology);
  p.end();
  return image;
}

QImage stages_chart(const nlohmann::json& in) {
  std::vector<std::pair<std::string, double>> stages;
  for (const auto& [name, seconds] : in.at("stages").items()) stages.emplace_back(name, seconds.get<double>());
  std::sort(stages.begin(), stages.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  double longest = 0, total = 0;
  for (const auto& [name, seconds] : stages) longest = std::max(longest, seconds), total += seconds;
  const int name_width = 180;
  const int width = kMargin * 2 + name_width + kBarWidth + 110;
  const int height = 90 + static_cast<int>(stages.size()) * kRow + kMargin;
  QPainter p;
  QImage image = canvas(width, height, QString::fromStdString(in.value("title", std::string("stage times"))), p);
  p.drawText(QRect(kMargin, 50, width, 20), Qt::AlignLeft, QObject::tr("seconds per stage, %1 s in all").arg(total, 0, 'f', 1));
  int y = 80;
  const QColor color(70, 130, 180);
  for (const auto& [name, seconds] : stages) {
    p.setPen(kInk);
    p.drawText(QRect(kMargin, y, name_width - 8, kRow - 6), Qt::AlignRight | Qt::AlignVCenter, QString::fromStdString(name));
    const int length = longest > 0 ? static_cast<int>(std::lround(seconds / longest * kBarWidth)) : 0;
    p.fillRect(kMargin + name_width, y, length, kRow - 6, color);
    p.drawText(QRect(kMargin + name_width + length + 6, y, 100, kRow - 6), Qt::AlignLeft | Qt::AlignVCenter,
               QString::number(seconds, 'f', 2) + " s");
    y += kRow;
  }
  p.end();
  return image;
}

}  // namespace wildocc
