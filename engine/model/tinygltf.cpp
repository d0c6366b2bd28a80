// The one definition of tinygltf's functions. frond compiles it rather than linking Debian's
// libtinygltf.so so that the sanitizer builds (and later the fuzz target) instrument the parser
// that reads users' files, and so that the configuration in tinygltf_include.h is the one used.
#define TINYGLTF_IMPLEMENTATION
#include "engine/model/tinygltf_include.h"
