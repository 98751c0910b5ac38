#pragma once
// A whole file replaced so that a reader, or a run killed at any moment (SIGKILL, a queue's
// time limit), finds either the file as it was or as it is now, never half written: the bytes
// go to PATH.tmp beside it, are flushed to the disk, and the temporary is renamed over PATH (a
// rename within a directory is atomic on POSIX file systems).
#include <string>

namespace cgc {

// Returns false (errno says why) when the temporary cannot be written or renamed: then PATH is
// as it was and the temporary is removed.
bool replace_file(const std::string& path, const std::string& bytes);

// For writers that make the file themselves (HDF5): they write replacement_of(PATH), close it,
// and finish_replacing(PATH) flushes and renames it (false: removed, PATH as it was).
std::string replacement_of(const std::string& path);
bool finish_replacing(const std::string& path);

}  // namespace cgc
