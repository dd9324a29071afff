#pragma once
/// @file
/// A seeded generator of RoboCup-Rescue-scale worlds (DESIGN §3.2, docs/worlds.md): a grid of
/// blocks (rooms, open halls, rubble fields, ramp and stairs areas) between corridors, with
/// holes, victims, radio stations, a scripted falling obstacle, and the coarse a priori map the
/// robot is given (DESIGN §3.1), whose zones are only correlated with the true hazards.

#include <cstdint>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <filesystem>
#include <string>

namespace ctxsar::sim {

/// What to generate. Every field is validated by WorldGenerator's constructor.
struct WorldGeneratorOptions {
  std::uint64_t seed = 2008;      ///< seeds the one std::mt19937_64 everything is drawn from
  double size_m = 200.0;          ///< side of the square arena, metres (>= 60)
  double resolution_m = 0.2;      ///< metres per cell of walls and terrain layers
  double block_m = 25.0;          ///< side of one block between corridor centre lines
  double corridor_width_m = 3.0;  ///< clear width of a corridor between its walls
  double wall_thickness_m = 0.4;
  double height_scale_m = 0.01;  ///< metres per gray level of the height layer
  int min_victims = 15;          ///< the victim count is drawn in [min_victims, max_victims]
  int max_victims = 25;
  double apriori_resolution_m = 1.0;    ///< cell size of the a priori map's images
  double apriori_block_m = 2.0;         ///< side of one a priori zone (a multiple of the above)
  double apriori_flip_fraction = 0.15;  ///< fraction of known a priori zones set to a wrong level
  /// Free text for world.yaml; empty gives "RoboCup-Rescue-scale arena, ctxsar_generate_world
  /// --seed N".
  std::string description;
};

/// A generated world and its a priori map, in the same frame (origin at the lower-left corner
/// of the arena).
struct GeneratedWorld {
  World world;
  world::AprioriMap apriori;
  std::uint64_t seed = 0;
  std::string description;
};

/// Generates worlds. Deterministic: the same options give the same world, and write() the same
/// bytes. Stateless after construction; const member functions are thread-safe.
class WorldGenerator {
 public:
  /// Throws ctxsar::LogicError on options out of range (sizes not positive, fewer than one
  /// block per side, victim counts not in 1..1000 or reversed, a flip fraction outside [0, 1],
  /// an a priori block that is not a whole number of a priori cells).
  explicit WorldGenerator(WorldGeneratorOptions options);

  /// Builds the world in memory.
  GeneratedWorld generate() const;

  const WorldGeneratorOptions& options() const { return options_; }

  /// Writes world.yaml, walls.pgm, height.pgm, roughness.pgm, holes.pgm, apriori.yaml,
  /// occupancy.pgm, mobility.pgm and victims.pgm (binary PGM P5) into dir, creating it. The files
  /// are what World::load and AprioriMap::load read back. Throws ctxsar::RuntimeError when a
  /// file cannot be written.
  static void write(const GeneratedWorld& generated, const std::filesystem::path& dir);

  /// The true mobility of the world's cells whose centres lie in the square [x0, x0 + side) x
  /// [y0, y0 + side), by the rule in docs/worlds.md: Hard with a hole, a step over 0.1 m between
  /// neighbouring cells, a slope over 0.35 or mean roughness over 0.45; Medium with a slope over
  /// 0.08 or mean roughness over 0.15; Easy otherwise; Unknown when no floor cell is there.
  static world::Mobility trueMobility(const World& world, double x0_m, double y0_m, double side_m);

  /// The true victim-identification difficulty of the same square: Hard with mean roughness over
  /// 0.45 or a victim of occlusion over 0.5 within 3 m of it, Medium with mean roughness over 0.1
  /// or a victim of occlusion over 0.25 within 3 m, Easy otherwise; Unknown without floor.
  static world::VictimDifficulty trueVictimDifficulty(const World& world, double x0_m, double y0_m,
                                                      double side_m);

  /// Square metres of floor, non-hole cells 4-connected to the start cell (flood fill on the
  /// walls' grid); 0 when the start is not on such a cell.
  static double reachableArea_m2(const World& world);

 private:
  WorldGeneratorOptions options_;
};

}  // namespace ctxsar::sim
