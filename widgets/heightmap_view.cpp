#include "widgets/heightmap_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <exception>

#include "core/perception/rgbd_capture.h"
#include "core/planning/circuit_planner.h"
#include "core/planning/palette.h"
#include "core/sim/observer.h"

namespace ink::widgets {
namespace {

QRgb rgb(const ink::Rgb8& c) {
  return qRgb(c[0], c[1], c[2]);
}

/// The height ramp of core's palette sampled at 1024 levels over [0, 1] (rendering a grid is a
/// table lookup per pixel).
QRgb heightFast(double t) {
  static const std::vector<QRgb> lut = [] {
    std::vector<QRgb> v(1024);
    for (int i = 0; i < 1024; ++i) v[i] = rgb(ink::height_ramp_color(i / 1023.0, 1.0));
    return v;
  }();
  return lut[static_cast<int>(std::clamp(t, 0.0, 1.0) * 1023 + 0.5)];
}

QImage colourBar(bool diverge) {
  QImage bar(1, 256, QImage::Format_RGB32);
  for (int i = 0; i < 256; ++i) {
    const double t = (255 - i) / 255.0;
    bar.setPixel(0, i, diverge ? rgb(ink::diverging_color(2 * t - 1)) : heightFast(t));
  }
  return bar;
}

QImage fromRgb(const std::vector<std::uint8_t>& rgb, int w, int h, bool flip) {
  QImage img(w, h, QImage::Format_RGB32);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * w + c) * 3;
      img.setPixel(c, flip ? h - 1 - r : r, qRgb(rgb[i], rgb[i + 1], rgb[i + 2]));
    }
  return img;
}

}  // namespace

HeightmapCanvas::HeightmapCanvas(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(400, 300);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void HeightmapCanvas::setImage(const QImage& image, const QString& barTitle, double barMin,
                               double barMax, const QImage& bar) {
  image_ = image;
  barTitle_ = barTitle;
  barMin_ = barMin;
  barMax_ = barMax;
  bar_ = bar;
  update();
}

void HeightmapCanvas::setPaths(const std::vector<QPolygonF>& paths) {
  paths_ = paths;
  update();
}

void HeightmapCanvas::setZoom(double z) {
  zoom_ = std::clamp(z, 0.5, 16.0);
  update();
}

QPointF HeightmapCanvas::origin() const {
  const double w = image_.width() * zoom_, h = image_.height() * zoom_;
  return QPointF(std::floor((width() - 90 - w) / 2 + pan_.x()),
                 std::floor((height() - h) / 2 + pan_.y()));
}

QPoint HeightmapCanvas::widgetPoint(int col, int row) const {
  const QPointF o = origin();
  const int flippedRow = image_.height() - 1 - row;
  return QPoint(int(std::floor(o.x() + (col + 0.5) * zoom_)),
                int(std::floor(o.y() + (flippedRow + 0.5) * zoom_)));
}

void HeightmapCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(60, 60, 64));
  if (image_.isNull()) return;
  const QPointF o = origin();
  const QRectF target(o, QSizeF(image_.width() * zoom_, image_.height() * zoom_));
  p.drawImage(target, image_);
  p.setPen(QColor(200, 200, 200));
  p.drawRect(target);
  if (!paths_.empty()) {
    p.setRenderHint(QPainter::Antialiasing);
    int c = 0;
    for (const auto& poly : paths_) {
      QPolygonF screen;
      for (const QPointF& q : poly)
        screen << QPointF(o.x() + q.x() * zoom_, o.y() + (image_.height() - q.y()) * zoom_);
      QPen pen(c == 0 ? QColor(255, 40, 40) : QColor(60, 120, 255), std::max(1.5, 1.6 * zoom_));
      pen.setCapStyle(Qt::RoundCap);
      p.setPen(pen);
      p.drawPolyline(screen);
      ++c;
    }
  }
  // Colour bar at the right edge.
  if (!bar_.isNull()) {
    const QRect br(width() - 70, 30, 18, height() - 60);
    p.drawImage(br, bar_);
    p.setPen(QColor(230, 230, 230));
    p.drawRect(br);
    QFont f = font();
    f.setPointSize(8);
    p.setFont(f);
    p.drawText(QRect(width() - 88, 4, 88, 22), Qt::AlignCenter, barTitle_);
    for (int i = 0; i <= 4; ++i) {
      const double v = barMax_ - (barMax_ - barMin_) * i / 4.0;
      const int y = br.top() + br.height() * i / 4;
      p.drawLine(br.right(), y, br.right() + 4, y);
      p.drawText(br.right() + 6, y + 4,
                 QString::number(v, 'f', std::abs(barMax_ - barMin_) < 10 ? 1 : 0));
    }
  }
}

