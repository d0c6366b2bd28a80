// Writing a whole file so that a failure leaves nothing behind that looks complete: the bytes
// go to `path`.tmp, which is renamed over `path` only once written and closed.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "engine/base/result.h"

namespace frond {

inline Result<bool> writeFileAtomically(const std::string& path, std::string_view bytes) {
    const std::string tmp = path + ".tmp";
    std::FILE* file = std::fopen(tmp.c_str(), "wb");
    if (!file) return Error{path + ": cannot write (" + std::strerror(errno) + ")"};
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    const int savedErrno = errno;
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed) {
        std::remove(tmp.c_str());
        return Error{path + ": cannot write (" + std::strerror(written ? errno : savedErrno) + ")"};
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::remove(tmp.c_str());
        return Error{path + ": cannot write (" + reason + ")"};
    }
    return true;
}

}  // namespace frond
