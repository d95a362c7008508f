#include "plant_sim/aircraft/aircraft_config.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "plant_sim/aircraft/json_reader.hpp"
#include "plant_sim/aircraft/try.hpp"

namespace midaas::plant {

using detail::check_positive;
using detail::check_range;
using detail::JsonReader;

const char* to_string(Element e) {
  switch (e) {
    case Element::fuselage:
      return "fuselage";
    case Element::wing:
      return "wing";
    case Element::stabilator:
      return "stabilator";
    case Element::fin:
      return "fin";
  }
  return "?";
}

const char* to_string(Symmetry s) {
  return s == Symmetry::symmetric ? "symmetric" : "antisymmetric";
}

const char* to_string(Surface s) {
  switch (s) {
    case Surface::stabilator:
      return "stabilator";
    case Surface::aileron:
      return "aileron";
    case Surface::rudder:
      return "rudder";
  }
  return "?";
}

bool surface_from_name(const std::string& name, Surface& out) {
  for (int s = 0; s < kSurfaceCount; ++s) {
    if (name == to_string(static_cast<Surface>(s))) {
      out = static_cast<Surface>(s);
      return true;
    }
  }
  return false;
}

const FlightCondition* AircraftConfig::condition(const std::string& n) const {
  for (const auto& c : conditions) {
    if (c.name == n)
      return &c;
  }
  return nullptr;
}

const StoresConfiguration* AircraftConfig::configuration(const std::string& n) const {
  for (const auto& c : configurations) {
    if (c.name == n)
      return &c;
  }
  return nullptr;
}

namespace {

Result<Element> parse_element(const JsonReader& r, const std::string& key) {
  PLANT_TRY(s, r.text(key));
  if (s == "fuselage")
    return Element::fuselage;
  if (s == "wing")
    return Element::wing;
  if (s == "stabilator")
    return Element::stabilator;
  if (s == "fin")
    return Element::fin;
  return r.error(key, "unknown element \"" + s + "\" (fuselage, wing, stabilator, fin)");
}

Result<Surface> parse_surface(const JsonReader& r, const std::string& key) {
  PLANT_TRY(s, r.text(key));
  Surface out{};
  if (surface_from_name(s, out))
    return out;
  return r.error(key, "unknown surface \"" + s + "\" (stabilator, aileron, rudder)");
}

Result<PointOnStructure> parse_point(const JsonReader& r, const std::string& name_key) {
  PointOnStructure p;
  PLANT_TRY(name, r.text(name_key));
  PLANT_TRY(element, parse_element(r, "element"));
  PLANT_TRY(pos, r.numbers("position_m", 3));
  p.name = name;
  p.element = element;
  p.position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  return p;
}

Result<AeroPanel> parse_panel(const JsonReader& r, const std::string& name_key) {
  AeroPanel a;
  PLANT_TRY(point, parse_point(r, name_key));
  PLANT_TRY(normal, r.text("normal"));
  if (normal != "y" && normal != "z")
    return r.error("normal", "must be \"y\" or \"z\"");
  PLANT_TRY(area, r.number("area_m2"));
  PLANT_CHECK(check_positive(r, "area_m2", area));
  PLANT_TRY(slope, r.number("lift_slope_per_rad"));
  PLANT_CHECK(check_range(r, "lift_slope_per_rad", slope, 0.0, 7.0));
  a.point = point;
  a.normal_axis = normal == "y" ? 1 : 2;
  a.area_m2 = area;
  a.lift_slope = slope;
  return a;
}

Status parse_derivatives(const JsonReader& r, Derivatives& d) {
  struct Field {
    const char* name;
    double* target;
  };
  const Field fields[] = {{"CD0", &d.CD0},
                          {"CD_induced_factor", &d.CD_induced_factor},
                          {"CD_u", &d.CD_u},
                          {"CD_alpha_extra", &d.CD_alpha_extra},
                          {"CL_alpha", &d.CL_alpha},
                          {"CL_q", &d.CL_q},
                          {"CL_u", &d.CL_u},
                          {"Cm_alpha", &d.Cm_alpha},
                          {"Cm_alpha_dot", &d.Cm_alpha_dot},
                          {"Cm_q", &d.Cm_q},
                          {"Cm_u", &d.Cm_u},
                          {"CL_de", &d.CL_de},
                          {"CD_de", &d.CD_de},
                          {"Cm_de", &d.Cm_de},
                          {"CY_beta", &d.CY_beta},
                          {"CY_p", &d.CY_p},
                          {"CY_r", &d.CY_r},
                          {"Cl_beta", &d.Cl_beta},
                          {"Cl_p", &d.Cl_p},
                          {"Cl_r", &d.Cl_r},
                          {"Cn_beta", &d.Cn_beta},
                          {"Cn_p", &d.Cn_p},
                          {"Cn_r", &d.Cn_r},
                          {"CY_da", &d.CY_da},
                          {"Cl_da", &d.Cl_da},
                          {"Cn_da", &d.Cn_da},
                          {"CY_dr", &d.CY_dr},
                          {"Cl_dr", &d.Cl_dr},
                          {"Cn_dr", &d.Cn_dr}};
  for (const auto& f : fields) {
    PLANT_TRY(v, r.number(f.name));
    PLANT_CHECK(check_range(r, f.name, v, -50.0, 50.0));
    *f.target = v;
  }
  // Signs a bare airframe must have for the model to make sense (damping derivatives).
  if (d.Cm_q >= 0)
    return r.error("Cm_q", "must be negative (pitch damping)");
  if (d.Cl_p >= 0)
    return r.error("Cl_p", "must be negative (roll damping)");
  if (d.Cn_r >= 0)
    return r.error("Cn_r", "must be negative (yaw damping)");
  if (d.CL_alpha <= 0)
    return r.error("CL_alpha", "must be positive");
  return {};
}

Result<ActuatorConfig> parse_actuator(const JsonReader& r) {
  ActuatorConfig a;
  PLANT_TRY(wn, r.number("natural_frequency_rad_s"));
  PLANT_CHECK(check_range(r, "natural_frequency_rad_s", wn, 1.0, 2000.0));
  PLANT_TRY(z, r.number("damping"));
  PLANT_CHECK(check_range(r, "damping", z, 0.05, 2.0));
  PLANT_TRY(lim, r.numbers("position_limits_rad", 2));
  if (!(lim[0] < 0.0 && lim[1] > 0.0)) {
    return r.error("position_limits_rad", "must be [min < 0, max > 0]");
  }
  PLANT_TRY(rate, r.number("rate_limit_rad_s"));
  PLANT_CHECK(check_positive(r, "rate_limit_rad_s", rate));
  a.natural_frequency_rad_s = wn;
  a.damping = z;
  a.position_min_rad = lim[0];
  a.position_max_rad = lim[1];
  a.rate_limit_rad_s = rate;
  return a;
}

Result<ShapeComponent> parse_shape(const JsonReader& r) {
  ShapeComponent c;
  PLANT_TRY(element, parse_element(r, "element"));
  PLANT_TRY(kind, r.text("kind"));
  PLANT_TRY(order, r.number("order"));
  PLANT_TRY(node, r.number("node", 0.0));
  PLANT_TRY(amp, r.number("amplitude"));
  c.element = element;
  if (kind == "bending") {
    c.kind = ShapeKind::bending;
  } else if (kind == "torsion") {
    c.kind = ShapeKind::torsion;
  } else if (kind == "vertical") {
    c.kind = ShapeKind::vertical;
  } else if (kind == "lateral") {
    c.kind = ShapeKind::lateral;
  } else {
    return r.error("kind",
                   "unknown shape kind \"" + kind + "\" (bending, torsion, vertical, lateral)");
  }
  const bool fuselage = element == Element::fuselage;
  if (fuselage && c.kind == ShapeKind::bending) {
    return r.error("kind", "a fuselage component is vertical, lateral or torsion");
  }
  if (!fuselage && (c.kind == ShapeKind::vertical || c.kind == ShapeKind::lateral)) {
    return r.error("kind", "a lifting-surface component is bending or torsion");
  }
  if (order != 1.0 && order != 2.0 && order != 3.0)
    return r.error("order", "must be 1, 2 or 3");
  PLANT_CHECK(check_range(r, "node", node, -0.95, 0.95));
  PLANT_CHECK(check_range(r, "amplitude", amp, -10.0, 10.0));
  c.order = static_cast<int>(order);
  c.node = node;
  c.amplitude = amp;
  return c;
}

Result<ModeConfig> parse_mode(const JsonReader& r) {
  ModeConfig m;
  PLANT_TRY(label, r.text("label"));
  PLANT_TRY(sym, r.text("symmetry"));
  PLANT_TRY(group, r.text("group"));
  PLANT_TRY(hz, r.number("frequency_hz"));
  PLANT_CHECK(check_range(r, "frequency_hz", hz, 1.0, 60.0));
  PLANT_TRY(z, r.number("damping"));
  PLANT_CHECK(check_range(r, "damping", z, 0.005, 0.1));
  PLANT_TRY(mass, r.number("generalized_mass_kg"));
  PLANT_CHECK(check_positive(r, "generalized_mass_kg", mass));
  PLANT_TRY(shape, r.array("shape"));
  if (shape.empty())
    return r.error("shape", "needs at least one component");
  m.label = label;
  m.group = group;
  if (sym == "symmetric") {
    m.symmetry = Symmetry::symmetric;
  } else if (sym == "antisymmetric") {
    m.symmetry = Symmetry::antisymmetric;
  } else {
    return r.error("symmetry", "must be \"symmetric\" or \"antisymmetric\", got \"" + sym + "\"");
  }
  m.frequency_hz = hz;
  m.damping = z;
  m.generalized_mass_kg = mass;
  for (const auto& s : shape) {
    PLANT_TRY(c, parse_shape(s));
    // Mirror symmetry: on the plane of symmetry a symmetric mode has no lateral motion, roll or
    // yaw; an antisymmetric one no vertical motion or pitch.
    if (c.element == Element::fuselage) {
      const bool lateral_kind = c.kind == ShapeKind::lateral || c.kind == ShapeKind::torsion;
      if (m.symmetry == Symmetry::symmetric && lateral_kind) {
        return s.error("kind", "a symmetric mode cannot have fuselage lateral bending or torsion");
      }
      if (m.symmetry == Symmetry::antisymmetric && !lateral_kind) {
        return s.error("kind", "an antisymmetric mode cannot have fuselage vertical bending");
      }
    }
    m.shape.push_back(c);
  }
  return m;
}

Result<std::map<std::string, double>> parse_group_map(const JsonReader& r, const std::string& key,
                                                      const std::set<std::string>& groups,
                                                      double lo, double hi) {
  std::map<std::string, double> out;
  if (!r.has(key))
    return out;
  PLANT_TRY(obj, r.object(key));
  PLANT_TRY(keys, obj.keys());
  for (const auto& k : keys) {
    if (!groups.count(k))
      return obj.error(k, "unknown mode group");
    PLANT_TRY(v, obj.number(k));
    PLANT_CHECK(check_range(obj, k, v, lo, hi));
    out[k] = v;
  }
  return out;
}

Result<StoresConfiguration> parse_configuration(const JsonReader& r, const std::string& name,
                                                const std::set<std::string>& groups) {
  StoresConfiguration c;
  c.name = name;
  PLANT_TRY(desc, r.text("description", ""));
  c.description = desc;
  PLANT_TRY(fr, parse_group_map(r, "frequency_ratio", groups, 0.5, 1.5));
  PLANT_TRY(dr, parse_group_map(r, "damping_ratio", groups, 0.2, 5.0));
  PLANT_TRY(ns, parse_group_map(r, "node_shift", groups, -0.3, 0.3));
  c.frequency_ratio = fr;
  c.damping_ratio = dr;
  c.node_shift = ns;
  if (r.has("amplitude_factor")) {
    PLANT_TRY(af, r.object("amplitude_factor"));
    PLANT_TRY(gkeys, af.keys());
    for (const auto& g : gkeys) {
      if (!groups.count(g))
        return af.error(g, "unknown mode group");
      PLANT_TRY(per_element, af.object(g));
      PLANT_TRY(ekeys, per_element.keys());
      for (const auto& e : ekeys) {
        if (e != "fuselage" && e != "wing" && e != "stabilator" && e != "fin") {
          return per_element.error(e, "unknown element");
        }
        PLANT_TRY(sides, per_element.object(e));
        PLANT_TRY(left, sides.number("left"));
        PLANT_TRY(right, sides.number("right"));
        PLANT_CHECK(check_range(sides, "left", left, 0.0, 3.0));
        PLANT_CHECK(check_range(sides, "right", right, 0.0, 3.0));
        c.amplitude_factor[g][e] = {left, right};
      }
    }
  }
  return c;
}

}  // namespace

Result<AircraftConfig> parse_aircraft_config(const std::string& json_text,
                                             const std::string& source_name) {
  PLANT_TRY(doc, detail::parse_json_text(json_text, source_name));
  const JsonReader root(doc, source_name, "");
  if (!doc.is_object())
    return root.error("the document must be a JSON object");
  AircraftConfig c;
  c.source_file = source_name;
  PLANT_TRY(name, root.text("name"));
  c.name = name;

  PLANT_TRY(mp, root.object("mass_properties"));
  PLANT_TRY(mass, mp.number("mass_kg"));
  PLANT_CHECK(check_positive(mp, "mass_kg", mass));
  PLANT_TRY(ixx, mp.number("ixx_kg_m2"));
  PLANT_CHECK(check_positive(mp, "ixx_kg_m2", ixx));
  PLANT_TRY(iyy, mp.number("iyy_kg_m2"));
  PLANT_CHECK(check_positive(mp, "iyy_kg_m2", iyy));
  PLANT_TRY(izz, mp.number("izz_kg_m2"));
  PLANT_CHECK(check_positive(mp, "izz_kg_m2", izz));
  PLANT_TRY(ixz, mp.number("ixz_kg_m2"));
  if (ixz * ixz >= ixx * izz)
    return mp.error("ixz_kg_m2", "inertia tensor is not positive definite");
  c.mass = {mass, ixx, iyy, izz, ixz};

  PLANT_TRY(rg, root.object("reference_geometry"));
  PLANT_TRY(area, rg.number("wing_area_m2"));
  PLANT_CHECK(check_positive(rg, "wing_area_m2", area));
  PLANT_TRY(chord, rg.number("mean_chord_m"));
  PLANT_CHECK(check_positive(rg, "mean_chord_m", chord));
  PLANT_TRY(span, rg.number("span_m"));
  PLANT_CHECK(check_positive(rg, "span_m", span));
  c.reference = {area, chord, span};

  PLANT_TRY(der, root.object("derivatives"));
  PLANT_CHECK(parse_derivatives(der, c.derivatives));

  PLANT_TRY(ua, root.object("unsteady_aero"));
  PLANT_TRY(wf, ua.number("wagner_fraction"));
  PLANT_CHECK(check_range(ua, "wagner_fraction", wf, 0.0, 0.9));
  PLANT_TRY(kmin, ua.number("lag_reduced_frequency_min"));
  PLANT_CHECK(check_range(ua, "lag_reduced_frequency_min", kmin, 0.05, 20.0));
  PLANT_TRY(kmax, ua.number("lag_reduced_frequency_max"));
  PLANT_CHECK(check_range(ua, "lag_reduced_frequency_max", kmax, kmin, 20.0));
  PLANT_TRY(rf, ua.number("rigid_lift_lag_fraction"));
  PLANT_CHECK(check_range(ua, "rigid_lift_lag_fraction", rf, 0.0, 0.9));
  PLANT_TRY(rk, ua.number("rigid_lift_lag_reduced_frequency"));
  PLANT_CHECK(check_range(ua, "rigid_lift_lag_reduced_frequency", rk, 0.05, 20.0));
  c.unsteady = {wf, kmin, kmax, rf, rk};

  PLANT_TRY(act, root.object("actuators"));
  for (int s = 0; s < kSurfaceCount; ++s) {
    PLANT_TRY(a, act.object(to_string(static_cast<Surface>(s))));
    PLANT_TRY(parsed, parse_actuator(a));
    c.actuators[static_cast<std::size_t>(s)] = parsed;
  }
  PLANT_TRY(eng, root.object("engine"));
  PLANT_TRY(tau, eng.number("time_constant_s"));
  PLANT_CHECK(check_range(eng, "time_constant_s", tau, 0.05, 20.0));
  PLANT_TRY(thrust, eng.number("thrust_per_unit_throttle_n"));
  PLANT_CHECK(check_positive(eng, "thrust_per_unit_throttle_n", thrust));
  c.engine = {tau, thrust};

  if (root.has("sensor_noise")) {
    PLANT_TRY(sn, root.object("sensor_noise"));
    PLANT_TRY(rate, sn.number("rate_rad_s"));
    PLANT_TRY(velocity, sn.number("velocity_m_s"));
    PLANT_TRY(accel, sn.number("accel_m_s2"));
    PLANT_TRY(hz, sn.number("sample_rate_hz"));
    PLANT_CHECK(check_range(sn, "rate_rad_s", rate, 0.0, 1.0));
    PLANT_CHECK(check_range(sn, "velocity_m_s", velocity, 0.0, 10.0));
    PLANT_CHECK(check_range(sn, "accel_m_s2", accel, 0.0, 10.0));
    PLANT_CHECK(check_positive(sn, "sample_rate_hz", hz));
    c.sensor_noise = {rate, velocity, accel, hz};
  }

  PLANT_TRY(st, root.object("structure"));
  PLANT_TRY(fus, st.object("fuselage"));
  PLANT_TRY(half, fus.number("half_length_m"));
  PLANT_CHECK(check_positive(fus, "half_length_m", half));
  auto& g = c.geometry;
  g.fuselage_half_length_m = half;
  // Wing and stabilator are the same kind of beam: root, tip, swept elastic axis, height.
  auto planform = [&](const char* key, double& root, double& tip, double& ea_x, double& sweep,
                      double& z) -> Status {
    PLANT_TRY(w, st.object(key));
    PLANT_TRY(ry, w.number("root_y_m"));
    PLANT_TRY(ty, w.number("tip_y_m"));
    if (!(ty > ry && ry >= 0))
      return w.error("tip_y_m", "must exceed root_y_m >= 0");
    PLANT_TRY(ex, w.number("elastic_axis_x_root_m"));
    PLANT_TRY(sw, w.number("elastic_axis_sweep"));
    PLANT_TRY(zz, w.number("z_m"));
    root = ry, tip = ty, ea_x = ex, sweep = sw, z = zz;
    return {};
  };
  PLANT_CHECK(
      planform("wing", g.wing_root_y, g.wing_tip_y, g.wing_ea_x_root, g.wing_ea_sweep, g.wing_z));
  PLANT_CHECK(planform("stabilator", g.stab_root_y, g.stab_tip_y, g.stab_ea_x_root, g.stab_ea_sweep,
                       g.stab_z));
  {
    PLANT_TRY(f, st.object("fin"));
    PLANT_TRY(ry, f.number("root_y_m"));
    PLANT_TRY(rz, f.number("root_z_m"));
    PLANT_TRY(h, f.number("height_m"));
    PLANT_CHECK(check_positive(f, "height_m", h));
    PLANT_TRY(ex, f.number("elastic_axis_x_m"));
    g.fin_root_y = ry, g.fin_root_z = rz, g.fin_height = h, g.fin_ea_x = ex;
  }

  PLANT_TRY(sensors, root.array("sensors"));
  std::set<std::string> sensor_names;
  for (const auto& s : sensors) {
    PLANT_TRY(p, parse_point(s, "name"));
    if (!sensor_names.insert(p.name).second)
      return s.error("name", "duplicate sensor " + p.name);
    c.sensors.push_back(p);
  }
  if (c.sensors.empty() || c.sensors.front().name != "cg") {
    return root.error("sensors", "the first sensor location must be \"cg\" (the SAS reads it)");
  }
  PLANT_TRY(panels, root.array("aero_panels"));
  for (const auto& p : panels) {
    PLANT_TRY(panel, parse_panel(p, "name"));
    c.aero_panels.push_back(panel);
  }
  PLANT_TRY(loads, root.array("control_loads"));
  std::array<int, kSurfaceCount> per_surface{};
  for (const auto& l : loads) {
    ControlLoad cl;
    PLANT_TRY(surface, parse_surface(l, "surface"));
    PLANT_TRY(panel, parse_panel(l, "surface"));
    PLANT_TRY(eff, l.number("effectiveness"));
    PLANT_CHECK(check_range(l, "effectiveness", eff, 0.0, 1.0));
    PLANT_TRY(sign, l.number("sign"));
    if (sign != 1.0 && sign != -1.0)
      return l.error("sign", "must be 1 or -1");
    PLANT_TRY(unb, l.number("unbalance_kg_m"));
    PLANT_CHECK(check_range(l, "unbalance_kg_m", unb, 0.0, 1000.0));
    cl.surface = surface;
    cl.panel = panel;
    cl.effectiveness = eff;
    cl.sign = sign;
    cl.unbalance_kg_m = unb;
    ++per_surface[static_cast<std::size_t>(surface)];
    c.control_loads.push_back(cl);
  }
  for (int s = 0; s < kSurfaceCount; ++s) {
    if (per_surface[static_cast<std::size_t>(s)] == 0) {
      return root.error("control_loads",
                        std::string("no load for surface ") + to_string(static_cast<Surface>(s)));
    }
  }

  PLANT_TRY(fcs, root.array("flight_conditions"));
  for (const auto& f : fcs) {
    FlightCondition fc;
    PLANT_TRY(n, f.text("name"));
    PLANT_TRY(alt, f.number("altitude_m"));
    PLANT_CHECK(check_range(f, "altitude_m", alt, 0.0, 11000.0));  // ISA troposphere model
    PLANT_TRY(mach, f.number("mach"));
    PLANT_CHECK(check_range(f, "mach", mach, 0.2, 0.98));
    PLANT_TRY(d, f.text("description", ""));
    fc.name = n, fc.altitude_m = alt, fc.mach = mach, fc.description = d;
    if (c.condition(n))
      return f.error("name", "duplicate flight condition " + n);
    c.conditions.push_back(fc);
  }
  PLANT_TRY(dc, root.text("default_condition"));
  if (!c.condition(dc))
    return root.error("default_condition", "no flight condition named " + dc);
  c.default_condition = dc;

  PLANT_TRY(modes, root.array("modes"));
  std::set<std::string> groups;
  for (const auto& m : modes) {
    PLANT_TRY(mode, parse_mode(m));
    groups.insert(mode.group);
    c.modes.push_back(mode);
  }
  if (c.modes.size() < 12)
    return root.error("modes", "at least 12 structural modes are required");

  if (root.has("aero_coupling")) {
    PLANT_TRY(couplings, root.array("aero_coupling"));
    for (const auto& r : couplings) {
      PLANT_TRY(pair, r.member("modes"));
      if (!pair.node().is_array() || pair.node().size() != 2 || !pair.node()[0].is_string() ||
          !pair.node()[1].is_string()) {
        return r.error("modes", "must be two mode labels");
      }
      AeroCoupling ac;
      int found = 0;
      for (std::size_t i = 0; i < c.modes.size(); ++i) {
        if (c.modes[i].label == pair.node()[0].get<std::string>())
          ac.mode_a = static_cast<int>(i), ++found;
        if (c.modes[i].label == pair.node()[1].get<std::string>())
          ac.mode_b = static_cast<int>(i), ++found;
      }
      if (found != 2 || ac.mode_a == ac.mode_b) {
        return r.error("modes", "must name two different modes of \"modes\" by label");
      }
      if (c.modes[static_cast<std::size_t>(ac.mode_a)].symmetry !=
          c.modes[static_cast<std::size_t>(ac.mode_b)].symmetry) {
        return r.error("modes", "a coupled pair must have the same symmetry");
      }
      PLANT_TRY(k, r.number("coefficient_per_pa_s2"));
      PLANT_CHECK(check_range(r, "coefficient_per_pa_s2", k, -1.0, 1.0));
      ac.coefficient = k;
      c.aero_coupling.push_back(ac);
    }
  }
  PLANT_TRY(cfgs, root.object("configurations"));
  PLANT_TRY(cfg_names, cfgs.keys());
  for (const auto& n : cfg_names) {
    PLANT_TRY(obj, cfgs.object(n));
    PLANT_TRY(parsed, parse_configuration(obj, n, groups));
    c.configurations.push_back(parsed);
  }
  PLANT_TRY(dcfg, root.text("default_configuration"));
  if (!c.configuration(dcfg)) {
    return root.error("default_configuration", "no configuration named " + dcfg);
  }
  c.default_configuration = dcfg;

  PLANT_TRY(dmg, root.object("damage"));
  PLANT_TRY(share, parse_group_map(dmg, "wing_energy_share", groups, 0.0, 1.0));
  c.damage.wing_energy_share = share;
  return c;
}

Result<AircraftConfig> load_aircraft_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    return make_error(file.string(), "cannot open aircraft config");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_aircraft_config(s.str(), file.string());
}

std::filesystem::path aircraft_config_path(const std::string& aircraft) {
  if (const char* dir = std::getenv("MIDAAS_PLANT_CONFIG_DIR")) {
    return std::filesystem::path(dir) / (aircraft + ".json");
  }
  return std::filesystem::path(MIDAAS_PLANT_CONFIG_DIR) / (aircraft + ".json");
}

}  // namespace midaas::plant
