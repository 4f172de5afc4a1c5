#include "ParamEditors.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

namespace skg {

namespace {

QHBoxLayout* row(QWidget* w) {
  auto* l = new QHBoxLayout(w);
  l->setContentsMargins(0, 0, 0, 0);
  l->setSpacing(4);
  return l;
}

// A spin box's size hint fits its widest possible text (-1000000.0000 for an
// open range), which made an inspector row wider than its dock. It may shrink
// to what a typical value needs and shares the row's width with the others.
void compact(QAbstractSpinBox* box) {
  box->setMinimumWidth(box->fontMetrics().horizontalAdvance("-0.00000") + 24);
  box->setSizePolicy(QSizePolicy::Ignored, box->sizePolicy().verticalPolicy());
}

class BoolEditor final : public ParamEditor {
public:
  BoolEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), box_(new QCheckBox(this)) {
    row(this)->addWidget(box_);
    connect(box_, &QCheckBox::toggled, this, [this](bool on) { Q_EMIT edited(ParamValue(on), false); });
  }
  void setValue(const ParamValue& v) override {
    QSignalBlocker b(box_);
    box_->setChecked(std::get<bool>(v));
  }

private:
  QCheckBox* box_;
};

// Ranged numbers: a slider for gestures, a field for exact values. Very wide
// ranges (> 1000x from a positive minimum) are mapped logarithmically.
class NumberEditor final : public ParamEditor {
public:
  NumberEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), slider_(new QSlider(Qt::Horizontal, this)) {
    isInt_ = s.type == ParamType::Int;
    lo_ = s.min.value_or(isInt_ ? -1e9 : -1e6);
    hi_ = s.max.value_or(isInt_ ? 1e9 : 1e6);
    log_ = lo_ > 0 && hi_ / lo_ > 1000;
    auto* l = row(this);
    slider_->setRange(0, 1000);
    l->addWidget(slider_, 3);
    if (isInt_) {
      auto* spin = new QSpinBox(this);
      spin->setRange(int(std::max(lo_, -2e9)), int(std::min(hi_, 2e9)));
      compact(spin);
      field_ = spin;
      connect(spin, &QSpinBox::valueChanged, this, [this](int v) { fieldEdited(v); });
    } else {
      auto* spin = new QDoubleSpinBox(this);
      spin->setRange(lo_, hi_);
      spin->setDecimals(4);
      spin->setSingleStep(std::max(1e-4, (hi_ - lo_) / 200.0));
      compact(spin);
      field_ = spin;
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this](double v) { fieldEdited(v); });
    }
    field_->setObjectName("field");
    connect(field_, &QAbstractSpinBox::editingFinished, this, &ParamEditor::gestureEnded);
    slider_->setObjectName("slider");
    l->addWidget(field_, 2);
    connect(slider_, &QSlider::valueChanged, this, [this](int pos) {
      const double v = fromSlider(pos);
      setField(v);
      Q_EMIT edited(value(v), slider_->isSliderDown());
    });
    connect(slider_, &QSlider::sliderReleased, this, [this] {
      Q_EMIT edited(value(fromSlider(slider_->value())), false);
      Q_EMIT gestureEnded();
    });
  }
  void setValue(const ParamValue& v) override {
    const double d = isInt_ ? double(std::get<std::int64_t>(v)) : std::get<double>(v);
    setField(d);
    QSignalBlocker b(slider_);
    slider_->setValue(toSlider(d));
  }

private:
  ParamValue value(double v) const {
    if (isInt_) return ParamValue(std::int64_t(std::llround(v)));
    return ParamValue(v);
  }
  // Typing commits at every keystroke ("2", then "2.5"); while the field has
  // focus those commits are one gesture, one undo step, ended by Enter or
  // leaving the field (editingFinished).
  void fieldEdited(double v) {
    QSignalBlocker b(slider_);
    slider_->setValue(toSlider(v));
    Q_EMIT edited(value(v), field_->hasFocus());
  }
  void setField(double v) {
    // The model echoing a value typed here: leave the text alone. setValue
    // would reformat it ("2" -> "2.0000", cursor at the end) between
    // keystrokes, so typing "2.5" ended at 2.
    if (field_->hasFocus()) {
      if (auto* i = qobject_cast<QSpinBox*>(field_); i && i->value() == int(std::llround(v))) return;
      if (auto* d = qobject_cast<QDoubleSpinBox*>(field_); d && d->value() == d->valueFromText(d->textFromValue(v))) return;
    }
    QSignalBlocker b(field_);
    if (auto* i = qobject_cast<QSpinBox*>(field_)) i->setValue(int(std::llround(v)));
    else static_cast<QDoubleSpinBox*>(field_)->setValue(v);
  }
  // The slider spans the declared range, or a sensible window of an open one.
  double sliderLo() const { return spec_.min ? lo_ : std::min(0.0, lo_); }
  double sliderHi() const { return spec_.max ? hi_ : sliderLo() + 100.0; }
  int toSlider(double v) const {
    const double a = sliderLo(), b = sliderHi();
    const double t = log_ ? std::log(std::max(v, a) / a) / std::log(b / a) : (v - a) / (b - a);
    return int(std::lround(std::clamp(t, 0.0, 1.0) * 1000));
  }
  double fromSlider(int pos) const {
    const double a = sliderLo(), b = sliderHi(), t = pos / 1000.0;
    return log_ ? a * std::pow(b / a, t) : a + t * (b - a);
  }
  QSlider* slider_;
  QAbstractSpinBox* field_ = nullptr;
  bool isInt_ = false, log_ = false;
  double lo_ = 0, hi_ = 1;
};

