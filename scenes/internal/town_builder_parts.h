#pragma once
// The town builder's pieces, shared by its translation units (town_builder.cpp: layout,
// roads, blocks and buildings; town_road_surface.cpp: ground tiles and the marks on the
// asphalt; town_furniture.cpp: trees, street lights, signs, fences, bikes;
// town_actors.cpp: parked and moving cars, cyclists, pedestrians). Internal to scenes/: BuildTown in
// town_builder.h is the interface.

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ground_textures.h"
#include "nav/core/random.h"
#include "scene_model.h"
#include "scenes/scene_options.h"

namespace semnav::scenes::internal::town {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector4f;

inline constexpr double kMarkingLift = 0.012;  // markings above the asphalt [m]
inline constexpr double kKerbTop = 0.3;        // kerb stone width on the pavement [m]
inline constexpr double kJunctionZone = 4.5;   // crosswalk zone at each segment end [m]

// An axis-aligned rectangle in ENU x/y.
struct Rect {
  double x0, y0, x1, y1;
  bool Overlaps(const Rect& o, double margin) const {
    return x0 < o.x1 + margin && o.x0 < x1 + margin && y0 < o.y1 + margin && o.y0 < y1 + margin;
  }
  bool Inside(const Rect& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

// One street frontage of a block: the kerb line from `origin` along `dir` for `length`,
// `inward` pointing into the block (dir x inward = +z).
struct Frontage {
  Vector2d origin, dir, inward;
  double length;
  bool inner_street;  // the road in front is an inner street (stop signs), not the ring
};

enum class BlockKind { kBuildings, kPark };

// What the buildings of one block share, so that blocks differ from each other.
struct BlockLook {
  int style = 0;              // the block's prevailing wall family
  double shop_share = 0.5;    // share of its buildings with a shop front
  double graffiti_share = 0;  // share with tags on the ground floor
  double grime = 0.5;         // weathering of its facades [0, 1]
};

struct Block {
  Rect rect;
  BlockLook look;
  std::vector<Frontage> frontages;
  std::array<bool, 4> front{};  // S, E, N, W edges face a road
  BlockKind kind = BlockKind::kBuildings;
  bool ring_loop = false;  // pedestrians walk around it
};

// A road segment between junctions (or a junction square when `junction`).
struct Segment {
  Vector2d a, b;  // centre line end points (a -> b)
  bool ring = false;
  bool junction = false;
  Rect rect;
};

inline double Yaw(const Vector2d& d) { return std::atan2(d.y(), d.x()); }
inline Vector3d V3(const Vector2d& p, double z) { return {p.x(), p.y(), z}; }
inline Vector2d Left(const Vector2d& d) { return {-d.y(), d.x()}; }

// A random window of a ground atlas for one tile, in one of 8 orientations.
inline UvRect AtlasWindow(RandomSequence& rng, double extent) {
  const double a = std::min(1.0, extent);
  const Vector2d c(rng.Uniform(0.0, 1.0 - a), rng.Uniform(0.0, 1.0 - a));
  const int k = static_cast<int>(rng.UniformInt(8));
  Eigen::Vector2f du(static_cast<float>(a), 0.0f), dv(0.0f, static_cast<float>(a));
  if (k & 1) std::swap(du, dv);
  if (k & 2) du = -du;
  if (k & 4) dv = -dv;
  const Eigen::Vector2f centre = (c + Vector2d(a / 2, a / 2)).cast<float>();
  return UvRect{centre - 0.5f * (du + dv), du, dv};
}

class TownBuilder {
 public:
  explicit TownBuilder(const SceneOptions& o)
      : o_(o), L_(o.layout), D_(o.density), T_(o.textures), seed_(o.seed) {
    pitch_ = RoadPitch(L_);
    X_ = L_.blocks_east * pitch_.x();
    Y_ = L_.blocks_north * pitch_.y();
    hw_ = L_.road_width_m / 2.0;
    pw_ = L_.pavement_width_m;
    kh_ = L_.kerb_height_m;
    tile_m_ = T_.ground_px / T_.ground_px_per_m;
  }

  SceneModel Build() {
    model_.name = o_.name;
    model_.lat = o_.geo_reference.lat;
    model_.lon = o_.geo_reference.lon;
    model_.h = o_.geo_reference.h;
    for (const char* s : {"winter", "spring", "summer", "autumn"}) model_.variants.push_back({s, "season"});
    for (const char* s : {"parked_A", "parked_B", "parked_C"}) model_.variants.push_back({s, "parked"});
    for (int k = 1; k <= D_.traffic_variants; ++k) {
      model_.variants.push_back({"traffic_" + std::to_string(k), "traffic"});
    }
    MakeSharedMaterials();
    LayOutRoads();
    LayOutBlocks();
    for (std::size_t i = 0; i < segments_.size(); ++i) BuildRoad(i);
    for (std::size_t i = 0; i < blocks_.size(); ++i) BuildBlock(i);
    BuildParkedCars();
    BuildTraffic();
    BuildRoute();
    // The renderer shades rays that leave the town as sky (no dome that would block the sun);
    // a mesh-less node carries the class so the scene names all 12.
    NewObject("sky", SemanticClass::kSky);
    return std::move(model_);
  }

 private:
  RandomSequence Rng(std::string_view what, std::uint64_t index, std::uint64_t sub = 0) const {
    return RandomStream(seed_, std::string("scenes/").append(what)).At(index, sub);
  }

  int AddTexture(const std::string& name, RgbImage image) {
    model_.textures.push_back(std::move(image));
    model_.texture_names.push_back(name);
    return static_cast<int>(model_.textures.size() - 1);
  }
  int AddMaterial(const std::string& name, int texture, Vector4f color = Vector4f::Ones()) {
    model_.materials.push_back({name, color, texture, 0.9f});
    return static_cast<int>(model_.materials.size() - 1);
  }
  SceneObject& NewObject(const std::string& name, SemanticClass c) {
    SceneObject obj;
    obj.name = name;
    obj.semantic_class = c;
    obj.instance_id = ++next_instance_;
    model_.objects.push_back(std::move(obj));
    return model_.objects.back();
  }
  // A moving actor of traffic variant `variant` (traffic_<variant>) drawn from `pool`, the
  // density pool a drive's street node thins.
  SceneObject& NewTrafficActor(const std::string& name, SemanticClass c, int variant, const char* pool) {
    SceneObject& obj = NewObject(name, c);
    obj.variant = "traffic_" + std::to_string(variant);
    obj.variant_group = "traffic";
    obj.pool = pool;
    return obj;
  }
  static void AddPart(SceneObject& obj, const std::string& name, TriMesh mesh, int material,
                      const std::string& variant = "", const std::string& group = "") {
    obj.parts.push_back({name, std::make_shared<const TriMesh>(std::move(mesh)), material, variant, group});
  }

  void MakeSharedMaterials();

  // ---- layout ---------------------------------------------------------------------------

  void LayOutRoads();

  void AddBlock(const Rect& r, std::array<bool, 4> front, const std::array<bool, 4>& inner,
                BlockKind kind, bool ring_loop);

  void LayOutBlocks();

  // ---- roads ----------------------------------------------------------------------------

  // ---- ground surfaces (town_road_surface.cpp) -----------------------------------------

  using TileMeshes = std::array<TriMesh, kCornerTiles>;
  using TileMaterials = std::array<int, kCornerTiles>;

  // The corner tiles of asphalt and paving, their variants (wheel-path polish) and the
  // materials of the marks on the road.
  void MakeGroundMaterials();

  // Corner tile of world cell (i, j) of the tile lattice (side tile_m_, origin at 0, 0): its
  // four corners' colours are keyed by their lattice indices, so neighbours agree.
  int GroundTileAt(int i, int j) const;

  // Cuts `r` along the tile lattice and adds each piece at height z to the mesh of its tile,
  // with UVs continuous in world x/y.
  void GroundQuads(TileMeshes& meshes, const Rect& r, double z) const;

  // One part per non-empty tile mesh, named `name`_<tile>.
  static void AddGroundParts(SceneObject& obj, const std::string& name, TileMeshes& meshes,
                             const TileMaterials& materials);

  // A quad over `r` at height z whose UVs are world x/y over `period_m` (for seamless
  // textures under repeat wrap).
  static void WorldQuad(TriMesh& mesh, const Rect& r, double z, double period_m);

  // Access covers, patches, cracks, the centre joint, wheel-path polish and oil stains of
  // street segment `s` (road_surface densities), as parts of `road`.
  void BuildRoadMarks(SceneObject& road, const Segment& s, RandomSequence& rng);

  // The four wheel paths of segment `s`, each two nested strips (a soft edge) of the asphalt
  // tiles darkened by road_surface.wheel_path_polish.
  void AddWheelPaths(SceneObject& road, const Segment& s);

  // Oil stains of segment `s`: in the parking strips and before inner streets' stop lines.
  TriMesh OilStains(const Segment& s, RandomSequence& rng) const;

  // A flat marking quad: centre c, along unit d, length len, width w.
  static void Mark(TriMesh& m, RandomSequence& rng, const Vector2d& c, const Vector2d& d,
                   double len, double w);

  void BuildRoad(std::size_t index);

  // ---- blocks ---------------------------------------------------------------------------

  void BuildBlock(std::size_t index);

  void BuildFrontage(const Block& b, const Rect& lot, std::size_t block, std::size_t fi);

  // ---- objects --------------------------------------------------------------------------

  bool TryBuilding(const Vector2d& c, const Frontage& f, double w, double depth, const Rect& lot,
                   const BlockLook& look, std::uint64_t key);

  // Tree, car and bike shapes come from small libraries whose meshes every instance shares
  // (the .glb stores each shape once); instances differ by shape, heading and material.
  struct TreeShape {
    std::shared_ptr<const TriMesh> trunk, crown, branches;
    int bark = -1;
    std::size_t foliage = 0;
  };
  static constexpr std::uint64_t kTreeShapes = 32, kCarShapes = 16, kBikeShapes = 8;

  const TreeShape& TreeShapeAt(std::uint64_t index);

  void BuildTree(const Vector2d& p, double z, std::string_view stream, std::uint64_t key);

  void BuildStreetLight(const Vector2d& p, const Frontage& f, std::uint64_t key);

  void BuildSign(const Vector2d& p, const Vector2d& facing, SignKind kind, RandomSequence& rng);

  void BuildFence(const Vector2d& p, const Vector2d& dir, double len, RandomSequence& rng);

  TriMesh BikeMesh(RandomSequence& rng);

  void BuildBikeRack(const Vector2d& p, const Frontage& f, std::uint64_t key);

  // Car body in its local frame: x forward, y left, z up, origin on the ground.
  struct CarShape {
    std::shared_ptr<const TriMesh> body, wheels;
    int texture = -1;
  };

  void AddCar(SceneObject& obj, RandomSequence& rng);

  CarShape MakeCarShape(RandomSequence& rng);

  void BuildParkedCars();

  // ---- moving actors --------------------------------------------------------------------

  // A closed path with arcs, as dense points; keyframes are taken at its vertices.
  static std::vector<Vector2d> RoundedLoop(const std::vector<Vector2d>& corners, double radius);

  static std::vector<Vector2d> Offset(const std::vector<Vector2d>& loop, double right);

  // Keyframes of an actor moving at `speed` around a closed loop, starting at arc length
  // `phase` along it.
  static ActorTrack LoopTrack(const std::vector<Vector2d>& loop, double z, double speed, double phase);

  std::vector<Vector2d> RingCentre() const;

  void BuildTraffic();

  // Street actors of traffic variant `variant` (docs/moving_things.md): cars on the inner
  // streets that stop at the stop lines, cyclists on the ring, walkers who cross the inner
  // streets on the zebras; then the pool ranks that drives draw densities by.
  void BuildStreetCars(int variant);
  void BuildCyclists(int variant);
  void AddCyclist(SceneObject& obj, RandomSequence& rng);
  void BuildCrossingWalkers(int variant);
  void AssignPoolRanks();

  TriMesh PedestrianMesh(RandomSequence& rng, double& height);

  void AddPedestrian(SceneObject& obj, RandomSequence& rng);

  void BuildWalkersAroundBlock(const Block& b, std::size_t index);

  void BuildRoute();

  const SceneOptions& o_;
  const LayoutOptions& L_;
  const DensityOptions& D_;
  const TextureOptions& T_;
  std::uint64_t seed_;
  Vector2d pitch_;
  double X_ = 0, Y_ = 0, hw_ = 0, pw_ = 0, kh_ = 0;
  SceneModel model_;
  std::uint32_t next_instance_ = 0;
  std::uint64_t sign_count_ = 0, fence_count_ = 0;
  std::vector<Segment> segments_;
  std::vector<Block> blocks_;
  std::vector<Rect> building_rects_;
  std::vector<TreeShape> tree_shapes_;
  std::vector<CarShape> car_shapes_;
  std::map<std::pair<int, std::size_t>, int> car_materials_;
  std::vector<std::shared_ptr<const TriMesh>> bike_shapes_;
  std::vector<int> bike_materials_;
  double tile_m_ = 8.0;  // side of a ground corner tile [m]
  TileMaterials asphalt_{}, paving_{};
  std::array<TileMaterials, 2> polish_{};  // wheel-path edge and centre
  int patch_ = -1, oil_ = -1, sealant_ = -1, crack_ = -1;
  std::vector<int> covers_;
  std::vector<int> roof_, bark_, fence_, sign_speed_, car_tex_;
  std::array<std::vector<int>, 3> foliage_;
  int kerb_ = -1, paint_ = -1, snow_ = -1, lawn_ = -1, metal_ = -1, lamp_ = -1, tyre_ = -1;
  int bike_metal_ = -1, fabric_tex_ = -1, skin_ = -1, sign_stop_ = -1, sign_park_ = -1, sign_cross_ = -1;
};

}  // namespace semnav::scenes::internal::town
