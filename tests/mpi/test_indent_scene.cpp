// The indent scene's 3D mesh solves on 1 and 2 ranks with the same result.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include <petsctime.h>

#include <sstream>

#include "cgc/path/checkpoint.hpp"
#include "cgc/scene/checkpointed_run.hpp"
#include "cgc/scene/indent_report.hpp"
#include "cgc/scene/indent_scene.hpp"

namespace {

// A very coarse quarter film: `elements` through the thickness (quadrature 13 resolves r0 at 4),
// weak adhesion, `states` states of loading.
cgc::scene::IndentSceneOptions small_indent(int states, int elements = 4) {
  cgc::scene::IndentSceneOptions o;
  o.mesh.elements_per_R0 = elements;
  o.quadrature = 13;
  o.path.max_steps = states;
  o.path.progress = false;
  o.mesh.R0 = o.R0();
  return o;
}

std::unique_ptr<cgc::assembly::Problem> indent_problem(MPI_Comm comm, const cgc::scene::IndentSceneOptions& o) {
  o.validate();
  std::unique_ptr<cgc::assembly::Problem> problem;
  REQUIRE(cgc::assembly::make_problem(comm, cgc::scene::indent_mesh(o), cgc::mesh::Partitioner::metis, cgc::scene::indent_problem_spec(o), &problem) == 0);
  return problem;
}

PetscErrorCode no_point(const cgc::path::PathPoint&) { return 0; }
PetscErrorCode no_state(const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return 0; }

// 25 states of loading: enough to be in contact (the tip reaches the film at u = gap = 1.5 r0).
std::vector<cgc::path::PathPoint> indent(MPI_Comm comm, double gamma_W = 1000, double azimuth = 0,
                                   bool attraction = true, std::vector<cgc::path::Jump>* jumps = nullptr,
                                   std::vector<cgc::path::PathPoint>* minima = nullptr) {
  cgc::scene::IndentSceneOptions o = small_indent(25);
  if (jumps) o.path.following = cgc::path::PathOptions::Following::jump;
  o.numbers.gamma_W = gamma_W;
  o.azimuth = azimuth;
  o.attraction = attraction ? PETSC_TRUE : PETSC_FALSE;
  auto problem = indent_problem(comm, o);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  if (jumps) *jumps = path.jumps();
  if (minima) *minima = path.minima();
  return path.path();
}

// P at travel u, interpolated linearly between the first two traced states around it (NaN if
// the path does not reach u).
double load_at(const std::vector<cgc::path::PathPoint>& path, double u) {
  for (size_t i = 1; i < path.size(); ++i)
    if ((path[i - 1].u - u) * (path[i].u - u) <= 0 && path[i].u != path[i - 1].u)
      return path[i - 1].P + (u - path[i - 1].u) / (path[i].u - path[i - 1].u) * (path[i].P - path[i - 1].P);
  return NAN;
}

}  // namespace

