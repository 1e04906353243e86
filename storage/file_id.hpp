// Which file a path names now (device and inode), to notice that a database file was removed,
// renamed away or replaced while a connection had it open: the connection keeps writing to the
// file it opened, which is no longer the one at the path.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

namespace plans::storage {

struct FileId {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const FileId&) const = default;
};

// The file at path (symlinks followed), or nothing if there is none; errno tells why (ENOENT: no
// such file).
std::optional<FileId> file_id(const std::filesystem::path& path);

}  // namespace plans::storage
