// hpn/temporary_files.h: the temporary files that atomic writes (hpn/atomic_file.h) have
// in flight, removed when the process is interrupted.
//
// AtomicFile registers its temporary file here while it exists. A program that wants
// SIGINT and SIGTERM to leave nothing behind (the hpn tools do) calls
// RemoveTemporaryFilesOnSignals() once at start: the handler unlinks every registered
// file, then re-raises the signal with its default action, so the process still dies of
// it (exit status 128 + N in a shell) and the targets keep their old content. A signal the
// process inherited as ignored (SIGINT in a shell's background job) stays ignored.
#ifndef HPN_TEMPORARY_FILES_H_
#define HPN_TEMPORARY_FILES_H_

#include <string>

namespace hpn {

// Installs the SIGINT and SIGTERM handlers described above.
void RemoveTemporaryFilesOnSignals();

namespace internal {

// The registry is fixed-size, as a signal handler can neither allocate nor lock: 64
// paths of up to 4095 bytes. Returns false for a path that does not fit or a 65th file
// at once (that write goes on; only an interrupt could then leave its temporary file).
bool RegisterTemporaryFile(const std::string& path);
// Forgets the path, after it was renamed or removed.
void UnregisterTemporaryFile(const std::string& path);

}  // namespace internal

}  // namespace hpn

#endif  // HPN_TEMPORARY_FILES_H_
