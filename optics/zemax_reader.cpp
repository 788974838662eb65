#include "optics/zemax_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "optics/text_encoding.h"

namespace stray::optics {
namespace {

struct Line {
  int number = 0;
  bool indented = false;
  std::vector<std::string> tokens;
  std::string rest;  // the text after the record name (NAME keeps its spaces)
};

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> lines;
  std::size_t begin = 0;
  int number = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view raw(text.data() + begin, end - begin);
    ++number;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    Line line;
    line.number = number;
    line.indented = !raw.empty() && (raw.front() == ' ' || raw.front() == '\t');
    std::istringstream in{std::string(raw)};
    for (std::string t; in >> t;) line.tokens.push_back(t);
    if (!line.tokens.empty()) {
      const auto pos = raw.find(line.tokens[0]) + line.tokens[0].size();
      std::string_view rest = raw.substr(pos);
      while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
      line.rest = std::string(rest);
      lines.push_back(std::move(line));
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  return lines;
}

// One SURF block as written (lens units), with the line of each record for messages.
struct RawSurface {
  int number = 0;
  int line = 0;
  std::string type = "STANDARD";
  int type_line = 0;
  double curvature = 0.0;
  int curvature_line = 0;
  double conic = 0.0;
  std::optional<double> thickness;
  bool thickness_infinite = false;
  int thickness_line = 0;
  std::string glass;  // empty: air
  int glass_solve = 0;
  double glass_nd = 0.0, glass_vd = 0.0;
  int glass_line = 0;
  std::optional<double> diameter;      // DIAM: semi-diameter
  std::optional<double> aperture;      // CLAP / FLAP: maximum radius
  bool stop = false;
  std::vector<std::pair<int, double>> parms;  // (index, value)
  std::vector<int> parm_lines;
};

class Reader {
 public:
  Reader(std::string file, const GlassCatalog& catalog) : file_(std::move(file)), catalog_(catalog) {}

  Prescription read(const std::string& text);

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw_input_error("{}:{}: {}", file_, line, what);
  }
  double number(const Line& l, std::size_t i) const;
  void global_record(const Line& l);
  void surface_record(const Line& l, RawSurface& s);
  Surface convert(const RawSurface& s) const;

