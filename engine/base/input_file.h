// Reading a user's input file (a scene, a model, a model's buffer or image) so that no input can
// hang, exhaust or mislead the reader: what is not a regular file (a FIFO, a device, a
// directory) is refused by name from stat before it is opened, and so is a file over the
// caller's size limit. And the nesting limit every JSON reader checks before it parses, so that
// no recursive parser, printer or destructor can run out of stack.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "engine/base/result.h"

namespace frond {

// How deep arrays and objects may nest in any JSON frond reads (a scene is 4 deep, a glTF 6
// plus its extras).
inline constexpr int kMaxJsonDepth = 256;

// What `st` is, for a message: "a directory", "a FIFO", ...; empty for a regular file.
inline std::string fileKind(const struct stat& st) {
    if (S_ISREG(st.st_mode)) return {};
    if (S_ISDIR(st.st_mode)) return "a directory";
    if (S_ISFIFO(st.st_mode)) return "a FIFO";
    if (S_ISCHR(st.st_mode)) return "a character device";
    if (S_ISBLK(st.st_mode)) return "a block device";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "not a regular file";
}

// The whole of `path`, at most `maxBytes` of it; `what` names it in errors ("scene file"), which
// read "PATH: cannot read WHAT: REASON". Symlinks are followed (the user named the path).
inline Result<std::string> readInputFile(const std::string& path, uint64_t maxBytes, const char* what) {
    const std::string fail = path + ": cannot read " + what + ": ";
    struct stat st = {};
    if (::stat(path.c_str(), &st) != 0)
        return Error{fail + (errno == ENOENT ? std::string("no such file") : std::strerror(errno))};
    if (!S_ISREG(st.st_mode)) return Error{fail + "it is " + fileKind(st) + ", not a regular file"};
    auto tooLarge = [&](uint64_t bytes) {
        return Error{fail + std::to_string(bytes) + " bytes, more than the limit of " +
                     std::to_string(maxBytes)};
    };
    if (uint64_t(st.st_size) > maxBytes) return tooLarge(uint64_t(st.st_size));
    // O_NONBLOCK: should the path have been swapped for a FIFO since the stat, open does not
    // wait for a writer; the fstat below then refuses it.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return Error{fail + std::strerror(errno)};
    std::string bytes;
    Status read;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        read = Error{fail + "it is " + fileKind(st) + ", not a regular file"};
    } else if (uint64_t(st.st_size) > maxBytes) {
        read = tooLarge(uint64_t(st.st_size));
    } else {
        // The file may grow while it is read: read to the limit and one byte past it.
        bytes.resize(size_t(st.st_size) + 1);
        size_t got = 0;
        while (read) {
            if (got == bytes.size()) {
                if (bytes.size() > maxBytes) {
                    read = tooLarge(bytes.size());
                    break;
                }
                bytes.resize(size_t(std::min<uint64_t>(maxBytes + 1, uint64_t(bytes.size()) * 2)));
            }
            const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) read = Error{fail + std::strerror(errno)};
            if (n <= 0) break;
            got += size_t(n);
        }
        bytes.resize(got);
    }
    ::close(fd);
    if (!read) return Error{read.error()};
    return bytes;
}

// `text` for a one-line message: at most `max` bytes, cut at a UTF-8 boundary with "..." marking
// the cut, control characters shown as '?'.
inline std::string shownPrefix(std::string_view text, size_t max) {
    size_t end = text.size();
    if (end > max) {
        end = max;
        while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
    }
    std::string out(text.substr(0, end));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return end < text.size() ? out + "..." : out;
}

// The position (1-based, as the JSON parser counts bytes in its messages) of the first `[` or
// `{` in `text` that opens a level deeper than `maxDepth`, or nothing. One pass, no recursion; brackets inside strings (escapes included) do not count.
// It does not validate: the parser that runs after it reports malformed text.
inline std::optional<size_t> findTooDeep(std::string_view text, int maxDepth = kMaxJsonDepth) {
    int depth = 0;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            for (++i; i < text.size() && text[i] != '"'; ++i)
                if (text[i] == '\\') ++i;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) return i + 1;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return std::nullopt;
}

// "nested deeper than 256 levels at byte N", the message of findTooDeep's answer.
inline std::string tooDeepMessage(size_t byte) {
    return "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (arrays and objects) at byte " +
           std::to_string(byte);
}

}  // namespace frond
