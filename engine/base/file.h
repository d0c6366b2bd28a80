// Writing files so that a failure leaves nothing behind that looks complete and replaces nothing
// that was not a file: the bytes go to a temporary created beside the target (exclusively, so
// no existing file or planted link is ever opened), every write and the close are checked, and
// only then is the temporary renamed over the target. No fsync: a full disk fails the write
// itself, and a frame sequence is not worth a disk flush a file. A target that exists and is
// not a regular file (a device such as /dev/full, a FIFO, a directory) or is a symbolic link is
// refused: frond neither writes through a link nor replaces one. Once an interrupt was asked
// for (engine/base/interrupt.h) nothing more is put in place. POSIX.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/base/input_file.h"
#include "engine/base/interrupt.h"
#include "engine/base/result.h"

namespace frond {

// Why `path` may not be written: it is a symbolic link, or exists and is not a regular file.
// Fine when it is absent or a regular file. The error names the path.
inline Status checkOutputPath(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return {};
        return Error{path + ": cannot write (" + std::strerror(errno) + ")"};
    }
    if (S_ISREG(st.st_mode)) return {};
    if (S_ISLNK(st.st_mode)) return Error{path + ": is a symbolic link; not writing through or replacing it"};
    return Error{path + ": is " + fileKind(st) + ", not a regular file; not replacing it"};
}

// A file written whole to `temporary`, beside `path`, and not yet in place.
struct PendingFile {
    std::string path, temporary;
};

namespace detail {

// A name beside `path` that no one else uses now: path.XXXXXX.tmp, created with O_EXCL.
inline int createTemporary(const std::string& path, std::string& name) {
    static std::atomic<unsigned> counter{0};
    static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    unsigned long long seed = (unsigned long long)::getpid() * 2654435761ull ^ (unsigned long long)std::time(nullptr);
    for (int attempt = 0; attempt < 100; ++attempt) {
        unsigned long long x = seed + 0x9e3779b97f4a7c15ull * (counter.fetch_add(1) + 1);
        std::string suffix;
        for (int i = 0; i < 6; ++i, x /= 36) suffix += digits[x % 36];
        name = path + "." + suffix + ".tmp";
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666);
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    return -1;
}

inline Error cannotWrite(const std::string& path, int error) {
    return Error{path + ": cannot write (" + std::strerror(error) + ")"};
}

}  // namespace detail

// Writes `bytes` to a new temporary beside `path`; on any failure the temporary is removed and
// the error names `path` and the reason. `path` itself is checked (checkOutputPath), not touched.
inline Result<PendingFile> writeTemporaryFile(const std::string& path, std::string_view bytes) {
    if (Status writable = checkOutputPath(path); !writable) return Error{writable.error()};
    PendingFile file{path, {}};
    const int fd = detail::createTemporary(path, file.temporary);
    if (fd < 0) return detail::cannotWrite(path, errno);
    int error = 0;
    for (size_t done = 0; done < bytes.size() && error == 0;) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n > 0) done += size_t(n);
        else if (n < 0 && errno != EINTR) error = errno;
        else if (n == 0) error = EIO;
    }
    if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
    if (error != 0) {
        ::unlink(file.temporary.c_str());
        return detail::cannotWrite(path, error);
    }
    return file;
}

// Removes the temporary; the target is left as it was.
inline void discardFile(const PendingFile& file) { ::unlink(file.temporary.c_str()); }

// Renames the temporary over the target, after checking the target again and that no interrupt
// was asked for; on failure the temporary is removed and the target left as it was.
inline Status commitFile(const PendingFile& file) {
    Status done = checkOutputPath(file.path);
    if (done && interruptSignal() != 0) done = Error{file.path + ": not written (interrupted)"};
    if (done && std::rename(file.temporary.c_str(), file.path.c_str()) != 0)
        done = detail::cannotWrite(file.path, errno);
    if (!done) discardFile(file);
    return done;
}

// Writes `path` whole or not at all: writeTemporaryFile, then commitFile.
inline Status writeFileAtomically(const std::string& path, std::string_view bytes) {
    Result<PendingFile> file = writeTemporaryFile(path, bytes);
    if (!file) return Error{file.error()};
    return commitFile(*file);
}

// Files written to their temporaries that go into place together or not at all; whatever is
// neither committed nor taken when this is destroyed is discarded.
class PendingFiles {
public:
    PendingFiles() = default;
    PendingFiles(PendingFiles&& other) noexcept : files_(std::exchange(other.files_, {})) {}
    PendingFiles& operator=(PendingFiles&& other) noexcept {
        discard();
        files_ = std::exchange(other.files_, {});
        return *this;
    }
    ~PendingFiles() { discard(); }

    void add(PendingFile file) { files_.push_back(std::move(file)); }
    void add(PendingFiles&& more) {
        for (PendingFile& f : more.files_) files_.push_back(std::move(f));
        more.files_.clear();
    }
    size_t size() const { return files_.size(); }

    // Every target checked first, then each renamed into place in order. On a failure the files
    // this call already put in place are removed as well as every temporary: no partial set is
    // left (a file a commit replaced cannot come back). The error names the file.
    Status commit() {
        for (const PendingFile& f : files_)
            if (Status writable = checkOutputPath(f.path); !writable) {
                discard();
                return writable;
            }
        for (size_t i = 0; i < files_.size(); ++i) {
            Status ok = commitFile(files_[i]);
            if (ok) continue;
            for (size_t j = 0; j < i; ++j) ::unlink(files_[j].path.c_str());
            for (size_t j = i + 1; j < files_.size(); ++j) discardFile(files_[j]);
            files_.clear();
            return ok;
        }
        files_.clear();
        return {};
    }

    void discard() {
        for (const PendingFile& f : files_) discardFile(f);
        files_.clear();
    }

private:
    std::vector<PendingFile> files_;
};

// Creates the directory `dir` and any missing parents. Returns the outermost folder this call
// created (empty when `dir` already existed) for removeCreatedDirectories.
inline Result<std::string> createOutputDirectory(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path created;
    for (fs::path p = fs::path(dir).lexically_normal(); !p.empty() && !fs::exists(fs::symlink_status(p, ec));
         p = p.parent_path()) {
        created = p;
        if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) return Error{dir + ": cannot create the directory (" + ec.message() + ")"};
    if (!fs::is_directory(dir, ec)) return Error{dir + ": is not a directory"};
    return created.string();
}

// Removes `dir` and its parents up to `created` (createOutputDirectory's answer), each only if
// it is empty; nothing when `created` is empty.
inline void removeCreatedDirectories(const std::string& dir, const std::string& created) {
    namespace fs = std::filesystem;
    if (created.empty()) return;
    std::error_code ec;
    const fs::path stop = fs::path(created).lexically_normal();
    for (fs::path p = fs::path(dir).lexically_normal(); !p.empty(); p = p.parent_path()) {
        if (!fs::remove(p, ec)) return;  // not empty, or already gone: stop there
        if (p == stop || p == p.parent_path()) return;
    }
}

}  // namespace frond
