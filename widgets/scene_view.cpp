#include "widgets/scene_view.h"

#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsSimpleTextItem>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QScreen>
#include <QScrollBar>
#include <QSet>
#include <QWheelEvent>
#include <cmath>
#include <cstdio>

namespace ink::widgets {
namespace {

constexpr int kRoleKind = 0;     ///< ItemKind as int, or -1 for decoration
constexpr int kRoleIndex = 1;    ///< item index
constexpr int kRoleHandle = 2;   ///< true for the rotate handle
constexpr int kRoleBlocked = 3;  ///< the circuit (0 = A, 1 = B) a "cut here" label is about
constexpr double kMm = 1000.0;   ///< scene units are millimetres

QPointF mm(Vec2 p) {
  return {p.x * kMm, p.y * kMm};
}
QPointF mm(double x, double y) {
  return {x * kMm, y * kMm};
}

QPolygonF polygon(const std::vector<Vec2>& pts) {
  QPolygonF poly;
  for (const auto& p : pts) poly << mm(p);
  return poly;
}

QColor qcolor(const ink::Color& c, int alpha = 255) {
  return QColor(c.r, c.g, c.b, alpha);
}

QColor circuitColor(int c, int alpha = 255) {
  return c == 0 ? QColor(220, 30, 30, alpha) : QColor(30, 80, 230, alpha);
}

void tag(QGraphicsItem* item, const ItemRef& ref) {
  item->setData(kRoleKind, static_cast<int>(ref.kind));
  item->setData(kRoleIndex, ref.index);
}

QGraphicsSimpleTextItem* label(QGraphicsScene* s, const QString& text, QPointF at, QColor c,
                               int pointSize = 9, bool bold = false) {
  auto* t = s->addSimpleText(text);
  QFont f = t->font();
  f.setPointSize(pointSize);
  f.setBold(bold);
  t->setFont(f);
  t->setBrush(c);
  t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
  const QRectF b = t->boundingRect();
  t->setPos(at);
  t->setTransform(QTransform::fromTranslate(-b.width() / 2, -b.height() / 2));
  t->setData(kRoleKind, -1);
  t->setAcceptedMouseButtons(Qt::NoButton);
  return t;
}

/// Arrow from a to b (scene units), head size in mm.
QPainterPath arrow(QPointF a, QPointF b, double head) {
  QPainterPath p(a);
  p.lineTo(b);
  const QLineF l(b, a);
  if (l.length() < 1e-6) return p;
  QLineF h1 = l, h2 = l;
  h1.setLength(head);
  h2.setLength(head);
  h1.setAngle(l.angle() + 25);
  h2.setAngle(l.angle() - 25);
  p.moveTo(h1.p2());
  p.lineTo(b);
  p.lineTo(h2.p2());
  return p;
}

Vec2 local(const Pose2& pose, double u, double v) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * u - s * v, pose.y + s * u + c * v};
}

}  // namespace

SceneView::SceneView(SceneDocument* doc, QWidget* parent) : QGraphicsView(parent), doc_(doc) {
  setScene(&scene_);
  scene_.setItemIndexMethod(QGraphicsScene::NoIndex);  // items change on every edit
  setRenderHint(QPainter::Antialiasing);
  setViewportUpdateMode(QGraphicsView::SmartViewportUpdate);  // only what changed is repainted
  setCacheMode(QGraphicsView::CacheBackground);  // table and grid change only with zoom or size
  setOptimizationFlag(QGraphicsView::DontSavePainterState);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setDragMode(QGraphicsView::NoDrag);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  // Scroll bars always shown: a fit that makes them appear shrinks the viewport, whose resize
  // fits again and hides them... (a resize loop that froze the app at some window sizes).
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOn);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOn);
  scale(1, -1);  // +y up
  band_ = new QRubberBand(QRubberBand::Rectangle, viewport());
  connect(doc_, &SceneDocument::changed, this, &SceneView::scheduleRebuild);
  connect(doc_, &SceneDocument::selectionChanged, this, &SceneView::scheduleRebuild);
  rebuild();
}

void SceneView::setPlan(const PlanOutcome& outcome) {
  plan_ = outcome;
  for (int c = 0; c < 2; ++c) {
    paths_[c].clear();
    const auto& cp = outcome.plan.circuits[c];
    if (outcome.planned && cp.feasible) paths_[c] = cp.path;
  }
  ghosts_.clear();
  if (outcome.planned && outcome.afterOracle)
    for (const auto& o : outcome.finalScene.objects) {
      const auto c = ink::object_corners(o);
      ghosts_.emplace_back(c.begin(), c.end());
    }
  scheduleRebuild();
}

