// glibc's allocator tuned for frond's frame loop. Called first thing in main, before any thread
// starts (mallopt's settings then hold for every arena the threads create).
#pragma once

namespace frond::app {

// Keeps freed memory in the process instead of returning it to the kernel every frame: a high
// trim threshold and top pad, and the largest mmap threshold glibc accepts. True when glibc
// accepted all three settings (false under a sanitizer's allocator or another libc).
bool tuneAllocator();

}  // namespace frond::app