TEST_CASE("coarse indent: the 3D film solves into contact, 2 ranks equal 1 rank") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  // The states, then the least force located between them (the attraction before contact).
  std::vector<double> serial;
  int n = 0;
  if (rank == 0) {
    std::vector<cgc::path::PathPoint> minima;
    for (const auto& p : indent(PETSC_COMM_SELF, 1000, 0, true, nullptr, &minima)) serial.insert(serial.end(), {p.u, p.P});
    n = static_cast<int>(serial.size() / 2);
    for (const auto& p : minima) serial.insert(serial.end(), {p.u, p.P});
  }
  int m = static_cast<int>(serial.size() / 2) - n;
  MPI_Bcast(&n, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  MPI_Bcast(&m, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  serial.resize(2 * (n + m));
  MPI_Bcast(serial.data(), 2 * (n + m), MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  std::vector<cgc::path::PathPoint> minima;
  const auto pts = indent(PETSC_COMM_WORLD, 1000, 0, true, nullptr, &minima);
  REQUIRE(static_cast<int>(pts.size()) == n);
  REQUIRE(static_cast<int>(minima.size()) == m);
  REQUIRE(m == 1);  // the most attractive state before contact, at u = 0.96 r0
  CHECK(minima[0].u < 1.5);
  CHECK(minima[0].P < 0);
  REQUIRE(n == 25);
  // The path reached contact: the load turns compressive once the tip meets the film.
  CHECK(pts.back().u > 1.5);
  CHECK(pts.back().P > 0);
  // Weak adhesion (gamma_W = 1000): no attraction before contact beyond a tiny fraction of the
  // final load.
  for (const auto& p : pts)
    if (p.u < 1.0) CHECK(p.P > -1e-3 * pts.back().P);
  // Partition-independent to roundoff (see the sphere scene's test for the margin).
  double Pmax = 0;
  for (int i = 0; i < n; ++i) Pmax = std::max(Pmax, std::abs(serial[2 * i + 1]));
  for (int i = 0; i < n; ++i) {
    CAPTURE(i);
    CHECK(std::abs(pts[i].u - serial[2 * i]) < 1e-8);
    CHECK(std::abs(pts[i].P - serial[2 * i + 1]) < 1e-8 * Pmax);
  }
  // The located minimum: its solves follow the same decisions on either partition, so it
  // agrees like the states do.
  CHECK(std::abs(minima[0].u - serial[2 * n]) < 1e-8);
  CHECK(std::abs(minima[0].P - serial[2 * n + 1]) < 1e-8 * Pmax);
}

TEST_CASE("coarse indent: the quarter model sees the pyramid's fourfold symmetry") {
  // Turned by 90 degrees about its axis the pyramid is the same body: the same path to roundoff
  // (the face normals are rotated by a 90-degree rotation matrix built from cos/sin: 1e-16).
  const auto a = indent(PETSC_COMM_WORLD), b = indent(PETSC_COMM_WORLD, 1000, 90);
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CAPTURE(i);
    CHECK(b[i].u == Approx(a[i].u).margin(1e-9));
    CHECK(b[i].P == Approx(a[i].P).margin(1e-9 * std::abs(a.back().P)));
  }
}

TEST_CASE("coarse indent: strong adhesion attracts before contact and lowers the load") {
  const auto weak = indent(PETSC_COMM_WORLD, 1000), strong = indent(PETSC_COMM_WORLD, 10);
  const double gap = 0.06 * 25.0;  // tip meets the undeformed film at u = g0 = 1.5 r0
  double weak_min = 0, strong_min = 0;
  for (const auto& p : weak)
    if (p.u < gap) weak_min = std::min(weak_min, p.P);
  for (const auto& p : strong)
    if (p.u < gap) strong_min = std::min(strong_min, p.P);
  CAPTURE(weak_min, strong_min);
  // 100 times the adhesion (gamma_W 1000 -> 10): the attraction before contact grows by about
  // that much (it is w0 over the interacting area); at least 30 times is asserted, allowing for
  // the film's deformation toward the tip under the strong pull.
  CHECK(strong_min < 0);
  CHECK(strong_min < 30 * weak_min);
  // At the same travel in contact (the last one both paths reached), the strongly adhering
  // film pushes back less.
  const double u = std::min(weak.back().u, strong.back().u);
  CAPTURE(u);
  REQUIRE(u > gap);
  CHECK(load_at(strong, u) < load_at(weak, u));
}

TEST_CASE("coarse indent: weak adhesion is close to adhesion switched off") {
  // gamma_W = 1000 against the same run with the attractive terms dropped (repulsive wall
  // only): the paths differ by the adhesive pull alone, which at this strength is a small part
  // of the load once the indenter is well in contact.
  const auto weak = indent(PETSC_COMM_WORLD, 1000), off = indent(PETSC_COMM_WORLD, 1000, 0, false);
  for (const auto& p : off) CHECK(p.P >= 0);  // nothing attracts
  const double u_end = std::min(weak.back().u, off.back().u), deep = 0.15 * 25.0;
  REQUIRE(u_end > deep);
  for (const auto& p : weak) {
    if (p.u > u_end || p.u < off.front().u) continue;
    const double Poff = load_at(off, p.u);
    CAPTURE(p.u, p.P, Poff);
    REQUIRE(std::isfinite(Poff));
    CHECK(p.P < Poff);  // adhesion only pulls
    // Measured on this 4-element film: the adhesive share falls from 3.4 % of the load just after
    // contact (u = 0.08 R0) to 0.26-0.5 % beyond 0.15 R0 of travel (it acts on the ring around
    // the contact while the load grows with the contact area); 1 % leaves a factor 2.
    if (p.u >= deep) CHECK(Poff - p.P < 0.01 * Poff);
  }
}

TEST_CASE("coarse indent, strong adhesion followed as the experiment: the film jumps to the tip at once") {
  // gamma_W = 2.17: at the initial gap the flat film has no equilibrium nearby. Followed as the
  // experiment (-path jump), the first state is where it lands, touching the tip and pulled
  // harder, reported as a jump at u = 0; every later jump on loading (a ring of the surface
  // snapping onto the faces) also lands more attracted; every state is stable.
  std::vector<cgc::path::Jump> jumps;
  const auto pts = indent(PETSC_COMM_WORLD, 2.17, 0, true, &jumps);
  REQUIRE(pts.size() == 25);
  REQUIRE(!jumps.empty());
  CHECK(pts.front().landed);
  CHECK(pts.front().u == 0);
  CHECK(jumps.front().kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps.front().u == 0);
  CHECK(jumps.front().a_to > 0);
  CHECK(std::isnan(jumps.front().P_limit));  // no states before it to extrapolate from
  for (const auto& j : jumps) {
    CAPTURE(j.u, j.P_from, j.P_to);
    CHECK(j.P_to < j.P_from);
  }
  for (const auto& p : pts) {
    CAPTURE(p.u, p.P);
    CHECK(p.stable);
    if (p.u < 1.5) CHECK(p.P < 0);  // before the tip reaches the undeformed surface (gap 1.5 r0)
  }
}

TEST_CASE("coarse indent: a checkpoint written on all ranks goes on on one") {
  // 10 states on every rank, saved to a file; each rank then reads it into a serial problem
  // and goes on to state 14: the same states as the serial run that never stopped, to the
  // margin of partition independence (the first test), which is what separates the saved state
  // from the serial run's.
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const std::string file = "indent_checkpoint_" + std::to_string(size) + ".bin";
  const cgc::scene::IndentSceneOptions o10 = small_indent(10), o14 = small_indent(14);
  const std::string scene = cgc::scene::indent_scene_name(o10);
  CHECK(cgc::scene::indent_scene_name(o14) == scene);  // max_steps does not make another scene
  {
    auto problem = indent_problem(PETSC_COMM_WORLD, o10);
    cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o10));
    REQUIRE(path.setup() == 0);
    REQUIRE(path.run(no_point, no_state) == 0);
    cgc::path::SavedRun saved;
    saved.scene = scene;
    saved.wall_seconds = 12.5;
    REQUIRE(path.checkpoint(&saved.path) == 0);
    // A jump, as an experiment's run would have saved (a traced run derives its own from its
    // states), to see every field of it come back.
    saved.path.jumps.push_back(cgc::path::Jump{cgc::path::Jump::Kind::pull_off, 0.5, -0.25, 2.0, -0.125, 0.0, -0.375, true});
    REQUIRE(cgc::path::write_checkpoint(file, *problem, saved) == 0);
  }
  auto serial = indent_problem(PETSC_COMM_SELF, o14);
  cgc::path::PathFollower whole(*serial, cgc::scene::indent_path_options(o14));
  REQUIRE(whole.setup() == 0);
  REQUIRE(whole.run(no_point, no_state) == 0);
  cgc::path::SavedRun saved;
  REQUIRE(cgc::path::read_checkpoint(file, scene, *serial, &saved) == 0);
  CHECK(saved.wall_seconds == 12.5);
  CHECK(saved.runs == 1);
  REQUIRE(saved.path.path.size() == 10);
  REQUIRE(saved.path.jumps.size() == 1);
  const cgc::path::Jump& j = saved.path.jumps[0];
  CHECK((j.kind == cgc::path::Jump::Kind::pull_off && j.u == 0.5 && j.P_from == -0.25 && j.a_from == 2.0 && j.P_to == -0.125 &&
         j.a_to == 0.0 && j.P_limit == -0.375 && j.landed));
  cgc::path::PathFollower rest(*serial, cgc::scene::indent_path_options(o14));
  REQUIRE(rest.setup() == 0);
  REQUIRE(rest.resume(saved.path) == 0);
  REQUIRE(rest.run(no_point, no_state) == 0);
  const auto& a = whole.path();
  const auto& b = rest.path();
  REQUIRE(a.size() == 14);
  REQUIRE(b.size() == 14);
  double Pmax = 0;
  for (const auto& p : a) Pmax = std::max(Pmax, std::abs(p.P));
  for (size_t i = 0; i < a.size(); ++i) {
    CAPTURE(i);
    CHECK(std::abs(a[i].u - b[i].u) < 1e-8);
    CHECK(std::abs(a[i].P - b[i].P) < 1e-8 * Pmax);
  }
  // Not read into another scene, another mesh, or from a file that is not there.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  cgc::scene::IndentSceneOptions other = o10;
  other.numbers.gamma_W = 10;
  saved.scene = cgc::scene::indent_scene_name(other);  // (the scene asked for may be the one read into)
  CHECK(cgc::path::read_checkpoint(file, saved.scene, *serial, &saved) != 0);
  auto finer = indent_problem(PETSC_COMM_SELF, small_indent(10, 5));
  CHECK(cgc::path::read_checkpoint(file, scene, *finer, &saved) != 0);
  cgc::scene::IndentSceneOptions wider = o10;  // the same number of nodes, other positions
  wider.mesh.width *= 1.0001;
  auto moved = indent_problem(PETSC_COMM_SELF, wider);
  REQUIRE(moved->global_dofs() == serial->global_dofs());
  CHECK(cgc::path::read_checkpoint(file, scene, *moved, &saved) != 0);
  CHECK(cgc::path::read_checkpoint(file + ".missing", scene, *serial, &saved) != 0);
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const std::string cut = file + ".cut" + std::to_string(rank);  // the first half of it
  {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  CHECK(cgc::path::read_checkpoint(cut, scene, *serial, &saved) != 0);
  PetscPopErrorHandler();
}

