// The simulated tabletop: a table, tokens on it (thin discs and square plates in two sizes and five colours, the
// Token Test's pieces) and a fixed RGB-D camera above it, written as MJCF for MuJoCo. Scenes come from JSON or
// from a seeded random layout.
//
// Frames: world = robot base, metres, z up; the table top is the plane z = table_height, centred at the origin.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace ris::sim {

enum class TokenShape { disc, square };
enum class TokenSize { small, large };

/// The five colours of the tokens, by name: red, green, blue, yellow, white (black is the thesis' sixth, left
/// out because it is invisible against the dark floor of some layouts).
const std::vector<std::string>& token_colours();

struct Token {
  std::string name;                 ///< Unique, e.g. "red_large_disc".
  TokenShape shape = TokenShape::disc;
  TokenSize size = TokenSize::large;
  std::string colour = "red";       ///< One of token_colours().
  double x = 0.0, y = 0.0;          ///< Centre on the table [m], world frame.
  double yaw_deg = 0.0;             ///< Rotation about z [deg] (squares).

  double radius_m() const;          ///< Disc radius or half the square's side [m]: 0.02 small, 0.03 large.
  static constexpr double kThickness = 0.004;  ///< [m]
};

struct TabletopScene {
  double table_height = 0.40;       ///< Table top above the floor (world z) [m].
  double table_half_x = 0.50, table_half_y = 0.40;  ///< Half extents of the table top [m] (wider than the view).
  double camera_height = 0.80;      ///< Camera above the table top, looking straight down [m].
  double camera_fovy_deg = 45.0;    ///< Vertical field of view [deg].
  int image_width = 640, image_height = 480;
  bool arm = true;                  ///< Include the 5-DOF arm (base at (0, arm_base_y) on the table top).
  double arm_base_y = -0.45;        ///< [m], outside the camera's view of the table.
  std::vector<Token> tokens;

  /// Throws InputError naming a bad value, an unknown colour, a duplicate name or a token off the table.
  void validate() const;
  /// The MJCF model of the scene (offscreen buffer sized for the image).
  std::string mjcf() const;
  nlohmann::json to_json() const;
  static TabletopScene from_json(const nlohmann::json& j);
  /// The MJCF of the arm alone (a <body> tree) and of its position actuators.
  std::string arm_xml() const;
  std::string arm_actuators_xml() const;
  /// The world position of a token's top centre [m].
  Eigen::Vector3d token_top(const Token& t) const { return {t.x, t.y, table_height + Token::kThickness}; }
};

/// `count` tokens of distinct shape/size/colour at random non-overlapping positions within the camera's view,
/// seeded. Throws InputError when they cannot all be placed.
TabletopScene random_token_layout(std::uint64_t seed, int count = 6, TabletopScene base = {});

}  // namespace ris::sim