class EnumEditor final : public ParamEditor {
public:
  EnumEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), combo_(new QComboBox(this)) {
    for (const auto& o : s.options) combo_->addItem(QString::fromStdString(o));
    row(this)->addWidget(combo_);
    connect(combo_, &QComboBox::currentTextChanged, this,
            [this](const QString& t) { Q_EMIT edited(ParamValue(t.toStdString()), false); });
  }
  void setValue(const ParamValue& v) override {
    QSignalBlocker b(combo_);
    combo_->setCurrentText(QString::fromStdString(std::get<std::string>(v)));
  }

private:
  QComboBox* combo_;
};

class TextEditor final : public ParamEditor {
public:
  TextEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), line_(new QLineEdit(this)) {
    auto* l = row(this);
    l->addWidget(line_);
    connect(line_, &QLineEdit::editingFinished, this, [this] { Q_EMIT edited(ParamValue(line_->text().toStdString()), false); });
    if (s.type == ParamType::FilePath) {
      auto* browse = new QToolButton(this);
      browse->setText("…");
      browse->setToolTip("Choose a file");
      l->addWidget(browse);
      connect(browse, &QToolButton::clicked, this, [this] { pick(); });
    }
  }
  void setValue(const ParamValue& v) override {
    QSignalBlocker b(line_);
    line_->setText(QString::fromStdString(std::get<std::string>(v)));
  }

private:
  void pick() {
    const QString filter = QString::fromStdString(spec_.fileFilter);
    QString path;
    switch (spec_.fileRole) {
      case FileRole::Read: path = QFileDialog::getOpenFileName(this, "Open", line_->text(), filter); break;
      case FileRole::ReadFolder: path = QFileDialog::getExistingDirectory(this, "Folder", line_->text()); break;
      case FileRole::Write: path = QFileDialog::getSaveFileName(this, "Write to", line_->text(), filter); break;
    }
    if (path.isEmpty()) return;
    line_->setText(path);
    Q_EMIT edited(ParamValue(path.toStdString()), false);
  }
  QLineEdit* line_;
};

class ColorEditor final : public ParamEditor {
public:
  ColorEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), button_(new QPushButton(this)) {
    row(this)->addWidget(button_);
    connect(button_, &QPushButton::clicked, this, [this] {
      const QColor c = QColorDialog::getColor(QColor::fromRgbF(float(value_.r), float(value_.g), float(value_.b), float(value_.a)),
                                              this, "Colour (linear)", QColorDialog::ShowAlphaChannel);
      if (!c.isValid()) return;
      value_ = {c.redF(), c.greenF(), c.blueF(), c.alphaF()};
      show(value_);
      Q_EMIT edited(ParamValue(value_), false);
    });
  }
  void setValue(const ParamValue& v) override {
    value_ = std::get<glm::dvec4>(v);
    show(value_);
  }

private:
  void show(glm::dvec4 c) {
    const QColor q = QColor::fromRgbF(float(std::clamp(c.r, 0.0, 1.0)), float(std::clamp(c.g, 0.0, 1.0)), float(std::clamp(c.b, 0.0, 1.0)));
    button_->setText(QString("%1, %2, %3").arg(c.r, 0, 'f', 3).arg(c.g, 0, 'f', 3).arg(c.b, 0, 'f', 3));
    button_->setStyleSheet(QString("background:%1; color:%2").arg(q.name(), q.lightnessF() > 0.5 ? "black" : "white"));
  }
  QPushButton* button_;
  glm::dvec4 value_{1.0};
};

class VectorEditor final : public ParamEditor {
public:
  VectorEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p) {
    const int n = s.type == ParamType::Vec2 ? 2 : 3;
    auto* l = row(this);
    for (int i = 0; i < n; ++i) {
      auto* f = new QDoubleSpinBox(this);
      f->setRange(-1e6, 1e6);
      f->setDecimals(4);
      f->setSingleStep(0.01);
      compact(f);
      l->addWidget(f);
      fields_.push_back(f);
      connect(f, &QDoubleSpinBox::valueChanged, this, [this] { Q_EMIT edited(current(), false); });
    }
  }
  void setValue(const ParamValue& v) override {
    std::vector<double> c;
    if (const auto* v2 = std::get_if<glm::dvec2>(&v)) c = {v2->x, v2->y};
    else if (const auto* v3 = std::get_if<glm::dvec3>(&v)) c = {v3->x, v3->y, v3->z};
    for (std::size_t i = 0; i < fields_.size() && i < c.size(); ++i) {
      QSignalBlocker b(fields_[i]);
      fields_[i]->setValue(c[i]);
    }
  }