namespace {
// One piece of an indent run as the app runs it: the states up to opt's max_steps, saved after
// each; resumed from the piece before when `resume`.
void indent_piece(const cgc::scene::IndentSceneOptions& opt, bool resume) {
  PetscLogDouble started = 0;
  REQUIRE(PetscTime(&started) == 0);
  auto problem = indent_problem(PETSC_COMM_WORLD, opt);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(opt));
  REQUIRE(path.setup() == 0);
  cgc::scene::CheckpointedRun pieces(*problem, opt.output_dir, cgc::scene::indent_scene_name(opt), 0, started);
  if (resume) REQUIRE(pieces.resume(path) == 0);
  CHECK(pieces.resumed() == resume);
  cgc::scene::IndentReport report(PETSC_COMM_WORLD, opt);
  REQUIRE(report.open(pieces) == 0);
  REQUIRE(path.run([&](const cgc::path::PathPoint& p) { return report.point(p); },
                   [&](const cgc::path::RecordTarget& t, const cgc::path::PathPoint& p, Vec x) {
                     return report.state(*problem, t, p, x);
                   },
                   [&] { return pieces.settled(path); }) == 0);
  REQUIRE(pieces.save(path) == 0);
  REQUIRE(report.finish(*problem, path, pieces) == 0);
}

