// Atomic file replacement: every output of dosator (configuration texts, CSV, VTK, LIGGGHTS data files,
// HDF5) is written through here, so that a reader -- or the next run after a crash -- sees either the old
// file or the complete new one, never a half-written file.
//
// The content is written to `path.tmp.<pid>` in the same folder, flushed to disk (fsync), renamed over
// `path` (atomic within one file system, POSIX rename(2)), and the folder is flushed so that the rename
// itself survives a power loss. On any failure the temporary file is removed and `path` is left untouched.
//
// An existing `path` that is not a regular file (a directory, FIFO, device, socket) is refused (InputError)
// instead of replaced. A symlink is written through: the temporary file is made next to the link's final
// target and renamed onto it, so the link stays and points to the new content. Before writing, temporaries
// `TARGET.tmp.<pid>` of processes that no longer exist (a killed run) are removed; a live process's never.
#pragma once
#include <filesystem>
#include <functional>
#include <ostream>

namespace dosator {

// Replaces `path` with the file that `fill` creates at the temporary path it is given (for writers that
// open files themselves, e.g. the HDF5 library). `fill` must close the file before it returns. Exceptions
// from `fill` propagate after the temporary file is removed; I/O failures throw std::runtime_error naming
// `path`.
void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& temporary)>& fill);

// Replaces `path` with the bytes `write` puts on the stream (binary mode: no newline translation).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

} // namespace dosator
