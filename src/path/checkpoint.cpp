#include "cgc/path/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>
#include <stdexcept>
#include <unordered_map>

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

// Reads the body in order from the file (buffered by stdio), so that no rank holds more of it
// than the run and a block of dof records; a body shorter than its counts say is a damaged file.
class Cursor {
public:
  Cursor(std::FILE* f, size_t n) : f_(f), n_(n) {}
  double next() {
    double v;
    read(&v, 1);
    return v;
  }
  size_t count(size_t record) {
    const double k = next();
    if (!(k >= 0) || k * record > static_cast<double>(n_ - i_)) throw std::runtime_error("truncated");
    return static_cast<size_t>(k);
  }
  void read(double* out, size_t n) {
    if (n > n_ - i_ || std::fread(out, sizeof(double), n, f_) != n) throw std::runtime_error("truncated");
    i_ += n;
  }

private:
  std::FILE* f_;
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

// This rank's dofs by key, to be found among the file's records of `record` doubles (the state
// before the last in the seventh, from format 5).
class OwnDofs {
public:
  OwnDofs(const std::vector<double>& keys, int record, PathCheckpoint* c)
      : c_(c), record_(record), missing_(keys.size() / 4) {
    where_.reserve(missing_);
    for (size_t i = 0; i < keys.size() / 4; ++i) where_.emplace(DofKey{keys[4 * i], keys[4 * i + 1], keys[4 * i + 2], keys[4 * i + 3]}, i);
    c->x.assign(missing_, 0.0);
    c->t.assign(missing_, 0.0);
    c->x_before.assign(record > 6 && c->before ? missing_ : 0, 0.0);
  }
  // Takes x, t (and the state before) of the records that are this rank's.
  void take(const double* records, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const double* r = records + record_ * i;
      const auto it = where_.find(DofKey{r[0], r[1], r[2], r[3]});
      if (it == where_.end()) continue;
      c_->x[it->second] = r[4];
      c_->t[it->second] = r[5];
      if (!c_->x_before.empty()) c_->x_before[it->second] = r[6];
      where_.erase(it);
      --missing_;
    }
  }
  bool all_found() const { return missing_ == 0; }

private:
  std::unordered_map<DofKey, size_t, DofKeyHash> where_;
  PathCheckpoint* c_;
  int record_;
  size_t missing_;
};

// The event of writing a checkpoint (-log_view), registered once per process.
PetscErrorCode write_event(PetscLogEvent* event) {
  static PetscLogEvent id = -1;
  PetscFunctionBeginUser;
  if (id < 0) PetscCall(PetscLogEventRegister("cgc checkpoint", PETSC_OBJECT_CLASSID, &id));
  *event = id;
  PetscFunctionReturn(0);
}

}  // namespace

