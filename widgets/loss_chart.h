#pragma once
// Loss curves of a training run (Qt Charts): the attention and the transport cross-entropy per
// iteration, each as the raw batch-1 values (thin, light) and a smoothed line (bias-corrected
// exponential moving average, bold). Points arrive one by one while a run trains (append) and
// are drawn in batches by a timer, so a fast run does not repaint per iteration; a finished or
// resumed run is shown whole (setRows).

#include <QList>
#include <QPointF>
#include <QWidget>
#include <vector>

#include "core/learning/trainer.h"

class QChart;
class QChartView;
class QLineSeries;
class QValueAxis;
class QLogValueAxis;
class QAbstractAxis;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QTimer;

namespace ink::widgets {

class LossChart : public QWidget {
  Q_OBJECT
 public:
  /// The two losses of the Transporter.
  enum class Curve { Attention, Transport };

  explicit LossChart(QWidget* parent = nullptr);

  /// Shows exactly these rows (a run's loss log; empty clears the chart).
  void setRows(const std::vector<ink::LossRow>& rows);
  /// Adds one iteration; drawn at the next flush (at most every 100 ms).
  void append(const ink::LossRow& row);
  /// Draws the appended points now (tests; the timer does it otherwise).
  void flush();
  /// The run's total iterations: the x axis grows with the points up to it (at least 10).
  void setIterations(int total);
  /// Smoothing factor of the moving average in [0, 1) (0 = none; default 0.9).
  void setSmoothing(double beta);
  double smoothing() const;
  /// A caption above the curves (the run folder).
  void setTitle(const QString& text);

  /// A logarithmic loss axis (the falls of a long run stay readable); off by default.
  void setLogScale(bool on);
  bool logScale() const;
  /// The axes' ranges now: x from 0 to the run's length (or the last point), y from the data
  /// (its smallest to its largest finite loss, with a margin; not from 0).
  QPointF xRange() const;
  QPointF yRange() const;

  /// The drawn points (iteration, loss) of a curve, raw or smoothed.
  QList<QPointF> points(Curve c, bool smoothed = false) const;
  /// The rows shown (drawn and pending).
  const std::vector<ink::LossRow>& rows() const { return rows_; }
  QChartView* view() const { return view_; }

 private:
  void rebuildSmoothed();
  void updateAxes();
  QChart* chart_ = nullptr;
  QChartView* view_ = nullptr;
  QLineSeries *attention_ = nullptr, *transport_ = nullptr;
  QLineSeries *attentionSmooth_ = nullptr, *transportSmooth_ = nullptr;
  QValueAxis *x_ = nullptr, *y_ = nullptr;
  QLogValueAxis* ylog_ = nullptr;
  QCheckBox* log_ = nullptr;
  QDoubleSpinBox* beta_ = nullptr;
  QLabel* title_ = nullptr;
  QTimer* flushTimer_ = nullptr;
  std::vector<ink::LossRow> rows_;
  std::size_t drawn_ = 0;  ///< rows_ already in the series
  int iterations_ = 0;
  double ymax_ = 0;
  double ymin_ = 0;             ///< smallest finite loss above 0 (for the log axis), 0 before any
  double emaA_ = 0, emaT_ = 0;  ///< running moving averages (before bias correction)
};

}  // namespace ink::widgets