void SceneView::setShowOracle(bool on) {
  showOracle_ = on;
  scheduleRebuild();
}

void SceneView::fitWorkspace() {
  const auto& ws = doc_->scene().workspace;
  fitInView(QRectF(-15, -15, ws.size_x * kMm + 30, ws.size_y * kMm + 30), Qt::KeepAspectRatio);
  fitted_ = true;
}

void SceneView::trueScale() {
  const double pxPerMm = (screen() ? screen()->physicalDotsPerInch() : 96.0) / 25.4;
  setTransform(QTransform::fromScale(pxPerMm, -pxPerMm));
}

QPoint SceneView::viewportPoint(double x, double y) const {
  return mapFromScene(mm(x, y));
}

Vec2 SceneView::worldPoint(const QPoint& p) const {
  const QPointF s = mapToScene(p);
  return {s.x() / kMm, s.y() / kMm};
}

Vec2 SceneView::visibleCentre() const {
  return worldPoint(viewport()->rect().center());
}

void SceneView::scheduleRebuild() {
  // Changes, selection and plans arriving in one event-loop pass are drawn once.
  if (rebuildQueued_) return;
  rebuildQueued_ = true;
  QMetaObject::invokeMethod(this, &SceneView::rebuild, Qt::QueuedConnection);
}

namespace {

/// Builds an exact text signature of what a layer draws (doubles in hex, so any change shows).
struct Sig {
  std::string s;
  Sig& operator<<(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%a,", v);
    s += b;
    return *this;
  }
  Sig& operator<<(const std::string& t) {
    s += t;
    s += ',';
    return *this;
  }
  Sig& operator<<(const ink::Color& c) {
    return *this << double(c.r) << double(c.g) << double(c.b);
  }
  Sig& operator<<(const std::vector<Vec2>& pts) {
    for (const auto& p : pts) *this << p.x << p.y;
    return *this;
  }
};

}  // namespace

void SceneView::layer(const std::string& key, const std::string& sig,
                      const std::function<void()>& build) {
  seen_.insert(key);
  auto it = layers_.find(key);
  if (it != layers_.end() && it->second.sig == sig) return;  // unchanged: keep items and caches
  if (it != layers_.end()) {
    for (QGraphicsItem* i : it->second.items) delete i;
    layers_.erase(it);
  }
  const QList<QGraphicsItem*> old = scene_.items();
  const QSet<QGraphicsItem*> before(old.begin(), old.end());
  build();
  Layer l;
  l.sig = sig;
  for (QGraphicsItem* i : scene_.items()) {
    if (before.contains(i)) continue;
    i->setCacheMode(QGraphicsItem::DeviceCoordinateCache);
    if (!i->parentItem()) l.items.push_back(i);
  }
  layers_[key] = std::move(l);
}

