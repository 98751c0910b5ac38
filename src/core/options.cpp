#include "cgc/core/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cgc {

namespace {
// Option families that PETSc reads lazily (KSP/PC at the first solve, viewers at the end):
// they cannot be checked before the run, PETSc reports them when unused.
bool petsc_family(const char* name) {
  static const char* prefixes[] = {"snes_", "ksp_", "pc_", "mat_", "vec_", "dm_", "petscpartitioner_", "log",
                                   "options_", "info", "malloc", "help", "viewer_", "draw", "on_error",
                                   "fp_trap", "objects", "check_pointer", "mpi", "sf_", "is_", "ts_",
                                   "petsc", "history", "memory", "no_signal", "start_in", "stop_for", "fieldsplit_",
                                   "mg_"};
  for (const char* p : prefixes)
    if (std::strncmp(name, p, std::strlen(p)) == 0) return true;
  return false;
}

// "pyramid or cone", "metis, ptscotch or simple".
std::string listing(const std::vector<const char*>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 < names.size() ? ", " : " or ") + std::string(names[i]);
  return out;
}
}  // namespace

void need(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void need(bool ok, const std::string& message, double value) {
  if (ok) return;
  char given[64];
  std::snprintf(given, sizeof given, ", got %g", value);
  throw std::invalid_argument(message + given);
}

PetscErrorCode read_choice_index(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                                 const std::vector<const char*>& names, PetscInt* index) {
  char given[256];
  PetscBool set;
  PetscFunctionBeginUser;
  // PETSc matches regardless of case and names no choices when none matches: checked here first.
  PetscCall(PetscOptionsGetString(PetscOptionsObject->options, PetscOptionsObject->prefix, name, given, sizeof given, &set));
  if (set) {
    PetscInt found = -1;
    for (size_t i = 0; i < names.size(); ++i)
      if (std::strcmp(given, names[i]) == 0) found = static_cast<PetscInt>(i);
    PetscCheck(found >= 0, PetscOptionsObject->comm, PETSC_ERR_USER_INPUT, "%s must be %s, got %s", name,
               listing(names).c_str(), given);
  }
  PetscCall(PetscOptionsEList(name, help, "", names.data(), static_cast<PetscInt>(names.size()), names[*index], index,
                              nullptr));
  PetscFunctionReturn(0);
}

PetscErrorCode accept_cgc_prefix() {
  struct Renamed {
    std::string from, to, value;
    bool flag;  // given without a value
  };
  std::vector<Renamed> renamed;
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));  // (nothing is read yet: all of them)
  for (PetscInt i = 0; i < n; ++i)
    if (std::strncmp(names[i], "cgc_", 4) == 0 && names[i][4] != '\0')
      renamed.push_back({std::string("-") + names[i], std::string("-") + (names[i] + 4), values[i] ? values[i] : "",
                         values[i] == nullptr});
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  for (const Renamed& r : renamed) {
    PetscCall(PetscOptionsSetValue(nullptr, r.to.c_str(), r.flag ? nullptr : r.value.c_str()));
    PetscCall(PetscOptionsClearValue(nullptr, r.from.c_str()));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode reject_unknown_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string unknown;
  for (PetscInt i = 0; i < n && unknown.empty(); ++i)
    if (!petsc_family(names[i])) unknown = names[i];
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(unknown.empty(), comm, PETSC_ERR_USER_INPUT,
             "unknown option -%s (run with -help for the list of options)", unknown.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode warn_unused_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  for (PetscInt i = 0; i < n; ++i)
    if (std::strncmp(names[i], "log", 3) && std::strcmp(names[i], "options_left"))
      PetscCall(PetscPrintf(comm, "warning: option -%s was never used (misspelled?)\n", names[i]));
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscFunctionReturn(0);
}

namespace {
// Options that take infinity as a value with a meaning: a rigid body (-E, -E1, -E2), no cut-off
// (-cutoff), no checkpoint before the end (-checkpoint_interval). Each is checked by its own
// component; nothing else may be infinite.
bool may_be_infinite(const std::string& name) {
  for (const char* n : {"E", "E1", "E2", "cutoff", "checkpoint_interval"})
    if (name == n) return true;
  return false;
}

// The entry `text` spelled a number that is not finite ("nan", "inf", "-inf", "1e999").
bool non_finite_number(const std::string& text, bool infinity_allowed) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return false;  // (no number: the option's reader says so)
  return std::isnan(x) || (std::isinf(x) && !infinity_allowed);
}
}  // namespace

