#pragma once
// Batch screenshots of the studio window (no interaction).
#include <QString>

namespace wildocc {
class MainWindow;
// Shows the window, renders it and saves it. Fails (with a message on
// stderr) when the render is uniform: offscreen GL without X fails silently
// with a flat grey image (MEASURED.md).
bool write_screenshot(MainWindow& window, const QString& file);
}  // namespace wildocc
