// Reading untrusted HDF5 files without letting libhdf5 take the process down (private to
// the core library).
//
// libhdf5 1.10.8 crashes, loops forever or allocates gigabytes on some corrupted files
// (fuzz/known_library_crashes/), inside calls no check of hpn's can precede (H5Fopen,
// H5Aexists, H5Aread of a variable-length string). So each read of an HDF5 file runs
// twice: first in a forked child of the process, under a time and a memory limit, then,
// if the child finished, in the caller. The child is a copy of the caller at that moment
// and makes the same calls, so the caller's read repeats one that is known to finish (an
// episode stream or a frame reader is checked once, at open: its child makes every read
// the handle can make, in order; see hdf5_dataset_io.cc and hdf5_observations.cc). A
// crash (a fault signal), a hang, an allocation past the memory limit or an abnormal exit
// of the child becomes one DatasetError (kCorrupted) naming the file and the object the
// child was reading; another signal (a Ctrl-C to the process group, the out-of-memory
// killer) one of kind kIo, which does not blame the file; a DatasetError the child's read
// threw is thrown as it is, and the caller does not read again (nor leak what libhdf5
// leaks on a failed read).
//
// The child: its signal handlers reset (SIGINT and SIGTERM never reach the registry of
// temporaries, hpn/temporary_files.h, and no crash handler of the program's, or a
// fuzzer's, runs in it), no core file, stdout and stderr to /dev/null, killed when the
// caller dies, and it ends with _exit: no atexit handler, static destructor or stdio
// flush of the caller's runs twice. It writes nothing but its answer on a pipe.
//
// Threads: only the forking thread lives on in the child, which may therefore use only
// locks no other thread held at the fork. glibc makes malloc and stdio safe across fork
// (its own fork handlers take and reset their locks); the lock that matters is libhdf5's
// global one. hpn's readers and writers hold Hdf5Lock around all their libhdf5 calls
// and the guard forks holding it, so no other hpn thread is inside libhdf5 then; hpn's
// parallel loops (oneTBB) never call libhdf5. A program calling libhdf5 itself from
// another thread meanwhile could leave the child blocked until its time limit.
//
// The limits: HPN_HDF5_CHECK_SECONDS (default 10) plus 1 s per 16 MiB of file, then
// SIGKILL; 0 turns the check off (the read then runs once, in the caller). Address space:
// the caller's at the fork plus twice what the file can hold uncompressed (FieldReader's
// budget) plus 256 MiB, so a length in the file that asks for gigabytes fails to allocate
// instead of filling memory.
#ifndef HPN_SRC_HDF5_READ_GUARD_H_
#define HPN_SRC_HDF5_READ_GUARD_H_

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>

#include "hpn/error.h"

namespace hpn::hdf5 {

// The lock around every libhdf5 call of hpn's, held while it lives (recursive: a guarded
// read may call another). In a check's child it takes nothing: the child has one thread,
// and the lock's owner there is the caller's thread, which the child does not have.
class Hdf5Lock {
 public:
  Hdf5Lock();
  Hdf5Lock(const Hdf5Lock&) = delete;
  Hdf5Lock& operator=(const Hdf5Lock&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

// The time limit of one check of a file of `file_size` bytes, from
// HPN_HDF5_CHECK_SECONDS; nothing when it is 0 (no check). Throws hpn::InvalidArgument
// naming the variable when it is not a non-negative number.
std::optional<double> CheckSeconds(int64_t file_size);

// Runs `read` in a forked child as above, `where` naming the file (and object) it reads.
// Returns when the child's read returned or threw anything but a DatasetError: the
// caller then makes the same read. Throws the child's DatasetError; a DatasetError
// (kCorrupted) naming the object last noted (NoteReading) when the child crashed (a fault
// signal), exited abnormally, ran out of its memory limit or of time; kIo when no child
// could be started or another signal (Ctrl-C to the group, the out-of-memory killer)
// ended it. Inside a child it returns at once: the enclosing check covers the read.
void CheckInChild(const FileLocation& where, int64_t file_size, const std::function<void()>& read);

// `read()` checked in a child, then run here, under Hdf5Lock.
template <typename Read>
auto GuardedRead(const FileLocation& where, int64_t file_size, Read&& read) {
  const Hdf5Lock lock;
  CheckInChild(where, file_size, [&] { (void)read(); });
  return read();
}

// Records the object a read is about to ask libhdf5 for, so that a crash there names it;
// does nothing outside a check's child.
void NoteReading(const FileLocation& where);

}  // namespace hpn::hdf5

#endif  // HPN_SRC_HDF5_READ_GUARD_H_