std::string text_of(const std::string& file) {
  std::ifstream in(file);
  std::stringstream all;
  all << in.rdbuf();
  return all.str();
}
}  // namespace

TEST_CASE("coarse indent in two pieces: the resumed run reports as one run") {
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  cgc::scene::IndentSceneOptions o = small_indent(6);
  o.output_dir = "indent_pieces_" + std::to_string(size);
  indent_piece(o, false);
  o.path.max_steps = 9;
  indent_piece(o, true);
  const std::string curve = text_of(o.output_dir + "/curve.csv"), summary = text_of(o.output_dir + "/summary.json");
  CHECK(std::count(curve.begin(), curve.end(), '\n') == 1 + 9);  // header, the first piece's 6, the second's 3
  CHECK_THAT(summary, Catch::Contains("\"runs\": 2") && Catch::Contains("\"steps\": 9"));
  CHECK_THAT(summary, Catch::Contains("\"completed\": \"no: "));  // (stopped at max_steps)
}

namespace {
// A coarse film (8 elements along R0; quadrature 7 resolves r0 there) under the equal-area
// cone, loaded for 25 states: the round film's (r, z) section (the scene's -indenter cone), or
// the square quarter film of the 3D scene with the cone in place of the pyramid.
std::vector<cgc::path::PathPoint> cone_indent(MPI_Comm comm, bool axisymmetric) {
  cgc::scene::IndentSceneOptions o = small_indent(25, 8);
  o.quadrature = 7;
  o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
  o.validate();
  cgc::scene::IndentMeshOptions m = o.mesh;
  m.axisymmetric = axisymmetric;
  cgc::assembly::ProblemSpec spec = cgc::scene::indent_problem_spec(o);
  if (!axisymmetric) spec.load_direction = cgc::Vec3(0, 0, -4);  // the quarter's share
  std::unique_ptr<cgc::assembly::Problem> problem;
  REQUIRE(cgc::assembly::make_problem(comm, cgc::scene::indent_scene_mesh(m), cgc::mesh::Partitioner::metis, spec, &problem) == 0);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  return path.path();
}
}  // namespace