namespace {

// The file's bytes before the dof records: magic, scene, the body's length, the run and the
// number of dof records.
std::string head_bytes(const SavedRun& run, PetscInt global_dofs) {
  std::vector<double> body = encode_run(run);
  body.push_back(static_cast<double>(global_dofs));
  const uint64_t scene_size = run.scene.size(), body_size = body.size() + dof_record * static_cast<uint64_t>(global_dofs);
  std::string bytes(magic, magic_size);
  bytes.append(reinterpret_cast<const char*>(&scene_size), 8).append(run.scene);
  bytes.append(reinterpret_cast<const char*>(&body_size), 8);
  bytes.append(reinterpret_cast<const char*>(body.data()), body.size() * sizeof(double));
  return bytes;
}

// Each rank's (key, x, t) records written collectively after the head, at the sum of the lower
// ranks' counts: no rank holds more than its own. MPI-IO's error text, or "" when all went well.
std::string write_records(MPI_Comm comm, const std::string& path, const std::string& head,
                          const std::vector<double>& records) {
  PetscMPIInt rank;
  MPI_Comm_rank(comm, &rank);
  long long mine = static_cast<long long>(records.size()), before = 0;
  MPI_Exscan(&mine, &before, 1, MPI_LONG_LONG, MPI_SUM, comm);
  if (rank == 0) before = 0;  // (MPI_Exscan leaves rank 0's undefined)
  MPI_File fh;
  int rc = MPI_File_open(comm, path.c_str(), MPI_MODE_WRONLY | MPI_MODE_CREATE, MPI_INFO_NULL, &fh);
  if (rc == MPI_SUCCESS) {
    rc = MPI_File_set_size(fh, 0);
    if (rc == MPI_SUCCESS && rank == 0)
      rc = MPI_File_write_at(fh, 0, head.data(), static_cast<int>(head.size()), MPI_BYTE, MPI_STATUS_IGNORE);
    const MPI_Offset at = static_cast<MPI_Offset>(head.size() + before * sizeof(double));
    const int wrote = MPI_File_write_at_all(fh, at, records.data(), static_cast<int>(mine), MPI_DOUBLE, MPI_STATUS_IGNORE);
    if (rc == MPI_SUCCESS) rc = wrote;
    const int closed = MPI_File_close(&fh);
    if (rc == MPI_SUCCESS) rc = closed;
  }
  int worst = rc == MPI_SUCCESS ? 0 : 1, any;
  MPI_Allreduce(&worst, &any, 1, MPI_INT, MPI_MAX, comm);
  if (!any) return "";
  char text[MPI_MAX_ERROR_STRING] = "failed on another rank";
  int length;
  if (rc != MPI_SUCCESS) MPI_Error_string(rc, text, &length);
  return text;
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
  // Written beside the last checkpoint and renamed over it by rank 0: the previous one or this.
  const std::string tmp = replacement_of(file);
  std::string failure = write_records(comm, tmp, head_bytes(run, problem.global_dofs()), local);
  if (failure.empty() && rank == 0 && !finish_replacing(file)) failure = std::strerror(errno ? errno : EIO);
  if (!failure.empty() && rank == 0) std::remove(tmp.c_str());
  int length = static_cast<int>(failure.size());
  PetscCallMPI(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  failure.resize(static_cast<size_t>(length), '?');
  PetscCallMPI(MPI_Bcast(failure.data(), length, MPI_CHAR, 0, comm));
  PetscCheck(failure.empty(), comm, PETSC_ERR_FILE_WRITE, "cannot write the checkpoint %s: %s", file.c_str(), failure.c_str());
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

// Every rank reads the file itself (as MPI-IO writes it: one file system for all), the same
// bytes, so the checks on them fail alike everywhere; only the opening can differ between ranks.
PetscErrorCode open_everywhere(MPI_Comm comm, const std::string& file, File* f, long long* size) {
  PetscFunctionBeginUser;
  f->reset(std::fopen(file.c_str(), "rb"));
  *size = -1;
  if (*f && std::fseek(f->get(), 0, SEEK_END) == 0) *size = std::ftell(f->get());
  if (*f && std::fseek(f->get(), 0, SEEK_SET) != 0) *size = -1;
  long long least;
  PetscCallMPI(MPI_Allreduce(size, &least, 1, MPI_LONG_LONG, MPI_MIN, comm));
  PetscCheck(least >= 0, comm, PETSC_ERR_FILE_OPEN,
             "cannot read the checkpoint %s (a run writes it into its -output_dir)", file.c_str());
  PetscFunctionReturn(0);
}

// `n` bytes at the file's position, or fewer if it ends first.
std::string bytes_of(std::FILE* f, size_t n) {
  std::string b(n, '\0');
  b.resize(std::fread(b.data(), 1, n, f));
  return b;
}

// The format of the file that starts with `head` (magic_size bytes); 0 if not a cgc checkpoint.
int format_of(const std::string& head) {
  if (head.compare(0, magic_size, magic) == 0) return format_now;
  for (int k = 0; k < format_now - 1; ++k)
    if (head.compare(0, magic_size, older_magic[k]) == 0) return k + 1;
  return 0;
}

// The run's part of the body and the dof records, this rank's taken from blocks of them.
PetscErrorCode read_body(MPI_Comm comm, const std::string& file, std::FILE* f, size_t body_size, int format,
                         const assembly::Problem& problem, SavedRun* run) {
  Cursor in(f, body_size);
  size_t dofs = 0;
  PetscFunctionBeginUser;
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
  const int record = dof_record_of(format);
  OwnDofs own(problem.dof_positions(), record, &run->path);
  constexpr size_t block = 4096;
  std::vector<double> records(record * block);
  int read_all = 1;
  for (size_t done = 0; done < dofs && read_all; done += block) {
    const size_t n = std::min(block, dofs - done);
    try {
      in.read(records.data(), record * n);
    } catch (const std::runtime_error&) {
      read_all = 0;
    }
    own.take(records.data(), n);
  }
  PetscCheck(read_all, comm, PETSC_ERR_FILE_UNEXPECTED, "the checkpoint %s is truncated", file.c_str());
  int found = own.all_found(), all;
  PetscCallMPI(MPI_Allreduce(&found, &all, 1, MPI_INT, MPI_LAND, comm));
  PetscCheck(all, comm, PETSC_ERR_USER_INPUT,
             "the checkpoint %s does not fit this mesh: a node's position is not among its dofs", file.c_str());
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode read_checkpoint(const std::string& file, const std::string& scene, const assembly::Problem& problem,
                               SavedRun* run) {
  MPI_Comm comm = problem.comm();
  File f(nullptr, std::fclose);
  long long size;
  PetscFunctionBeginUser;
  PetscCall(open_everywhere(comm, file, &f, &size));
  const std::string head = bytes_of(f.get(), magic_size + 8);
  const bool has_magic = head.size() == magic_size + 8;
  const int format = has_magic ? format_of(head) : 0;
  const bool of_cgc = has_magic && head.compare(0, magic_size - 1, magic, magic_size - 1) == 0;  // (but the format digit)
  PetscCheck(format > 0 || !of_cgc, comm, PETSC_ERR_FILE_UNEXPECTED,
             "the checkpoint %s is of format %c, written by another version of cgc; this one reads formats 1 to 5",
             file.c_str(), head[magic_size - 1]);
  PetscCheck(format > 0, comm, PETSC_ERR_FILE_UNEXPECTED, "%s is not a cgc checkpoint", file.c_str());
  uint64_t scene_size = 0, body_size = 0;
  std::memcpy(&scene_size, &head[magic_size], 8);
  const uint64_t body_at = magic_size + 8 + scene_size + 8;
  PetscCheck(scene_size <= static_cast<uint64_t>(size) && body_at <= static_cast<uint64_t>(size), comm,
             PETSC_ERR_FILE_UNEXPECTED, "the checkpoint %s is truncated", file.c_str());
  const std::string saved_scene = bytes_of(f.get(), scene_size);  // (scene may be run->scene)
  PetscCheck(saved_scene == scene, comm, PETSC_ERR_USER_INPUT,
             "the checkpoint %s is of another scene: it was written by\n  %s\nthis run is\n  %s", file.c_str(),
             saved_scene.c_str(), scene.c_str());
  run->scene = saved_scene;
  const std::string length = bytes_of(f.get(), 8);
  if (length.size() == 8) std::memcpy(&body_size, length.data(), 8);
  PetscCheck(length.size() == 8 && body_size * sizeof(double) == static_cast<uint64_t>(size) - body_at, comm,
             PETSC_ERR_FILE_UNEXPECTED, "the checkpoint %s is truncated", file.c_str());
  PetscCall(read_body(comm, file, f.get(), body_size, format, problem, run));
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
