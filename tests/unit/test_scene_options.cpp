// Bad scene options are rejected with a message naming the option.
#include <catch2/catch.hpp>

#include "cgc/scene/indent_scene.hpp"
#include "cgc/scene/sphere_scene.hpp"

using Catch::Contains;

TEST_CASE("sphere scene options: defaults valid, bad values named", "[options]") {
  cgc::scene::SphereSceneOptions ok;
  REQUIRE_NOTHROW(ok.validate());
  auto bad = [&](auto change, const char* name) {
    cgc::scene::SphereSceneOptions o;
    change(o);
    CAPTURE(name);
    REQUIRE_THROWS_WITH(o.validate(), Contains(name));
  };
  bad([](auto& o) { o.sphere.nu = 0.5; }, "-nu1");
  bad([](auto& o) { o.block.nu = 0.7; }, "-nu2");
  bad([](auto& o) { o.sphere.E = 0; }, "-E1");
  bad([](auto& o) { o.numbers.gamma_W = -11.55; }, "-gamma_w");
  bad([](auto& o) { o.numbers.gamma_L = 0; }, "-gamma_l");
  bad([](auto& o) { o.mesh.h = 2.5; }, "-h");                       // cannot resolve r0
  bad([](auto& o) { o.mesh.h = 1.0, o.quadrature = 1; }, "-quadrature");  // points 1 r0 apart
  bad([](auto& o) { o.quadrature = 99; }, "-quadrature");
  bad([](auto& o) { o.u_start = 0; }, "-u_start");
  bad([](auto& o) { o.lambda = 0; }, "-lambda");
  bad([](auto& o) { o.mesh.growth = 3; }, "growth");
  bad([](auto& o) { o.mesh.fine_extent = 0; }, "fine_extent");
  bad([](auto& o) { o.mesh.block_width = 0.5; }, "block_width");
  bad([](auto& o) { o.path.max_steps = 1; }, "-max_steps");
}

TEST_CASE("indent scene options: defaults valid, bad values named", "[options]") {
  cgc::scene::IndentSceneOptions ok;
  ok.mesh.R0 = ok.R0();
  REQUIRE_NOTHROW(ok.validate());
  auto bad = [&](auto change, const char* name) {
    cgc::scene::IndentSceneOptions o;
    o.mesh.R0 = o.R0();
    change(o);
    CAPTURE(name);
    REQUIRE_THROWS_WITH(o.validate(), Contains(name));
  };
  bad([](auto& o) { o.film.nu = 0.5; }, "-nu");
  bad([](auto& o) { o.numbers.gamma_W = 0; }, "-gamma_w");
  bad([](auto& o) { o.mesh.elements_per_R0 = 4; }, "-mesh / -quadrature");  // 6 r0 elements, 8 points
  bad([](auto& o) { o.mesh.elements_per_R0 = 1; }, "elements along R0");
  bad([](auto& o) { o.u_max = 0.01; }, "-u_max");
  bad([](auto& o) { o.gap = 0; }, "-gap");
  bad([](auto& o) { o.gap = 0.03; }, "-gap");  // 0.75 r0 (R0 = 25 r0): the tip starts inside the law's core
  bad([](auto& o) { o.path.reuse_its = -1; }, "-reuse_its");
  bad([](auto& o) { o.path.jump_du = 0; }, "-jump_du");
}
