#include "widgets/properties_panel.h"

#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QVBoxLayout>
#include <cmath>

#include "core/scene/scene_parameters.h"
#include "widgets/number_field.h"

namespace ink::widgets {
namespace {

using U = PropertyField::Unit;
constexpr double kDeg = M_PI / 180;

double scaleOf(U u) {
  return u == U::Millimetre ? 1000.0 : u == U::Degree ? 1 / kDeg : 1.0;
}

template <class Get, class Set>
PropertyField field(QString key, QString label, U unit, double lo, double hi, Get g, Set s) {
  PropertyField f;
  f.key = std::move(key);
  f.label = std::move(label);
  f.unit = unit;
  f.min = lo;
  f.max = hi;
  f.get = g;
  f.set = s;
  return f;
}

U unitOf(ink::ParameterUnit u) {
  return u == ink::ParameterUnit::Length  ? U::Millimetre
         : u == ink::ParameterUnit::Angle ? U::Degree
                                          : U::Plain;
}

/// The fields of core's declaration `params` (scene_parameters.h) of the item `at(scene, ref)`
/// returns: key, label, unit and range as validation has them.
template <class Item, class At>
void add_declared(std::vector<PropertyField>& f,
                  const std::vector<ink::ItemParameter<Item>>& params, At at) {
  for (const ink::ItemParameter<Item>& p : params) {
    const U unit = unitOf(p.unit);
    const double k = scaleOf(unit);
    PropertyField pf = field(
        p.key, p.label, unit, p.min * k, p.max * k,
        [get = p.get, at](const ink::Scene& s, const ItemRef& r) { return get(at(s, r)); },
        [set = p.set, at](ink::Scene& s, const ItemRef& r, double v) { set(at(s, r), v); });
    pf.minExclusive = !p.min_inclusive;
    f.push_back(std::move(pf));
  }
}

}  // namespace

std::vector<PropertyField> fields_of(const ink::Scene& scene, const ItemRef* item) {
  std::vector<PropertyField> f;
  if (!item) {
    f.push_back(field(
        "inverted", "inverted electrodes", U::Bool, 0, 1,
        [](const ink::Scene& s, const ItemRef&) { return s.electrodes.inverted ? 1.0 : 0.0; },
        [](ink::Scene& s, const ItemRef&, double v) {
          // Inverting swaps the places of the two power bars (the rest stays).
          if ((v != 0) != s.electrodes.inverted) {
            ink::Electrode* p[2] = {nullptr, nullptr};
            for (auto& e : s.electrodes.bars)
              if (e.side == ink::Side::Power) p[e.polarity == ink::Polarity::Positive ? 0 : 1] = &e;
            if (p[0] && p[1]) {
              std::swap(p[0]->center, p[1]->center);
              std::swap(p[0]->yaw, p[1]->yaw);
            }
          }
          s.electrodes.inverted = v != 0;
        }));
    // The scene-wide numbers as core declares them (scene_parameters.h): one range for the
    // dock and for validation.
    for (const ink::SceneParameter& p : ink::scene_parameters()) {
      const U unit = unitOf(p.unit);
      const double k = scaleOf(unit);
      PropertyField pf = field(
          p.key, p.label, unit, p.min * k, p.max * k,
          [get = p.get](const ink::Scene& s, const ItemRef&) { return get(s); },
          [set = p.set](ink::Scene& s, const ItemRef&, double v) { set(s, v); });
      pf.minExclusive = !p.min_inclusive;
      f.push_back(std::move(pf));
    }
    return f;
  }
  const ItemRef r = *item;
  if (!item_exists(scene, r)) return f;
  switch (r.kind) {
    case ItemKind::Object:
      add_declared(
          f, ink::object_parameters(scene.objects[r.index].kind),
          [](auto& s, const ItemRef& r) -> auto& { return s.objects[r.index]; });
      f.push_back(field(
          "movable", "movable", U::Bool, 0, 1,
          [](const ink::Scene& s, const ItemRef& r) {
            return s.objects[r.index].movable ? 1.0 : 0.0;
          },
          [](ink::Scene& s, const ItemRef& r, double v) { s.objects[r.index].movable = v != 0; }));
      break;
    case ItemKind::Zone:
      if (scene.zones[r.index].shape == ZoneShape::Rect) {
        add_declared(
            f, ink::rect_zone_parameters(),
            [](auto& s, const ItemRef& r) -> auto& { return s.zones[r.index]; });
      } else {
        // A polygon moves as a whole: its centroid, in the range of a zone's centre.
        for (const ink::ItemParameter<ink::ForbiddenZone>& p : ink::rect_zone_parameters()) {
          const std::string key = p.key;
          if (key != "x" && key != "y") continue;
          const bool isX = key == "x";
          f.push_back(field(
              p.key, QString("centroid ") + p.key, U::Millimetre, p.min * 1000, p.max * 1000,
              [isX](const ink::Scene& s, const ItemRef& r) {
                const Vec2 c = item_position(s, r);
                return isX ? c.x : c.y;
              },
              [isX](ink::Scene& s, const ItemRef& r, double v) {
                const Vec2 c = item_position(s, r);
                s = move_items(s, {r}, isX ? v - c.x : 0, isX ? 0 : v - c.y);
              }));
        }
      }
      break;
    case ItemKind::Electrode:
      add_declared(
          f, ink::electrode_parameters(),
          [](auto& s, const ItemRef& r) -> auto& { return s.electrodes.bars[r.index]; });
      break;
    case ItemKind::Waste:
      add_declared(
          f, ink::waste_parameters(), [](auto& s, const ItemRef&) -> auto& { return *s.waste; });
      break;
    case ItemKind::Stroke:
      add_declared(
          f, ink::stroke_parameters(),
          [](auto& s, const ItemRef& r) -> auto& { return s.strokes[r.index]; });
      break;
  }
  return f;
}

PropertiesPanel::PropertiesPanel(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(4, 4, 4, 4);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  QFont bold = title_->font();
  bold.setBold(true);
  title_->setFont(bold);
  outer->addWidget(title_);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* inner = new QWidget(scroll);
  auto* iv = new QVBoxLayout(inner);
  iv->setContentsMargins(0, 0, 0, 0);
  // The description scrolls with the fields: a long one must not make the dock (and the
  // window) taller.
  description_ = new QLabel(inner);
  description_->setWordWrap(true);
  description_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  iv->addWidget(description_);
  auto* fields = new QWidget(inner);
  form_ = new QFormLayout(fields);
  form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  iv->addWidget(fields);
  iv->addStretch(1);
  scroll->setWidget(inner);
  outer->addWidget(scroll, 1);
  problems_ = new QLabel(this);
  problems_->setWordWrap(true);
  problems_->setStyleSheet("color:#842029;");
  problems_->hide();
  outer->addWidget(problems_);
  connect(doc_, &SceneDocument::selectionChanged, this, &PropertiesPanel::rebuild);
  connect(doc_, &SceneDocument::changed, this, &PropertiesPanel::rebuild);
  rebuild();
}

QStringList PropertiesPanel::shownKeys() const {
  QStringList k;
  for (const auto& f : fields_) k << f.key;
  return k;
}

bool PropertiesPanel::applyValue(const QString& key, double displayValue) {
  // Only the fields shown (those every selected item has) can be edited.
  if (std::none_of(fields_.begin(), fields_.end(),
                   [&](const PropertyField& f) { return f.key == key; }))
    return false;
  ink::Scene s = doc_->scene();
  bool any = false;
  const auto sel = doc_->selectedItems();
  auto applyTo = [&](const ItemRef* r) {
    for (const auto& f : fields_of(s, r))
      if (f.key == key) {
        const double v = f.unit == U::Bool ? displayValue : displayValue / scaleOf(f.unit);
        f.set(s, r ? *r : ItemRef{}, v);
        any = true;
      }
  };
  if (sel.empty()) {
    applyTo(nullptr);
  } else {
    for (const auto& r : sel) applyTo(&r);
  }
  if (any) doc_->edit("Set " + key, s);
  return any;
}

void PropertiesPanel::rebuild() {
  const ink::Scene& s = doc_->scene();
  const auto sel = doc_->selectedItems();
  // The scene's description (what the task is about) with its parameters.
  description_->setText(QString::fromStdString(s.description));
  description_->setVisible(sel.empty() && !s.description.empty());
  // Common fields: those of the first item whose key every selected item has.
  std::vector<PropertyField> common;
  if (sel.empty()) {
    common = fields_of(s, nullptr);
    title_->setText(QString("Scene \"%1\" (nothing selected)").arg(QString::fromStdString(s.name)));
  } else {
    common = fields_of(s, &sel.front());
    for (std::size_t i = 1; i < sel.size(); ++i) {
      const auto other = fields_of(s, &sel[i]);
      common.erase(std::remove_if(common.begin(), common.end(),
                                  [&](const PropertyField& f) {
                                    return std::none_of(
                                        other.begin(), other.end(),
                                        [&](const PropertyField& g) { return g.key == f.key; });
                                  }),
                   common.end());
    }
    title_->setText(sel.size() == 1 ? QString::fromStdString(item_name(s, sel.front()))
                                    : QString("%1 items selected: common fields").arg(sel.size()));
  }
  QString key;
  for (const auto& f : common) key += f.key + "|";
  key += QString::number(sel.size());
  if (!sel.empty()) key += QString::number(int(sel.front().kind));
  if (key == layoutKey_) {
    fields_ = common;
    refresh();
    return;
  }
  layoutKey_ = key;
  while (form_->rowCount() > 0) form_->removeRow(0);
  editors_.clear();
  fields_ = common;
  if (!sel.empty() && sel.front().kind == ItemKind::Object && sel.size() == 1)
    form_->addRow("id", new QLabel(QString::fromStdString(s.objects[sel.front().index].id)));
  for (const auto& f : fields_) {
    const QString k = f.key;
    if (f.unit == U::Bool) {
      auto* cb = new QCheckBox;
      connect(cb, &QCheckBox::toggled, this, [this, k](bool on) { applyValue(k, on ? 1 : 0); });
      form_->addRow(f.label, cb);
      editors_.push_back(cb);
      continue;
    }
    auto* nf = new NumberField;
    nf->setObjectName(k);
    if (f.unit == U::Degree)
      nf->setRange(-360, 360);
    else
      nf->setRange(f.min, f.max, f.minExclusive);
    nf->setDecimals(f.unit == U::Plain ? 3 : 2);
    nf->setSingleStep(f.unit == U::Degree ? 15 : f.unit == U::Millimetre ? 1 : 0.05);
    const QString unit = f.unit == U::Millimetre ? "mm" : f.unit == U::Degree ? "\u00b0" : "";
    nf->setUnit(unit);
    connect(nf, &NumberField::valueEntered, this, [this, k](double v) { applyValue(k, v); });
    const QString label = f.label;
    connect(nf, &NumberField::problemChanged, this, [this] { showProblems(); });
    QWidget* row = nf;
    if (!unit.isEmpty()) {
      row = new QWidget;
      auto* h = new QHBoxLayout(row);
      h->setContentsMargins(0, 0, 0, 0);
      h->addWidget(nf, 1);
      h->addWidget(new QLabel(unit));
    }
    form_->addRow(label, row);
    editors_.push_back(nf);
  }
  showProblems();
  refresh();
}

void PropertiesPanel::showProblems() {
  QStringList lines;
  for (std::size_t i = 0; i < fields_.size() && i < editors_.size(); ++i)
    if (auto* nf = qobject_cast<NumberField*>(editors_[i]); nf && !nf->problem().isEmpty())
      lines << tr("%1: %2 - not applied").arg(fields_[i].label, nf->problem());
  problems_->setText(lines.join('\n'));
  problems_->setVisible(!lines.isEmpty());
}

QString PropertiesPanel::descriptionText() const {
  return description_->isVisibleTo(const_cast<PropertiesPanel*>(this)) ? description_->text()
                                                                       : QString();
}

QString PropertiesPanel::problemText() const {
  return problems_->text();
}

void PropertiesPanel::refresh() {
  const ink::Scene& s = doc_->scene();
  const auto sel = doc_->selectedItems();
  for (std::size_t i = 0; i < fields_.size() && i < editors_.size(); ++i) {
    const auto& f = fields_[i];
    const double v = f.get(s, sel.empty() ? ItemRef{} : sel.front());
    if (auto* cb = qobject_cast<QCheckBox*>(editors_[i])) {
      QSignalBlocker b(cb);
      cb->setChecked(v != 0);
    } else if (auto* nf = qobject_cast<NumberField*>(editors_[i])) {
      if (!nf->problem().isEmpty()) continue;  // the invalid entry stays shown until fixed
      nf->setValue(v * scaleOf(f.unit));
    }
  }
}

}  // namespace ink::widgets
