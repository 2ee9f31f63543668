#include "widgets/loss_chart.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPen>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace ink::widgets {
namespace {

QLineSeries* makeSeries(QChart* chart, const QString& name, QColor color, qreal width) {
  auto* s = new QLineSeries(chart);
  s->setName(name);
  QPen pen(color);
  pen.setWidthF(width);
  s->setPen(pen);
  chart->addSeries(s);
  return s;
}

}  // namespace

LossChart::LossChart(QWidget* parent) : QWidget(parent) {
  chart_ = new QChart;
  chart_->setMargins(QMargins(4, 4, 4, 4));
  chart_->legend()->setAlignment(Qt::AlignBottom);
  const QColor blue(31, 119, 180), orange(230, 120, 20);
  attention_ = makeSeries(chart_, "attention", blue.lighter(165), 1.0);
  transport_ = makeSeries(chart_, "transport", orange.lighter(160), 1.0);
  attentionSmooth_ = makeSeries(chart_, "attention (smoothed)", blue, 2.5);
  transportSmooth_ = makeSeries(chart_, "transport (smoothed)", orange.darker(110), 2.5);
  x_ = new QValueAxis(chart_);
  x_->setTitleText("iteration");
  x_->setLabelFormat("%d");
  y_ = new QValueAxis(chart_);
  y_->setTitleText("cross-entropy (nats)");
  y_->setLabelFormat("%.1f");
  ylog_ = new QLogValueAxis(chart_);
  ylog_->setTitleText("cross-entropy (nats, log scale)");
  ylog_->setLabelFormat("%.2g");
  ylog_->setBase(10);
  ylog_->setMinorTickCount(8);
  chart_->addAxis(x_, Qt::AlignBottom);
  chart_->addAxis(y_, Qt::AlignLeft);
  chart_->addAxis(ylog_, Qt::AlignLeft);
  ylog_->hide();  // setLogScale() swaps the two
  for (auto* s : {attention_, transport_, attentionSmooth_, transportSmooth_}) {
    s->attachAxis(x_);
    s->attachAxis(y_);
  }
  view_ = new QChartView(chart_, this);
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setMinimumHeight(180);

  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  auto* top = new QHBoxLayout;
  title_ = new QLabel("no run", this);
  title_->setTextFormat(Qt::PlainText);
  title_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(title_, 1);
  top->addWidget(new QLabel("smoothing", this));
  beta_ = new QDoubleSpinBox(this);
  beta_->setObjectName("smoothing");
  beta_->setRange(0, 0.99);
  beta_->setSingleStep(0.05);
  beta_->setDecimals(2);
  beta_->setValue(0.9);
  beta_->setToolTip(
      "weight of the past in the moving average of the bold lines (0 = raw values); the "
      "average is bias-corrected, so its first points are not pulled towards 0");
  top->addWidget(beta_);
  log_ = new QCheckBox("log scale", this);
  log_->setToolTip("a logarithmic loss axis: the falls late in a run stay readable");
  connect(log_, &QCheckBox::toggled, this, &LossChart::setLogScale);
  top->addWidget(log_);
  l->addLayout(top);
  l->addWidget(view_, 1);

  flushTimer_ = new QTimer(this);
  flushTimer_->setSingleShot(true);
  flushTimer_->setInterval(100);
  connect(flushTimer_, &QTimer::timeout, this, &LossChart::flush);
  connect(beta_, &QDoubleSpinBox::valueChanged, this, [this] { rebuildSmoothed(); });
  updateAxes();
}

void LossChart::setRows(const std::vector<ink::LossRow>& rows) {
  flushTimer_->stop();
  rows_ = rows;
  drawn_ = 0;
  ymax_ = ymin_ = 0;
  emaA_ = emaT_ = 0;
  for (auto* s : {attention_, transport_, attentionSmooth_, transportSmooth_}) s->clear();
  flush();
}

