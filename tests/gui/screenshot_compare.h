#pragma once
// Screenshot comparison shared by the GUI tests: a pixel is bad when a
// channel differs by more than 24, at most 1 % of the pixels may be bad, the
// render must not be uniform (a GL context without X renders flat grey), and
// the actual image is saved beside the test binary on failure.
// WILDOCC_UPDATE_REFERENCES=1 rewrites the references.
#include <QtTest/QtTest>
#include <QImage>

namespace wildocc::test {

inline constexpr int kTolerance = 24;
inline constexpr double kBadPixelBudget = 0.01;

inline bool is_uniform(const QImage& image) {
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3)
      if (image.pixel(x, y) != image.pixel(0, 0)) return false;
  return true;
}

inline double bad_pixel_fraction(const QImage& a, const QImage& b) {
  size_t bad = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      if (std::abs(qRed(p) - qRed(q)) > kTolerance || std::abs(qGreen(p) - qGreen(q)) > kTolerance ||
          std::abs(qBlue(p) - qBlue(q)) > kTolerance)
        ++bad;
    }
  return double(bad) / (double(a.width()) * a.height());
}


inline void compare_with_reference(const QImage& actual, const QString& name) {
    QVERIFY2(!is_uniform(actual), "the render is uniform: no working OpenGL context?");
    const QString reference = QStringLiteral(WILDOCC_REFERENCE_DIR "/") + name + ".png";
    if (qEnvironmentVariableIsSet("WILDOCC_UPDATE_REFERENCES")) {
      QVERIFY(actual.save(reference));
      QSKIP("reference rewritten");
    }
    const QImage expected = QImage(reference).convertToFormat(QImage::Format_RGB888);
    const QString saved = QCoreApplication::applicationDirPath() + "/" + name + "-actual.png";
    if (expected.isNull() || expected.size() != actual.size()) {
      actual.save(saved);
      QFAIL(qPrintable("missing or differently sized reference " + reference + "; actual saved to " + saved));
    }
    const double bad = bad_pixel_fraction(actual, expected);
    qInfo("%s: %.3f %% of pixels differ by more than %d", qPrintable(name), 100 * bad, kTolerance);
    if (bad > kBadPixelBudget) {
      actual.save(saved);
      QFAIL(qPrintable(QString("%1 %% bad pixels (budget %2 %%); actual saved to %3").arg(100 * bad).arg(100 * kBadPixelBudget).arg(saved)));
    }
  }


}  // namespace wildocc::test
