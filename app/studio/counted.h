#pragma once
// "1 scan", "3 scans": counts in the studio's messages. (tr()'s %n needs a
// translation file to choose the plural; the studio ships none.)
#include <QString>
#include <cstddef>

namespace wildocc {

inline QString counted(size_t n, const QString& one, const QString& many) {
  return QString::number(n) + ' ' + (n == 1 ? one : many);
}

}  // namespace wildocc
