#include "zeus/envelope/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

constexpr const char* kBrakeStates[] = {"released", "braking", "holding"};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    throw InputError(fmt::format("{}:{}: {}: {}", source_, node.Mark().line + 1, key, problem));
  }
  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("expected a number, found '{}'", node.Scalar()));
    }
  }
  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string");
    return node.Scalar();
  }
  bool flag(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, key, "expected true or false");
    }
  }
  std::vector<std::pair<double, double>> pairs(const YAML::Node& node,
                                               const std::string& key) const {
    if (!node.IsSequence()) fail(node, key, "expected a list of [x, y] pairs");
    std::vector<std::pair<double, double>> out;
    for (const auto& p : node) {
      if (!p.IsSequence() || p.size() != 2) fail(p, key, "expected a [x, y] pair");
      out.emplace_back(number(p[0], key), number(p[1], key));
    }
    return out;
  }
  int line(const YAML::Node& node) const { return node.Mark().line + 1; }

 private:
  std::string source_;
};

void read_limits(const Reader& r, const YAML::Node& node, EnvelopeLimits& l) {
  if (!node) return;
  if (!node.IsMap()) r.fail(node, "limits", "expected a map");
  const std::pair<const char*, double*> numbers[] = {
      {"wheelbase_m", &l.wheelbase_m},
      {"steer_ratio", &l.steer_ratio},
      {"steer_angle_max_rad", &l.steer_angle_max_rad},
      {"lat_accel_max_mps2", &l.lat_accel_max_mps2},
      {"lat_jerk_max_mps3", &l.lat_jerk_max_mps3},
      {"accel_max_mps2", &l.accel_max_mps2},
      {"accel_min_mps2", &l.accel_min_mps2},
      {"jerk_up_max_mps3", &l.jerk_up_max_mps3},
      {"jerk_down_max_mps3", &l.jerk_down_max_mps3},
      {"speed_max_mps", &l.speed_max_mps},
      {"overspeed_decel_mps2", &l.overspeed_decel_mps2},
      {"brake_decel_max_mps2", &l.brake_decel_max_mps2},
      {"brake_rate_max_mps3", &l.brake_rate_max_mps3},
      {"standstill_speed_mps", &l.standstill_speed_mps},
      {"brake_hold_decel_mps2", &l.brake_hold_decel_mps2},
      {"safe_stop_jerk_mps3", &l.safe_stop_jerk_mps3},
  };
  for (const auto& [key, target] : numbers) {
    if (node[key]) *target = r.number(node[key], std::string("limits.") + key);
  }
  if (node["steer_rate_table"]) {
    l.steer_rate_table = r.pairs(node["steer_rate_table"], "limits.steer_rate_table");
    if (l.steer_rate_table.empty()) {
      r.fail(node["steer_rate_table"], "limits.steer_rate_table", "expected at least one point");
    }
  }
}

FieldSpec read_field(const Reader& r, const std::string& where, const std::string& signal,
                     const YAML::Node& node, const char* quantity_key) {
  FieldSpec f;
  f.signal = signal;
  f.line = r.line(node);
  const std::string key = where + ".fields." + signal;
  if (node.IsScalar()) {
    f.quantity = node.Scalar();
    return f;
  }
  if (!node.IsMap()) r.fail(node, key, "expected a quantity or a map");
  if (node["value"]) f.constant = r.number(node["value"], key + ".value");
  if (node[quantity_key]) f.quantity = r.text(node[quantity_key], key + "." + quantity_key);
  if (node["scale"]) f.scale = r.number(node["scale"], key + ".scale");
  if (node["raw"]) f.raw = r.flag(node["raw"], key + ".raw");
  if (node["invert"]) f.invert = r.flag(node["invert"], key + ".invert");
  if (node["threshold"]) f.threshold = r.number(node["threshold"], key + ".threshold");
  if (node["table"]) f.table = r.pairs(node["table"], key + ".table");
  if (const auto map = node["map"]) {
    if (!map.IsMap()) r.fail(map, key + ".map", "expected a map");
    f.raw = true;  // a map names raw values
    for (const auto& entry : map) {
      const std::string name = r.text(entry.first, key + ".map");
      if (entry.second.IsSequence()) {
        for (const auto& v : entry.second) {
          f.map.emplace_back(name, static_cast<std::int64_t>(r.number(v, key + ".map")));
        }
      } else {
        f.map.emplace_back(name, static_cast<std::int64_t>(r.number(entry.second, key + ".map")));
      }
    }
  }
  if (!f.constant && f.quantity.empty()) r.fail(node, key, "names no quantity and no value");
  return f;
}

