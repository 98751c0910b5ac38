// The options' two spellings: the apps' -<name> and DESIGN.md's -cgc_<name>.
#include <catch2/catch.hpp>

#include "cgc/scene/indent_scene.hpp"
#include "cgc/core/options.hpp"

TEST_CASE("options spelled -cgc_<name> are the apps' -<name>; the -cgc_ spelling wins over the other") {
  PetscOptionsInsertString(nullptr, "-cgc_gamma_w 10 -cgc_attraction false -gamma_l 30 -cgc_gamma_l 40 -cgc_path jump");
  REQUIRE(cgc::accept_cgc_prefix() == 0);
  PetscBool left;
  PetscOptionsHasName(nullptr, nullptr, "-cgc_gamma_w", &left);
  CHECK_FALSE(left);  // renamed, not left behind as an unknown option
  cgc::scene::IndentSceneOptions opt;
  REQUIRE(cgc::scene::read_indent_options(PETSC_COMM_WORLD, &opt) == 0);
  CHECK(opt.gamma_W == 10);
  CHECK_FALSE(opt.attraction);
  CHECK(opt.gamma_L == 40);
  CHECK(opt.path.following == cgc::path::PathOptions::Following::jump);
  for (const char* name : {"-gamma_w", "-attraction", "-gamma_l", "-path"}) PetscOptionsClearValue(nullptr, name);
}
