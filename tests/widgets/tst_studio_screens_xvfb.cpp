// The studio's main screens under a real X server (Xvfb, GL on llvmpipe): each
// screen is raised with --show-dock, written with --screenshot, and checked to
// be drawn (many colours, not a blank or uniform window) and to fit a 1280x800
// screen. That raising works is checked widget by widget in tst_studio_show_dock.
#include <QImage>
#include <QProcess>
#include <QSet>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

namespace {

int distinct_colours(const QImage& image) {
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2) colours.insert(image.pixel(x, y));
  return static_cast<int>(colours.size());
}

}  // namespace

class TstStudioScreensXvfb : public QObject {
  Q_OBJECT
 private slots:
  void everyMainScreenIsDrawn() {
    if (QStandardPaths::findExecutable(QStringLiteral("xvfb-run")).isEmpty())
      QSKIP("xvfb-run is not installed");
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QStringList screens{QString(), QStringLiteral("3D hands"), QStringLiteral("Episodes"),
                              QStringLiteral("Review"), QStringLiteral("Mapping")};
    for (const QString& dock : screens) {
      const QString file =
          dir.filePath((dock.isEmpty() ? QStringLiteral("default") : dock) + ".png");
      QStringList args{QStringLiteral("-a"),
                       QStringLiteral("-s"),
                       QStringLiteral("-screen 0 1280x800x24"),
                       QStringLiteral(SEEDUMI_STUDIO),
                       QStringLiteral("--rig"),
                       QStringLiteral("sim"),
                       QStringLiteral("--data"),
                       dir.filePath(QStringLiteral("data")),
                       QStringLiteral("--screenshot"),
                       file,
                       QStringLiteral("--quit-after"),
                       QStringLiteral("5")};
      if (!dock.isEmpty()) args << QStringLiteral("--show-dock") << dock;
      QProcess studio;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      env.remove(QStringLiteral("QT_QPA_PLATFORM"));  // the real xcb platform, with GL
      env.insert(QStringLiteral("XDG_CONFIG_HOME"), dir.filePath(QStringLiteral("config")));
      studio.setProcessEnvironment(env);
      studio.start(QStringLiteral("xvfb-run"), args);
      QVERIFY(studio.waitForStarted());
      QVERIFY(studio.waitForFinished(180000));
      const QString log =
          QString::fromUtf8(studio.readAllStandardOutput() + studio.readAllStandardError());
      QVERIFY2(studio.exitStatus() == QProcess::NormalExit && studio.exitCode() == 0,
               qPrintable(log));
      const QImage image(file);
      QVERIFY2(!image.isNull(), qPrintable(file + "\n" + log));
      QVERIFY2(image.width() <= 1280 && image.height() <= 800,
               qPrintable(QStringLiteral("%1 is %2x%3, larger than the screen")
                              .arg(file)
                              .arg(image.width())
                              .arg(image.height())));
      QVERIFY2(distinct_colours(image) >= 64, qPrintable(file + " looks blank"));
    }
  }
};

QTEST_MAIN(TstStudioScreensXvfb)
#include "tst_studio_screens_xvfb.moc"