void HeightmapCanvas::wheelEvent(QWheelEvent* e) {
  setZoom(zoom_ * std::pow(1.0015, e->angleDelta().y()));
}

void HeightmapCanvas::mousePressEvent(QMouseEvent* e) {
  dragging_ = true;
  last_ = e->pos();
}

void HeightmapCanvas::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_ && (e->buttons() & Qt::LeftButton)) {
    pan_ += e->pos() - last_;
    last_ = e->pos();
    update();
  } else {
    dragging_ = false;
  }
  if (image_.isNull()) return;
  const QPointF o = origin();
  const int col = int(std::floor((e->position().x() - o.x()) / zoom_));
  const int fr = int(std::floor((e->position().y() - o.y()) / zoom_));
  const int row = image_.height() - 1 - fr;
  if (col < 0 || fr < 0 || col >= image_.width() || fr >= image_.height())
    emit hovered(-1, -1);
  else
    emit hovered(col, row);
}

void HeightmapCanvas::leaveEvent(QEvent*) {
  emit hovered(-1, -1);
}

HeightmapView::HeightmapView(SceneDocument* doc, LivePlanner* planner, QWidget* parent)
    : QWidget(parent), doc_(doc), planner_(planner) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel("Source:"));
  source_ = new QComboBox(this);
  source_->addItems({"exact terrain", "fused observation", "fused observation + depth noise",
                     "capture folder..."});
  // Long item texts must not widen the tab: the combos shrink to 10 characters and elide.
  source_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  source_->setMinimumContentsLength(10);
  bar->addWidget(source_);
  bar->addWidget(new QLabel("Layer:"));
  layer_ = new QComboBox(this);
  layer_->addItems({"height", "colormap (RGB)", "labels", "cost map A", "cost map B",
                    "difference fused \u2212 exact"});
  layer_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  layer_->setMinimumContentsLength(10);
  bar->addWidget(layer_);
  paths_ = new QCheckBox("planned paths", this);
  paths_->setChecked(true);
  bar->addWidget(paths_);
  auto* one = new QToolButton(this);  // compact: the bar must fit a 1024 px window
  one->setText("1:1");
  one->setToolTip("one screen pixel per heightmap pixel");
  auto* fit = new QToolButton(this);
  fit->setText("2x");
  bar->addWidget(one);
  bar->addWidget(fit);
  bar->addStretch(1);
  l->addLayout(bar);
  // The layer's legend and the source's state on a line of their own, wrapped: read whole
  // at 1024 px (beside the controls it was cut off), never widening the tab.
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  l->addWidget(status_);
  canvas_ = new HeightmapCanvas(this);
  l->addWidget(canvas_, 1);
  readout_ = new QLabel("hover the image for pixel, position, height and label", this);
  readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  readout_->setWordWrap(true);
  l->addWidget(readout_);
  auto* stripBox = new QWidget(this);
  strip_ = new QHBoxLayout(stripBox);
  strip_->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea(this);
  scroll->setObjectName("cameraStrip");
  scroll->setWidget(stripBox);
  scroll->setWidgetResizable(true);
  scroll->setFixedHeight(150);
  l->addWidget(scroll);

  connect(source_, &QComboBox::activated, this, [this](int i) {
    if (i == 3) {
      const QString dir = QFileDialog::getExistingDirectory(
          this, "Capture folder (NAME.json, NAME_color.png, NAME_depth.png)");
      if (dir.isEmpty() || !loadCapture(dir)) source_->setCurrentIndex(0), setSource(Source::Exact);
      return;
    }
    setSource(static_cast<Source>(i));
  });
  connect(layer_, &QComboBox::currentIndexChanged, this,
          [this](int i) { setLayer(static_cast<Layer>(i)); });
  connect(paths_, &QCheckBox::toggled, this, &HeightmapView::render);
  connect(one, &QToolButton::clicked, this, [this] { canvas_->setZoom(1); });
  connect(fit, &QToolButton::clicked, this, [this] { canvas_->setZoom(2); });
  connect(canvas_, &HeightmapCanvas::hovered, this, [this](int c, int r) {
    readout_->setText(c < 0 ? QString("outside the grid") : readout(c, r));
  });
  connect(doc_, &SceneDocument::changed, this, &HeightmapView::sceneChanged);
  if (planner_)
    connect(planner_, &LivePlanner::planned, this, [this] {
      // A plan after the oracle's moves lies on another layout than the document's: the
      // terrain (and a fused observation) follow it.
      const bool layout = shownAfterOracle_ || (&shownScene() != &doc_->scene());
      if (layout) {
        sceneChanged();
      } else if (isVisible()) {
        render();
      } else {
        dirty_ = true;
      }
    });
  debounce_.setSingleShot(true);
  debounce_.setInterval(400);
  connect(&debounce_, &QTimer::timeout, this, &HeightmapView::observe);
  coalesce_.setSingleShot(true);
  coalesce_.setInterval(30);
  connect(&coalesce_, &QTimer::timeout, this, &HeightmapView::refreshNow);
  connect(&jobs_, &JobRunner::failed, this, [this](const QString& error) {
    observing_ = false;
    setSourceStatus("observation failed: " + error);
    showCameras();
    render();
    emit observationReady();
  });
  refreshNow();
  showCameras();
}