  std::string file_;
  const GlassCatalog& catalog_;
  double metres_per_unit_ = 1e-3;
  std::string name_;
  std::optional<double> enpd_, fnum_;
  std::vector<std::pair<int, double>> wavm_;  // (slot, µm)
  std::vector<double> wavl_;
  std::optional<int> wavelengths_in_use_, primary_;
  int primary_line_ = 0;
  int field_type_ = 0;                  // FTYP: 0 angle in degrees (others: heights, not read)
  std::optional<int> fields_in_use_;
  std::vector<double> xfln_, yfln_;     // XFLN / YFLN per field slot
  std::vector<RawSurface> surfaces_;
};

double Reader::number(const Line& l, std::size_t i) const {
  if (i >= l.tokens.size()) fail(l.number, fmt::format("{}: value {} is missing", l.tokens[0], i));
  const std::string& t = l.tokens[i];
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    fail(l.number, fmt::format("{}: '{}' is not a finite number", l.tokens[0], t));
  return v;
}

void Reader::global_record(const Line& l) {
  const std::string& r = l.tokens[0];
  if (r == "MODE") {
    if (l.tokens.size() < 2 || l.tokens[1] != "SEQ")
      fail(l.number, fmt::format("MODE {}: only sequential files (MODE SEQ) are supported", l.rest));
  } else if (r == "UNIT") {
    const std::string u = l.tokens.size() > 1 ? l.tokens[1] : "";
    if (u == "MM") metres_per_unit_ = 1e-3;
    else if (u == "CM") metres_per_unit_ = 1e-2;
    else if (u == "IN") metres_per_unit_ = 0.0254;
    else if (u == "METER" || u == "M") metres_per_unit_ = 1.0;
    else fail(l.number, fmt::format("UNIT '{}' is not supported (MM, CM, IN, METER)", u));
  } else if (r == "NAME") {
    name_ = l.rest;
  } else if (r == "ENPD") {
    enpd_ = number(l, 1), fnum_.reset();
  } else if (r == "FNUM") {
    fnum_ = number(l, 1), enpd_.reset();
  } else if (r == "FLOA") {
    enpd_.reset(), fnum_.reset();  // "float by stop size": the stop's semi-diameter sets the pupil
  } else if (r == "OBNA") {
    fail(l.number, "the object-space NA aperture (OBNA) is not supported: the object must be at infinity");
  } else if (r == "WAVM") {
    wavm_.emplace_back(static_cast<int>(number(l, 1)), number(l, 2));
  } else if (r == "WAVL") {
    for (std::size_t i = 1; i < l.tokens.size(); ++i) wavl_.push_back(number(l, i));
  } else if (r == "PWAV") {
    primary_ = static_cast<int>(number(l, 1));
    primary_line_ = l.number;
  } else if (r == "FTYP") {
    if (l.tokens.size() > 1) field_type_ = static_cast<int>(number(l, 1));
    if (l.tokens.size() > 3) fields_in_use_ = static_cast<int>(number(l, 3));
    if (l.tokens.size() > 4) wavelengths_in_use_ = static_cast<int>(number(l, 4));
  } else if (r == "XFLN" || r == "YFLN") {
    // Field coordinates, one per field slot; read leniently (they do not change the prescription).
    std::vector<double>& values = r == "XFLN" ? xfln_ : yfln_;
    values.clear();
    for (std::size_t i = 1; i < l.tokens.size(); ++i) {
      double v = 0.0;
      const std::string& t = l.tokens[i];
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      values.push_back(ec == std::errc() && end == t.data() + t.size() && std::isfinite(v) ? v : 0.0);
    }
  } else {
    static const std::set<std::string> kSurfaceOnly = {"TYPE", "CURV", "CONI", "DISZ", "GLAS", "DIAM",
                                                       "CLAP", "FLAP", "STOP", "PARM", "XDAT"};
    if (kSurfaceOnly.count(r)) fail(l.number, fmt::format("{} outside a SURF block", r));
    // Everything else at the top level (VERS, NOTE, GCAT, fields, POLS, merit function, TOL …) does
    // not change the prescription.
  }
}

void Reader::surface_record(const Line& l, RawSurface& s) {
  const std::string& r = l.tokens[0];
  static const std::set<std::string> kCosmetic = {"COMM", "HIDE", "MIRR", "SLAB", "POPS", "COAT",
                                                  "FIMP", "MEMA", "OEMA", "PZUP", "MAZH", "TCE"};
  if (r == "TYPE") {
    s.type = l.tokens.size() > 1 ? l.tokens[1] : "";
    s.type_line = l.number;
    if (s.type != "STANDARD" && s.type != "EVENASPH")
      fail(l.number, fmt::format("surface {}: TYPE {} is not supported (STANDARD and EVENASPH are)", s.number, s.type));
  } else if (r == "CURV") {
    s.curvature = number(l, 1);
    s.curvature_line = l.number;
  } else if (r == "CONI") {
    s.conic = number(l, 1);
  } else if (r == "DISZ") {
    s.thickness_line = l.number;
    if (l.tokens.size() > 1 && l.tokens[1] == "INFINITY") s.thickness_infinite = true, s.thickness.reset();
    else s.thickness = number(l, 1), s.thickness_infinite = false;
  } else if (r == "GLAS") {
    if (l.tokens.size() < 2) fail(l.number, "GLAS without a glass name");
    s.glass = l.tokens[1];
    s.glass_line = l.number;
    s.glass_solve = l.tokens.size() > 2 ? static_cast<int>(number(l, 2)) : 0;
    if (s.glass_solve == 1) s.glass_nd = number(l, 4), s.glass_vd = number(l, 5);
    else if (s.glass_solve != 0 && s.glass_solve != 2)
      fail(l.number, fmt::format("surface {}: glass solve type {} is not supported (fixed 0, model 1, pickup 2 are)",
                                 s.number, s.glass_solve));
  } else if (r == "DIAM") {
    s.diameter = number(l, 1);
  } else if (r == "CLAP" || r == "FLAP") {
    if (number(l, 1) != 0.0)
      fail(l.number, fmt::format("surface {}: an annular aperture ({} minimum radius {}) is not supported",
                                 s.number, r, l.tokens[1]));
    s.aperture = number(l, 2);
  } else if (r == "STOP") {
    s.stop = true;
  } else if (r == "PARM") {
    s.parms.emplace_back(static_cast<int>(number(l, 1)), number(l, 2));
    s.parm_lines.push_back(l.number);
  } else if (r == "XDAT") {
    if (l.tokens.size() > 2 && number(l, 2) != 0.0)
      fail(l.number, fmt::format("surface {}: extra data (XDAT) is not supported", s.number));
  } else if (!kCosmetic.count(r)) {
    fail(l.number, fmt::format("surface {}: record '{}' is not supported (it may change the optics)", s.number, r));
  }
}

Surface Reader::convert(const RawSurface& s) const {
  const double f = metres_per_unit_;
  Surface out;
  out.curvature_per_m = s.curvature / f;
  out.conic = s.conic;
  if (s.thickness_infinite) fail(s.thickness_line, fmt::format("surface {}: DISZ INFINITY is only allowed on the object", s.number));
  out.thickness_m = s.thickness.value_or(0.0) * f;
  if (s.glass.empty()) {
    out.material = Material::air();
  } else if (s.glass == "MIRROR") {
    out.material = Material::mirror();
  } else {
    try {
      if (s.glass_solve == 1) out.material = Material::of(model_glass(fmt::format("model:{},{}", s.glass_nd, s.glass_vd), s.glass_nd, s.glass_vd));
      else out.material = material_from_name(s.glass, catalog_);
    } catch (const InputError& e) {
      fail(s.glass_line, fmt::format("surface {}: {}", s.number, e.what()));
    }
    if (s.glass_solve == 1)
      out.material.glass.source += fmt::format(" (GLAS {} at {}:{})", s.glass, file_, s.glass_line);
  }
  const std::optional<double> radius = s.aperture ? s.aperture : s.diameter;
  if (radius && *radius > 0.0) out.semi_diameter_m = *radius * f;
  out.is_stop = s.stop;
  // Aspheric terms: PARM i is the coefficient of r^(2i) in lens units, i = 1 … 8.
  for (std::size_t k = 0; k < s.parms.size(); ++k) {
    const auto [i, value] = s.parms[k];
    if (value == 0.0) continue;
    if (s.type != "EVENASPH")
      fail(s.parm_lines[k], fmt::format("surface {}: PARM {} = {} on a {} surface is not supported", s.number, i, value, s.type));
    if (i < 1 || i > 8) fail(s.parm_lines[k], fmt::format("surface {}: EVENASPH has PARM 1 to 8, not {}", s.number, i));
    if (out.aspheric.size() < static_cast<std::size_t>(i)) out.aspheric.resize(i, 0.0);
    out.aspheric[i - 1] = value * std::pow(f, 1.0 - 2.0 * i);
  }
  return out;
}

Prescription Reader::read(const std::string& text) {
  RawSurface* current = nullptr;
  for (const Line& l : split_lines(text)) {
    if (l.tokens[0] == "SURF") {
      RawSurface s;
      s.number = static_cast<int>(number(l, 1));
      s.line = l.number;
      if (s.number != static_cast<int>(surfaces_.size()))
        fail(l.number, fmt::format("SURF {} where SURF {} was expected", s.number, surfaces_.size()));
      surfaces_.push_back(s);
      current = &surfaces_.back();
    } else if (l.indented && current) {
      surface_record(l, *current);
    } else {
      current = nullptr;
      global_record(l);
    }
  }
  if (surfaces_.size() < 3) throw_input_error("{}: {} SURF blocks; a lens needs an object, a surface and an image", file_, surfaces_.size());

  const RawSurface& object = surfaces_.front();
  if (!object.thickness_infinite)
    fail(object.thickness_line ? object.thickness_line : object.line,
         "the object must be at infinity (DISZ INFINITY on SURF 0); finite conjugates are not supported");
  if (!object.glass.empty()) fail(object.glass_line, "object space must be air");
  if (object.stop) fail(object.line, "the object surface cannot be the stop");
  const RawSurface& image = surfaces_.back();
  if (image.curvature != 0.0) fail(image.curvature_line, fmt::format("SURF {}: a curved image surface is not supported", image.number));
  if (image.stop) fail(image.line, "the image surface cannot be the stop");

  Prescription p;
  p.name = name_;
  p.source = file_;
  for (std::size_t i = 1; i + 1 < surfaces_.size(); ++i) p.surfaces.push_back(convert(surfaces_[i]));
  if (enpd_) p.entrance_pupil_diameter_m = *enpd_ * metres_per_unit_;
  p.image_f_number = fnum_;
  if (field_type_ == 0) {
    const std::size_t n = fields_in_use_ ? static_cast<std::size_t>(std::max(*fields_in_use_, 0))
                                         : std::max(xfln_.size(), yfln_.size());
    double largest_deg = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = i < xfln_.size() ? xfln_[i] : 0.0, y = i < yfln_.size() ? yfln_[i] : 0.0;
      largest_deg = std::max(largest_deg, std::hypot(x, y));
    }
    if (largest_deg > 0.0 && largest_deg < 90.0) p.max_field_angle_rad = largest_deg * std::numbers::pi / 180.0;
  }