TEST_CASE("coarse cone: the round film's section carries the load of the 3D quarter film") {
  // The same cone, the same element size (8 elements along R0) on the round film's (r, z)
  // section and on the 3D quarter film: the axisymmetric model (-indenter cone) must carry the
  // 3D film's load: sign, share of the quarter, ring measure and the cone's geometry alike.
  const auto round = cone_indent(PETSC_COMM_WORLD, true), square = cone_indent(PETSC_COMM_WORLD, false);
  REQUIRE(round.size() == 25);
  const double R0 = 25.0, gap = 0.06 * R0, deep = 0.15 * R0;
  const double u_end = std::min(round.back().u, square.back().u);
  REQUIRE(u_end > deep + 1.0);
  int apart = 0, in_contact = 0;
  for (const auto& p : round) {
    if (p.u > u_end || p.u < square.front().u) continue;
    const double P3 = load_at(square, p.u);
    CAPTURE(p.u, p.P, P3);
    REQUIRE(std::isfinite(P3));
    // What separates them is how the hexahedra facet the round film (squares of 3.1 r0 against
    // rings). Measured: before contact (the attraction) within 0.9 %; in contact 14 % at its
    // onset, where P is small and steep, falling as the contact covers more elements (5 % at
    // 0.09 R0, 2.2 % at 0.15 R0, 1.2 % and 0.8 % at 0.18 and 0.21 R0). Asserted with a factor 2
    // where the difference has settled: before the tip is within 0.5 r0 of the film, and beyond
    // 0.15 R0 of travel.
    if (p.u < gap - 0.5) {
      ++apart;
      CHECK(std::abs(p.P - P3) <= 0.02 * std::abs(P3));
    }
    if (p.u > deep) {
      ++in_contact;
      CHECK(std::abs(p.P - P3) <= 0.025 * P3);
    }
  }
  CHECK(apart >= 3);  // (states on both stretches were compared)
  CHECK(in_contact >= 2);
}

namespace {
// The cone at gamma_W = 1000 on the round film, `elements` along R0 at `order`, loaded for 30
// states (quadrature 13: 0.48 r0 between contact points at 4 elements).
std::vector<cgc::path::PathPoint> cone_at_order(MPI_Comm comm, int elements, int order) {
  cgc::scene::IndentSceneOptions o = small_indent(30, elements);
  o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
  o.order = order;
  auto problem = indent_problem(comm, o);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  return path.path();
}
}  // namespace

TEST_CASE("cone at order 2: Q2P1 on a coarse film is nearer the fine film's P(u) than Q1P0 on as many nodes") {
  // Q2P1 at 4 elements along R0 has the nodes of Q1P0 at 8; the reference is Q1P0 at 16.
  // Measured beyond 0.1 R0 of travel (the largest relative difference of P over the states):
  // Q2P1 at 4 is 2.0 % off the reference, Q1P0 at 8 is 6.0 % off; the reference itself is 0.63 %
  // off Q1P0 at 32 (and Q2P1 at 4 1.4 %, Q2P1 at 8 0.36 %), so the order of the two holds
  // whatever the reference's own error.
  const auto q2 = cone_at_order(PETSC_COMM_WORLD, 4, 2), q1 = cone_at_order(PETSC_COMM_WORLD, 8, 1),
             fine = cone_at_order(PETSC_COMM_WORLD, 16, 1);
  const double R0 = 25.0, deep = 0.1 * R0;
  int compared = 0;
  double worst_q2 = 0, worst_q1 = 0;
  for (const auto& p : q2) {
    const double Pf = load_at(fine, p.u), P1 = load_at(q1, p.u);
    if (p.u < deep || !std::isfinite(Pf) || !std::isfinite(P1)) continue;
    ++compared;
    worst_q2 = std::max(worst_q2, std::abs(p.P - Pf) / Pf);
    worst_q1 = std::max(worst_q1, std::abs(P1 - Pf) / Pf);
  }
  CAPTURE(compared, worst_q2, worst_q1);
  REQUIRE(compared >= 3);
  CHECK(worst_q2 < worst_q1);
}