HeightmapView::~HeightmapView() = default;  // jobs_ drops a running observation and waits

void HeightmapView::setSource(Source s) {
  if (source_->currentIndex() != int(s)) source_->setCurrentIndex(int(s));
  if (s == Source::Fused || s == Source::FusedNoisy) {
    fused_.reset();
    images_.clear();
    observe();
  }
  if (s == Source::Exact) render();
}

void HeightmapView::setLayer(Layer l) {
  if (layer_->currentIndex() != int(l)) layer_->setCurrentIndex(int(l));
  render();
}

bool HeightmapView::loadCapture(const QString& dir) {
  try {
    ink::RgbdCapture cap = ink::load_capture(dir.toStdString());
    ink::HeightmapFusion fusion(cap.cameras, doc_->scene().workspace);
    fused_ = fusion.fuse(cap.images);
    images_ = cap.images;
    cameraNames_.clear();
    for (const auto& c : cap.cameras) cameraNames_.push_back(QString::fromStdString(c.name()));
    captureDir_ = dir;
  } catch (const std::exception& e) {
    setSourceStatus(QString("<span style='color:#c00'>%1</span>")
                        .arg(QString::fromStdString(e.what()).toHtmlEscaped()));
    return false;
  }
  source_->setCurrentIndex(int(Source::Capture));
  setSourceStatus("capture " + dir);
  showCameras();
  render();
  return true;
}

void HeightmapView::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refreshNow();
}

void HeightmapView::sceneChanged() {
  dirty_ = true;
  const auto s = static_cast<Source>(source_->currentIndex());
  if (s == Source::Fused || s == Source::FusedNoisy) debounce_.start();
  if (isVisible() && !coalesce_.isActive()) coalesce_.start();
}

const ink::Scene& HeightmapView::shownScene() const {
  // After the oracle's moves the paths lie on another layout: show the one B was planned on
  // (the final layout, A's ink on it), never the initial one under them.
  if (planner_ && planner_->latest().planned && planner_->latest().afterOracle &&
      planner_->latest().revision == doc_->revision())
    return planner_->latest().plannedOn[1];
  return doc_->scene();
}

void HeightmapView::refreshNow() {
  shownAfterOracle_ = &shownScene() != &doc_->scene();
  ink::build_terrain(shownScene(), &terrain_);
  dirty_ = false;
  render();
}

void HeightmapView::observe() {
  const auto s = static_cast<Source>(source_->currentIndex());
  if (s != Source::Fused && s != Source::FusedNoisy) return;
  const ink::Scene scene = shownScene();
  const bool noisy = s == Source::FusedNoisy;
  observing_ = true;
  setSourceStatus("rendering the three cameras\u2026");
  jobs_.submit(
      [scene, noisy](const JobContext&) {
        ink::DepthNoise noise;
        if (noisy) noise = {0.0002, 0.0008};
        ink::Observer observer(ink::default_rig_cameras(), scene.workspace, noise);
        return observer.observe(scene, 0);
      },
      [this](ink::Observation obs) {
        observing_ = false;
        fused_ = std::move(obs.heightmap);
        images_ = std::move(obs.images);
        cameraNames_.clear();
        for (const auto& c : ink::default_rig_cameras())
          cameraNames_.push_back(QString::fromStdString(c.name()));
        setSourceStatus(QString("fused from %1 cameras, %2 pixels hole-filled, %3 empty")
                            .arg(images_.size())
                            .arg(fused_->filled)
                            .arg(fused_->empty));
        showCameras();
        render();
        emit observationReady();
      });
}

