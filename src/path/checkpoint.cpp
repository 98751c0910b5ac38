#include "cgc/path/checkpoint.hpp"

#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <unordered_map>

#include "cgc/core/gather.hpp"
#include "cgc/core/options.hpp"
#include "cgc/core/replace_file.hpp"

namespace cgc::path {

namespace {

// The file: this magic, the scene's length (uint64) and text, the body's length in doubles
// (uint64) and the body: the run's scalars, the states, the jumps, the record flags, the
// located minima, the softening, and the free dofs as (x, y, z, component, value,
// tangent, the state before). Older formats are read as runs without what they lack: format 1
// without minima, formats 1 and 2 without the softening, formats 1 to 3 without the jumps' force
// at the limit point, formats 1 to 4 without the state before the last and the residual floor.
constexpr char magic[] = "cgc checkpoint 5";
constexpr int format_now = 5;
constexpr const char* older_magic[] = {"cgc checkpoint 1", "cgc checkpoint 2", "cgc checkpoint 3", "cgc checkpoint 4"};
constexpr size_t magic_size = sizeof magic - 1;
// Doubles each (jumps: 7 before format 4; dofs: 6 before format 5).
constexpr int point_record = 9, jump_record = 8, dof_record = 7;
int dof_record_of(int format) { return format >= 5 ? dof_record : dof_record - 1; }

void put(std::vector<double>* b, std::initializer_list<double> values) { b->insert(b->end(), values); }

std::vector<double> encode_run(const SavedRun& r) {
  const PathCheckpoint& c = r.path;
  std::vector<double> b;
  put(&b, {r.wall_seconds, static_cast<double>(r.runs), double(c.retracting), double(c.completed), c.u_started,
           c.orientation, c.step, double(c.tangent), c.u, c.t_u});
  auto put_points = [&b](const std::vector<PathPoint>& points) {
    b.push_back(static_cast<double>(points.size()));
    for (const PathPoint& p : points)
      put(&b, {double(p.step), p.u, p.P, p.a, double(p.newton_its), p.seconds, double(p.retracting),
               double(p.stable), double(p.landed)});
  };
  put_points(c.path);
  b.push_back(static_cast<double>(c.jumps.size()));
  for (const Jump& j : c.jumps)
    put(&b, {j.kind == Jump::Kind::pull_off ? 1.0 : 0.0, j.u, j.P_from, j.a_from, j.P_to, j.a_to, double(j.landed), j.P_limit});
  b.push_back(static_cast<double>(c.recorded.size()));
  for (bool done : c.recorded) b.push_back(done);
  put_points(c.minima);
  put(&b, {c.softness, c.softness_before});
  put(&b, {double(c.before), c.u_before, c.residual_floor});
  return b;
}

// Reads the body in order; a body shorter than its counts say is a damaged file.
class Cursor {
public:
  Cursor(const double* data, size_t n) : data_(data), n_(n) {}
  double next() {
    if (i_ >= n_) throw std::runtime_error("truncated");
    return data_[i_++];
  }
  size_t count(size_t record) {
    const double k = next();
    if (!(k >= 0) || k * record > static_cast<double>(n_ - i_)) throw std::runtime_error("truncated");
    return static_cast<size_t>(k);
  }
  const double* here() const { return data_ + i_; }

private:
  const double* data_;
  size_t n_, i_ = 0;
};

void decode_points(Cursor& in, std::vector<PathPoint>* points) {
  points->resize(in.count(point_record));
  for (PathPoint& p : *points) {
    p.step = static_cast<int>(in.next());
    p.u = in.next(), p.P = in.next(), p.a = in.next();
    p.newton_its = static_cast<int>(in.next());
    p.seconds = in.next();
    p.retracting = in.next() != 0, p.stable = in.next() != 0, p.landed = in.next() != 0;
  }
}

void decode_run(Cursor& in, int format, SavedRun* r) {
  PathCheckpoint& c = r->path;
  r->wall_seconds = in.next();
  r->runs = static_cast<long>(in.next());
  c.retracting = in.next() != 0;
  c.completed = in.next() != 0;
  c.u_started = in.next();
  c.orientation = in.next();
  c.step = in.next();
  c.tangent = in.next() != 0;
  c.u = in.next();
  c.t_u = in.next();
  decode_points(in, &c.path);
  c.jumps.resize(in.count(format >= 4 ? jump_record : jump_record - 1));
  for (Jump& j : c.jumps) {
    j.kind = in.next() != 0 ? Jump::Kind::pull_off : Jump::Kind::jump_in;
    j.u = in.next(), j.P_from = in.next(), j.a_from = in.next(), j.P_to = in.next(), j.a_to = in.next();
    j.landed = in.next() != 0;
    if (format >= 4) j.P_limit = in.next();
  }
  c.recorded.resize(in.count(1));
  for (size_t i = 0; i < c.recorded.size(); ++i) c.recorded[i] = in.next() != 0;
  c.minima.clear();
  if (format >= 2) decode_points(in, &c.minima);
  c.softness = c.softness_before = 0;
  if (format >= 3) c.softness = in.next(), c.softness_before = in.next();
  c.before = false, c.u_before = 0, c.residual_floor = 0;
  if (format >= 5) c.before = in.next() != 0, c.u_before = in.next(), c.residual_floor = in.next();
}

// A dof's key: its node's reference position and its component. The positions come from the
// same mesh generator whatever the partition, so they match exactly.
struct DofKey {
  double x, y, z, c;
  bool operator==(const DofKey& o) const { return x == o.x && y == o.y && z == o.z && c == o.c; }
};
struct DofKeyHash {
  size_t operator()(const DofKey& k) const {
    std::hash<double> h;
    size_t s = h(k.x);
    for (double v : {k.y, k.z, k.c}) s ^= h(v) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    return s;
  }
};

// Fills the checkpoint's x and t of this rank's dofs from the file's dof records; false if a
// dof of this mesh is not among them.
bool place_dofs(const double* records, size_t n, int record, const std::vector<double>& keys, PathCheckpoint* c) {
  std::unordered_map<DofKey, size_t, DofKeyHash> where;
  where.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double* r = records + record * i;
    where.emplace(DofKey{r[0], r[1], r[2], r[3]}, i);
  }
  const size_t mine = keys.size() / 4;
  c->x.resize(mine);
  c->t.resize(mine);
  c->x_before.assign(record > 6 && c->before ? mine : 0, 0.0);
  for (size_t i = 0; i < mine; ++i) {
    const auto it = where.find(DofKey{keys[4 * i], keys[4 * i + 1], keys[4 * i + 2], keys[4 * i + 3]});
    if (it == where.end()) return false;
    const double* r = records + record * it->second;
    c->x[i] = r[4], c->t[i] = r[5];
    if (!c->x_before.empty()) c->x_before[i] = r[6];
  }
  return true;
}

// The event of writing a checkpoint (-log_view), registered once per process.
PetscErrorCode write_event(PetscLogEvent* event) {
  static PetscLogEvent id = -1;
  PetscFunctionBeginUser;
  if (id < 0) PetscCall(PetscLogEventRegister("cgc checkpoint", PETSC_OBJECT_CLASSID, &id));
  *event = id;
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode write_checkpoint(const std::string& file, const assembly::Problem& problem, const SavedRun& run) {
  MPI_Comm comm = problem.comm();
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscLogEvent event;
  PetscCall(write_event(&event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  const std::vector<double> keys = problem.dof_positions();
  const size_t mine = keys.size() / 4;
  const bool before = run.path.before;
  PetscCheck(run.path.x.size() == mine && run.path.t.size() == mine && (!before || run.path.x_before.size() == mine),
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "write_checkpoint: the state has %d entries on this rank, the problem %d", (int)run.path.x.size(), (int)mine);
  std::vector<double> local(dof_record * mine);
  for (size_t i = 0; i < mine; ++i) {
    std::memcpy(&local[dof_record * i], &keys[4 * i], 4 * sizeof(double));
    local[dof_record * i + 4] = run.path.x[i];
    local[dof_record * i + 5] = run.path.t[i];
    local[dof_record * i + 6] = before ? run.path.x_before[i] : 0.0;
  }
  std::vector<double> body, records;
  PetscCall(gather_to_root(comm, local, &records));
  if (rank == 0) {
    body = encode_run(run);
    body.push_back(static_cast<double>(problem.global_dofs()));
    body.insert(body.end(), records.begin(), records.end());
  }
  int error = 0;  // (rank 0's errno)
  if (rank == 0) {
    const uint64_t scene_size = run.scene.size(), body_size = body.size();
    std::string bytes(magic, magic_size);
    bytes.append(reinterpret_cast<const char*>(&scene_size), 8).append(run.scene);
    bytes.append(reinterpret_cast<const char*>(&body_size), 8);
    bytes.append(reinterpret_cast<const char*>(body.data()), body_size * sizeof(double));
    if (!replace_file(file, bytes)) error = errno ? errno : EIO;  // the previous checkpoint or this one
  }
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm));
  PetscCheck(!error, comm, PETSC_ERR_FILE_WRITE, "cannot write the checkpoint %s: %s", file.c_str(), std::strerror(error));
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

namespace {

// Rank 0 reads the whole file and every rank gets its bytes, so that the checks on them fail
// alike everywhere.
PetscErrorCode broadcast_file(MPI_Comm comm, const std::string& file, std::string* bytes) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  long long size = -1;
  if (rank == 0) {
    if (FILE* f = std::fopen(file.c_str(), "rb")) {
      if (std::fseek(f, 0, SEEK_END) == 0) size = std::ftell(f);
      if (size >= 0 && size < INT_MAX) {
        bytes->resize(size);
        std::rewind(f);
        if (std::fread(&(*bytes)[0], 1, size, f) != static_cast<size_t>(size)) size = -1;
      }
      std::fclose(f);
    }
  }
  PetscCallMPI(MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, comm));
  PetscCheck(size >= 0 && size < INT_MAX, comm, PETSC_ERR_FILE_OPEN,
             "cannot read the checkpoint %s (a run writes it into its -output_dir)", file.c_str());
  bytes->resize(size);
  PetscCallMPI(MPI_Bcast(&(*bytes)[0], static_cast<int>(size), MPI_BYTE, 0, comm));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode read_checkpoint(const std::string& file, const std::string& scene, const assembly::Problem& problem,
                               SavedRun* run) {
  MPI_Comm comm = problem.comm();
  PetscFunctionBeginUser;
  std::string bytes;
  PetscCall(broadcast_file(comm, file, &bytes));

  // Every rank has the same bytes: the checks below fail alike on all of them.
  uint64_t scene_size = 0, body_size = 0;
  const bool has_magic = bytes.size() >= magic_size + 8;
  int format = has_magic && bytes.compare(0, magic_size, magic) == 0 ? format_now : 0;
  for (int k = 0; k < format_now - 1 && has_magic && format == 0; ++k)
    if (bytes.compare(0, magic_size, older_magic[k]) == 0) format = k + 1;
  const bool of_cgc = has_magic && bytes.compare(0, magic_size - 1, magic, magic_size - 1) == 0;  // (but the format digit)
  PetscCheck(format > 0 || !of_cgc, comm, PETSC_ERR_FILE_UNEXPECTED,
             "the checkpoint %s is of format %c, written by another version of cgc; this one reads formats 1 to 5",
             file.c_str(), bytes[magic_size - 1]);
  PetscCheck(format > 0, comm, PETSC_ERR_FILE_UNEXPECTED, "%s is not a cgc checkpoint", file.c_str());
  std::memcpy(&scene_size, &bytes[magic_size], 8);
  const size_t body_at = magic_size + 8 + scene_size + 8;
  PetscCheck(scene_size <= bytes.size() && body_at <= bytes.size(), comm, PETSC_ERR_FILE_UNEXPECTED,
             "the checkpoint %s is truncated", file.c_str());
  const std::string saved_scene = bytes.substr(magic_size + 8, scene_size);  // (scene may be run->scene)
  PetscCheck(saved_scene == scene, comm, PETSC_ERR_USER_INPUT,
             "the checkpoint %s is of another scene: it was written by\n  %s\nthis run is\n  %s", file.c_str(),
             saved_scene.c_str(), scene.c_str());
  run->scene = saved_scene;
  std::memcpy(&body_size, &bytes[body_at - 8], 8);
  PetscCheck(body_size * sizeof(double) == bytes.size() - body_at, comm, PETSC_ERR_FILE_UNEXPECTED,
             "the checkpoint %s is truncated", file.c_str());
  std::vector<double> body(body_size);
  std::memcpy(body.data(), &bytes[body_at], body_size * sizeof(double));
  Cursor in(body.data(), body.size());
  size_t dofs = 0;
  PetscCall(guard(comm, [&] {
    try {
      decode_run(in, format, run);
      dofs = in.count(dof_record_of(format));
    } catch (const std::runtime_error&) {
      throw std::runtime_error("the checkpoint " + file + " is truncated");
    }
  }));
  PetscCheck(dofs == static_cast<size_t>(problem.global_dofs()), comm, PETSC_ERR_USER_INPUT,
             "the checkpoint %s has %zu free dofs, this mesh %d: written on another mesh", file.c_str(), dofs,
             (int)problem.global_dofs());
  int found = place_dofs(in.here(), dofs, dof_record_of(format), problem.dof_positions(), &run->path), all;
  PetscCallMPI(MPI_Allreduce(&found, &all, 1, MPI_INT, MPI_LAND, comm));
  PetscCheck(all, comm, PETSC_ERR_USER_INPUT,
             "the checkpoint %s does not fit this mesh: a node's position is not among its dofs", file.c_str());
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
