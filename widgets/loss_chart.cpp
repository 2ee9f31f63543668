#include "widgets/loss_chart.h"

#include <QChart>
#include <QChartView>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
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
  chart_->addAxis(x_, Qt::AlignBottom);
  chart_->addAxis(y_, Qt::AlignLeft);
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
  ymax_ = 0;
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
    for (double v : {r.attention, r.transport})
      if (std::isfinite(v)) ymax_ = std::max(ymax_, v);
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
  // The x axis grows with the run (readable from the first points on), up to the total.
  const int last = drawn_ > 0 ? rows_[drawn_ - 1].iteration : 0;
  const int right =
      iterations_ > 0 ? std::min(iterations_, std::max(10, last)) : std::max(10, last);
  x_->setRange(0, std::max(right, last));
  x_->applyNiceNumbers();
  y_->setRange(0, ymax_ > 0 ? ymax_ * 1.08 : 1.0);
  y_->applyNiceNumbers();
}

QList<QPointF> LossChart::points(Curve c, bool smoothed) const {
  const QLineSeries* s = c == Curve::Attention ? (smoothed ? attentionSmooth_ : attention_)
                                               : (smoothed ? transportSmooth_ : transport_);
  return s->points();
}

}  // namespace ink::widgets