std::vector<MessageSpec> read_messages(const Reader& r, const YAML::Node& node,
                                       const std::string& section, const char* quantity_key) {
  std::vector<MessageSpec> out;
  if (!node) return out;
  if (!node.IsMap()) r.fail(node, section, "expected a map of messages");
  for (const auto& entry : node) {
    MessageSpec m;
    m.name = r.text(entry.first, section);
    m.line = r.line(entry.first);
    const std::string where = section + "." + m.name;
    const YAML::Node spec = entry.second;
    if (!spec.IsMap()) r.fail(spec, where, "expected a map");
    if (spec["cycle_ms"]) m.cycle_ms = r.number(spec["cycle_ms"], where + ".cycle_ms");
    if (spec["min_interval_ms"]) {
      m.min_interval_ms = r.number(spec["min_interval_ms"], where + ".min_interval_ms");
    }
    if (spec["counter"]) m.counter = r.text(spec["counter"], where + ".counter");
    if (const auto checksum = spec["checksum"]) {
      if (!checksum.IsMap() || !checksum["signal"] || !checksum["scheme"]) {
        r.fail(checksum, where + ".checksum", "expected {signal: NAME, scheme: NAME}");
      }
      m.checksum_signal = r.text(checksum["signal"], where + ".checksum.signal");
      m.checksum_scheme = r.text(checksum["scheme"], where + ".checksum.scheme");
    }
    if (const auto fields = spec["fields"]) {
      if (!fields.IsMap()) r.fail(fields, where + ".fields", "expected a map");
      for (const auto& field : fields) {
        m.fields.push_back(read_field(r, where, r.text(field.first, where + ".fields"),
                                      field.second, quantity_key));
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

double interpolate(const std::vector<std::pair<double, double>>& table, double x, bool inverse) {
  // Piecewise linear through (first, second), or through (second, first) when inverse.
  auto in = [&](std::size_t i) { return inverse ? table[i].second : table[i].first; };
  auto out = [&](std::size_t i) { return inverse ? table[i].first : table[i].second; };
  const std::size_t n = table.size();
  if (n == 0) return x;
  const bool rising = n < 2 || in(n - 1) >= in(0);
  auto before = [&](double a, double b) { return rising ? a <= b : a >= b; };
  if (before(x, in(0))) return out(0);
  if (before(in(n - 1), x)) return out(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    if (before(x, in(i))) {
      const double t = (x - in(i - 1)) / (in(i)-in(i - 1));
      return out(i - 1) + t * (out(i) - out(i - 1));
    }
  }
  return out(n - 1);
}

}  // namespace

double EnvelopeLimits::steer_rate_at(double speed_mps) const {
  return interpolate(steer_rate_table, std::fabs(speed_mps), false);
}

double EnvelopeLimits::fastest_steer_rate() const {
  double fastest = 0.0;
  for (const auto& [speed, rate] : steer_rate_table) fastest = std::max(fastest, rate);
  return fastest;
}

double FieldSpec::to_quantity(double signal_value) const {
  if (!map.empty()) {
    const auto raw_value = static_cast<std::int64_t>(std::llround(signal_value));
    for (const auto& [name, value] : map) {
      if (value != raw_value) continue;
      for (std::size_t i = 0; i < std::size(kGearNames); ++i) {
        if (name == kGearNames[i]) return static_cast<double>(i);
      }
      for (std::size_t i = 0; i < std::size(kBrakeStates); ++i) {
        if (name == kBrakeStates[i]) return static_cast<double>(i);
      }
      try {
        return std::stod(name);
      } catch (const std::exception&) {
        return std::nan("");
      }
    }
    return std::nan("");  // a raw value the map does not name
  }
  if (threshold) return ((signal_value >= *threshold) != invert) ? 1.0 : 0.0;
  if (invert) return signal_value != 0.0 ? 0.0 : 1.0;
  if (!table.empty()) return interpolate(table, signal_value, true);
  return signal_value * scale;
}

const FieldSpec* MessageSpec::field(const std::string& quantity) const {
  for (const auto& f : fields) {
    if (f.quantity == quantity) return &f;
  }
  return nullptr;
}

EnvelopeProfile load_envelope_profile(const std::filesystem::path& yaml_path) {
  const Reader r(yaml_path.string());
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    throw InputError(fmt::format("{}: cannot open the profile", yaml_path.string()));
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: {}", yaml_path.string(), e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected a map", yaml_path.string()));
  EnvelopeProfile p;
  p.yaml_path = yaml_path;
  if (root["name"]) p.name = r.text(root["name"], "name");
  if (root["dbc"]) {
    const std::filesystem::path dbc = r.text(root["dbc"], "dbc");
    p.dbc_path = dbc.is_absolute() ? dbc : yaml_path.parent_path() / dbc;
  }
  if (const auto lon = root["longitudinal"]; lon && lon["propulsion_min_mps2"]) {
    p.propulsion_min_mps2 =
        r.number(lon["propulsion_min_mps2"], "longitudinal.propulsion_min_mps2");
  }
  read_limits(r, root["limits"], p.limits);
  if (const auto hooks = root["hooks"]; hooks && hooks["steer_torque_from_angle"]) {
    const auto hook = hooks["steer_torque_from_angle"];
    TorqueLimits t;
    const std::pair<const char*, double*> numbers[] = {
        {"max_torque", &t.max_torque},       {"max_rate_up", &t.max_rate_up},
        {"max_rate_down", &t.max_rate_down}, {"driver_allowance", &t.driver_allowance},
        {"driver_factor", &t.driver_factor}, {"driver_torque_per_nm", &t.driver_torque_per_nm},
    };
    for (const auto& [key, target] : numbers) {
      if (hook[key])
        *target = r.number(hook[key], std::string("hooks.steer_torque_from_angle.") + key);
    }
    p.torque = t;
  }
  p.commands = read_messages(r, root["commands"], "commands", "from");
  p.reports = read_messages(r, root["reports"], "reports", "to");
  if (p.commands.empty()) {
    throw InputError(fmt::format("{}: no commands: nothing to check", yaml_path.string()));
  }
  return p;
}

}  // namespace zeus::envelope