void SceneView::rebuild() {
  rebuildQueued_ = false;
  const auto& s = doc_->scene();
  const double w = s.workspace.size_x * kMm, h = s.workspace.size_y * kMm;
  scene_.setSceneRect(QRectF(-60, -60, w + 120, h + 120));
  seen_.clear();
  // Each item, the paths, the oracle and the handle are layers: only those whose signature
  // changed are rebuilt; the rest keep their items and cached pixmaps (fast drags).
  auto itemSig = [&](const ItemRef& ref) {
    Sig g;
    g << double(int(ref.kind)) << double(ref.index) << item_outline(s, ref)
      << (doc_->isSelected(ref) ? 1.0 : 0.0) << (doc_->issuesOf(ref).empty() ? 0.0 : 1.0);
    switch (ref.kind) {
      case ItemKind::Object: {
        const auto& o = s.objects[ref.index];
        g << o.id << o.color << double(int(o.kind)) << o.z << o.deck_length << o.slope_length
          << (o.movable ? 1.0 : 0.0) << (plan_.planned && plan_.afterOracle ? 1.0 : 0.0);
        break;
      }
      case ItemKind::Zone:
        g << s.zones[ref.index].id << s.zones[ref.index].color;
        break;
      case ItemKind::Electrode: {
        const auto& e = s.electrodes.bars[ref.index];
        g << e.color << double(int(e.side)) << double(int(e.polarity)) << e.width << e.length;
        const Vec2 tip = ink::electrode_tip(e, s.workspace);
        g << tip.x << tip.y;
        break;
      }
      case ItemKind::Waste:
        g << s.waste->color;
        break;
      case ItemKind::Stroke: {
        const auto& st = s.strokes[ref.index];
        g << st.width << double(int(st.circuit));
        for (const auto& p : st.points) g << p.z;
        break;
      }
    }
    return g.s;
  };
  std::vector<ItemRef> refs = all_items(s);
  for (std::size_t i = 0; i < s.strokes.size(); ++i) refs.push_back({ItemKind::Stroke, int(i)});
  for (const auto& ref : refs)
    layer(field_of_item(ref), itemSig(ref), [&] { addItemGraphics(ref); });
  Sig paths;
  paths << s.ink.width;
  for (const auto& p : paths_) {
    paths << double(p.size());
    for (const auto& q : p) paths << q.x << q.y;
  }
  for (const auto& g : ghosts_) paths << g;
  for (const auto& o : plan_.finalScene.objects) paths << o.color;
  layer("paths", paths.s, [&] { addPaths(); });
  Sig blocked;
  for (int c = 0; c < 2; ++c) {
    const ink::CircuitDiagnosis& d = plan_.diagnosis[c];
    if (!plan_.planned || plan_.plan.circuits[c].feasible || !d.has_cut) continue;
    blocked << double(c) << d.cut.x << d.cut.y;
    for (const auto& b : d.blocked_by) blocked << b.text();
  }
  layer("blocked", blocked.s, [&] { addBlocked(); });
  if (showOracle_) {
    Sig o;
    for (const auto& a : s.task.oracle) {
      o << a.object << a.place.x << a.place.y << a.place.yaw;
      const int i = s.find_object(a.object);
      if (i >= 0) o << item_outline(s, {ItemKind::Object, i});
    }
    layer("oracle", o.s, [&] { addOracle(); });
  }
  Sig hs;
  for (const auto& r : doc_->selection()) hs << double(int(r.kind)) << double(r.index);
  if (doc_->selection().size() == 1) {
    const ItemRef r = doc_->selection().front();
    hs << item_outline(s, r) << item_yaw(s, r);
  }
  layer("handle", hs.s, [&] { addHandle(); });
  for (auto it = layers_.begin(); it != layers_.end();) {
    if (seen_.count(it->first)) {
      ++it;
      continue;
    }
    for (QGraphicsItem* i : it->second.items) delete i;
    it = layers_.erase(it);
  }
}

