// tiny_gltf.h (Debian's libtinygltf-dev) with its own warnings silenced, so that frond's
// -Wconversion -Wshadow stay on for frond's code. Every file of engine/model includes tinygltf
// through here, with the same configuration macros, so the one implementation (tinygltf.cpp)
// matches every use.
#pragma once

// Images are decoded by frond's own loader (gltf.cpp, stb_image from libstb) so that their size
// is checked first and every image arrives as RGBA8; nothing is written.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-variable"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wclass-memaccess"
#endif
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