private:
  ParamValue current() const {
    if (fields_.size() == 2) return ParamValue(glm::dvec2(fields_[0]->value(), fields_[1]->value()));
    return ParamValue(glm::dvec3(fields_[0]->value(), fields_[1]->value(), fields_[2]->value()));
  }
  std::vector<QDoubleSpinBox*> fields_;
};

class PointsEditor final : public ParamEditor {
public:
  PointsEditor(const ParamSpec& s, QWidget* p) : ParamEditor(s, p), table_(new QTableWidget(0, 4, this)) {
    auto* l = new QVBoxLayout(this);
    l->setContentsMargins(0, 0, 0, 0);
    table_->setHorizontalHeaderLabels({"region", "u", "v", "weight"});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->hide();
    table_->setMinimumHeight(160);
    l->addWidget(table_);
    auto* buttons = new QWidget(this);
    auto* bl = row(buttons);
    auto* add = new QPushButton("Add point", buttons);
    auto* remove = new QPushButton("Remove", buttons);
    bl->addWidget(add);
    bl->addWidget(remove);
    l->addWidget(buttons);
    connect(table_, &QTableWidget::cellChanged, this, [this] { Q_EMIT edited(current(), false); });
    connect(add, &QPushButton::clicked, this, [this] {
      auto pts = std::get<std::vector<NamedPoint>>(current());
      pts.push_back({"region", {0.5, 0.5}, 1.0});
      Q_EMIT edited(ParamValue(pts), false);
    });
    connect(remove, &QPushButton::clicked, this, [this] {
      auto pts = std::get<std::vector<NamedPoint>>(current());
      const int r = table_->currentRow();
      if (r < 0 || r >= int(pts.size())) return;
      pts.erase(pts.begin() + r);
      Q_EMIT edited(ParamValue(pts), false);
    });
  }
  void setValue(const ParamValue& v) override {
    QSignalBlocker b(table_);
    const auto& pts = std::get<std::vector<NamedPoint>>(v);
    table_->setRowCount(int(pts.size()));
    for (int i = 0; i < int(pts.size()); ++i) {
      const NamedPoint& pt = pts[std::size_t(i)];
      table_->setItem(i, 0, new QTableWidgetItem(QString::fromStdString(pt.name)));
      table_->setItem(i, 1, new QTableWidgetItem(QString::number(pt.position.x, 'f', 4)));
      table_->setItem(i, 2, new QTableWidgetItem(QString::number(pt.position.y, 'f', 4)));
      table_->setItem(i, 3, new QTableWidgetItem(QString::number(pt.weight, 'g', 4)));
    }
  }

private:
  ParamValue current() const {
    std::vector<NamedPoint> pts;
    auto num = [&](int r, int c) { return table_->item(r, c) ? table_->item(r, c)->text().toDouble() : 0.0; };
    for (int r = 0; r < table_->rowCount(); ++r)
      pts.push_back({table_->item(r, 0) ? table_->item(r, 0)->text().toStdString() : std::string(),
                     {num(r, 1), num(r, 2)}, num(r, 3)});
    return ParamValue(pts);
  }
  QTableWidget* table_;
};

}  // namespace

ParamEditor* createParamEditor(const ParamSpec& spec, QWidget* parent) {
  switch (spec.type) {
    case ParamType::Bool: return new BoolEditor(spec, parent);
    case ParamType::Int:
    case ParamType::Float: return new NumberEditor(spec, parent);
    case ParamType::Enum: return new EnumEditor(spec, parent);
    case ParamType::String:
    case ParamType::FilePath: return new TextEditor(spec, parent);
    case ParamType::Color: return new ColorEditor(spec, parent);
    case ParamType::Vec2:
    case ParamType::Vec3: return new VectorEditor(spec, parent);
    case ParamType::Points: return new PointsEditor(spec, parent);
  }
  return nullptr;
}

QWidget* editorWithButton(ParamEditor* editor, const QString& text, const QString& tip, QToolButton*& button, QWidget* parent) {
  auto* cell = new QWidget(parent);
  auto* h = new QHBoxLayout(cell);
  h->setContentsMargins(0, 0, 0, 0);
  h->addWidget(editor, 1);
  button = new QToolButton(cell);
  button->setText(text);
  button->setToolTip(tip);
  h->addWidget(button);
  return cell;
}

QString rowLabelText(const std::string& label, bool mixed) {
  const QString l = QString::fromStdString(label).toHtmlEscaped();
  return mixed ? "<i>" + l + " (mixed)</i>" : l;
}

}  // namespace skg