QString HeightmapView::readout(int col, int row) const {
  if (!terrain_.contains(col, row)) return "outside the grid";
  const ink::Vec2 c = terrain_.center(col, row);
  const int i = terrain_.index(col, row);
  QString s = QString("col %1, row %2 | x %3 mm, y %4 mm | ")
                  .arg(col)
                  .arg(row)
                  .arg(c.x * 1000, 0, 'f', 2)
                  .arg(c.y * 1000, 0, 'f', 2);
  const auto src = static_cast<Source>(source_->currentIndex());
  const double exact = terrain_.height[i] * 1000;
  if (src != Source::Exact && fused_ && col < fused_->cols && row < fused_->rows) {
    const double f = fused_->at(col, row) * 1000;
    s += QString("height %1 mm (fused; exact %2 mm, diff %3 mm)")
             .arg(f, 0, 'f', 2)
             .arg(exact, 0, 'f', 2)
             .arg(f - exact, 0, 'f', 2);
  } else {
    s += QString("height %1 mm").arg(exact, 0, 'f', 2);
  }
  s += QString(" | label %1").arg(ink::to_string(terrain_.label[i]));
  return s;
}

void HeightmapView::setSourceStatus(const QString& text) {
  sourceStatus_ = text;
  status_->setText(text);
}

QString HeightmapView::statusText() const {
  return status_->text();
}

QString HeightmapView::readoutText() const {
  return readout_->text();
}

void HeightmapView::render() {
  const int W = terrain_.cols(), H = terrain_.rows();
  if (W == 0 || H == 0) return;
  const auto src = static_cast<Source>(source_->currentIndex());
  const auto layer = static_cast<Layer>(layer_->currentIndex());
  const bool useFused = src != Source::Exact && fused_ && fused_->cols == W && fused_->rows == H;
  const float* height = useFused ? fused_->height.data() : terrain_.height.data();
  QImage img(W, H, QImage::Format_RGB32);
  QString title;
  QString hint;  ///< what this layer shows; empty: the source's status stays
  double lo = 0, hi = 1;
  QImage bar;
  if (layer == Layer::Height) {
    double mx = 0.01;
    for (int i = 0; i < W * H; ++i) mx = std::max(mx, double(height[i]));
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c)
        reinterpret_cast<QRgb*>(img.scanLine(H - 1 - r))[c] = heightFast(height[r * W + c] / mx);
    title = "height mm";
    hi = mx * 1000;
    bar = colourBar(false);
  } else if (layer == Layer::Colormap) {
    if (useFused) {
      img = fromRgb(fused_->rgb, W, H, true);
    } else {
      // The exact terrain has no colours: show its labels as `inkctl plan --png` does.
      const ink::Scene& scene = shownScene();
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c)
          reinterpret_cast<QRgb*>(img.scanLine(H - 1 - r))[c] =
              rgb(ink::terrain_color(scene, terrain_, r * W + c));
      title = "no colormap";
    }
  } else if (layer == Layer::Labels) {
    const ink::Scene& scene = shownScene();
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c)
        reinterpret_cast<QRgb*>(img.scanLine(H - 1 - r))[c] =
            rgb(ink::terrain_color(scene, terrain_, r * W + c));
    title = "labels";
  } else if (layer == Layer::CostA || layer == Layer::CostB) {
    const ink::CircuitId cid = layer == Layer::CostA ? ink::CircuitId::A : ink::CircuitId::B;
    try {
      // The cost map the latest plan was planned on (B's with A's planned ink; after the
      // oracle's moves when the plan is), else the document's scene as it stands.
      const PlanOutcome* o = planner_ && planner_->latest().planned ? &planner_->latest() : nullptr;
      const ink::CostMap map =
          o ? ink::CostMap(o->plannedOn[int(cid)], ink::build_terrain(o->plannedOn[int(cid)]), cid)
            : ink::circuit_cost_map(doc_->scene(), {}, cid);
      const bool withA = o && cid == ink::CircuitId::B &&
                         o->plannedOn[1].strokes.size() > doc_->scene().strokes.size();
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c)
          reinterpret_cast<QRgb*>(img.scanLine(H - 1 - r))[c] =
              rgb(ink::cost_color(map, r * W + c));
      title = QString("cost %1").arg(cid == ink::CircuitId::A ? "A" : "B");
      hint = (QString("cost map %1%2%3: white free, yellow slope, dark blocked%4")
                  .arg(cid == ink::CircuitId::A ? "A" : "B")
                  .arg(o && o->afterOracle ? " after the oracle's moves" : "")
                  .arg(withA ? " (with A's ink)" : "")
                  .arg(map.problem().empty() ? ""
                                             : " \u2014 " + QString::fromStdString(map.problem())));
    } catch (const std::exception& e) {
      img.fill(Qt::black);
      hint = QString("cost map: %1").arg(e.what());
    }
  } else if (layer == Layer::Difference) {
    if (!fused_ || fused_->cols != W || fused_->rows != H) {
      img.fill(QColor(80, 80, 80));
      hint = "difference: choose a fused observation or a capture as the source first";
    } else {
      const double range = 5.0;  // mm either way
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c) {
          const int i = r * W + c;
          img.setPixel(
              c, H - 1 - r,
              rgb(ink::diverging_color((fused_->height[i] - terrain_.height[i]) * 1000 / range)));
        }
      title = "\u0394z mm";
      lo = -range;
      hi = range;
      bar = colourBar(true);
    }
  }
  if (hint.isEmpty() && shownAfterOracle_)
    hint = sourceStatus_ + (sourceStatus_.isEmpty() ? "" : " \u2014 ") +
           "after the oracle's moves: the layout circuit B was planned on";
  canvas_->setImage(img, title, lo, hi, bar);
  // The line above the image follows the layer: a cost map's legend never stays under the
  // height layer.
  status_->setText(hint.isEmpty() ? sourceStatus_ : hint);
  std::vector<QPolygonF> polys;
  if (paths_->isChecked() && planner_ && planner_->latest().planned) {
    const double res = terrain_.resolution();
    for (const auto& cp : planner_->latest().plan.circuits) {
      QPolygonF p;
      if (cp.feasible)
        for (const auto& q : cp.path) p << QPointF(q.x / res, q.y / res);
      polys.push_back(p);
    }
  }
  canvas_->setPaths(polys);
}