void SceneView::addItemGraphics(const ItemRef& ref) {
  const auto& s = doc_->scene();
  const bool selected = doc_->isSelected(ref);
  const bool invalid = !doc_->issuesOf(ref).empty();
  QPen pen(QColor(40, 40, 40), 0);
  pen.setCosmetic(true);
  if (invalid) pen = QPen(QColor(230, 0, 0), 3), pen.setCosmetic(true);
  if (selected) {
    pen.setColor(invalid ? QColor(230, 0, 0) : QColor(255, 140, 0));
    pen.setWidthF(3);
    pen.setStyle(Qt::DashLine);
  }
  const QPolygonF outline = polygon(item_outline(s, ref));
  switch (ref.kind) {
    case ItemKind::Waste: {
      auto* it = scene_.addPolygon(outline, pen, QBrush(qcolor(s.waste->color, 90)));
      tag(it, ref);
      it->setZValue(0);
      label(&scene_, "waste zone", mm(s.waste->min.x + 0.025, s.waste->max.y - 0.008),
            QColor(30, 50, 140), 8, true)
          ->setZValue(0.5);
      break;
    }
    case ItemKind::Zone: {
      const auto& z = s.zones[ref.index];
      auto* it = scene_.addPolygon(outline, pen, QBrush(qcolor(z.color, 200)));
      tag(it, ref);
      it->setZValue(1);
      auto* hatch =
          scene_.addPolygon(outline, Qt::NoPen, QBrush(QColor(60, 30, 10, 120), Qt::BDiagPattern));
      hatch->setZValue(1.1);
      hatch->setAcceptedMouseButtons(Qt::NoButton);
      hatch->setData(kRoleKind, -1);
      label(&scene_, QString::fromStdString(z.id), outline.boundingRect().center(),
            QColor(255, 255, 255), 8)
          ->setZValue(1.2);
      break;
    }
    case ItemKind::Stroke: {
      const auto& st = s.strokes[ref.index];
      QPainterPath p;
      for (std::size_t i = 0; i < st.points.size(); ++i) {
        const QPointF q = mm(st.points[i].x, st.points[i].y);
        i == 0 ? p.moveTo(q) : p.lineTo(q);
      }
      QPen ink(circuitColor(static_cast<int>(st.circuit), 255).darker(130), st.width * kMm,
               Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
      auto* it = scene_.addPath(p, ink);
      tag(it, ref);
      it->setZValue(2);
      break;
    }
    case ItemKind::Object: {
      const auto& o = s.objects[ref.index];
      // With "Plan after oracle" the circuits belong to the final layout: dim the present one.
      QColor fill = qcolor(o.color, plan_.planned && plan_.afterOracle ? 70 : 230);
      auto* it = scene_.addPolygon(outline, pen, QBrush(fill));
      tag(it, ref);
      it->setZValue(3 + o.z);
      QPen detail(fill.darker(170), 0);
      detail.setCosmetic(true);
      detail.setWidthF(1.5);
      const double L = ink::object_length(o);
      if (o.kind == ObjectKind::Prism) {
        auto* ridge = scene_.addLine(
            QLineF(mm(local(o.pose, -L / 2, 0)), mm(local(o.pose, L / 2, 0))), detail);
        ridge->setParentItem(it);
      } else if (o.kind == ObjectKind::Ramp) {
        const double d = o.deck_length / 2, hw = o.size.y / 2;
        QPolygonF deck;
        for (auto [u, v] : {std::pair{-d, -hw}, {d, -hw}, {d, hw}, {-d, hw}})
          deck << mm(local(o.pose, u, v));
        auto* dk = scene_.addPolygon(deck, detail, QBrush(fill.lighter(125)));
        dk->setParentItem(it);
        QPen ap(QColor(20, 20, 20), 0);
        ap.setCosmetic(true);
        ap.setWidthF(1.5);
        auto* ar = scene_.addPath(
            arrow(mm(local(o.pose, -L / 2 + 4e-3, 0)), mm(local(o.pose, L / 2 - 4e-3, 0)), 6), ap);
        ar->setParentItem(it);
      } else if (o.kind == ObjectKind::Cuboid && !o.movable) {
        // fixed objects: cross
        auto* x1 = scene_.addLine(QLineF(outline[0], outline[2]), detail);
        x1->setParentItem(it);
      }
      label(&scene_, QString::fromStdString(o.id), mm(o.pose.x, o.pose.y), QColor(10, 10, 10), 8)
          ->setZValue(3.5 + o.z);
      break;
    }
    case ItemKind::Electrode: {
      const auto& e = s.electrodes.bars[ref.index];
      auto* it = scene_.addPolygon(outline, pen, QBrush(qcolor(e.color)));
      tag(it, ref);
      it->setZValue(5);
      const bool pos = e.polarity == Polarity::Positive;
      // Polarity mark beside the bar, on the workspace side.
      const Vec2 tip = ink::electrode_tip(e, s.workspace);
      const double side = e.side == Side::Robot ? 1 : -1;
      auto* mark = label(&scene_, pos ? "+" : "\u2212",
                         mm(e.center.x + side * (e.width / 2 + 0.008), e.center.y),
                         pos ? QColor(200, 0, 0) : QColor(0, 0, 180), 14, true);
      mark->setZValue(5.5);
      auto* dot = scene_.addEllipse(QRectF(mm(tip) - QPointF(2, 2), QSizeF(4, 4)), Qt::NoPen,
                                    QBrush(QColor(0, 0, 0)));
      dot->setZValue(5.6);
      dot->setData(kRoleKind, -1);
      label(&scene_, QString(e.side == Side::Robot ? "robot" : "power") + (pos ? " +" : " \u2212"),
            mm(e.center.x, e.center.y - e.length / 2 - 0.007), QColor(60, 60, 60), 7)
          ->setZValue(5.5);
      break;
    }
  }
}

void SceneView::addPaths() {
  for (int c = 0; c < 2; ++c) {
    if (paths_[c].size() < 2) continue;
    QPainterPath p;
    for (std::size_t i = 0; i < paths_[c].size(); ++i) {
      const QPointF q = mm(paths_[c][i].x, paths_[c][i].y);
      i == 0 ? p.moveTo(q) : p.lineTo(q);
    }
    const double width = doc_->scene().ink.width * kMm;
    auto* it = scene_.addPath(
        p, QPen(circuitColor(c, 200), width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    it->setZValue(10);
    it->setData(kRoleKind, -1);
    it->setAcceptedMouseButtons(Qt::NoButton);
    const QPointF mid = p.pointAtPercent(0.5);
    label(&scene_, c == 0 ? "A" : "B", mid + QPointF(0, 9), circuitColor(c), 10, true)
        ->setZValue(10.5);
  }
  QPen ghost(QColor(40, 40, 40), 0, Qt::DashLine);
  ghost.setCosmetic(true);
  ghost.setWidthF(1.5);
  for (std::size_t i = 0; i < ghosts_.size(); ++i) {
    const QColor c = i < plan_.finalScene.objects.size()
                         ? qcolor(plan_.finalScene.objects[i].color, 200)
                         : QColor(150, 150, 150, 200);
    auto* it = scene_.addPolygon(polygon(ghosts_[i]), ghost, QBrush(c));
    it->setZValue(7);
    it->setToolTip("where the oracle leaves this object (the circuits are planned on this layout)");
    it->setData(kRoleKind, -1);
    it->setAcceptedMouseButtons(Qt::NoButton);
  }
}

QStringList SceneView::blockedLabels() const {
  QStringList out;
  for (QGraphicsItem* it : scene_.items())
    if (it->data(kRoleBlocked).isValid())
      if (auto* t = dynamic_cast<QGraphicsSimpleTextItem*>(it)) out << t->text();
  return out;
}

void SceneView::addBlocked() {
  // Why a circuit cannot be drawn, where the user looks: its electrodes ringed, what cuts it
  // outlined, a cross at the cut's narrowest place with the items named (core's diagnosis).
  const auto& s = doc_->scene();
  for (int c = 0; c < 2; ++c) {
    const ink::CircuitDiagnosis& d = plan_.diagnosis[c];
    if (!plan_.planned || plan_.plan.circuits[c].feasible || !d.has_cut) continue;
    const ink::CircuitId id = c == 0 ? ink::CircuitId::A : ink::CircuitId::B;
    const QColor col = c == 0 ? QColor(200, 30, 30) : QColor(30, 60, 200);
    QPen pen(col, 0, Qt::DashLine);
    pen.setCosmetic(true);
    pen.setWidthF(2.5);
    auto add = [&](QGraphicsItem* it) {
      it->setZValue(9);
      it->setData(kRoleKind, -1);
      it->setAcceptedMouseButtons(Qt::NoButton);
    };
    for (const auto& e : s.electrodes.bars)
      if (e.polarity == ink::circuit_polarity(id)) {
        const Vec2 t = ink::electrode_tip(e, s.workspace);
        add(scene_.addEllipse(QRectF(mm(t) - QPointF(12, 12), QSizeF(24, 24)), pen));
      }
    QStringList names;
    for (const auto& b : d.blocked_by) {
      names << QString::fromStdString(b.text());
      std::vector<Vec2> outline;
      if (b.kind == ink::BlockingItem::Kind::Object) {
        const int i = s.find_object(b.id);
        if (i >= 0) outline = item_outline(s, {ItemKind::Object, i});
      } else if (b.kind == ink::BlockingItem::Kind::Zone) {
        for (std::size_t z = 0; z < s.zones.size(); ++z)
          if (s.zones[z].id == b.id) outline = item_outline(s, {ItemKind::Zone, int(z)});
      }
      if (!outline.empty()) add(scene_.addPolygon(polygon(outline), pen));
    }
    QPen cross(col, 0);
    cross.setCosmetic(true);
    cross.setWidthF(3);
    const QPointF at = mm(d.cut);
    add(scene_.addLine(QLineF(at - QPointF(8, 8), at + QPointF(8, 8)), cross));
    add(scene_.addLine(QLineF(at - QPointF(8, -8), at + QPointF(8, -8)), cross));
    auto* t = label(&scene_, QString("%1 cut here by %2").arg(c == 0 ? "A" : "B", names.join(", ")),
                    at + QPointF(10, 10), col, 9, true);
    t->setZValue(9.5);
    t->setData(kRoleKind, -1);
    t->setData(kRoleBlocked, c);
  }
}

void SceneView::addOracle() {
  const auto& s = doc_->scene();
  QPen pen(QColor(120, 0, 160), 0, Qt::DashLine);
  pen.setCosmetic(true);
  pen.setWidthF(2);
  int step = 1;
  for (const auto& a : s.task.oracle) {
    const int i = s.find_object(a.object);
    if (i < 0) continue;
    const auto& o = s.objects[i];
    auto* ar = scene_.addPath(arrow(mm(o.pose.x, o.pose.y), mm(a.place.x, a.place.y), 10), pen);
    ar->setZValue(8);
    ar->setData(kRoleKind, -1);
    ar->setAcceptedMouseButtons(Qt::NoButton);
    Object moved = o;
    moved.pose = a.place;
    const auto c = ink::object_corners(moved);
    QPen ghost(QColor(120, 0, 160), 0, Qt::DotLine);
    ghost.setCosmetic(true);
    auto* g = scene_.addPolygon(polygon({c.begin(), c.end()}), ghost);
    g->setZValue(8);
    g->setData(kRoleKind, -1);
    g->setAcceptedMouseButtons(Qt::NoButton);
    label(&scene_, QString::number(step++), mm(a.place.x, a.place.y), QColor(120, 0, 160), 10, true)
        ->setZValue(8.5);
  }
}

void SceneView::addHandle() {
  const auto& sel = doc_->selection();
  if (sel.size() != 1) return;
  const ItemRef r = sel.front();
  if (r.kind == ItemKind::Waste || r.kind == ItemKind::Stroke) return;
  const auto& s = doc_->scene();
  double extent = 0;
  const Vec2 c = item_position(s, r);
  for (const auto& p : item_outline(s, r))
    extent = std::max(extent, std::hypot(p.x - c.x, p.y - c.y));
  const double yaw = item_yaw(s, r);
  const Vec2 h = local({c.x, c.y, yaw}, 0, extent + 0.012);
  QPen pen(QColor(255, 140, 0), 0);
  pen.setCosmetic(true);
  pen.setWidthF(2);
  auto* line = scene_.addLine(QLineF(mm(c), mm(h)), pen);
  line->setZValue(20);
  line->setData(kRoleKind, -1);
  auto* knob = scene_.addEllipse(QRectF(mm(h) - QPointF(4, 4), QSizeF(8, 8)), pen,
                                 QBrush(QColor(255, 220, 150)));
  knob->setZValue(21);
  knob->setData(kRoleKind, -1);
  knob->setData(kRoleHandle, true);
  knob->setToolTip("Drag to rotate (Q/E: 15 degrees, Shift: 1 degree)");
}

bool SceneView::hitTest(const QPoint& p, ItemRef* ref, bool* handle) const {
  *handle = false;
  const QRect r(p - QPoint(3, 3), QSize(7, 7));
  for (QGraphicsItem* it : items(r)) {
    if (it->data(kRoleHandle).toBool()) {
      *handle = true;
      return true;
    }
  }
  for (QGraphicsItem* it : items(p)) {
    QGraphicsItem* top = it;
    while (top->parentItem()) top = top->parentItem();
    const QVariant k = top->data(kRoleKind);
    if (!k.isValid() || k.toInt() < 0) continue;
    *ref = {static_cast<ItemKind>(k.toInt()), top->data(kRoleIndex).toInt()};
    if (ref->kind == ItemKind::Stroke) continue;  // ink is selected from the validation list
    return true;
  }
  return false;
}

void SceneView::mousePressEvent(QMouseEvent* e) {
  if (rebuildQueued_) rebuild();  // hit-test what the document holds now
  setFocus();
  pressView_ = e->pos();
  pressScene_ = mapToScene(e->pos());
  if (e->button() == Qt::MiddleButton || e->button() == Qt::RightButton) {
    gesture_ = Gesture::Pan;
    return;
  }
  if (e->button() != Qt::LeftButton) return;
  ItemRef ref;
  bool handle = false;
  const bool hit = hitTest(e->pos(), &ref, &handle);
  const bool ctrl = e->modifiers() & Qt::ControlModifier;
  pressSceneSpec_ = doc_->scene();
  if (handle) {
    gesture_ = Gesture::Rotate;
    dragItems_ = doc_->selectedItems();
    anchor_ = item_position(pressSceneSpec_, dragItems_.front());
    anchorYaw_ = item_yaw(pressSceneSpec_, dragItems_.front());
    mergeKey_ = doc_->newMergeKey();
    return;
  }
  if (hit) {
    QList<ItemRef> sel = doc_->selection();
    if (ctrl) {
      sel.contains(ref) ? (void)sel.removeAll(ref) : sel.push_back(ref);
      doc_->setSelection(sel);
      gesture_ = Gesture::None;
      return;
    }
    if (!sel.contains(ref)) doc_->setSelection({ref});
    gesture_ = Gesture::Move;
    dragItems_ = doc_->selectedItems();
    anchor_ = item_position(pressSceneSpec_, ref);
    mergeKey_ = doc_->newMergeKey();
    return;
  }
  gesture_ = Gesture::Band;
  bandBase_ = ctrl ? doc_->selection() : QList<ItemRef>{};
  if (!ctrl) doc_->setSelection({});
  band_->setGeometry(QRect(pressView_, QSize()));
  band_->show();
}

void SceneView::mouseMoveEvent(QMouseEvent* e) {
  const Vec2 w = worldPoint(e->pos());
  emit cursorMoved(w.x, w.y);
  const QPointF now = mapToScene(e->pos());
  switch (gesture_) {
    case Gesture::Move: {
      double dx = (now.x() - pressScene_.x()) / kMm, dy = (now.y() - pressScene_.y()) / kMm;
      if (snap_) {
        dx = std::round((anchor_.x + dx) / kSnapStep) * kSnapStep - anchor_.x;
        dy = std::round((anchor_.y + dy) / kSnapStep) * kSnapStep - anchor_.y;
      }
      doc_->edit("Move", move_items(pressSceneSpec_, dragItems_, dx, dy), mergeKey_);
      break;
    }
    case Gesture::Rotate: {
      const double a0 =
          std::atan2(pressScene_.y() / kMm - anchor_.y, pressScene_.x() / kMm - anchor_.x);
      const double a1 = std::atan2(now.y() / kMm - anchor_.y, now.x() / kMm - anchor_.x);
      double d = a1 - a0;
      if (snap_) {
        const double step = M_PI / 12;
        d = std::round((anchorYaw_ + d) / step) * step - anchorYaw_;
      }
      doc_->edit("Rotate", rotate_items(pressSceneSpec_, dragItems_, d), mergeKey_);
      break;
    }
    case Gesture::Band: {
      const QRect r = QRect(pressView_, e->pos()).normalized();
      band_->setGeometry(r);
      QList<ItemRef> sel = bandBase_;
      const QPolygonF area = mapToScene(r);
      for (const auto& ref : all_items(doc_->scene())) {
        const QPolygonF poly = polygon(item_outline(doc_->scene(), ref));
        bool inside = !poly.isEmpty();
        for (const QPointF& p : poly) inside &= area.containsPoint(p, Qt::OddEvenFill);
        if (inside && !sel.contains(ref)) sel.push_back(ref);
      }
      doc_->setSelection(sel);
      break;
    }
    case Gesture::Pan: {
      const QPoint d = e->pos() - pressView_;
      pressView_ = e->pos();
      horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
      verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
      break;
    }
    case Gesture::None:
      break;
  }
}

void SceneView::mouseReleaseEvent(QMouseEvent*) {
  if (gesture_ == Gesture::Band) band_->hide();
  gesture_ = Gesture::None;
  mergeKey_ = 0;
}

void SceneView::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  const double current = transform().m11();
  if ((current < 0.2 && f < 1) || (current > 40 && f > 1)) return;
  scale(f, f);
  fitted_ = true;
  viewport()->update();
}

void SceneView::nudge(double dx, double dy, bool repeat) {
  if (doc_->selection().isEmpty()) return;
  if (!repeat || keyMergeKey_ == 0) keyMergeKey_ = doc_->newMergeKey();
  doc_->edit("Nudge", move_items(doc_->scene(), doc_->selectedItems(), dx, dy), keyMergeKey_);
}

void SceneView::rotateBy(double dyaw, bool repeat) {
  if (doc_->selection().isEmpty()) return;
  if (!repeat || keyMergeKey_ == 0) keyMergeKey_ = doc_->newMergeKey();
  doc_->edit("Rotate", rotate_items(doc_->scene(), doc_->selectedItems(), dyaw), keyMergeKey_);
}

void SceneView::keyPressEvent(QKeyEvent* e) {
  const bool shift = e->modifiers() & Qt::ShiftModifier;
  const double step = shift ? 0.010 : 0.001;
  const double deg = (shift ? 1.0 : 15.0) * M_PI / 180;
  const bool rep = e->isAutoRepeat();
  switch (e->key()) {
    case Qt::Key_Left:
      return nudge(-step, 0, rep);
    case Qt::Key_Right:
      return nudge(step, 0, rep);
    case Qt::Key_Up:
      return nudge(0, step, rep);
    case Qt::Key_Down:
      return nudge(0, -step, rep);
    case Qt::Key_Q:
      return rotateBy(deg, rep);
    case Qt::Key_E:
      return rotateBy(-deg, rep);
    case Qt::Key_Escape:
      doc_->setSelection({});
      return;
    default:
      QGraphicsView::keyPressEvent(e);
  }
}

void SceneView::scrollContentsBy(int dx, int dy) {
  QGraphicsView::scrollContentsBy(dx, dy);
  viewport()->update();  // the rulers stay put while the content scrolls
}

void SceneView::resizeEvent(QResizeEvent* e) {
  QGraphicsView::resizeEvent(e);
  if (!fitted_ || transform().m11() < 0.3) fitWorkspace(), fitted_ = false;
}

void SceneView::showEvent(QShowEvent* e) {
  QGraphicsView::showEvent(e);
  if (!fitted_) fitWorkspace(), fitted_ = false;
}

void SceneView::drawBackground(QPainter* p, const QRectF& rect) {
  p->setRenderHint(QPainter::Antialiasing, false);
  p->fillRect(rect, QColor(225, 225, 228));
  const auto& ws = doc_->scene().workspace;
  const QRectF table(0, 0, ws.size_x * kMm, ws.size_y * kMm);
  p->fillRect(table, QColor(250, 250, 245));
  const double pxPerMm = std::abs(transform().m11());
  auto lines = [&](double step, QColor c) {
    if (step * pxPerMm < 4) return;
    QPen pen(c, 0);
    pen.setCosmetic(true);
    p->setPen(pen);
    const QRectF r = rect.intersected(table);
    for (double x = std::ceil(r.left() / step) * step; x <= r.right(); x += step)
      p->drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    for (double y = std::ceil(r.top() / step) * step; y <= r.bottom(); y += step)
      p->drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
  };
  lines(1, QColor(238, 238, 232));
  lines(10, QColor(215, 215, 205));
  lines(50, QColor(180, 180, 170));
  QPen edge(QColor(90, 90, 90), 0);
  edge.setCosmetic(true);
  edge.setWidthF(1.5);
  p->setPen(edge);
  p->drawRect(table);
}

void SceneView::drawForeground(QPainter* p, const QRectF&) {
  // Rulers live in the viewport margins: paint them on the view widget itself.
  p->save();
  p->resetTransform();
  p->setRenderHint(QPainter::Antialiasing, false);
  const double pxPerMm = std::abs(transform().m11());
  double major = 10;
  for (double m : {10.0, 20.0, 50.0, 100.0, 200.0})
    if (m * pxPerMm >= 45) {
      major = m;
      break;
    } else {
      major = m;
    }
  // Thin in-view rulers along the top and left edges of the viewport.
  const QRect vr = viewport()->rect();
  p->fillRect(QRect(0, 0, vr.width(), kRuler - 4), QColor(245, 245, 245, 230));
  p->fillRect(QRect(0, 0, kRuler + 8, vr.height()), QColor(245, 245, 245, 230));
  QFont f = font();
  f.setPointSize(7);
  p->setFont(f);
  p->setPen(QColor(60, 60, 60));
  const Vec2 w0 = worldPoint(QPoint(0, vr.height())), w1 = worldPoint(QPoint(vr.width(), 0));
  for (double x = std::floor(w0.x * kMm / major) * major; x <= w1.x * kMm; x += major / 5) {
    const int px = mapFromScene(QPointF(x, 0)).x();
    const bool big = std::fmod(std::abs(x) + 1e-6, major) < 1e-3;
    p->drawLine(px, kRuler - 4, px, kRuler - (big ? 12 : 8));
    if (big && px > kRuler + 8) p->drawText(px + 2, 9, QString::number(x, 'f', 0));
  }
  for (double y = std::floor(w0.y * kMm / major) * major; y <= w1.y * kMm; y += major / 5) {
    const int py = mapFromScene(QPointF(0, y)).y();
    const bool big = std::fmod(std::abs(y) + 1e-6, major) < 1e-3;
    p->drawLine(kRuler + 8, py, kRuler + 8 - (big ? 8 : 4), py);
    if (big && py > kRuler)
      p->drawText(QRect(0, py - 6, kRuler + 6, 12), Qt::AlignLeft, QString::number(y, 'f', 0));
  }
  p->drawText(QRect(0, 0, kRuler + 8, kRuler - 4), Qt::AlignCenter, "mm");
  p->restore();
}

}  // namespace ink::widgets
