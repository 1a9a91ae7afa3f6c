// configure_opengl_surface keeps freed memory on the heap. Mesa's llvmpipe
// bins a frame into 64 kB blocks and frees them when the frame is drawn: for
// a scan's 68 k points ~10 MB a frame. With glibc's default policy the heap's
// top went back to the kernel after each frame and the next frame faulted it
// in again (bench_render: 2,630 page faults and 44-52 ms a frame apart in
// time, 15-17 ms kept). Which frames hit it depends on where the blocks land
// in the heap, so this test replays the pattern itself: blocks freed at the
// heap's top and asked for again. It counts page faults, not time.
#include <sys/resource.h>
#include <QtTest/QtTest>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "widgets/views/opengl_setup.h"

using namespace wildocc;

namespace {
long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Page faults of writing `blocks` freshly allocated blocks of `size` bytes.
long faults_of_a_frame(size_t blocks, size_t size) {
  std::vector<void*> held(blocks);
  const long before = minor_faults();
  for (void*& block : held) {
    block = std::malloc(size);
    std::memset(block, 1, size);
  }
  const long faults = minor_faults() - before;
  for (auto it = held.rbegin(); it != held.rend(); ++it) std::free(*it);
  return faults;
}
}  // namespace

class TestRenderHeap : public QObject {
  Q_OBJECT
 private slots:
  void a_frames_freed_blocks_are_reused_without_page_faults() {
    const size_t blocks = 160, size = 64 << 10;  // 10 MB, as a frame of 68 k points
    faults_of_a_frame(blocks, size);             // the first frame grows the heap
    long faults = 0;
    for (int frame = 0; frame < 5; ++frame) faults += faults_of_a_frame(blocks, size);
    qInfo("page faults a frame: %ld (10 MB is %zu pages)", faults / 5, blocks * size / 4096);
    QVERIFY2(faults / 5 < 100, qPrintable(QString("%1 page faults a frame").arg(faults / 5)));
  }
};

int main(int argc, char** argv) {
  configure_opengl_surface();
  QCoreApplication app(argc, argv);
  TestRenderHeap test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_render_heap.moc"