void HeightmapView::showCameras() {
  while (QLayoutItem* it = strip_->takeAt(0)) {
    delete it->widget();
    delete it;
  }
  // One captioned thumbnail.
  auto thumb = [this](const QImage& img, const QString& caption, const QString& tip) {
    auto* box = new QWidget;
    auto* v = new QVBoxLayout(box);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(1);
    auto* pic = new QLabel;
    pic->setPixmap(QPixmap::fromImage(img).scaledToHeight(112, Qt::SmoothTransformation));
    pic->setToolTip(tip);
    auto* cap = new QLabel(caption);
    cap->setAlignment(Qt::AlignCenter);
    v->addWidget(pic);
    v->addWidget(cap);
    strip_->addWidget(box);
  };
  for (std::size_t k = 0; k < images_.size(); ++k) {
    const auto& im = images_[k];
    if (im.width <= 0 || im.height <= 0) continue;
    const QString name = k < cameraNames_.size() ? cameraNames_[k] : QString("camera %1").arg(k);
    thumb(fromRgb(im.rgb, im.width, im.height, false), name + " colour", name + ": colour image");
    float mx = 0, mn = 1e9;
    for (float d : im.depth)
      if (d > 0) mx = std::max(mx, d), mn = std::min(mn, d);
    QImage depth(im.width, im.height, QImage::Format_RGB32);
    for (int r = 0; r < im.height; ++r)
      for (int c = 0; c < im.width; ++c) {
        const float d = im.depth[static_cast<std::size_t>(r) * im.width + c];
        reinterpret_cast<QRgb*>(depth.scanLine(r))[c] =
            d <= 0 ? qRgb(0, 0, 0) : heightFast(mx > mn ? (mx - d) / (mx - mn) : 0.5);
      }
    thumb(depth, QString("%1 depth %2\u2013%3 m").arg(name).arg(mn, 0, 'f', 2).arg(mx, 0, 'f', 2),
          name + ": depth, near = yellow, far = violet, no return = black");
  }
  if (auto* strip = findChild<QWidget*>("cameraStrip"))
    strip->setFixedHeight(images_.empty() ? 34 : 150);
  if (images_.empty())
    strip_->addWidget(
        new QLabel("camera images (colour and depth of the three rig cameras) appear here for a "
                   "fused observation or a capture"));
  strip_->addStretch(1);
}

bool HeightmapView::sourceByName(const QString& name, Source* out) {
  static const std::pair<const char*, Source> names[] = {
      {"exact", Source::Exact}, {"fused", Source::Fused}, {"noisy", Source::FusedNoisy}};
  for (const auto& [n, v] : names)
    if (name == QLatin1String(n)) return *out = v, true;
  return false;
}

bool HeightmapView::layerByName(const QString& name, Layer* out) {
  static const std::pair<const char*, Layer> names[] = {
      {"height", Layer::Height}, {"colormap", Layer::Colormap}, {"labels", Layer::Labels},
      {"costa", Layer::CostA},   {"costb", Layer::CostB},       {"difference", Layer::Difference}};
  for (const auto& [n, v] : names)
    if (name == QLatin1String(n)) return *out = v, true;
  return false;
}

}  // namespace ink::widgets
