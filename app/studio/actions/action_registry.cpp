#include "app/studio/actions/action_registry.h"

#include <QAction>
#include <QActionGroup>
#include <QIcon>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QWidget>
#include <stdexcept>

namespace wildocc {

ActionRegistry::ActionRegistry(QWidget& owner, std::function<void(const QString&, const QString&)> report)
    : QObject(&owner), owner_(owner), report_(std::move(report)) {}

QAction* ActionRegistry::add(ActionSpec spec, std::function<void(bool)> slot) {
  auto* action = new QAction(&owner_);
  const QString id = spec.id;
  connect(action, &QAction::triggered, this, [this, id, slot = std::move(slot)](bool checked) {
    try {
      slot(checked);
    } catch (const std::exception& e) {
      report_(id, QString::fromStdString(e.what()));
    } catch (...) {
      report_(id, tr("unknown error"));
    }
  });
  return install(std::move(spec), action);
}

QAction* ActionRegistry::add(ActionSpec spec, std::function<void()> slot) {
  return add(std::move(spec), [slot = std::move(slot)](bool) { slot(); });
}

QAction* ActionRegistry::adopt(ActionSpec spec, QAction* action) {
  return install(std::move(spec), action);
}

void ActionRegistry::separator(const QString& menu) {
  entries_.push_back({ActionSpec{{}, menu}, nullptr, true});
}

QAction* ActionRegistry::install(ActionSpec spec, QAction* action) {
  if (find(spec.id)) throw std::logic_error("action declared twice: " + spec.id.toStdString());
  action->setObjectName(spec.id);
  action->setText(spec.text);
  action->setShortcuts(spec.shortcuts);
  if (!spec.tooltip.isEmpty()) action->setToolTip(spec.tooltip);
  if (!spec.icon.isEmpty()) action->setIcon(QIcon::fromTheme(spec.icon));
  if (spec.checkable) action->setCheckable(true);
  if (!spec.group.isEmpty()) {
    QActionGroup*& group = groups_[spec.group];
    if (!group) group = new QActionGroup(this);
    group->addAction(action);
  }
  owner_.addAction(action);  // shortcuts work wherever the focus is in the window
  entries_.push_back({std::move(spec), action, false});
  apply_override(entries_.back());
  return action;
}

// A user's own keys for an action replace the declared ones.
void ActionRegistry::apply_override(Entry& entry) {
  const QString key = "shortcuts/" + entry.spec.id;
  QSettings settings;
  if (!settings.contains(key)) return;
  entry.action->setShortcuts(QKeySequence::listFromString(settings.value(key).toString()));
}

QAction* ActionRegistry::find(const QString& id) const {
  for (const Entry& e : entries_)
    if (!e.is_separator && e.spec.id == id) return e.action;
  return nullptr;
}

std::vector<QString> ActionRegistry::ids() const {
  std::vector<QString> out;
  for (const Entry& e : entries_)
    if (!e.is_separator) out.push_back(e.spec.id);
  return out;
}

const ActionSpec& ActionRegistry::spec(const QString& id) const {
  for (const Entry& e : entries_)
    if (!e.is_separator && e.spec.id == id) return e.spec;
  throw std::out_of_range("no action " + id.toStdString());
}

QMenu* ActionRegistry::menu_at(QMenuBar& bar, const QString& path) {
  if (auto it = menus_.find(path); it != menus_.end()) return it->second;
  const int slash = path.lastIndexOf('/');
  QMenu* menu = slash < 0 ? bar.addMenu(path) : menu_at(bar, path.left(slash))->addMenu(path.mid(slash + 1));
  menus_[path] = menu;
  return menu;
}

QMenu* ActionRegistry::menu(const QString& path) const {
  const auto it = menus_.find(path);
  return it == menus_.end() ? nullptr : it->second;
}

void ActionRegistry::build_menus(QMenuBar& bar) {
  for (Entry& e : entries_) {
    if (e.spec.menu.isEmpty()) continue;  // a shortcut without a menu entry
    QMenu* menu = menu_at(bar, e.spec.menu);
    if (e.is_separator)
      menu->addSeparator();
    else
      menu->addAction(e.action);
  }
  update_enabled();
}

void ActionRegistry::update_enabled() {
  for (Entry& e : entries_)
    if (!e.is_separator && e.spec.enabled_when) e.action->setEnabled(e.spec.enabled_when());
}

QString ActionRegistry::shortcut_table() const {
  QString text = "<table>";
  for (const Entry& e : entries_) {
    if (e.is_separator) continue;
    QStringList keys;
    for (const QKeySequence& k : e.action->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    QString where = e.spec.menu;
    text += QString("<tr><td>%1</td><td>&nbsp;%2&nbsp;</td><td><b>%3</b></td></tr>")
                .arg(where.remove('&').replace('/', " › "), e.action->text().remove('&').toHtmlEscaped(),
                     keys.join(", ").toHtmlEscaped());
  }
  return text + "</table>";
}

}  // namespace wildocc
