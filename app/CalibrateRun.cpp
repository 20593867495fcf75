#include "app/CalibrateRun.h"

#include "app/ExitCode.h"
#include "core/base/FileWrite.h"
#include "core/calibration/CalibrationWriter.h"
#include "core/io/CalibrationFolder.h"

#include <QDir>
#include <QRegularExpression>

#include <cmath>

namespace stereoavoid {

namespace {

QString rows(const auto &matrix)
{
    QStringList values;
    for (int r = 0; r < int(matrix.rows()); ++r)
        for (int c = 0; c < int(matrix.cols()); ++c)
            values << QString::number(matrix(r, c), 'g', 17);
    return values.join(QStringLiteral(", "));
}

// A ROS camera_info YAML for one camera of the rectified pair.
QByteArray rosCameraInfo(const QString &name, ImageSize size, const Eigen::Matrix3d &K, const Eigen::VectorXd &D,
                         const Eigen::Matrix3d &R, const Eigen::Matrix<double, 3, 4> &P)
{
    QStringList d;
    for (int i = 0; i < int(D.size()); ++i)
        d << QString::number(D(i), 'g', 17);
    while (d.size() < 5)
        d << QStringLiteral("0");
    QString text;
    QTextStream s(&text);
    s << "image_width: " << size.width << "\nimage_height: " << size.height << "\ncamera_name: " << name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << rows(K) << "]\n"
      << "distortion_model: " << (d.size() > 5 ? "rational_polynomial" : "plumb_bob") << "\n"
      << "distortion_coefficients:\n  rows: 1\n  cols: " << d.size() << "\n  data: [" << d.join(QStringLiteral(", ")) << "]\n"
      << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [" << rows(R) << "]\n"
      << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << rows(P) << "]\n";
    s.flush();
    return text.toUtf8();
}

} // namespace

int runCalibration(const CalibrateOptions &options, QTextStream &out, QTextStream &err)
{
    const auto fail = [&err](int code, const QString &message) {
        err << "stereo-avoid: " << message << Qt::endl;
        return code;
    };
    const QRegularExpression boardPattern(QStringLiteral("^(\\d+)x(\\d+)$"));
    const auto match = boardPattern.match(options.board);
    if (!match.hasMatch() || match.captured(1).toInt() < 2 || match.captured(2).toInt() < 2)
        return fail(ExitBadUsage, QStringLiteral("--board: '%1' is not COLSxROWS of inner corners, as in 9x6").arg(options.board));
    if (!(options.square > 0.0) || options.square > 10.0)
        return fail(ExitBadUsage, QStringLiteral("--square: the side of a square in metres, from 0 to 10 (0.025 for 25 mm)"));
    if (options.output.isEmpty())
        return fail(ExitBadUsage, QStringLiteral("--calibrate needs --output FILE for the calibration"));

    ChessboardSpec board;
    board.innerCorners = cv::Size(match.captured(1).toInt(), match.captured(2).toInt());
    board.squareMetres = options.square;
    auto outcome = calibrateFolder(options.folder.toStdString(), board);
    if (!outcome)
        return fail(ExitBadInput, QString::fromStdString(outcome.error()));

    out << "pairs used: " << outcome->usedPairs << " of " << outcome->pairs.size() << '\n';
    for (const PairOutcome &p : outcome->pairs) {
        if (p.used)
            out << QStringLiteral("  %1: used, RMS left %2 px, right %3 px%4\n")
                       .arg(QString::fromStdString(p.name))
                       .arg(p.rmsLeft, 0, 'f', 3)
                       .arg(p.rmsRight, 0, 'f', 3)
                       .arg(p.reordered ? QStringLiteral(" (right corners reversed to match)") : QString());
        else
            out << QStringLiteral("  %1: rejected, %2\n").arg(QString::fromStdString(p.name), QString::fromStdString(p.rejectedBecause));
    }
    const StereoCalibration &c = outcome->calibration;
    out << QStringLiteral("RMS reprojection error: left %1 px, right %2 px, stereo %3 px\n")
               .arg(outcome->rmsLeft, 0, 'f', 3)
               .arg(outcome->rmsRight, 0, 'f', 3)
               .arg(outcome->rmsStereo, 0, 'f', 3);
    out << QStringLiteral("focal length: left %1 x %2 px, right %3 x %4 px; rectified %5 px\n")
               .arg(c.K1(0, 0), 0, 'f', 2)
               .arg(c.K1(1, 1), 0, 'f', 2)
               .arg(c.K2(0, 0), 0, 'f', 2)
               .arg(c.K2(1, 1), 0, 'f', 2)
               .arg(c.focalLength(), 0, 'f', 2);
    out << QStringLiteral("baseline: %1 m\n").arg(outcome->baselineMetres, 0, 'f', 5);
    out << QStringLiteral("mean |y_left - y_right| of corners: %1 px before rectification, %2 px after\n")
               .arg(outcome->meanAbsDyBefore, 0, 'f', 3)
               .arg(outcome->meanAbsDyAfter, 0, 'f', 3);

    if (auto written = writeCalibration(c, options.output.toStdString()); !written)
        return fail(ExitBadInput, QString::fromStdString(written.error()));
    out << "calibration written: " << options.output << '\n';
    if (!options.rosOutput.isEmpty()) {
        const QDir dir(options.rosOutput);
        if (!QDir().mkpath(options.rosOutput))
            return fail(ExitBadInput, options.rosOutput + QStringLiteral(": cannot create the folder"));
        if (!writeWholeFile(dir.filePath(QStringLiteral("left.yaml")),
                            rosCameraInfo(QStringLiteral("left"), c.imageSize, c.K1, c.D1, c.R1, c.P1))
            || !writeWholeFile(dir.filePath(QStringLiteral("right.yaml")),
                               rosCameraInfo(QStringLiteral("right"), c.imageSize, c.K2, c.D2, c.R2, c.P2)))
            return fail(ExitBadInput, options.rosOutput + QStringLiteral(": the camera_info files cannot be written"));
        out << "ROS camera_info written: " << dir.filePath(QStringLiteral("left.yaml")) << ", "
            << dir.filePath(QStringLiteral("right.yaml")) << '\n';
    }
    out.flush();
    return ExitDone;
}

} // namespace stereoavoid