void LossChart::append(const ink::LossRow& row) {
  rows_.push_back(row);
  if (!flushTimer_->isActive()) flushTimer_->start();
}

void LossChart::flush() {
  flushTimer_->stop();
  if (drawn_ >= rows_.size()) {
    updateAxes();
    return;
  }
  const double b = beta_->value();
  QList<QPointF> a, t, as, ts;
  for (; drawn_ < rows_.size(); ++drawn_) {
    const ink::LossRow& r = rows_[drawn_];
    emaA_ = b * emaA_ + (1 - b) * r.attention;
    emaT_ = b * emaT_ + (1 - b) * r.transport;
    const double debias = 1 - std::pow(b, static_cast<double>(drawn_ + 1));
    a.append({double(r.iteration), r.attention});
    t.append({double(r.iteration), r.transport});
    as.append({double(r.iteration), emaA_ / debias});
    ts.append({double(r.iteration), emaT_ / debias});
    for (double v : {r.attention, r.transport}) {
      if (!std::isfinite(v)) continue;
      ymax_ = std::max(ymax_, v);
      if (v > 0) ymin_ = ymin_ > 0 ? std::min(ymin_, v) : v;
    }
  }
  attention_->append(a);
  transport_->append(t);
  attentionSmooth_->append(as);
  transportSmooth_->append(ts);
  updateAxes();
}

void LossChart::rebuildSmoothed() {
  const std::size_t n = drawn_;
  const std::vector<ink::LossRow> rows = rows_;
  setRows({rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(n)});
  rows_ = rows;  // the pending rows stay pending
  if (rows_.size() > drawn_) flushTimer_->start();
}

void LossChart::setIterations(int total) {
  iterations_ = total;
  updateAxes();
}

void LossChart::setSmoothing(double beta) {
  beta_->setValue(beta);
}

double LossChart::smoothing() const {
  return beta_->value();
}

void LossChart::setTitle(const QString& text) {
  title_->setText(text);
}

void LossChart::updateAxes() {
  // The x axis is the run's length when known (how far the run has come shows), else it grows
  // with the points (readable from the first ones on).
  const int last = drawn_ > 0 ? rows_[drawn_ - 1].iteration : 0;
  x_->setRange(0, std::max(iterations_ > 0 ? iterations_ : std::max(10, last), last));
  // The loss axis spans the data, not 0 .. max: a transport at 9-10 nats is not a flat line.
  const double lo = ymin_ > 0 ? ymin_ : 0.1, hi = ymax_ > 0 ? ymax_ : 1.0;
  const double pad = std::max(0.05 * (hi - lo), 0.05);
  y_->setRange(std::max(0.0, lo - pad), hi + pad);
  y_->applyNiceNumbers();
  ylog_->setRange(lo / 1.15, hi * 1.15);
}

void LossChart::setLogScale(bool on) {
  if (on == logScale()) return;
  QSignalBlocker block(log_);
  log_->setChecked(on);
  QAbstractAxis* from = on ? static_cast<QAbstractAxis*>(y_) : ylog_;
  QAbstractAxis* to = on ? static_cast<QAbstractAxis*>(ylog_) : y_;
  for (auto* s : {attention_, transport_, attentionSmooth_, transportSmooth_}) {
    s->detachAxis(from);
    s->attachAxis(to);
  }
  from->hide();
  to->show();
  updateAxes();
}

bool LossChart::logScale() const {
  return attention_->attachedAxes().contains(ylog_);
}

QPointF LossChart::xRange() const {
  return {x_->min(), x_->max()};
}

QPointF LossChart::yRange() const {
  return logScale() ? QPointF(ylog_->min(), ylog_->max()) : QPointF(y_->min(), y_->max());
}

QList<QPointF> LossChart::points(Curve c, bool smoothed) const {
  const QLineSeries* s = c == Curve::Attention ? (smoothed ? attentionSmooth_ : attention_)
                                               : (smoothed ? transportSmooth_ : transport_);
  return s->points();
}

}  // namespace ink::widgets
