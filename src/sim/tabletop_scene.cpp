#include "ris/sim/tabletop_scene.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>

#include "ris/core/error.h"

namespace ris::sim {

const std::vector<std::string>& token_colours() {
  static const std::vector<std::string> c = {"red", "green", "blue", "yellow", "white"};
  return c;
}

namespace {
const char* rgba(const std::string& colour) {
  if (colour == "red") return "0.85 0.1 0.1 1";
  if (colour == "green") return "0.1 0.7 0.15 1";
  if (colour == "blue") return "0.1 0.2 0.85 1";
  if (colour == "yellow") return "0.9 0.8 0.1 1";
  return "0.95 0.95 0.95 1";
}
}  // namespace

std::string TabletopScene::arm_xml() const {
  // A 5-DOF arm in the spirit of ASIBOT: base yaw, three pitch joints, a roll at the wrist, and a finger whose
  // tip is the site "tip". Lengths [m]: column 0.10, upper arm 0.35, forearm 0.35, wrist 0.10, finger 0.08.
  return fmt::format(R"(    <body name="arm_base" pos="0 {0} {1}">
      <geom type="cylinder" size="0.06 0.05" pos="0 0 0.05" rgba="0.3 0.3 0.32 1" material="matte"/>
      <body name="link1" pos="0 0 0.10">
        <joint name="j1" type="hinge" axis="0 0 1" range="-170 170" damping="2"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.05" size="0.045" rgba="0.35 0.35 0.38 1" material="matte"/>
        <body name="link2" pos="0 0 0.05">
          <joint name="j2" type="hinge" axis="1 0 0" range="-120 120" damping="2"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.35" size="0.035" rgba="0.35 0.35 0.38 1" material="matte"/>
          <body name="link3" pos="0 0 0.35">
            <joint name="j3" type="hinge" axis="1 0 0" range="-150 150" damping="2"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.35" size="0.03" rgba="0.35 0.35 0.38 1" material="matte"/>
            <body name="link4" pos="0 0 0.35">
              <joint name="j4" type="hinge" axis="1 0 0" range="-120 120" damping="1"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.10" size="0.025" rgba="0.35 0.35 0.38 1" material="matte"/>
              <body name="link5" pos="0 0 0.10">
                <joint name="j5" type="hinge" axis="0 0 1" range="-170 170" damping="1"/>
                <geom name="finger" type="capsule" fromto="0 0 0 0 0 0.07" size="0.008" rgba="0.2 0.2 0.2 1" material="matte"/>
                <site name="tip" pos="0 0 0.08" size="0.005"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
)",
                     arm_base_y, table_height);
}

std::string TabletopScene::arm_actuators_xml() const {
  std::string a = "  <actuator>\n";
  for (const char* j : {"j1", "j2", "j3", "j4", "j5"})
    a += fmt::format("    <position name=\"{0}\" joint=\"{0}\" kp=\"200\" ctrlrange=\"-3 3\"/>\n", j);
  return a + "  </actuator>\n";
}

double Token::radius_m() const { return size == TokenSize::small ? 0.02 : 0.03; }

void TabletopScene::validate() const {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0 && std::isfinite(v))) throw InputError(fmt::format("scene: {} = {} must be positive", name, v));
  };
  positive("table_height", table_height);
  positive("table_half_x", table_half_x);
  positive("table_half_y", table_half_y);
  positive("camera_height", camera_height);
  if (!(camera_fovy_deg > 1.0 && camera_fovy_deg < 170.0))
    throw InputError(fmt::format("scene: camera_fovy_deg = {} must be in (1, 170)", camera_fovy_deg));
  if (image_width < 16 || image_height < 16 || image_width > 4096 || image_height > 4096)
    throw InputError(fmt::format("scene: image {}x{} must be within 16..4096 px", image_width, image_height));
  std::set<std::string> names;
  for (const Token& t : tokens) {
    if (t.name.empty() || !names.insert(t.name).second)
      throw InputError(fmt::format("scene: token name '{}' is empty or used twice", t.name));
    if (std::find(token_colours().begin(), token_colours().end(), t.colour) == token_colours().end())
      throw InputError(fmt::format("scene: token '{}' has colour '{}'; expected red, green, blue, yellow or white", t.name,
                                   t.colour));
    if (!(std::abs(t.x) + t.radius_m() <= table_half_x && std::abs(t.y) + t.radius_m() <= table_half_y))
      throw InputError(fmt::format("scene: token '{}' at ({}, {}) m is not on the table", t.name, t.x, t.y));
  }
}

std::string TabletopScene::mjcf() const {
  validate();
  std::string tokens_xml;
  for (const Token& t : tokens) {
    const double r = t.radius_m(), h = Token::kThickness / 2;
    const std::string geom =
        t.shape == TokenShape::disc ? fmt::format("type=\"cylinder\" size=\"{} {}\"", r, h)
                                    : fmt::format("type=\"box\" size=\"{} {} {}\"", r, r, h);
    tokens_xml += fmt::format(
        "    <body name=\"{0}\" pos=\"{1} {2} {3}\" euler=\"0 0 {4}\">\n"
        "      <geom name=\"{0}\" {5} rgba=\"{6}\" material=\"matte\"/>\n    </body>\n",
        t.name, t.x, t.y, table_height + h, t.yaw_deg, geom, rgba(t.colour));
  }
  return fmt::format(R"(<mujoco model="ris tabletop">
  <compiler autolimits="true" angle="degree"/>
  <visual>
    <global offwidth="{0}" offheight="{1}"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <map znear="0.01" zfar="50"/>
  </visual>
  <asset>
    <material name="matte" specular="0" shininess="0" reflectance="0"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.25 0.25 0.28 1" material="matte"/>
    <light name="top" pos="0 0 {7}" dir="0 0 -1" diffuse="0.4 0.4 0.4" specular="0 0 0" castshadow="false"/>
    <body name="table" pos="0 0 {2}">
      <geom name="table_top" type="box" size="{3} {4} 0.01" pos="0 0 -0.01" rgba="0.62 0.6 0.58 1" material="matte"/>
    </body>
    <camera name="rgbd" pos="0 0 {5}" fovy="{6}"/>
{8}{9}  </worldbody>
{10}</mujoco>
)",
                     image_width, image_height, table_height, table_half_x, table_half_y, table_height + camera_height,
                     camera_fovy_deg, table_height + camera_height + 0.5, tokens_xml, arm ? arm_xml() : "",
                     arm ? arm_actuators_xml() : "");
}