  // Wavelengths (always µm): the WAVM slots in use, else WAVL.
  std::vector<double> um;
  if (!wavm_.empty()) {
    std::sort(wavm_.begin(), wavm_.end());
    const std::size_t n = wavelengths_in_use_ ? static_cast<std::size_t>(std::max(*wavelengths_in_use_, 0)) : wavm_.size();
    for (std::size_t i = 0; i < wavm_.size() && i < n; ++i) um.push_back(wavm_[i].second);
  } else {
    um = wavl_;
  }
  if (!um.empty()) {
    p.wavelengths_m.clear();
    p.wavelengths_given = true;
    for (double w : um) p.wavelengths_m.push_back(w * 1e-6);
    const int primary = primary_.value_or(1);
    if (primary < 1 || primary > static_cast<int>(um.size()))
      fail(primary_line_, fmt::format("PWAV {}: there are {} wavelengths", primary, um.size()));
    p.primary_wavelength = static_cast<std::size_t>(primary - 1);
  }
  p.validate();
  return p;
}

}  // namespace

Prescription parse_zemax(std::string_view bytes, const std::string& file, const GlassCatalog& catalog) {
  return Reader(file, catalog).read(decode_text(bytes));
}

Prescription read_zemax(const std::filesystem::path& file, const GlassCatalog& catalog) {
  return Reader(file.string(), catalog).read(read_text_file(file));
}

}  // namespace stray::optics