TEST_CASE("cone at gamma_W = 2.17 traced: a start from which the surfaces jump together says so and names the experiment's path") {
  // nu = 0.45 at 10 el/R0 (the hard-case matrix's case): the state at u = 0 converges (the film
  // already pulled to the tip), the trace's second state one first step on does not; the stop
  // must say where and what to do, not advise a start further apart (the first state stood).
  cgc::scene::IndentSceneOptions o = small_indent(20, 10);
  o.quadrature = cgc::scene::IndentSceneOptions{}.quadrature;  // (the app's, as the matrix ran it)
  o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
  o.numbers.gamma_W = 2.17;
  o.film.nu = 0.45;
  o.path.following = cgc::path::PathOptions::Following::trace;
  auto problem = indent_problem(PETSC_COMM_WORLD, o);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  CHECK_FALSE(path.completed());
  CHECK(path.path().size() == 1);
  CHECK_THAT(path.diagnosis(), Catch::Contains("jump together") && Catch::Contains("-path jump"));
  // Followed as the experiment (what -path auto picks here), the same case goes on.
  o.path.following = cgc::path::PathOptions::Following::jump;
  cgc::path::PathFollower experiment(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(experiment.setup() == 0);
  REQUIRE(experiment.run(no_point, no_state) == 0);
  CHECK(experiment.path().size() == 20);
}

TEST_CASE("cone at gamma_W = 2.17 followed as the experiment: stretched relaxations land where the damped steps alone do") {
  // The default cone film (10 el/R0), loaded to 0.2 R0 and unloaded to 0.05 R0: 7 jumps on
  // loading (the film to the tip at u = 0, then ring by ring) and 3 on unloading. The reference
  // is the relaxation by damped Newton steps alone (JumpStrategy::stretch off): the same states
  // and jumps, each landing on the same stable state; and the stretches must make the
  // relaxations cheaper: measured 320 Newton iterations against 390 (0.82; a jump's count holds
  // the static steps that found no state before its relaxation too, the same in both), asked
  // below 0.9.
  auto run = [](bool stretch, std::vector<cgc::path::Jump>* jumps, int* relax_its) {
    cgc::scene::IndentSceneOptions o;
    o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
    o.numbers.gamma_W = 2.17;
    o.u_max = 0.2, o.u_end = 0.05;
    o.path.following = cgc::path::PathOptions::Following::jump;
    o.path.stretch_relaxations = stretch;
    o.path.progress = false;
    o.mesh.R0 = o.R0();
    auto problem = indent_problem(PETSC_COMM_WORLD, o);
    cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
    REQUIRE(path.setup() == 0);
    REQUIRE(path.run(no_point, no_state) == 0);
    REQUIRE(path.completed());
    *jumps = path.jumps();
    *relax_its = 0;
    for (const auto& p : path.path())
      if (p.landed) *relax_its += p.newton_its;
    return path.path();
  };
  std::vector<cgc::path::Jump> damped_jumps, stretched_jumps;
  int damped_its, stretched_its;
  const auto damped = run(false, &damped_jumps, &damped_its);
  const auto stretched = run(true, &stretched_jumps, &stretched_its);
  REQUIRE(damped_jumps.size() == 10);
  REQUIRE(stretched_jumps.size() == damped_jumps.size());
  REQUIRE(stretched.size() == damped.size());
  // A landing is the stable state that settle()'s Newton converges to at the SNES tolerance
  // (residual 1e-8 E r0^2): two relaxations reaching the same minimum agree to about that over
  // the film's stiffness, far below 1e-6 of P (measured: to all 10 printed digits).
  for (size_t i = 0; i < damped_jumps.size(); ++i) {
    CAPTURE(i, damped_jumps[i].u, damped_jumps[i].P_to, stretched_jumps[i].P_to);
    CHECK(stretched_jumps[i].kind == damped_jumps[i].kind);
    CHECK(stretched_jumps[i].u == Approx(damped_jumps[i].u).margin(1e-9));
    CHECK(stretched_jumps[i].P_to == Approx(damped_jumps[i].P_to).epsilon(1e-6));
  }
  for (size_t i = 0; i < damped.size(); ++i) {
    CAPTURE(i, damped[i].u, damped[i].P, stretched[i].P);
    CHECK(stretched[i].u == Approx(damped[i].u).margin(1e-9));
    CHECK(stretched[i].P == Approx(damped[i].P).epsilon(1e-6).margin(1e-9));
  }
  CAPTURE(damped_its, stretched_its);
  CHECK(stretched_its < 0.9 * damped_its);
}

TEST_CASE("cone at gamma_W = 2.17 followed as the experiment: the limit-point forces it extrapolates are the traced path's") {
  // The default cone film (10 el/R0) snaps ring by ring on loading. The traced path locates each
  // limit point (its force by the parabola through the states around it: to some 1e-6 E R0^2,
  // test_path.cpp's estimate at these state spacings); the experiment's path leaves from the last
  // stable state before it, up to jump_du short, whose force is off to first order (the square
  // root of the distance in u), and extrapolates to the limit point along the softening of its
  // last two states (Jump::P_limit), to second order. The traced path to u = 0.2435 R0 in 300
  // states holds 8 such limit points (after the film's jump to the tip at the start, which has
  // no states before it). Measured: each extrapolated force nearer the traced one than the last
  // state's; summed 1.55e-3 E R0^2 against the last states' 6.0e-3 (0.26). Asked below 0.33:
  // with lambda from the ratio of norms (it put the limit points at half their distance) and
  // the steps not ending short of them, the build before commit ed56b49 measured 0.37.
  auto options = [](cgc::path::PathOptions::Following following) {
    cgc::scene::IndentSceneOptions o;
    o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
    o.numbers.gamma_W = 2.17;
    o.u_max = 0.25, o.u_end = 0.05;
    o.path.following = following;
    o.path.max_steps = 300;
    o.path.progress = false;
    o.mesh.R0 = o.R0();
    return o;
  };
  auto jumps_of = [](const cgc::scene::IndentSceneOptions& o) {
    auto problem = indent_problem(PETSC_COMM_WORLD, o);
    cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
    REQUIRE(path.setup() == 0);
    REQUIRE(path.run(no_point, no_state) == 0);
    return path.jumps();
  };
  const auto traced = jumps_of(options(cgc::path::PathOptions::Following::trace));
  const auto jumped = jumps_of(options(cgc::path::PathOptions::Following::jump));
  const double jump_du = cgc::path::PathOptions{}.jump_du;
  double limit_off = 0, from_off = 0;
  int matched = 0;
  for (const auto& t : traced) {
    if (t.kind != cgc::path::Jump::Kind::jump_in) continue;
    // The experiment leaves from within jump_du before its limit point; the traced path
    // locates it between states up to limit_ds (0.01) apart along the path, by a parabola
    // (measured: the two 9e-5 to 9e-4 r0 apart). Neighbouring limit points are 0.8 r0 apart.
    const auto j = std::min_element(jumped.begin(), jumped.end(), [&](const cgc::path::Jump& a, const cgc::path::Jump& b) {
      return std::abs(a.u - t.u) + (a.kind != t.kind) * 1e9 < std::abs(b.u - t.u) + (b.kind != t.kind) * 1e9;
    });
    CAPTURE(t.u, t.P_limit);
    REQUIRE(j != jumped.end());
    REQUIRE(std::abs(j->u - t.u) < 2 * jump_du);
    REQUIRE(std::isfinite(j->P_limit));
    CAPTURE(j->u, j->P_from, j->P_limit);
    CHECK(std::abs(j->P_limit - t.P_limit) < std::abs(j->P_from - t.P_limit));
    limit_off += std::abs(j->P_limit - t.P_limit), from_off += std::abs(j->P_from - t.P_limit);
    ++matched;
  }
  CHECK(matched == 8);
  CAPTURE(limit_off, from_off);
  CHECK(limit_off < 0.33 * from_off);
}