nlohmann::json TabletopScene::to_json() const {
  nlohmann::json tokens_j = nlohmann::json::array();
  for (const Token& t : tokens)
    tokens_j.push_back({{"name", t.name},
                        {"shape", t.shape == TokenShape::disc ? "disc" : "square"},
                        {"size", t.size == TokenSize::small ? "small" : "large"},
                        {"colour", t.colour},
                        {"x", t.x},
                        {"y", t.y},
                        {"yaw_deg", t.yaw_deg}});
  return {{"table_height", table_height}, {"table_half_x", table_half_x}, {"table_half_y", table_half_y},
          {"camera_height", camera_height}, {"camera_fovy_deg", camera_fovy_deg}, {"image_width", image_width},
          {"image_height", image_height}, {"tokens", tokens_j}};
}

TabletopScene TabletopScene::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("scene: expected a JSON object, got " + j.dump());
  TabletopScene s;
  try {
    for (const auto& [k, v] : j.items()) {
      if (k == "table_height") s.table_height = v.get<double>();
      else if (k == "table_half_x") s.table_half_x = v.get<double>();
      else if (k == "table_half_y") s.table_half_y = v.get<double>();
      else if (k == "camera_height") s.camera_height = v.get<double>();
      else if (k == "camera_fovy_deg") s.camera_fovy_deg = v.get<double>();
      else if (k == "image_width") s.image_width = v.get<int>();
      else if (k == "image_height") s.image_height = v.get<int>();
      else if (k == "tokens") {
        for (const auto& t : v) {
          Token tok;
          tok.name = t.at("name").get<std::string>();
          const std::string shape = t.value("shape", "disc"), size = t.value("size", "large");
          if (shape != "disc" && shape != "square")
            throw InputError("scene: token '" + tok.name + "' shape '" + shape + "' must be disc or square");
          if (size != "small" && size != "large")
            throw InputError("scene: token '" + tok.name + "' size '" + size + "' must be small or large");
          tok.shape = shape == "disc" ? TokenShape::disc : TokenShape::square;
          tok.size = size == "small" ? TokenSize::small : TokenSize::large;
          tok.colour = t.value("colour", "red");
          tok.x = t.at("x").get<double>();
          tok.y = t.at("y").get<double>();
          tok.yaw_deg = t.value("yaw_deg", 0.0);
          s.tokens.push_back(tok);
        }
      } else {
        throw InputError("scene: unknown field '" + k + "'");
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("scene: ") + e.what());
  }
  s.validate();
  return s;
}

TabletopScene random_token_layout(std::uint64_t seed, int count, TabletopScene base) {
  std::mt19937_64 rng(seed);
  // Every shape × size × colour once, in random order.
  std::vector<Token> kinds;
  for (const auto shape : {TokenShape::disc, TokenShape::square})
    for (const auto size : {TokenSize::small, TokenSize::large})
      for (const auto& colour : token_colours()) {
        Token t;
        t.shape = shape;
        t.size = size;
        t.colour = colour;
        t.name = fmt::format("{}_{}_{}", colour, size == TokenSize::small ? "small" : "large",
                             shape == TokenShape::disc ? "disc" : "square");
        kinds.push_back(t);
      }
  if (count < 0 || count > int(kinds.size()))
    throw InputError(fmt::format("random layout: {} tokens asked, at most {} distinct ones exist", count, kinds.size()));
  std::shuffle(kinds.begin(), kinds.end(), rng);
  // The camera's view of the table top, less a margin.
  const double half_h = base.camera_height * std::tan(base.camera_fovy_deg * std::numbers::pi / 360.0);
  const double half_w = half_h * base.image_width / base.image_height;
  const double reach_x = std::min(base.table_half_x, half_w) - 0.05, reach_y = std::min(base.table_half_y, half_h) - 0.05;
  std::uniform_real_distribution<double> ux(-reach_x, reach_x), uy(-reach_y, reach_y), yaw(0.0, 90.0);
  base.tokens.clear();
  for (int i = 0; i < count; ++i) {
    Token t = kinds[std::size_t(i)];
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      t.x = ux(rng);
      t.y = uy(rng);
      placed = std::all_of(base.tokens.begin(), base.tokens.end(), [&](const Token& o) {
        return std::hypot(o.x - t.x, o.y - t.y) > 1.5 * (o.radius_m() + t.radius_m()) + 0.01;
      });
    }
    if (!placed) throw InputError(fmt::format("random layout: no room for {} tokens on the table", count));
    t.yaw_deg = t.shape == TokenShape::square ? yaw(rng) : 0.0;
    base.tokens.push_back(t);
  }
  base.validate();
  return base;
}

}  // namespace ris::sim