PetscErrorCode reject_non_finite_numbers(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string option, value;
  for (PetscInt i = 0; i < n && option.empty(); ++i) {
    if (!values[i]) continue;
    std::istringstream entries(values[i]);  // (a list's entries one by one)
    for (std::string entry; option.empty() && std::getline(entries, entry, ',');)
      if (non_finite_number(entry, may_be_infinite(names[i]))) option = names[i], value = entry;
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(option.empty(), comm, PETSC_ERR_USER_INPUT, "-%s must be a finite number, got %s", option.c_str(), value.c_str());
  PetscFunctionReturn(0);
}

bool help_requested() {
  PetscBool help = PETSC_FALSE;
  return PetscOptionsHasHelp(nullptr, &help) == 0 && help;
}

namespace {
// What the error handler learnt of the error being raised, for app_main's exit.
struct ErrorReport {
  std::string app;
  std::vector<std::string> options_files;  // given on the command line
  bool user = false;        // a user's mistake: reported in one line
  bool everywhere = false;  // raised on every rank (on a communicator of them all)
};

// PETSc's own errors while it reads the options database or an options file.
bool reading_options(const char* function) { return function && std::strncmp(function, "PetscOptions", 12) == 0; }

// PETSc's messages on a value that is no number or no truth value name the value only: the
// option given it, found in the database ("" if none).
std::string option_of(const std::string& message) {
  std::string value;
  for (const std::string lead : {"Input string ", "Unknown logical value: "})
    if (message.compare(0, lead.size(), lead) == 0) value = message.substr(lead.size(), message.find(' ', lead.size()) - lead.size());
  char* all = nullptr;
  if (value.empty() || PetscOptionsGetAll(nullptr, &all) || !all) return "";
  std::istringstream words(all);
  std::string before, word, option;
  while (words >> word && option.empty()) {
    if (before.size() > 1 && before[0] == '-' && (word == value || ("," + word + ",").find("," + value + ",") != std::string::npos))
      option = before;  // (a list's entry too)
    before = word;
  }
  PetscFree(all);
  return option;
}

// "-options_file a.yaml: " for the files given, unless `text` names one of them already.
std::string files_unless_named(const std::string& text, const std::vector<std::string>& files) {
  std::string given;
  for (const std::string& f : files) {
    if (text.find(f) != std::string::npos) return "";
    given += (given.empty() ? "" : ", ") + f;
  }
  return given.empty() ? "" : "-options_file " + given + ": ";
}

PetscErrorCode one_line_errors(MPI_Comm comm, int line, const char* function, const char* file, PetscErrorCode n,
                               PetscErrorType p, const char* message, void* ctx) {
  ErrorReport& report = *static_cast<ErrorReport*>(ctx);
  if (p == PETSC_ERROR_INITIAL) {
    const bool options = reading_options(function);
    int size = 1, world = 1, rank = 0, world_rank = 0;
    MPI_Comm_size(comm, &size);
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world);
    MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    // (A file that cannot be opened or read, or is damaged, an options file, a checkpoint or a
    // mesh, is named by the user; one that cannot be written is in the -output_dir the user
    // named.)
    report.user = n == PETSC_ERR_USER_INPUT || n == PETSC_ERR_FILE_OPEN || n == PETSC_ERR_FILE_READ ||
                  n == PETSC_ERR_FILE_WRITE || n == PETSC_ERR_FILE_UNEXPECTED || options;
    // Every rank reads the same options database, but rank 0 alone a plain options file.
    const bool database = options && std::strncmp(function, "PetscOptionsInsertFile", 22) != 0;
    report.everywhere = size == world || database;
    const bool speak = options && size != world ? world_rank == 0 : rank == 0;  // one rank for all
    std::string text = message ? message : "";
    const std::string option = options ? option_of(text) : "";
    // PETSc's YAML parser names no file: the ones given are named for it.
    if (std::strncmp(function, "PetscOptionsInsert", 18) == 0) text = files_unless_named(text, report.options_files) + text;
    if (report.user && speak)
      std::fprintf(stderr, "%s: %s%s\n", report.app.c_str(), option.empty() ? "" : (option + ": ").c_str(), text.c_str());
  }
  if (report.user) return n;  // (the callers' PETSC_ERROR_REPEAT calls: nothing more to say)
  return PetscTraceBackErrorHandler(comm, line, function, file, n, p, message, nullptr);
}
}  // namespace

int app_main(int argc, char** argv, const char* help, PetscErrorCode (*run)()) {
  static ErrorReport report;  // PETSc keeps the pointer as long as the process runs
  report.app = argc > 0 ? argv[0] : "cgc";
  report.app = report.app.substr(report.app.find_last_of('/') + 1);
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strncmp(argv[i], "-options_file", 13) == 0) report.options_files.push_back(argv[i + 1]);
  // Pushed before PetscInitialize, which reads the options files, and never popped: the
  // allocator may change inside PetscInitialize (-malloc_debug).
  if (PetscPushErrorHandler(one_line_errors, &report)) return 1;
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr, help);
  if (!ierr) ierr = accept_cgc_prefix();
  if (!ierr) ierr = reject_non_finite_numbers(PETSC_COMM_WORLD);
  if (!ierr) ierr = run();
  if (!ierr) return PetscFinalize() ? 1 : 0;
  if (!report.user || !report.everywhere) {  // the other ranks may wait for this one: end them all
    MPI_Abort(MPI_COMM_WORLD, ierr);
    return ierr;
  }
  PetscBool petsc = PETSC_FALSE;
  int mpi = 0, mpi_done = 0;
  PetscInitialized(&petsc);
  if (petsc) PetscFinalize();
  MPI_Initialized(&mpi);
  MPI_Finalized(&mpi_done);
  if (mpi && !mpi_done) MPI_Finalize();  // (PetscInitialize failed after starting MPI)
  return 1;
}

}  // namespace cgc
