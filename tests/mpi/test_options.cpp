// The options' two spellings (the apps' -<name> and DESIGN.md's -cgc_<name>), and choices by name.
#include <catch2/catch.hpp>

#include <string>

#include "cgc/core/options.hpp"
#include "cgc/scene/indent_scene.hpp"
#include "cgc/scene/sphere_scene.hpp"

using Catch::Contains;

namespace {
std::string raised;  // the message of the last error raised

PetscErrorCode remember(MPI_Comm, int, const char*, const char*, PetscErrorCode n, PetscErrorType p,
                        const char* message, void*) {
  if (p == PETSC_ERROR_INITIAL) raised = message ? message : "";
  return n;
}

// The message f fails with ("" if it succeeds).
template <class F>
std::string failure_of(F&& f) {
  raised.clear();
  PetscPushErrorHandler(remember, nullptr);
  const PetscErrorCode e = f();
  PetscPopErrorHandler();
  return e ? raised : "";
}
}  // namespace

TEST_CASE("options spelled -cgc_<name> are the apps' -<name>; the -cgc_ spelling wins over the other") {
  PetscOptionsInsertString(nullptr, "-cgc_gamma_w 10 -cgc_attraction false -gamma_l 30 -cgc_gamma_l 40 -cgc_path jump");
  REQUIRE(cgc::accept_cgc_prefix() == 0);
  PetscBool left;
  PetscOptionsHasName(nullptr, nullptr, "-cgc_gamma_w", &left);
  CHECK_FALSE(left);  // renamed, not left behind as an unknown option
  cgc::scene::IndentSceneOptions opt;
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &opt) == 0);
  CHECK(opt.numbers.gamma_W == 10);
  CHECK_FALSE(opt.attraction);
  CHECK(opt.numbers.gamma_L == 40);
  CHECK(opt.path.following == cgc::path::PathOptions::Following::jump);
  for (const char* name : {"-gamma_w", "-attraction", "-gamma_l", "-path"}) PetscOptionsClearValue(nullptr, name);
}

TEST_CASE("choices are read by name; any other name is refused naming the option and the choices") {
  PetscOptionsInsertString(nullptr, "-kinematics small -partitioner simple");
  cgc::scene::SphereSceneOptions opt;
  REQUIRE(cgc::scene::read_sphere_options(PETSC_COMM_WORLD, &opt) == 0);
  CHECK(opt.kinematics == cgc::element::Kinematics::small);
  CHECK(opt.partitioner == cgc::mesh::Partitioner::simple);
  PetscOptionsClearValue(nullptr, "-kinematics");
  // (BF has no linear theory: -kinematics small -formulation BF is refused, tests/cli.)
  PetscOptionsSetValue(nullptr, "-formulation", "BF");
  cgc::scene::SphereSceneOptions bf;
  REQUIRE(cgc::scene::read_sphere_options(PETSC_COMM_WORLD, &bf) == 0);
  CHECK(bf.formulation == cgc::assembly::Formulation::BF);
  CHECK(bf.cutoff == 20.0);  // BF's cut-off unless -cutoff
  PetscOptionsClearValue(nullptr, "-formulation");

  PetscOptionsSetValue(nullptr, "-partitioner", "parmetis");
  cgc::scene::SphereSceneOptions sphere;
  CHECK_THAT(failure_of([&] { return cgc::scene::read_sphere_options(PETSC_COMM_WORLD, &sphere); }),
             Contains("-partitioner must be metis, ptscotch or simple, got parmetis"));
  PetscOptionsSetValue(nullptr, "-partitioner", "metis");
  PetscOptionsSetValue(nullptr, "-indenter", "Cone");  // (names are matched exactly)
  cgc::scene::IndentSceneOptions indent;
  CHECK_THAT(failure_of([&] { return cgc::scene::read_indent_options(PETSC_COMM_WORLD, &indent); }),
             Contains("-indenter must be pyramid or cone, got Cone"));
  PetscOptionsClearValue(nullptr, "-indenter");
  PetscOptionsClearValue(nullptr, "-partitioner");
}

TEST_CASE("need: a user's value checked, the message naming the option, its range and the value given") {
  CHECK_NOTHROW(cgc::need(true, "-x must be > 0", -1.0));
  CHECK_THROWS_WITH(cgc::need(false, "-x must be > 0", -1.0), "-x must be > 0, got -1");
  CHECK_THROWS_WITH(cgc::need(false, "-x must be > 0"), "-x must be > 0");
}

TEST_CASE("the path mode auto (the scenes' default) follows the experiment below gamma_W = 5 and traces above it") {
  using F = cgc::path::PathOptions::Following;
  cgc::scene::IndentSceneOptions indent;  // the defaults: gamma_W = 1000, -path auto
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &indent) == 0);
  CHECK(indent.path.following == F::automatic);
  CHECK(cgc::scene::indent_path_options(indent).following == F::trace);
  cgc::scene::SphereSceneOptions sphere;  // gamma_W = 11.55: the traced S-curve beside Maugis'
  REQUIRE(cgc::scene::read_sphere_options(PETSC_COMM_WORLD, &sphere) == 0);
  CHECK(cgc::scene::sphere_path_options(sphere, cgc::scene::sphere_maugis(sphere)).following == F::trace);
  // Either side of the threshold, and a mode given is kept whatever gamma_W.
  PetscOptionsInsertString(nullptr, "-gamma_w 2.17");
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &indent) == 0);
  CHECK(cgc::scene::indent_path_options(indent).following == F::jump);
  PetscOptionsInsertString(nullptr, "-path trace");
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &indent) == 0);
  CHECK(cgc::scene::indent_path_options(indent).following == F::trace);
  PetscOptionsInsertString(nullptr, "-gamma_w 10 -path auto");
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &indent) == 0);
  CHECK(cgc::scene::indent_path_options(indent).following == F::trace);
  for (const char* name : {"-gamma_w", "-path"}) PetscOptionsClearValue(nullptr, name);
  // The follower has no gamma_W: an unresolved choice is refused there, naming -path.
  cgc::path::PathOptions unresolved;
  unresolved.following = F::automatic;
  CHECK_THROWS_WITH(unresolved.validate(), Catch::Contains("-path auto"));
}

TEST_CASE("the cone factors at every Newton iteration unless -reuse_its says otherwise; the 3D film keeps its factorisation") {
  // (docs/performance.md: on the round film's section a factorisation costs 6 triangular
  // solves, on the 3D film some 40.)
  cgc::scene::IndentSceneOptions film;
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &film) == 0);
  CHECK(film.path.reuse_its == 10);
  PetscOptionsInsertString(nullptr, "-indenter cone");
  cgc::scene::IndentSceneOptions cone;
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &cone) == 0);
  CHECK(cone.path.reuse_its == 0);
  PetscOptionsInsertString(nullptr, "-reuse_its 5");
  cgc::scene::IndentSceneOptions kept;
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &kept) == 0);
  CHECK(kept.path.reuse_its == 5);
  for (const char* name : {"-indenter", "-reuse_its"}) PetscOptionsClearValue(nullptr, name);
}
