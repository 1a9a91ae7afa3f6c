#pragma once
// Every action of the studio, declared once: id, text, shortcuts, icon, menu,
// tooltip and when it is enabled. Menus, the window's shortcuts, Help ›
// Shortcuts (F1) and the user's shortcut overrides (QSettings
// "shortcuts/<id>", e.g. "Ctrl+K; K") are all generated from it — the
// KActionCollection idea. A triggered action's slot never lets an exception
// out: it goes to the error handler (status bar or dialog), the studio stays up.
#include <QKeySequence>
#include <QList>
#include <QObject>
#include <QString>
#include <functional>
#include <map>
#include <vector>

class QAction;
class QActionGroup;
class QMenu;
class QMenuBar;
class QWidget;

namespace wildocc {

struct ActionSpec {
  QString id;    // stable: "file.open", "edit.tool.paint" (the override key)
  QString menu;  // "&File" or a submenu path "&Edit/&Tools"
  QString text;  // with its & mnemonic
  QList<QKeySequence> shortcuts;
  QString tooltip;
  QString icon;  // a freedesktop theme name ("document-open"), may be empty
  bool checkable = false;
  QString group;                       // exclusive group of checkable actions, may be empty
  std::function<bool()> enabled_when;  // empty: always enabled
};

class ActionRegistry : public QObject {
  Q_OBJECT
 public:
  // `owner`: the window the shortcuts work in; `report`: where a failing slot's error goes.
  ActionRegistry(QWidget& owner, std::function<void(const QString& action, const QString& error)> report);

  // Declares an action and what it does (`checked` is the new state of a checkable one).
  QAction* add(ActionSpec spec, std::function<void(bool checked)> slot);
  QAction* add(ActionSpec spec, std::function<void()> slot);
  // Takes over an action made elsewhere (QUndoStack's undo/redo, the edit tools).
  QAction* adopt(ActionSpec spec, QAction* action);
  void separator(const QString& menu);

  QAction* find(const QString& id) const;
  std::vector<QString> ids() const;
  const ActionSpec& spec(const QString& id) const;

  // The menu bar from the declarations, in declaration order, with the user's
  // shortcut overrides applied. Call once, after every action is declared.
  void build_menus(QMenuBar& bar);
  QMenu* menu(const QString& path) const;
  // Re-evaluates every enabled_when.
  void update_enabled();
  // Help › Shortcuts: every action, its menu and its shortcuts (HTML table).
  QString shortcut_table() const;

 private:
  struct Entry {
    ActionSpec spec;
    QAction* action = nullptr;
    bool is_separator = false;
  };
  QAction* install(ActionSpec spec, QAction* action);
  QMenu* menu_at(QMenuBar& bar, const QString& path);
  void apply_override(Entry& entry);

  QWidget& owner_;
  std::function<void(const QString&, const QString&)> report_;
  std::vector<Entry> entries_;
  std::map<QString, QActionGroup*> groups_;
  std::map<QString, QMenu*> menus_;
};

}  // namespace wildocc
